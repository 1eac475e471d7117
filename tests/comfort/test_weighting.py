"""Tests of railride.comfort.weighting against the standards' tables and closed forms."""

import math
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import signal as sps

from railride.comfort.digital_weighting import (
    digital_weighting,
    digital_weighting_error,
    minimum_sample_rate_hz,
)
from railride.comfort.weighting import (
    WEIGHTING_NAMES,
    analog_weighting,
    weighting_magnitude_squared,
    weighting_response,
)
from railride.errors import AccuracyWarning, ParameterError

# Independent reference: ISO 2631-1:1997, Table 3 (principal frequency weightings),
# one-third-octave band centres 0.1-80 Hz, weighting factors x 1000 as printed (3
# significant figures; 4 digits above 1000). Transcribed from a public copy of the table;
# that copy prints Wd(10 Hz) = 212, out of line with its neighbours (the 1/f slope above
# 2 Hz gives 253 * 8/10 = 202) and with ISO 2631-1, which prints 202: 202 is used.
ISO2631_TABLE3_F_HZ = np.array([
    0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5,
    3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0,
])
ISO2631_TABLE3_WK_X1000 = np.array([
    31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531, 631,
    804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132,
])
ISO2631_TABLE3_WD_X1000 = np.array([
    62.4, 97.3, 158, 243, 365, 530, 713, 853, 944, 992, 1011, 1008, 968, 890, 776,
    642, 512, 409, 323, 253, 202, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1,
])


@pytest.mark.parametrize(
    ("name", "table"), [("wk", ISO2631_TABLE3_WK_X1000), ("wd", ISO2631_TABLE3_WD_X1000)]
)
def test_iso2631_table3(name, table):
    # The table is printed to 3 significant figures: half a unit in the last place is
    # at most 0.5 % (for a value of 100), so rtol = 5e-3. Evaluated at the nominal band
    # centres (at the exact 10^(n/10) centres the table is matched less well).
    computed = 1000.0 * np.abs(weighting_response(name, ISO2631_TABLE3_F_HZ))
    assert_allclose(computed, table, rtol=5e-3)


def test_wd_not_wk():
    # The two tables differ by far more than their rounding: a swap would be caught.
    assert not np.allclose(ISO2631_TABLE3_WK_X1000, ISO2631_TABLE3_WD_X1000, rtol=0.05)


def _en12299_wb_closed_form(f):
    """EN 12299 Wb written independently, in the standard's normalised layout.

    Ha: s^2/(s^2 + w1 s/Q1 + w1^2); Hl: 1/(1 + s/(Q1 w2) + s^2/w2^2);
    Ht: (1 + s/w3)/(1 + s/(Q2 w4) + s^2/w4^2);
    Hs: K (1 + s/(Q3 w5) + s^2/w5^2)/(1 + s/(Q4 w6) + s^2/w6^2), K = 0.4.
    """
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * x for x in (0.4, 100.0, 16.0, 16.0, 2.5, 4.0))
    q1, q2, q3, q4, k = 0.71, 0.63, 0.8, 0.8, 0.4
    ha = s**2 / (s**2 + w1 * s / q1 + w1**2)
    hl = 1.0 / (1.0 + s / (q1 * w2) + (s / w2) ** 2)
    ht = (1.0 + s / w3) / (1.0 + s / (q2 * w4) + (s / w4) ** 2)
    hs = k * (1.0 + s / (q3 * w5) + (s / w5) ** 2) / (1.0 + s / (q4 * w6) + (s / w6) ** 2)
    return ha * hl * ht * hs


def test_wb_en12299_against_closed_form():
    # Second, independently written form of eqs 70-71 (EN 12299): equal to round-off.
    f = np.geomspace(0.05, 500.0, 300)
    assert_allclose(weighting_response("wb", f), _en12299_wb_closed_form(f), rtol=1e-12)


def test_wb_asymptotes_and_normalisation():
    # Hb = Wb / Wa: DC gain K = 0.4 (eq 71 normalisation) and, above f4, the
    # velocity-proportional asymptote K (f6/f5)^2 * f3 / f = 1.024 * 16 / f (ISO 8041 K).
    hb_low = np.abs(weighting_response("wb", [1e-3]) / weighting_response("wa", [1e-3]))
    assert_allclose(hb_low, 0.4, rtol=1e-4)  # corrections O((f/f5)^2) = 2e-7
    f_high = 1e4
    hb_high = np.abs(weighting_response("wb", [f_high]) / weighting_response("wa", [f_high]))
    # relative corrections O((f4/f)^2, (f5/f)^2) ~ 3e-6
    assert_allclose(hb_high * f_high, 1.024 * 16.0, rtol=1e-4)
    # ISO 2631-4 Wb shares both asymptotes (K = 1.024 high-frequency gain).
    for f in (1e-3, f_high):
        r = np.abs(weighting_response("wb_iso2631", [f]) / weighting_response("wb", [f]))
        assert_allclose(r, 1.0, rtol=2e-3)  # Q1 0.71 vs 1/sqrt(2): <0.5 % at 1e-3 Hz


def test_wb_en_vs_iso_differ_where_expected():
    centres = 1000.0 ** (np.arange(-4, 21) / 10.0)  # 1/3-octave centres 0.4 ... 100 Hz
    en = np.abs(weighting_response("wb", centres))
    iso = np.abs(weighting_response("wb_iso2631", centres))
    ratio = iso / en
    # At f = f3 = f4 = 16 Hz the transition magnitude is Q4 sqrt(2): ratio 0.55/0.63
    # times the step ratio (both steps within 1 % of 1.024 there).
    i16 = int(np.argmin(np.abs(centres - 16.0)))
    assert_allclose(ratio[i16], 0.55 / 0.63, rtol=0.02)
    # Near the step (2.5-4 Hz) the Q's (0.9/0.95 vs 0.8/0.8) differ: a visible change.
    assert np.max(np.abs(ratio[(centres > 2) & (centres < 6)] - 1.0)) > 0.02
    # Far from all corners they agree (below 0.8 Hz within 3 %).
    assert_allclose(ratio[centres < 0.8], 1.0, rtol=0.03)


def test_wa_closed_form_at_f1():
    # 2nd-order high-pass at its corner: HP(i w1) = -w1^2 / (i w1^2 / Q) = i Q, so
    # |Wa(f1)| = Q1 = 0.71; the 100 Hz low-pass changes it by O((f1/f2)^2) = 1.6e-5.
    h = weighting_response("wa", [0.4])[0]
    assert_allclose(abs(h), 0.71, rtol=1e-4)
    assert_allclose(np.angle(h), math.pi / 2, atol=1e-2)  # +90 deg, less 0.3 deg LP lag


def _sperling_b(f):
    f = np.asarray(f, dtype=float)
    num = 1.911 * f**2 + (0.25 * f**2) ** 2
    den = (1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2
    return 0.588 * np.sqrt(num / den)


def test_sperling_magnitude_is_the_published_formula():
    f = np.geomspace(0.1, 100.0, 200)
    assert_allclose(np.abs(weighting_response("sperling_vertical", f)), _sperling_b(f), rtol=1e-12)
    assert_allclose(
        np.abs(weighting_response("sperling_lateral", f)), 1.25 * _sperling_b(f), rtol=1e-12
    )
    # minimum phase realisation: all zeros in the closed left half-plane
    assert np.all(analog_weighting("sperling_vertical").zeros.real <= 0.0)


@pytest.mark.parametrize("name", WEIGHTING_NAMES)
def test_zpk_and_magnitude_squared_consistent(name):
    f = np.geomspace(0.05, 300.0, 100)
    aw = analog_weighting(name)
    _, h = sps.freqs_zpk(aw.zeros, aw.poles, aw.gain, worN=2 * np.pi * f)
    assert_allclose(h, weighting_response(name, f), rtol=1e-9)  # round-off of two paths
    assert np.all(aw.poles.real < 0.0)
    assert_allclose(weighting_magnitude_squared(name, f), np.abs(h) ** 2, rtol=1e-9)


def test_vectorised_shape():
    f = np.ones((3, 4))
    assert weighting_response("wk", f).shape == (3, 4)


# Error bounds, magnitude [dB] and phase [deg], as measured when the design was made: this
# test is their specification; the digital_weighting docstring and docs/accuracy.md
# (section 4) report them.
DOCUMENTED = {
    200: {"wb": (4.9, 27), "wb_iso2631": (4.6, 25), "wd": (5.3, 20), "wk": (5.1, 25),
          "wa": (1.3, 17), "sperling_vertical": (0.37, 1.2)},
    500: {"wb": (0.48, 2.8), "wb_iso2631": (0.45, 2.5), "wd": (0.51, 2.0), "wk": (0.49, 2.6),
          "wa": (0.11, 1.7), "sperling_vertical": (0.057, 0.18)},
    1000: {"wb": (0.11, 0.66), "wb_iso2631": (0.11, 0.6), "wd": (0.12, 0.5),
           "wk": (0.12, 0.62), "wa": (0.03, 0.4), "sperling_vertical": (0.014, 0.044)},
}


@pytest.mark.parametrize("fs", [200, 500, 1000])
@pytest.mark.parametrize("name", ["wa", "wb", "wb_iso2631", "wd", "wk", "sperling_vertical"])
def test_digital_matches_analog_within_documented_error(fs, name):
    # Independent evaluation of the ratio (not digital_weighting_error) on the band
    # 0.4 (0.5 Sperling) .. min(80 (30), 0.4 fs); the documented figures are rounded up
    # to 2 significant figures, so a 5 % margin covers the rounding only.
    lo, top = (0.5, 30.0) if name.startswith("sperling") else (0.4, 80.0)
    f = np.linspace(lo, min(top, 0.4 * fs), 3001)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        dw = digital_weighting(name, fs)
    _, hd = sps.sosfreqz(dw.sos, worN=f, fs=fs)
    ratio = hd / weighting_response(name, f)
    mag_db, ph_deg = DOCUMENTED[fs][name]
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) <= 1.05 * mag_db
    assert np.max(np.abs(np.angle(ratio, deg=True))) <= 1.05 * ph_deg
    err = digital_weighting_error(name, fs)
    assert err.max_magnitude_error_db <= 1.05 * mag_db
    assert err.band_hz == (lo, min(top, 0.4 * fs))


def test_digital_error_decreases_with_fs():
    e = [digital_weighting_error("wb", fs).max_magnitude_error_db for fs in (500, 1000, 2000)]
    # bilinear warping error ~ (f/fs)^2: each doubling cuts it by about 4
    assert e[0] > 3 * e[1] > 9 * e[2]


@pytest.mark.parametrize(("name", "f_sine"), [("wb", 5.0), ("wk", 1.0), ("wd", 12.5)])
def test_sine_steady_state_gain(name, f_sine):
    fs = 500.0
    t = np.arange(int(60 * fs)) / fs
    x = np.sin(2 * np.pi * f_sine * t)
    y = digital_weighting(name, fs).apply(x)
    # steady state: discard 30 s (slowest pole: 0.4 Hz high-pass, time constant
    # 1/(zeta w1) = 0.56 s, so the transient is below e^-50)
    keep = t >= 30.0
    phase = 2 * np.pi * f_sine * t[keep]
    basis = np.column_stack([np.sin(phase), np.cos(phase)])
    coef, *_ = np.linalg.lstsq(basis, y[keep], rcond=None)
    gain = complex(coef[0], coef[1])  # a sin + b cos = Im(G e^{iwt}), G = a + i b
    h_digital = digital_weighting(name, fs).response([f_sine])[0]
    assert_allclose(abs(gain), abs(h_digital), rtol=1e-6)  # exact steady state of the IIR
    assert_allclose(np.angle(gain), np.angle(h_digital), atol=1e-6)
    # and the analog gain within the documented 0.48 dB (fs = 500 Hz table), i.e. 5.7 %
    assert_allclose(abs(gain), abs(weighting_response(name, [f_sine])[0]), rtol=0.057)


def test_apply_axis():
    dw = digital_weighting("wb", 500.0)
    x = np.random.default_rng(1).standard_normal((2, 1000))
    assert_allclose(dw.apply(x.T, axis=0).T, dw.apply(x, axis=-1), rtol=1e-12)


def test_bad_name_lists_valid_ones():
    with pytest.raises(ParameterError, match=r"name = 'wz': expected one of .*'wb', 'wb_iso2631'"):
        weighting_response("wz", [1.0])
    with pytest.raises(ParameterError, match="expected one of 'wa'"):
        digital_weighting("WB", 500.0)


def test_fs_too_low():
    assert minimum_sample_rate_hz("wb") == 100.0
    with pytest.raises(ParameterError, match=r"fs_hz = 50\.0 Hz: expected fs_hz >= 100 Hz"):
        digital_weighting("wb", 50.0)
    with pytest.raises(ParameterError, match=r"fs_hz >= 75 Hz"):
        digital_weighting("sperling_vertical", 60.0)
    expected = r"fs_hz = nan Hz: expected a positive, finite sampling rate"
    with pytest.raises(ParameterError, match=expected):
        digital_weighting("wb", float("nan"))


def test_low_fs_warns():
    with pytest.warns(AccuracyWarning, match="only up to 60 Hz"):
        digital_weighting("wb", 150.0)


def test_nonfinite_frequency():
    expected = r"frequency_hz = nan Hz at index 1: expected finite values >= 0 Hz"
    with pytest.raises(ParameterError, match=expected):
        weighting_response("wb", [1.0, np.nan])
    expected = r"frequency_hz = -1\.0 Hz at index 0: expected finite values >= 0 Hz"
    with pytest.raises(ParameterError, match=expected):
        weighting_magnitude_squared("wd", [-1.0])
    with pytest.raises(ParameterError, match="exceeds the Nyquist"):
        digital_weighting("wb", 500.0).response([300.0])
    with pytest.raises(ParameterError, match=r"signal = inf at index 1: expected finite samples"):
        digital_weighting("wb", 500.0).apply([0.0, np.inf])
    with pytest.raises(ParameterError, match="band_hz"):
        digital_weighting_error("wb", 500.0, band_hz=(10.0, 1.0))
