"""EN 12299 a_P95 on any band: right (against an independent reference) or refused (issue 10).

The reference does not use the Nyström discretisation the engine uses. A PSD G on a grid
fⱼ with trapezoid weights wⱼ is exactly the spectrum of y(t) = Σ cⱼ (aⱼ cos ωⱼt + bⱼ sin ωⱼt),
cⱼ = sqrt(Gⱼwⱼ), aⱼ, bⱼ iid N(0, 1) (same covariance R(τ) = Σ Gⱼwⱼ cos ωⱼτ as the engine's).
Its window mean square is m = zᵀQz, z = (a, b), with Q from the closed-form integrals
∫₀^T cos·cos, cos·sin, sin·sin, so m = Σ μₖ χ²(1) with μₖ the eigenvalues of Q: exact for
any band, however narrow. Two checks follow from it:

* the quantile of Σ μₖ χ²(1) (by the engine's quadratic-form solver) must match the engine
  to its documented accuracy, 1e-3 relative (docs/accuracy.md, section 2);
* a seeded Monte Carlo of Σ μₖ χ²(1) (N = 100 000 draws): the empirical CDF at the engine's
  quantile must be 0.95 within 4 binomial standard errors, 4·sqrt(0.95·0.05/N) = 0.0028.

For B·T ≪ 1 the window RMS is nearly deterministic in shape: m ≈ σ²·χ²(2)/2, so
a_P95 → σ·sqrt(ln 20) (the third check).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.comfort import window_quantile as wq
from railride.comfort.spectral import trapezoid_weights
from railride.errors import ParameterError

T = 5.0
P = 0.95
SIGMA = 1e-5  # [m s⁻²], the RMS of the example


def _cos_integral(x):
    """∫₀^T cos(x t) dt."""
    small = np.abs(x) * T < 1e-9
    return np.where(small, T, np.sin(x * T) / np.where(small, 1.0, x))


def _sin_integral(x):
    """∫₀^T sin(x t) dt."""
    small = np.abs(x) * T < 1e-9
    return np.where(small, x * T**2 / 2, (1 - np.cos(x * T)) / np.where(small, 1.0, x))


def exact_weights(f, g):
    """Eigenvalues μₖ of m = zᵀQz for the discrete-spectrum process (module docstring)."""
    c = np.sqrt(g * trapezoid_weights(f))
    w = 2 * np.pi * f
    a, b = w[:, None], w[None, :]
    cc = 0.5 * (_cos_integral(a - b) + _cos_integral(a + b))
    ss = 0.5 * (_cos_integral(a - b) - _cos_integral(a + b))
    cs = 0.5 * (_sin_integral(b + a) + _sin_integral(b - a))        # ∫ cos(a t) sin(b t)
    q = np.block([[cc, cs], [cs.T, ss]]) * np.outer(np.tile(c, 2), np.tile(c, 2)) / T
    mu = np.linalg.eigvalsh(q)
    return np.sort(mu[mu > 1e-14 * mu.max()])[::-1]


def reference_quantile(mu):
    a = 2.0 * mu[None, :]
    return float(np.sqrt(wq.quadratic_form_quantile(a, np.full(a.shape, 0.5), P))[0])


def flat_band(lo, hi, n=257):
    f = np.linspace(lo, hi, n)
    return f, np.full(f.size, SIGMA**2 / (hi - lo))


WIDTHS = [20.0, 2.0, 0.2, 0.02, 2e-3, 2e-4, 2e-5, 1e-6]
UPPER_EDGES = [20.0, 12.8, 1.0, 50.0]


@pytest.mark.parametrize("upper", UPPER_EDGES)
@pytest.mark.parametrize("width", WIDTHS)
def test_window_rms_quantile_matches_exact_reference(width, upper):
    lo = max(upper - width, 0.0)
    f, g = flat_band(lo, upper)
    got = wq.window_rms_quantile(f, g, T, P)
    assert np.isfinite(got) and got > 0
    assert_allclose(got, reference_quantile(exact_weights(f, g)), rtol=1e-3)


@pytest.mark.parametrize("centre", [0.7, 5.0, 19.99])
def test_narrow_band_limit_is_exponential(centre):
    # B·T = 5e-6: m = σ²·χ²(2)/2 to O(B·T) and O(1/(f₀T)), so a_P95 = σ·sqrt(ln 20)
    f, g = flat_band(centre - 5e-7, centre + 5e-7)
    got = float(wq.window_rms_quantile(f, g, T, P))
    assert_allclose(got, SIGMA * np.sqrt(np.log(20.0)), rtol=2e-2)


@pytest.mark.parametrize(("lo", "hi"), [(19.99, 20.0), (10.0, 20.0), (0.0, 20.0),
                                        (1.0, 1.001)])
def test_window_rms_quantile_against_seeded_monte_carlo(lo, hi):
    f, g = flat_band(lo, hi)
    mu = exact_weights(f, g)
    got = float(wq.window_rms_quantile(f, g, T, P))
    rng = np.random.default_rng(20261215)
    n = 100_000
    m = np.zeros(n)
    for k in range(0, mu.size, 64):
        z = rng.standard_normal((n, min(64, mu.size - k)))
        m += z**2 @ mu[k:k + 64]
    cdf = np.mean(m <= got**2)
    assert abs(cdf - P) <= 4 * np.sqrt(P * (1 - P) / n), cdf


def test_batch_of_bands_is_right_per_row():
    # one batch mixing a broad and a narrow band at 20 Hz (one node count for both)
    f = np.linspace(0.0, 20.0, 513)
    broad = np.full(f.size, SIGMA**2 / 20.0)
    narrow = np.where(f >= 19.99, SIGMA**2 / 0.01, 0.0)
    got = wq.window_rms_quantile(f, np.stack([broad, narrow]), T, P)
    assert_allclose(got, [reference_quantile(exact_weights(f, broad)),
                          reference_quantile(exact_weights(f, narrow))], rtol=1e-3)


def test_narrow_band_beyond_the_engine_is_refused():
    # content at 150 Hz needs more than HARD_MAX_NODES = 2048 nodes (102.4 Hz for 5 s)
    f, g = flat_band(149.99, 150.0)
    with pytest.raises(ParameterError, match=r"^EN 12299 a_P95: .* narrow-band content above "
                                             r"102\.4 Hz.*at most 102\.4 Hz"):
        wq.window_rms_quantile(f, g, T, P)


def test_broad_band_above_the_engine_is_still_computed():
    # broad content above 102.4 Hz is lumped with the broad-band variance, which is right
    # for a continuous spectrum: the grid must resolve 1/T (0.195 Hz < 0.2 Hz), else the
    # reference's line spectrum is not broad band
    f, g = flat_band(0.0, 200.0, n=1025)
    got = float(wq.window_rms_quantile(f, g, T, P))
    assert_allclose(got, reference_quantile(exact_weights(f, g)), rtol=1e-3)
