"""Tests of railride.comfort.window_quantile (distribution of a window's mean square).

References used as independent checks:
* Karhunen-Loève eigenvalues of the Ornstein-Uhlenbeck kernel σ²e^{−α|τ|} on [0, T]:
  λ = 2ασ²/(α² + b²) with b tan(bT/2) = α (even) or b cot(bT/2) = −α (odd)
  (H. L. Van Trees, Detection, Estimation and Modulation Theory I, 1968, sect. 3.4).
* Exact gamma / χ² quantiles (scipy.stats) for sums of equal eigenvalues.
* Monte Carlo of gamma sums, tolerance from the binomial law.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import stats
from scipy.optimize import brentq

from railride.comfort import measures as comfort
from railride.comfort import window_quantile as wq
from railride.comfort.weighting import weighting_magnitude_squared
from railride.errors import ParameterError

GRID = np.linspace(0.0, 100.0, 8001)


def sdof_psd(f: np.ndarray, fn: float, zeta: float, q: float = 1.0) -> np.ndarray:
    """One-sided PSD [unit² Hz⁻¹] of x in x'' + 2ζωn x' + ωn² x = √q·white (two-sided q)."""
    wn, w = 2 * np.pi * fn, 2 * np.pi * f
    return 2.0 * q / ((wn**2 - w**2) ** 2 + (2 * zeta * wn * w) ** 2)


# ----------------------------------------------------------------------------- KL / quantile
def ou_eigenvalues(sigma2: float, alpha: float, window: float, count: int) -> np.ndarray:
    half = window / 2.0
    values = []
    for k in range(count):
        even = brentq(lambda b: b * np.tan(b * half) - alpha,
                      k * np.pi / half + 1e-12, (k + 0.5) * np.pi / half - 1e-12)
        odd = brentq(lambda b: b / np.tan(b * half) + alpha,
                     (k + 0.5) * np.pi / half + 1e-12, (k + 1) * np.pi / half - 1e-12)
        values += [2 * alpha * sigma2 / (alpha**2 + even**2),
                   2 * alpha * sigma2 / (alpha**2 + odd**2)]
    return np.sort(values)[::-1]


def test_karhunen_loeve_eigenvalues_of_ornstein_uhlenbeck_closed_form():
    sigma2, alpha, window = 1.0, 2.0, 5.0
    f = np.linspace(0.0, 200.0, 200001)
    psd = 4 * sigma2 * alpha / (alpha**2 + (2 * np.pi * f) ** 2)
    lam = wq.karhunen_loeve_eigenvalues(f, psd, window, n_nodes=256)[:10]
    # the Nyström error of the kinked OU kernel decreases as 1/n: measured 4e-4 at n = 64
    # and <= 4e-5 at n = 256 for the first 10 eigenvalues -> rtol 1e-4 at n = 256
    assert_allclose(lam, ou_eigenvalues(sigma2, alpha, window, 5)[:10], rtol=1e-4)


def test_karhunen_loeve_trace_equals_window_times_variance():
    f = GRID
    psd = sdof_psd(f, 1.0, 0.1)
    lam = wq.karhunen_loeve_eigenvalues(f, psd, 5.0, n_nodes=128)
    # trace of the Nyström matrix is n·h·R_L(0) = T·σ_L², exact by construction, with σ_L²
    # the full-grid trapezoid sum restricted to f <= f_L = n/(4T) = 6.4 Hz
    weights = np.zeros_like(f)
    weights[:-1] += np.diff(f) / 2
    weights[1:] += np.diff(f) / 2
    low = f <= 128 / 20.0
    assert_allclose(lam.sum() / 5.0, np.sum((psd * weights)[low]), rtol=1e-12)


def test_karhunen_loeve_rejects_odd_node_count():
    with pytest.raises(ParameterError, match=r"n_nodes = .*: expected an even integer >= 2"):
        wq.karhunen_loeve_eigenvalues(GRID, np.ones_like(GRID), 5.0, n_nodes=33)


@pytest.mark.parametrize(
    ("weights", "powers", "reference"),
    [
        ([2.0], [0.5], stats.chi2.ppf(0.95, 1)),                 # one χ²(1)
        ([1.0, 1.0, 1.0], [0.5, 0.5, 0.5], stats.gamma.ppf(0.95, 1.5)),
        ([2.0] * 40, [0.5] * 40, stats.chi2.ppf(0.95, 40)),
        ([0.5], [7.3], stats.gamma.ppf(0.95, 7.3, scale=0.5)),
    ],
)
def test_quadratic_form_inversion_is_exact_for_gamma_sums(weights, powers, reference):
    q = wq.quadratic_form_quantile(np.array([weights]), np.array([powers]), 0.95)
    # the contour inversion converges exponentially; 1e-10 leaves room for round-off
    assert_allclose(q, reference, rtol=1e-10)


def test_quadratic_form_inversion_against_monte_carlo_unequal_weights():
    a = np.array([[1.0, 0.3, 0.05]])
    p = np.array([[0.5, 0.5, 10.0]])
    q = wq.quadratic_form_quantile(a, p, 0.95)[0]
    rng = np.random.default_rng(20240611)
    n = 1_000_000
    sample = (a[0] * rng.gamma(p[0], size=(n, 3))).sum(axis=1)
    frac = np.mean(sample <= q)
    # binomial standard error of the empirical CDF at the true quantile; 4 SE
    assert abs(frac - 0.95) < 4 * np.sqrt(0.95 * 0.05 / n)


def test_window_rms_quantile_is_the_engine_of_window_rms_p95():
    # the measure applies the weighting and calls the engine: same numbers, bit for bit
    f = GRID
    psd = np.stack([sdof_psd(f, 1.0, 0.1), sdof_psd(f, 4.0, 0.3)])
    weighted = psd * weighting_magnitude_squared("wb", f)
    assert_allclose(wq.window_rms_quantile(f, weighted, 5.0, 0.95),
                    comfort.window_rms_p95(f, psd, "wb"), rtol=0, atol=0)
    assert_allclose(wq.window_rms_quantile_gamma(f, weighted, 5.0, 0.95),
                    comfort.window_rms_p95_gamma(f, psd, "wb"), rtol=0, atol=0)
