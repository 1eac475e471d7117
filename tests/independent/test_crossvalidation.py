r"""Time domain vs frequency domain (DESIGN.md "independent checks"; issue 4, item 3).

For the preset coach at 80, 160 and 250 km/h, a 1200 s run of
:func:`railride.timedomain.simulate.simulate`
over a seeded synthetic ORE B176 "high quality" profile (:func:`railride.track.profile.
synthesize_profile`, wavelengths 1-200 m) must reproduce :func:`railride.pipeline.ride.ride_comfort`
(eqs 65-68 of Dumitriu 2015, integrated over the SAME band, V/200 m .. V/1 m in Hz): the RMS
acceleration (eq 68) and the Wb-weighted RMS (eqs 70-71) at the carbody centre and above
both bogies, and the EN 12299 a_ZP95 estimate (Karhunen-Loeve, railride.comfort.measures)
against the 95th percentile of the 5 s RMS values of the record (railride.timedomain.evaluate).
fs = 200 Hz resolves the band (V/λmin = 69 Hz < 100 Hz at 250 km/h).

Statistical error, derived
--------------------------
*Whole-record mean square.* The profile is η(s) = Σ a_k cos(Ω_k s + φ_k), φ_k iid uniform,
a_k fixed, Ω_k on a uniform grid. Seen at speed V it is a sum of cosines at f_k = VΩ_k/2π,
uniformly spaced by Δf ≈ 1/(T_run-in + T); a linear time-invariant response (acceleration,
weighted or not) is y(t) = Σ A_k cos(2π f_k t + θ_k) with A_k = a_k |H(f_k)| (2πf_k)² |W(f_k)|
and θ_k still iid uniform. Its mean square over a record of length T is

    m̂ = Σ A_k²/2 + Σ_{j<k} A_j A_k [c(f_j − f_k, θ_j − θ_k) + c(f_j + f_k, θ_j + θ_k)]
          + Σ_k (A_k²/2) c(2f_k, 2θ_k),      c(f, θ) = (1/T)∫₀^T cos(2πft + θ) dt.

E[m̂] = Σ A_k²/2 (the frequency-domain value, up to the bin discretisation). With
B_k = A_k² and D(f) = sinc(fT) = sin(πfT)/(πfT), var c(f, θ) = D(f)²/2 for uniform θ, and
the terms are uncorrelated (their phase combinations differ), so EXACTLY

    var m̂ = Σ_{j<k} (B_j B_k/2) [D(f_j − f_k)² + D(f_j + f_k)²] + Σ_k (B_k²/8) D(2f_k)².

On the uniform grid the two double sums are an autocorrelation and a self-convolution of B
(FFT, O(K log K) for K ≈ 10⁵ components). For a zero-mean GAUSSIAN process of one-sided PSD
G the same mean square has var ≈ (1/T)∫₀^∞ G² df = Σ_k B_k²/(4ΔfT): it contains the
j = k terms (random amplitudes, D(0) = 1) that fixed amplitudes do not have. Here ΔfT ≈ 0.98
and D(dΔf) ≈ 0 for d ≥ 1, so the exact variance is about 40 times smaller than the
Gaussian one (relative SE of an RMS 0.1-0.3 % instead of 0.6-1.8 %): the Gaussian value is
conservative; we use the exact one. SE of an RMS = SE(m̂)/(2 E m̂).

*95th percentile of N window RMS values.* Within a 5 s window the response is a sum of
~6000 random-phase cosines per Hz, a Gaussian process to excellent approximation (the
fixed-amplitude correction is of relative order Δf·5 s ≈ 0.4 %), so the distribution of one
window's RMS is the one railride.comfort.measures.window_rms_p95 inverts. The sample quantile of N
values has standard error sqrt(p(1−p)/N)/pdf(q) = sqrt(p(1−p)/N)·dq/dp; dq/dp is taken by
central difference of window_rms_p95 at p = 0.94 and 0.96 on the discrete spectrum
G_k = B_k/(2Δf). Neighbouring windows are correlated: for Gaussian y the window mean
squares m_i have var m = (4/T_w²)∫₀^{T_w}(T_w − τ)R² dτ and
cov(m_i, m_{i+L}) = (2/T_w²)∫ max(0, T_w − |τ − L T_w|) R(τ)² dτ (R the autocovariance,
from B by FFT); the variance of the empirical CDF, and so of the quantile, is inflated by
at most 1 + 2Σ_{L≥1}|ρ_L| (indicator correlations do not exceed |ρ_L|); we use L ≤ 3.

Tolerance: 4 standard errors (two-sided miss probability 6e-5 per quantity) plus the
deterministic errors, each computed, not guessed:
  * simulate's input interpolation, amplitude error (2πf/fs)⁴/720 per component
    (railride.timedomain.simulate notes), power-averaged over the B_k;
  * ride_comfort's integration rtol (1e-4) and the midpoint-bin discretisation of the
    profile (Σ B_k/2 vs the integral,
    computed);
  * for weighted values, the time-domain weighting's deviation from the analog one,
    |H_eff|²/|W|² − 1 power-averaged over the B_k (railride.timedomain.evaluate's end-to-end
    response);
  * for a_P95: the KL estimate's accuracy (1e-3, railride.comfort.measures notes) and one window
    (the weighting filter's start-up, 1/N in probability).
The whole-record weighted RMS skips the first 5 s (filter start-up) and uses T − 5 s.

Measured agreement (seed = speed in km/h; td/fd − 1 over the 3 speeds × 3 points):
RMS |Δ| ≤ 0.31 % (tolerances 0.6-1.1 %, SE 0.15-0.27 %); Wb-RMS |Δ| ≤ 0.20 % (tolerances
0.5-0.95 %); a_ZP95 −3.0 % … +0.5 % (tolerances 5.9-13 %, SE 1.3-3.0 %). 8 of the 9 a_ZP95
differences are negative (mean −1.4 %, the three points of one run are strongly
correlated): a bias of ~1 % on either side cannot be excluded at this record length.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.signal import fftconvolve

from railride.comfort import measures as comfort
from railride.comfort import weighting as wt
from railride.frequency.response import carbody_response
from railride.model.assembly import assemble_model
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.timedomain import evaluate
from railride.timedomain.simulate import default_run_in, simulate
from railride.track.profile import synthesize_profile
from railride.track.registry import track_spectrum

K_SE = 4.0                     # standard errors allowed
RECORD_S = 1200.0              # record length T
FS = 200.0                     # sampling rate [Hz]
BAND_M = (1.0, 200.0)          # wavelength band of the synthetic track [m]
WINDOW_S = 5.0
P = 0.95
KL_ACCURACY = 1e-3             # railride.comfort.measures notes: a_P95 to < 1e-3
RC_RTOL = 1e-4


def exact_ms_variance(b: np.ndarray, f0: float, df: float, t: float) -> float:
    """var of the mean square over t of Σ sqrt(b_k) cos(2π(f0 + kΔf)t + θ_k), θ iid U."""
    n = b.size
    auto = fftconvolve(b, b[::-1])[n:]                    # Σ_k b_k b_{k+d}, d = 1..n-1
    diff = 0.5 * np.sum(np.sinc(np.arange(1, n) * df * t) ** 2 * auto)
    conv = fftconvolve(b, b)                              # Σ_{j+k=n} b_j b_k
    total = np.sum(conv * np.sinc((2 * f0 + np.arange(conv.size) * df) * t) ** 2)
    diag = np.sum(b**2 * np.sinc(2 * (f0 + np.arange(n) * df) * t) ** 2)
    return float(diff + 0.25 * (total - diag) + diag / 8.0)


def window_correlation_inflation(b: np.ndarray, f0: float, df: float, tw: float,
                                 lags: int = 3) -> float:
    """1 + 2 Σ|ρ_L| for the mean squares of consecutive windows of a Gaussian process."""
    n_fft = 1 << int(np.ceil(np.log2(8 * b.size)))
    spec = np.zeros(n_fft, dtype=complex)
    spec[: b.size] = b / 2
    dtau = 1.0 / (n_fft * df)
    tau = np.arange(int((lags + 1) * tw / dtau) + 1) * dtau
    r = (np.exp(2j * np.pi * f0 * tau) * np.fft.ifft(spec)[: tau.size] * n_fft).real
    r2 = r**2
    var = 4 / tw**2 * np.trapezoid(np.clip(tw - tau, 0, None) * r2, tau)
    rho = [2 / tw**2 * np.trapezoid(np.clip(tw - np.abs(tau - lag * tw), 0, None) * r2, tau)
           / var for lag in range(1, lags + 1)]
    return 1.0 + 2.0 * float(np.sum(np.abs(rho)))


@pytest.fixture(scope="module")
def model():
    return assemble_model(preset())


@pytest.mark.parametrize("speed_kmh", [80.0, 160.0, 250.0])
def test_time_domain_reproduces_frequency_domain(model, speed_kmh):
    v = speed_kmh / 3.6
    spectrum = track_spectrum("ore-b176-high")
    run_in = default_run_in(model)
    spread = model.vehicle.carbody.bogie_semi_spacing + model.vehicle.bogie.semi_wheelbase
    profile = synthesize_profile(spectrum, v * (run_in + RECORD_S) + 2 * spread + 2.0,
                                 wavelength_band_m=BAND_M, seed=int(speed_kmh))
    sim = simulate(model, profile, v, duration_s=RECORD_S, fs_hz=FS,
                   start_position_m=1.0 + spread + v * run_in, run_in_s=run_in)
    band_hz = (v / BAND_M[1], v / BAND_M[0])
    assert band_hz[1] < FS / 2
    fd = ride_comfort(model, v, track=spectrum, band_hz=band_hz, rtol=RC_RTOL,
                      measures=("a_rms", "n_mv", "n_mv_en12299"))

    # the realisation's own discrete spectrum (component frequencies, amplitudes)
    f = v * profile.wavenumber_rad_m / (2 * np.pi)
    df = f[1] - f[0]
    resp = carbody_response(model, f, v)
    w_an = np.abs(wt.weighting_response("wb", f))
    eff_ratio = np.abs(evaluate.effective_weighting_response("wb", FS, f)) ** 2 / w_an**2 - 1
    sim_err = (2 * np.pi * f / FS) ** 4 / 720
    m = evaluate.oversampling_factor(FS)
    n_win = int(WINDOW_S * FS)

    for j, h in enumerate((resp.centre, resp.bogie1, resp.bogie2)):
        acc = sim.acceleration_m_s2[j]
        b = (profile.amplitude_m * np.abs(h) * (2 * np.pi * f) ** 2) ** 2
        bw = b * w_an**2
        # --- RMS (eq 68) over the whole record
        td = np.sqrt(np.mean(acc**2))
        ref = fd.a_rms_m_s2[0, j]
        se = np.sqrt(exact_ms_variance(b, f[0], df, RECORD_S)) / (2 * b.sum() / 2)
        disc = abs(b.sum() / 2 / ref**2 - 1) / 2
        tol = K_SE * se + np.sum(b * sim_err) / b.sum() + disc + RC_RTOL
        assert_allclose(td, ref, rtol=tol, err_msg=f"a_rms {speed_kmh} km/h point {j}")
        # --- Wb-weighted RMS, skipping the filter's start-up window
        weighted = evaluate.weight_signal(acc, FS, "wb")[m * n_win:]
        td = np.sqrt(np.mean(weighted**2))
        ref = fd.a_w_rms_m_s2[0, j]
        se = np.sqrt(exact_ms_variance(bw, f[0], df, RECORD_S - WINDOW_S)) / bw.sum()
        disc = abs(bw.sum() / 2 / ref**2 - 1) / 2
        weight_err = abs(np.sum(bw * eff_ratio)) / bw.sum() / 2
        tol = K_SE * se + np.sum(bw * sim_err) / bw.sum() + disc + RC_RTOL + weight_err
        assert_allclose(td, ref, rtol=tol, err_msg=f"Wb rms {speed_kmh} km/h point {j}")
        # --- EN 12299 a_ZP95 vs the 95th percentile of the record's 5 s RMS values
        res = evaluate.evaluate_acceleration(acc, FS)
        ref = fd.a_zp95_m_s2[0, j]
        g = bw / (2 * df)
        q_lo, q_hi = (float(comfort.window_rms_p95(f, g, None, probability=p))
                      for p in (P - 0.01, P + 0.01))
        dq_dp = (q_hi - q_lo) / 0.02
        inflation = window_correlation_inflation(bw, f[0], df, WINDOW_S)
        n = res.n_windows
        se = np.sqrt(P * (1 - P) / n * inflation) * dq_dp / ref
        tol = (K_SE * se + dq_dp / n / ref + KL_ACCURACY + weight_err
               + np.sum(bw * sim_err) / bw.sum())
        assert_allclose(res.a_zp95_m_s2, ref, rtol=tol, err_msg=f"a_ZP95 {speed_kmh} km/h {j}")
        # power: the paper's eq 72 level 1.645σ is rejected by the same tolerance
        assert abs(1.6448536 * fd.a_w_rms_m_s2[0, j] / res.a_zp95_m_s2 - 1) > tol
