"""Tests of railride.timedomain.evaluate (time-domain comfort measures).

Independent checks: a sinusoid of known amplitude (weighted RMS = A/√2·|W(f)|, Sperling's
closed form), and a long seeded Gaussian record of known PSD compared with the
frequency-domain estimates of railride.comfort.measures within the record's statistical error.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.comfort import digital_weighting as dw
from railride.comfort import measures as comfort
from railride.comfort import weighting as wt
from railride.errors import ParameterError
from railride.timedomain import evaluate

FS = 1000.0


def sine(amplitude: float, f0: float, duration: float, fs: float = FS) -> np.ndarray:
    t = np.arange(int(round(duration * fs))) / fs
    return amplitude * np.sin(2 * np.pi * f0 * t)


def sperling_b_vertical(f: float) -> float:
    """Sperling's vertical B(f) written out from Forstberg (2000), independent of the code."""
    return 0.588 * np.sqrt((1.911 * f**2 + (0.25 * f**2) ** 2)
                           / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2))


# ----------------------------------------------------------------------------- sinusoid
def test_sinusoid_weighted_rms_nmvz_and_aw():
    amp, f0 = 0.5, 2.0                      # 10 whole cycles per 5 s window
    res = evaluate.evaluate_acceleration(sine(amp, f0, 100.0), FS)
    wb_digital = np.abs(dw.digital_weighting("wb", FS).response(np.array([f0])))[0]
    wb_analog = np.abs(wt.weighting_response("wb", np.array([f0])))[0]
    wk_analog = np.abs(wt.weighting_response("wk", np.array([f0])))[0]
    assert res.n_windows == 20
    # after the start-up transient of the causal filter (first window) the RMS is the
    # steady-state A/√2·|H_d(f0)|; the transient decays by e^-10 within a window -> 1e-6
    assert_allclose(res.window_rms_z_m_s2[1:], amp / np.sqrt(2) * wb_digital, rtol=1e-6)
    # the digital Wb deviates from the analog one by 0.11 dB at most up to 80 Hz at
    # 1000 Hz (weighting.digital_weighting table), far less at 2 Hz -> rtol 1e-3
    assert_allclose(res.a_zp95_m_s2, amp / np.sqrt(2) * wb_analog, rtol=1e-3)
    assert_allclose(res.n_mvz, 6 * res.a_zp95_m_s2, rtol=1e-15)
    # a_w over the whole record: the transient is 1/20 of the record -> rtol 1e-3 as above
    assert_allclose(res.a_w_m_s2, amp / np.sqrt(2) * wk_analog, rtol=1e-3)
    assert res.n_mv is None and res.a_xp95_m_s2 is None and res.wz_lateral is None


def test_sinusoid_sperling():
    amp, f0 = 0.5, 2.0
    res = evaluate.evaluate_acceleration(sine(amp, f0, 20.0), FS)
    # whole cycles per 5 s block: the periodogram holds exactly A²/2 in the f0 bin
    assert_allclose(res.wz, (100 * amp * sperling_b_vertical(f0)) ** 0.3, rtol=1e-9)
    # Sperling's original Wz = 0.896 (A³ F(f)/f)^0.1, F = 0.325 f²: the B filter
    # approximates it to 0.47 % at 2 Hz -> rtol 1e-2
    assert_allclose(res.wz, 0.896 * ((100 * amp) ** 3 * 0.325 * f0) ** 0.1, rtol=1e-2)


def test_three_axes_nmv():
    z, x, y = sine(0.4, 2.0, 30.0), sine(0.2, 1.0, 30.0), sine(0.3, 1.0, 30.0)
    res = evaluate.evaluate_acceleration(z, FS, ax=x, ay=y)
    wd = np.abs(wt.weighting_response("wd", np.array([1.0])))[0]
    assert_allclose(res.a_xp95_m_s2, 0.2 / np.sqrt(2) * wd, rtol=1e-3)   # as above
    assert_allclose(res.a_yp95_m_s2, 0.3 / np.sqrt(2) * wd, rtol=1e-3)
    expected = 6 * np.sqrt(res.a_xp95_m_s2**2 + res.a_yp95_m_s2**2 + res.a_zp95_m_s2**2)
    assert_allclose(res.n_mv, expected, rtol=1e-15)
    lateral_b = 1.25 * sperling_b_vertical(1.0)
    assert_allclose(res.wz_lateral, (100 * 0.3 * lateral_b) ** 0.3, rtol=1e-9)


def test_as_dict_is_json_ready():
    res = evaluate.evaluate_acceleration(sine(0.4, 2.0, 10.0), FS)
    d = json.loads(json.dumps(res.as_dict()))
    for key in ("n_mvz", "n_mv", "a_zp95_m_s2", "wz", "a_w_m_s2", "fs_hz", "duration_s"):
        assert key in d
    assert d["n_mv"] is None
    assert_allclose(d["n_mvz"], res.n_mvz, rtol=0)
    assert_allclose(d["duration_s"], 10.0, rtol=0)
    assert len(d["window_rms_z_m_s2"]) == 2


# ----------------------------------------------------------------------------- Gaussian record
def gaussian_record(psd_of_f, duration: float, fs: float, rng: np.random.Generator) -> np.ndarray:
    """Circular stationary Gaussian record with one-sided PSD psd_of_f (exact spectral
    synthesis: independent complex Gaussian Fourier coefficients of variance G Δf)."""
    n = int(round(duration * fs))
    freq = np.fft.rfftfreq(n, d=1.0 / fs)
    df = fs / n
    g = psd_of_f(freq)
    g[0] = 0.0
    coeff = (rng.standard_normal(freq.size) + 1j * rng.standard_normal(freq.size))
    coeff *= np.sqrt(g * df / 4.0)
    # x(t) = Σ 2·Re(c e^{iωt}) with E|c|² = G df/2: variance Σ 4·E|c|²/2 = Σ G df
    return np.fft.irfft(coeff * n, n=n)


def coach_like_psd(f: np.ndarray) -> np.ndarray:
    """Acceleration PSD with a 1.2 Hz body mode and a 9 Hz bending mode [(m s⁻²)² Hz⁻¹]."""
    def mode(fn: float, zeta: float, gain: float) -> np.ndarray:
        r = f / fn
        return gain / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    return mode(1.2, 0.15, 2e-3) + mode(9.0, 0.03, 2e-5)


def test_gaussian_record_matches_frequency_domain():
    fs, n_windows = 500.0, 2000
    rng = np.random.default_rng(12299)
    record = gaussian_record(coach_like_psd, 5.0 * n_windows, fs, rng)
    res = evaluate.evaluate_acceleration(record, fs)
    f = np.linspace(0.0, 100.0, 20001)
    psd = coach_like_psd(f)

    # a_ZP95: the fraction of 5 s windows below the frequency-domain a_P95 is, for
    # independent windows, Binomial(n, 0.95)/n with SE sqrt(0.95·0.05/n) = 0.0049. The
    # 1.2 Hz mode decorrelates in 1/(2πζf) = 0.9 s << 5 s, so neighbouring windows are
    # nearly independent; 4 SE. (The filter transient affects one window: 1/n = 5e-4.)
    a_p95 = comfort.window_rms_p95(f, psd, "wb")
    frac = np.mean(res.window_rms_z_m_s2 <= a_p95)
    assert abs(frac - 0.95) < 4 * np.sqrt(0.95 * 0.05 / n_windows)
    # power: the paper's eq 72 level 1.645σ (a_P95 is 1.23σ here) is clearly rejected
    sigma = comfort.weighted_rms(f, psd, "wb")
    assert np.mean(res.window_rms_z_m_s2 <= 1.6448536 * sigma) > 0.99

    # whole-record mean squares: relative SD of a mean square over a record of length L is
    # sqrt(∫G_w² df / L)/σ_w² (long-record limit); a_w ∝ ms^0.5 and Wz ∝ ms^0.15; 4 SD
    length = 5.0 * n_windows
    cases = (("wk", res.a_w_m_s2, 0.5), ("sperling_vertical", res.wz, 0.15))
    for name, measured, exponent in cases:
        g_w = psd * wt.weighting_magnitude_squared(name, f)
        ms = np.trapezoid(g_w, f)
        rel_sd = np.sqrt(np.trapezoid(g_w**2, f) / length) / ms
        expected = (np.sqrt(ms) if name == "wk"
                    else comfort.sperling_from_weighted_mean_square(ms))
        assert_allclose(measured, expected, rtol=4 * exponent * rel_sd + 1e-3)
        # + 1e-3: digital-vs-analog weighting error at 500 Hz below 40 Hz (< 0.1 dB)


# ----------------------------------------------------------------------------- errors
def test_nan_sample_rejected():
    x = sine(0.1, 2.0, 10.0)
    x[123] = np.nan
    with pytest.raises(ParameterError, match="az contains 1 NaN or inf samples"):
        evaluate.evaluate_acceleration(x, FS)


def test_short_record_rejected():
    with pytest.raises(ParameterError, match="expected at least one 5 s window = 5000 samples"):
        evaluate.evaluate_acceleration(np.zeros(4999), FS)


def test_low_sampling_rate_rejected():
    expected = r"fs_hz = 50\.0 Hz: expected fs_hz >= 100 Hz for weighting 'wb'"
    with pytest.raises(ParameterError, match=expected):
        evaluate.evaluate_acceleration(np.zeros(500), 50.0)


def test_bad_sampling_rate_rejected():
    expected = r"fs_hz = -1\.0 Hz: expected a positive, finite sampling rate"
    with pytest.raises(ParameterError, match=expected):
        evaluate.evaluate_acceleration(np.zeros(500), -1.0)


def test_mismatched_lengths_rejected():
    z = np.zeros(6000)
    expected = r"lengths of ax, ay = \(6000, 5999\): expected the length of az"
    with pytest.raises(ParameterError, match=expected):
        evaluate.evaluate_acceleration(z, FS, ax=np.zeros(6000), ay=np.zeros(5999))


def test_single_horizontal_axis_rejected():
    with pytest.raises(ParameterError, match="ax and ay must be given together"):
        evaluate.evaluate_acceleration(np.zeros(6000), FS, ax=np.zeros(6000))


def test_two_dimensional_input_rejected():
    with pytest.raises(ParameterError, match=r"(?s)az = .*: expected a 1-D array of samples"):
        evaluate.evaluate_acceleration(np.zeros((2, 6000)), FS)
