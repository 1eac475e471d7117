"""Tests of railride.comfort.measures (frequency-domain comfort measures).

References used as independent checks:
* Φ⁻¹(0.95) = √2·erfinv(0.9) (closed form) and its printed value 1.6448536.
* Karhunen-Loève eigenvalues of the Ornstein-Uhlenbeck kernel σ²e^{−α|τ|} on [0, T]:
  λ = 2ασ²/(α² + b²) with b tan(bT/2) = α (even) or b cot(bT/2) = −α (odd)
  (H. L. Van Trees, Detection, Estimation and Modulation Theory I, 1968, sect. 3.4).
* Exact gamma / χ² quantiles (scipy.stats) for sums of equal eigenvalues.
* Monte Carlo of exactly simulated Gaussian processes, tolerance from the binomial law.
* Sperling's original formula Wz = 0.896·(A³F(f)/f)^(1/10) for a sinusoid.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import linalg, special, stats

from railride.comfort import measures as comfort
from railride.comfort import weighting as wt
from railride.errors import ParameterError


# ----------------------------------------------------------------------------- fixtures
def sdof_psd(f: np.ndarray, fn: float, zeta: float, q: float = 1.0) -> np.ndarray:
    """One-sided PSD [unit² Hz⁻¹] of x in x'' + 2ζωn x' + ωn² x = √q·white (two-sided q).

    Its variance is q / (4 ζ ωn³).
    """
    wn, w = 2 * np.pi * fn, 2 * np.pi * f
    return 2.0 * q / ((wn**2 - w**2) ** 2 + (2 * zeta * wn * w) ** 2)


def simulate_sdof_windows(fn: float, zeta: float, q: float, fs: float, duration: float,
                          n_windows: int, rng: np.random.Generator) -> np.ndarray:
    """Independent windows of the stationary SDOF process, sampled exactly.

    Exact discretisation of the linear SDE (state transition matrix and the exact noise
    covariance, Van Loan's method), started from the stationary distribution.
    """
    wn = 2 * np.pi * fn
    a = np.array([[0.0, 1.0], [-wn**2, -2 * zeta * wn]])
    qmat = np.array([[0.0, 0.0], [0.0, q]])
    dt = 1.0 / fs
    big = linalg.expm(np.block([[-a, qmat], [np.zeros((2, 2)), a.T]]) * dt)
    phi = big[2:, 2:].T
    qd = phi @ big[:2, 2:]
    p_inf = linalg.solve_continuous_lyapunov(a, -qmat)
    chol_q = np.linalg.cholesky(qd)
    state = rng.standard_normal((n_windows, 2)) @ np.linalg.cholesky(p_inf).T
    n = int(round(duration * fs))
    out = np.empty((n_windows, n))
    for k in range(n):
        out[:, k] = state[:, 0]
        state = state @ phi.T + rng.standard_normal((n_windows, 2)) @ chol_q.T
    return out


GRID = np.linspace(0.0, 100.0, 8001)


# ----------------------------------------------------------------------------- eq 72
def test_gaussian_quantile_matches_closed_form_and_printed_value():
    ratio = comfort.nmv_gaussian_quantile(1.0) / 6.0
    # independent closed form; both are double-precision evaluations of the same number
    assert_allclose(ratio, np.sqrt(2.0) * special.erfinv(0.9), rtol=1e-13)
    # printed to 8 significant digits -> half a unit in the last digit
    assert_allclose(ratio, 1.6448536, rtol=5e-8 / 1.6448536)
    assert_allclose(comfort.nmv_gaussian_quantile([0.1, 0.2]), 6 * ratio * np.array([0.1, 0.2]),
                    rtol=1e-15)


def test_gaussian_quantile_rejects_negative_rms():
    expected = r"a_w_rms = -1\.0 m/s\^2: expected finite values >= 0 m/s\^2"
    with pytest.raises(ParameterError, match=expected):
        comfort.nmv_gaussian_quantile(-1.0)


# ----------------------------------------------------------------------------- RMS
def test_weighted_rms_of_sdof_matches_closed_form_variance():
    fn, zeta, q = 1.2, 0.1, 3.0
    f = np.linspace(0.0, 200.0, 400001)
    rms = comfort.weighted_rms(f, sdof_psd(f, fn, zeta, q), None)
    exact = np.sqrt(q / (4 * zeta * (2 * np.pi * fn) ** 3))
    # truncation at 200 Hz removes ∫ 2q/ω⁴ df ≈ 1e-9 relative; trapezoid error with
    # 200 points per half-power bandwidth is below 1e-6 -> rtol 1e-6
    assert_allclose(rms, exact, rtol=1e-6)


def test_weighted_rms_applies_callable_weighting_and_batch():
    f = np.linspace(0.0, 10.0, 1001)
    psd = np.stack([np.ones_like(f), 4.0 * np.ones_like(f)])
    rms = comfort.weighted_rms(f, psd, lambda x: 0.5 * np.ones_like(x))
    # ∫ 0.25·1 df over 10 Hz = 2.5 (trapezoid exact for constants)
    assert_allclose(rms, np.sqrt([2.5, 10.0]), rtol=1e-14)


def test_weighted_rms_named_weighting_is_weighting_module():
    f = np.linspace(0.1, 80.0, 2000)
    psd = sdof_psd(f, 1.0, 0.2)
    w2 = wt.weighting_magnitude_squared("wb", f)
    expected = np.sqrt(np.trapezoid(psd * w2, f))
    assert_allclose(comfort.weighted_rms(f, psd, "wb"), expected, rtol=1e-12)


@pytest.mark.parametrize(
    ("freq", "psd", "match"),
    [
        (np.array([0.0, 2.0, 1.0]), np.ones(3), "expected strictly increasing frequencies"),
        (np.array([0.0, 1.0, 2.0]), np.ones(4), r"shape of psd = \(4,\): expected \(\.\.\., 3\)"),
        (np.array([0.0, 1.0, 2.0]), np.array([1.0, -1.0, 1.0]),
         r"psd = -1\.0 .* at index 1: expected finite values >= 0"),
        (np.array([0.0, 1.0, 2.0]), np.array([1.0, np.nan, 1.0]),
         "psd = nan .* at index 1: expected finite values"),
        (np.array([1.0]), np.ones(1), "at least 2 frequencies"),
    ],
)
def test_bad_grid_or_psd_raise(freq, psd, match):
    with pytest.raises(ParameterError, match=match):
        comfort.weighted_rms(freq, psd, None)


def test_bad_weighting_type_raises():
    with pytest.raises(ParameterError, match=r"weighting = 3\.0: expected a weighting name"):
        comfort.weighted_rms(GRID, np.ones_like(GRID), 3.0)


@pytest.mark.parametrize(("fn", "zeta"), [(1.0, 0.05), (1.0, 0.25), (6.0, 0.7)])
def test_window_rms_p95_against_monte_carlo(fn, zeta):
    """Exactly simulated 5 s windows; fraction below the predicted a_P95 is Binomial."""
    q, fs, n_windows = 1.0, 200.0, 20000
    rng = np.random.default_rng(1000 + int(10 * fn) + int(100 * zeta))
    x = simulate_sdof_windows(fn, zeta, q, fs, 5.0, n_windows, rng)
    rms = np.sqrt(np.mean(x**2, axis=1))
    f = np.linspace(0.0, 100.0, 20001)
    predicted = comfort.window_rms_p95(f, sdof_psd(f, fn, zeta, q), None)
    frac = np.mean(rms <= predicted)
    # windows are independent -> count ~ Binomial(n, 0.95); tolerance 4 standard errors
    # (0.0062 for 20000 windows). The sampled mean square (200 Hz) differs from the
    # continuous one by O((πf/fs)²) < 1e-3 in the quantile, far inside that.
    assert abs(frac - 0.95) < 4 * np.sqrt(0.95 * 0.05 / n_windows)
    # the test has power: the paper's Gaussian 1.645σ is rejected for the narrow band
    sigma = np.sqrt(q / (4 * zeta * (2 * np.pi * fn) ** 3))
    if zeta < 0.1:
        assert abs(np.mean(rms <= 1.6448536 * sigma) - 0.95) > 0.02


def test_window_rms_p95_limits_broad_and_narrow_band():
    f = GRID
    broad = comfort.window_rms_p95(f, np.where(f <= 50.0, 1.0, 0.0), None)
    sigma_broad = np.sqrt(50.0)
    # band-limited white noise, T·B = 250: m ≈ σ²χ²(2TB)/(2TB) (prolate eigenvalues),
    # whose 95 % point gives 1.0733σ; the plunge region of ~ln(TB) eigenvalues shifts it
    # by ~1e-3 -> rtol 2e-3
    assert_allclose(broad / sigma_broad, np.sqrt(stats.chi2.ppf(0.95, 500) / 500), rtol=2e-3)
    narrow = comfort.window_rms_p95(f, sdof_psd(f, 1.0, 0.02), None)
    sigma_narrow = comfort.weighted_rms(f, sdof_psd(f, 1.0, 0.02), None)
    assert narrow / sigma_narrow > 1.5   # far above σ for a lightly damped 1 Hz mode


def test_window_rms_p95_is_insensitive_to_node_count():
    """Accuracy estimate of the eigenvalue discretisation (reported in docs/accuracy.md)."""
    f = GRID
    psd = sdof_psd(f, 1.0, 0.15) * (2 * np.pi * f) ** 4 + sdof_psd(f, 9.0, 0.05) * 1e5
    base = comfort.window_rms_p95(f, psd, None)
    fine = comfort.window_rms_p95(f, psd, None, max_nodes=512)
    # measured 2e-5 for this 1 Hz + 9 Hz spectrum; 1e-3 is the stated accuracy
    # (docs/accuracy.md, section 2, which quotes this test)
    assert_allclose(base, fine, rtol=1e-3)
    with pytest.raises(ParameterError, match=r"max_nodes = .*: expected an integer >= 32"):
        comfort.window_rms_p95(f, psd, None, max_nodes=8)


def test_gamma_approximation_close_to_exact():
    f = GRID
    psd = np.stack([sdof_psd(f, 1.0, 0.05), sdof_psd(f, 1.0, 0.2), sdof_psd(f, 4.0, 0.5)])
    exact = comfort.window_rms_p95(f, psd, None)
    gamma = comfort.window_rms_p95_gamma(f, psd, None)
    # measured deviations: -0.45 %, -0.34 %, -0.06 %: the moment-matched gamma has too
    # light a right tail for few dominant eigenvalues; pinned to catch regressions
    assert_allclose(gamma, exact, rtol=6e-3)
    assert np.all(gamma < exact)


def test_batch_axis_matches_single_calls():
    f = GRID
    psd = np.stack([sdof_psd(f, 1.0 + 0.5 * k, 0.1) for k in range(4)]).reshape(2, 2, -1)
    batch = comfort.window_rms_p95(f, psd, None)
    single = np.array([comfort.window_rms_p95(f, p, None) for p in psd.reshape(4, -1)])
    # the node count is shared across the batch (max bandwidth) -> agreement to the
    # discretisation accuracy (1e-3, see test above), not to round-off
    assert batch.shape == (2, 2)
    assert_allclose(batch.ravel(), single, rtol=1e-3)


def test_zero_psd_gives_zero():
    assert_allclose(comfort.window_rms_p95(GRID, np.zeros((2, GRID.size)), None), 0.0, atol=0)


def test_bad_window_and_probability_raise():
    expected = r"window_s = 0\.0 s: expected a positive, finite duration"
    with pytest.raises(ParameterError, match=expected):
        comfort.window_rms_p95(GRID, np.ones_like(GRID), None, window_s=0.0)
    expected = r"probability = 1\.0: expected a finite value in \(0, 1\)"
    with pytest.raises(ParameterError, match=expected):
        comfort.window_rms_p95(GRID, np.ones_like(GRID), None, probability=1.0)


# ----------------------------------------------------------------------------- N_MV
def test_mean_comfort_standard_wiring():
    f = np.linspace(0.0, 100.0, 4001)
    pz, px, py = sdof_psd(f, 1.0, 0.1), sdof_psd(f, 0.8, 0.2), sdof_psd(f, 1.5, 0.1)
    res = comfort.mean_comfort_standard(f, pz, psd_x=px, psd_y=py)
    az = comfort.window_rms_p95(f, pz, "wb")
    ax = comfort.window_rms_p95(f, px, "wd")
    ay = comfort.window_rms_p95(f, py, "wd")
    assert_allclose(res.a_zp95_m_s2, az, rtol=1e-14)
    assert_allclose(res.n_mvz, 6 * az, rtol=1e-14)
    assert_allclose(res.n_mv, 6 * np.sqrt(ax**2 + ay**2 + az**2), rtol=1e-14)
    only_z = comfort.mean_comfort_standard(f, pz, method="gamma")
    assert only_z.n_mv is None and only_z.a_xp95_m_s2 is None
    assert_allclose(only_z.a_zp95_m_s2, comfort.window_rms_p95_gamma(f, pz, "wb"), rtol=1e-14)


def test_mean_comfort_standard_errors():
    f = GRID
    expected = r"method = 'imhof': expected one of 'karhunen_loeve', 'gamma'"
    with pytest.raises(ParameterError, match=expected):
        comfort.mean_comfort_standard(f, np.ones_like(f), method="imhof")
    with pytest.raises(ParameterError, match="psd_x and psd_y must be given together"):
        comfort.mean_comfort_standard(f, np.ones_like(f), psd_x=np.ones_like(f))


@pytest.mark.parametrize(
    ("n", "verdict"),
    [(0.0, "very comfortable"), (0.999, "very comfortable"), (1.0, "comfortable"),
     (1.999, "comfortable"), (2.0, "medium"), (3.999, "medium"), (4.0, "uncomfortable"),
     (4.999, "uncomfortable"), (5.0, "very uncomfortable"), (12.0, "very uncomfortable")],
)
def test_comfort_scale_boundaries(n, verdict):
    assert comfort.comfort_verdict(n) == verdict


def test_comfort_verdict_vectorised_and_errors():
    out = comfort.comfort_verdict([0.5, 2.5, 6.0])
    assert list(out) == ["very comfortable", "medium", "very uncomfortable"]
    with pytest.raises(ParameterError, match=r"n = -0\.1: expected finite comfort indices >= 0"):
        comfort.comfort_verdict(-0.1)


# ----------------------------------------------------------------------------- Sperling, ISO
def sperling_b_vertical(f: float) -> float:
    """Sperling's vertical weighting B(f), written out here from Forstberg (2000)."""
    return 0.588 * np.sqrt((1.911 * f**2 + (0.25 * f**2) ** 2)
                           / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2))


def line_psd(f: np.ndarray, f0: float, amplitude: float) -> np.ndarray:
    """PSD of a sinusoid as one trapezoid 'hat' at grid point f0 with area A²/2."""
    psd = np.zeros_like(f)
    k = int(np.argmin(np.abs(f - f0)))
    psd[k] = amplitude**2 / 2 / (f[1] - f[0])
    return psd


def test_sperling_index_of_sinusoid():
    f = np.linspace(0.0, 40.0, 4001)
    f0, amp = 2.0, 0.5                                        # [Hz], [m/s²]
    wz = comfort.sperling_index(f, line_psd(f, f0, amp), "vertical")
    # exact for a sinusoid: Wz = (A[cm/s²]·B(f))^0.3
    assert_allclose(wz, (100 * amp * sperling_b_vertical(f0)) ** 0.3, rtol=1e-9)
    # Sperling's original formula with F(f) = 0.325 f² (0.5-5.9 Hz): the filter B only
    # approximates (0.896¹⁰F/f)^(1/3); at 2 Hz the two differ by 0.47 % -> rtol 1e-2
    original = 0.896 * ((100 * amp) ** 3 * 0.325 * f0**2 / f0) ** 0.1
    assert_allclose(wz, original, rtol=1e-2)
    lateral = comfort.sperling_index(f, line_psd(f, f0, amp), "lateral")
    assert_allclose(lateral, (100 * amp * 1.25 * sperling_b_vertical(f0)) ** 0.3, rtol=1e-9)


def test_sperling_direction_error():
    expected = "direction = 'longitudinal': expected one of 'vertical', 'lateral'"
    with pytest.raises(ParameterError, match=expected):
        comfort.sperling_index(GRID, np.ones_like(GRID), "longitudinal")


def test_iso2631_weighted_rms_of_sinusoid():
    f = np.linspace(0.0, 40.0, 4001)
    amp = 0.3
    aw = comfort.iso2631_weighted_rms(f, line_psd(f, 5.0, amp))
    wk = np.abs(wt.weighting_response("wk", np.array([5.0])))[0]
    assert_allclose(aw, amp / np.sqrt(2) * wk, rtol=1e-12)
