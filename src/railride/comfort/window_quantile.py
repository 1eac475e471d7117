"""Window-quantile engine: the distribution of a Gaussian process's mean square over a window.

The EN 12299 a_P95 of a stationary Gaussian process (95th percentile of consecutive 5 s
RMS values) is the 0.95 quantile of the RMS over *one* window. This module computes that
quantile from the one-sided PSD of the (already weighted) process; the comfort measures
(:func:`railride.comfort.measures.window_rms_p95`) apply the weighting and call it.

Public API
----------
* :func:`karhunen_loeve_eigenvalues` — eigenvalues of the covariance operator on [0, T].
* :func:`quadratic_form_quantile` — quantile of Σ aⱼ·Γⱼ, Γⱼ ~ Gamma(pⱼ, 1) independent.
* :func:`window_rms_quantile` — quantile of the window RMS from a PSD (exact distribution).
* :func:`window_rms_quantile_gamma` — the same with a moment-matched gamma distribution.

Method, in short: over one window [0, T] the Karhunen-Loève expansion of a stationary
zero-mean Gaussian process y with one-sided PSD G gives the window mean square
m = (1/T)∫₀^T y² dt = Σₖ (λₖ/T) ξₖ², ξₖ iid N(0, 1), with λₖ the eigenvalues of the
covariance operator on [0, T]; the EN 12299 a_P95 is sqrt(q₀.₉₅(m)). The eigenvalues come
from a Nyström discretisation (two half-size symmetric problems, by centrosymmetry) of
the part of G below n/(4T); the largest 40 are kept, taken from the projections of the two
halves on a cached band-limited basis with an a-posteriori error bound checked per spectrum
(:mod:`railride.comfort.band_limited_basis`; the full eigen-decomposition where the bound
is not met, and as the reference ``method="eigvalsh"``), and the rest, whose sums come in
closed form from the trace and Frobenius norm [9], with any content above
the Nyström band, lumped into one moment-matched gamma term (that content's variance is
taken as broad band, ∫G²df/T; where it is narrow, B_eq·T < 50, and matters, more than 1 %
of var[m], the Nyström size grows instead, up to :data:`HARD_MAX_NODES`, and beyond that
the band is refused: a band much narrower than 1/T has a nearly deterministic window RMS
that the broad-band formula overstates by 1/(B_eq·T), issue 10); the quantile of the sum is
started by a Lugannani-Rice saddle-point solve [6] and refined by Newton steps on the
exact inversion integral [7] along a parabola through the saddle point. The derivation
and the numerics are in docs/theory.md (section 9, "EN 12299 a_P95 from a PSD"); the
measured accuracy (10⁻³ relative at the default node cap) and the tests that measure it
(tests/comfort/test_window_quantile.py, tests/comfort/test_comfort.py) are in
docs/accuracy.md, section 2.

References
----------
.. [1] EN 12299:2009, "Railway applications - Ride comfort for passengers - Measurement
   and evaluation", CEN, 2009, clause 5.2.
.. [2] H. L. Van Trees, "Detection, Estimation and Modulation Theory, Part I", Wiley,
   1968, sect. 3.4 (Karhunen-Loève expansion).
.. [6] R. Lugannani and S. Rice, "Saddle point approximation for the distribution of the
   sum of independent random variables", Adv. Appl. Probab. 12 (1980) 475-490.
.. [7] J. P. Imhof, "Computing the distribution of quadratic forms in normal variables",
   Biometrika 48 (1961) 419-426.
.. [8] F. E. Satterthwaite, "An approximate distribution of estimates of variance
   components", Biometrics Bulletin 2 (1946) 110-114.
.. [9] R. A. Horn and C. R. Johnson, "Matrix Analysis", 2nd ed., Cambridge University
   Press, 2013.
.. [10] C.-K. Li and R.-C. Li, "A note on eigenvalues of perturbed Hermitian matrices",
   Linear Algebra Appl. 395 (2005) 183-190.
"""

from __future__ import annotations

import threading
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from railride import validation
from railride.comfort.band_limited_basis import REDUCED_MAX_NODES, band_limited_basis
from railride.comfort.spectral import (
    check_probability,
    check_psd_grid,
    check_window_s,
    trapezoid_weights,
)
from railride.errors import ParameterError
from railride.threads import for_each_in_two_threads, one_blas_thread

__all__ = [
    "HARD_MAX_NODES",
    "MAX_NODES",
    "MIN_NODES",
    "karhunen_loeve_eigenvalues",
    "quadratic_form_quantile",
    "window_rms_quantile",
    "window_rms_quantile_gamma",
]

MIN_NODES = 32
"""Smallest Nyström size [-]."""

MAX_NODES = 256
"""Default cap on the Nyström size (resolves the kernel to 12.8 Hz for T = 5 s) [-]."""

HARD_MAX_NODES = 2048
"""Largest Nyström size used when the content above the default cap is narrow-band
(resolves the kernel to 102.4 Hz for T = 5 s) [-]."""

_KEPT_EIGENVALUES = 40
_BAND_FRACTION = 1e-4
_LUMP_VARIANCE_SHARE = 1e-2
"""Largest share of var[m] the broad-band model of the content above the Nyström band may
carry when that content is narrow (B_eq·T < :data:`_LUMP_MIN_DOF`) [-]."""
_LUMP_MIN_DOF = 50.0
"""Equivalent bandwidth × window above which the broad-band model var = ∫G²df/T of the
content above the Nyström band is trusted whatever its share (error O(1/(B_eq·T))) [-]."""
_CONTOUR_STEP = 0.1
_CONTOUR_NODES = 200
_CONTOUR_FIRST = 120
"""Contour nodes evaluated for every spectrum; the others only where still needed [-]."""
_CONTOUR_NEGLIGIBLE = 1e-18
"""Integrand × weight, as a share of the tail probability, below which the last of the
first nodes shows the rest of the contour to be negligible [-]."""
_BISECTION_STEPS = 44
"""Bisection steps of the saddle-point start (u = s·a_max to 2⁻⁴⁴ ≈ 6e-14; the exact
inversion that follows is valid on any such contour, so the start only has to be close) [-]."""
_BATCH_CHUNK = 32
_SQRT_2PI = float(np.sqrt(2.0 * np.pi))
_REDUCTION_RTOL = 1e-10
"""Largest bound (2) of :mod:`railride.comfort.band_limited_basis` on the error of a
leading eigenvalue, as a share of the trace, accepted from the reduced problem [-]."""
_REDUCED_CHUNK = 128
"""Spectra per reduced eigenvalue batch (its r × r matrices: 5 MB at r = 72) [-]."""
_QUANTILE_CHUNK = 256
"""Spectra per contour-inversion batch: bounds its memory to about 40 MB [-]."""

# --------------------------------------------------------------------------- KL eigenvalues
def _choose_nodes(f: np.ndarray, g: np.ndarray, window_s: float,
                  max_nodes: int = MAX_NODES) -> int:
    cum = np.cumsum(g * trapezoid_weights(f), axis=-1)
    total = cum[..., -1:]
    idx = np.argmax(cum >= (1.0 - _BAND_FRACTION) * total, axis=-1)
    f_band = float(np.max(f[idx])) if idx.size else float(f[-1])
    n = int(np.ceil(4.0 * f_band * window_s))
    n += n % 2
    return int(np.clip(n, MIN_NODES, max(max_nodes, MIN_NODES)))


def _nystrom(f: np.ndarray, g: np.ndarray, window_s: float,
             n_nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nyström eigenvalues of the part of g below f_L = n/(4T), plus that part's split.

    Returns (eigenvalues descending (..., n) [(m s⁻²)² s], variance above f_L [(m s⁻²)²],
    ∫_{f>f_L} g² df [(m s⁻²)⁴ Hz⁻¹]).
    """
    h = window_s / n_nodes
    f_low = n_nodes / (4.0 * window_s)
    w = trapezoid_weights(f)
    low = f <= f_low
    lags = h * np.arange(n_nodes)
    cos = np.cos(2.0 * np.pi * np.outer(f[low], lags))
    # R_L(kh), (..., n): einsum, not BLAS matmul, so that the summation order (and the last
    # digit of a_P95) does not depend on the number of BLAS threads
    r = np.einsum("...f,fk->...k", g[..., low] * w[low], cos)
    var_high = (g[..., ~low] * w[~low]).sum(axis=-1)
    sq_high = (g[..., ~low] ** 2 * w[~low]).sum(axis=-1)
    m = n_nodes // 2
    i = np.arange(m)
    toeplitz_index = np.abs(i[:, None] - i[None, :])              # A[:m, :m]
    hankel_index = (2 * m - 1) - i[:, None] - i[None, :]          # A[:m, m:]·J
    flat = (h * r).reshape(-1, n_nodes)
    lam = np.empty(flat.shape)
    step = max(1, _BATCH_CHUNK * 128**2 // m**2)                 # bounded memory per chunk
    # one BLAS thread: LAPACK's threads cost far more than they save on these small
    # matrices (measured 0.6 ms against 8 ms of CPU per 128×128 eigvalsh on a loaded
    # two-core machine), and the batch is already the unit of work
    with one_blas_thread():
        for start in range(0, flat.shape[0], step):
            chunk = flat[start : start + step]
            toeplitz, hankel = chunk[:, toeplitz_index], chunk[:, hankel_index]
            lam[start : start + step] = np.concatenate(
                [np.linalg.eigvalsh(toeplitz + hankel), np.linalg.eigvalsh(toeplitz - hankel)],
                axis=-1)
    lam = -np.sort(-np.clip(lam, 0.0, None), axis=-1).reshape(r.shape)
    return lam, var_high, sq_high


def karhunen_loeve_eigenvalues(frequency_hz: ArrayLike, psd: ArrayLike, window_s: float,
                               n_nodes: int | None = None) -> np.ndarray:
    """Eigenvalues λₖ of the covariance operator of a stationary process on [0, T].

    Nyström (midpoint) discretisation of ∫₀^T R(t − s) φ(s) ds = λ φ(t), with
    R(τ) = ∫₀^∞ psd(f) cos(2πfτ) df; only the part of ``psd`` below n/(4T) enters (see the
    module docstring). The window mean square is m = Σ (λₖ/T) ξₖ², ξₖ iid N(0, 1).

    Parameters
    ----------
    frequency_hz : array_like
        Ascending frequency grid, shape (n_freq,) [Hz].
    psd : array_like
        One-sided PSD of the (already weighted) process, shape (..., n_freq)
        [(m s⁻²)² Hz⁻¹].
    window_s : float
        Window length T [s].
    n_nodes : int, optional
        Number of Nyström nodes (even, >= 2); chosen from the bandwidth when omitted.

    Returns
    -------
    numpy.ndarray
        Eigenvalues in descending order, shape (..., n_nodes) [(m s⁻²)² s].
    """
    f, g = check_psd_grid(frequency_hz, psd)
    t = check_window_s(window_s)
    if n_nodes is None:
        n_nodes = _choose_nodes(f, g, t)
    elif int(n_nodes) != n_nodes or n_nodes < 2 or n_nodes % 2:
        raise validation.error("n_nodes", n_nodes, "an even integer >= 2")
    return _nystrom(f, g, t, int(n_nodes))[0]


# --------------------------------------------------------------------------- quantile
_EigenMethod = Literal["reduced", "eigvalsh"]
"""How the engine gets the leading Nyström eigenvalues: "reduced" (the band-limited basis
of :mod:`railride.comfort.band_limited_basis`, the default) or "eigvalsh" (every
eigenvalue of both halves; the reference, today's method before issue 11)."""

_EIGEN_METHODS: tuple[str, ...] = ("reduced", "eigvalsh")


def _full_summary(f: np.ndarray, g: np.ndarray, window_s: float, n_nodes: int
                  ) -> tuple[np.ndarray, ...]:
    """Leading eigenvalues and the sums over the rest, from every eigenvalue (reference).

    Returns (kept (..., k) [(m s⁻²)² s], Σ rest [(m s⁻²)² s], Σ rest² [(m s⁻²)⁴ s²],
    Σ all² [(m s⁻²)⁴ s²], variance above f_L [(m s⁻²)²], ∫_{f>f_L} g² df
    [(m s⁻²)⁴ Hz⁻¹]).
    """
    lam, var_high, sq_high = _nystrom(f, g, window_s, n_nodes)
    k = min(_KEPT_EIGENVALUES, lam.shape[-1])
    rest = lam[..., k:]
    return (lam[..., :k], rest.sum(axis=-1), (rest**2).sum(axis=-1),
            (lam**2).sum(axis=-1), var_high, sq_high)


def _reduced_summary(f: np.ndarray, g: np.ndarray, window_s: float, n_nodes: int
                     ) -> tuple[np.ndarray, ...]:
    """The same as :func:`_full_summary`, from the band-limited reduction.

    The leading eigenvalues are those of U_rᵀ P U_r and U_rᵀ M U_r (eq 1-2 of
    :mod:`railride.comfort.band_limited_basis`); the sums over the rest come in closed form
    from the lags, Σλ = tr(A) = n·h·R(0) and Σλ² = ‖A‖²_F = h²[n R(0)² + 2Σₖ(n − k)R(kh)²]
    (the trace and Frobenius norm are invariant under the orthogonal split, [9, sect. 1.2,
    2.5]), minus the kept ones. A spectrum whose bound (2) exceeds _REDUCTION_RTOL·tr(A) is
    solved in full instead.
    """
    w = trapezoid_weights(f)
    low = f <= n_nodes / (4.0 * window_s)
    basis = band_limited_basis(f[low], w[low], window_s, n_nodes)
    h = window_s / n_nodes
    batch = g.shape[:-1]
    rows = g.reshape(int(np.prod(batch)), f.size)
    k = min(_KEPT_EIGENVALUES, n_nodes)
    kept = np.zeros((rows.shape[0], k))
    trace, sum_sq, gnu = (np.empty(rows.shape[0]) for _ in range(3))
    mult = np.concatenate([[n_nodes], 2.0 * (n_nodes - np.arange(1, n_nodes))])
    lower = [np.tril_indices(ut.shape[0]) for ut in (basis.even_t, basis.odd_t)]
    def chunk(start: int) -> None:
        part = slice(start, start + _REDUCED_CHUNK)
        g_low = rows[part][:, low]
        # h·R(kh) per spectrum, (spectra, n): a 2-D product on one thread (deterministic)
        lags = h * ((g_low * w[low]) @ basis.cos_lags)
        trace[part] = n_nodes * lags[:, 0]
        sum_sq[part] = lags**2 @ mult
        # G·ν of (2), the larger of the halves: ‖F‖ <= G·ν and ‖E‖² <= tr(A)·G·ν
        gnu[part] = np.maximum(g_low @ basis.even_tail, g_low @ basis.odd_tail)
        halves = []
        for lag_matrices, index in zip((basis.even_lags, basis.odd_lags), lower,
                                       strict=True):
            r = int(np.sqrt(2 * index[0].size + 0.25) - 0.5)
            if r:
                # U_rᵀ(P or M)U_r = Σₖ h·R(kh)·U_rᵀ(E_k ± F_k)U_r: one product; only the
                # lower triangle is filled, the one eigvalsh reads (UPLO="L")
                reduced = np.zeros((lags.shape[0], r, r))
                reduced[:, index[0], index[1]] = lags @ lag_matrices
                halves.append(np.linalg.eigvalsh(reduced, UPLO="L"))
        lam = -np.sort(-np.clip(np.concatenate(halves, axis=-1), 0.0, None), axis=-1)
        top = min(k, lam.shape[-1])
        kept[part, :top] = lam[:, :top]

    # bounded memory per chunk; the chunks on two threads where two cores are free (numpy
    # releases the GIL in LAPACK, BLAS and ufunc loops: 1.7 times faster on the eigenvalue
    # solves, measured; each chunk writes its own rows, so the numbers do not depend on it)
    with one_blas_thread():
        for_each_in_two_threads(chunk, range(0, rows.shape[0], _REDUCED_CHUNK))
    var_high = (g[..., ~low] * w[~low]).sum(axis=-1)
    sq_high = (g[..., ~low] ** 2 * w[~low]).sum(axis=-1)
    loose = np.flatnonzero(_reduction_bound(trace, gnu, kept[:, -1]) > _REDUCTION_RTOL * trace)
    summary = [kept, np.clip(trace - kept.sum(axis=-1), 0.0, None),
               np.clip(sum_sq - (kept**2).sum(axis=-1), 0.0, None), sum_sq]
    if loose.size:   # the basis does not capture these spectra well enough: solve in full
        full = _full_summary(f, g.reshape(-1, g.shape[-1])[loose], window_s, n_nodes)
        for part, value in zip(summary, full[:4], strict=True):
            part[loose] = value
    return (summary[0].reshape(*batch, k), *(part.reshape(batch) for part in summary[1:]),
            var_high, sq_high)


def _reduction_bound(trace: np.ndarray, gnu: np.ndarray, theta_k: np.ndarray) -> np.ndarray:
    """Bound on the error of every kept eigenvalue of the reduced problem [(m s⁻²)² s].

    Weyl's ‖E‖ + ‖F‖ of eq (2) of :mod:`railride.comfort.band_limited_basis`, or, where
    the smallest kept Ritz value θ_k clears the dropped block's spectrum (η >= θ_k − ‖F‖ >
    0), the quadratic bound ‖E‖²/η of [10], whichever is smaller; ‖E‖² <= tr(A)·G·ν and
    ‖F‖ <= G·ν. ``trace`` is tr(A), ``gnu`` the larger G·ν of the two halves, ``theta_k``
    the smallest kept Ritz value, all [(m s⁻²)² s].
    """
    e_sq = np.clip(trace, 0.0, None) * gnu
    linear = np.sqrt(e_sq) + gnu
    gap = theta_k - gnu
    quadratic = np.where(gap > 0.0, e_sq / np.where(gap > 0.0, gap, 1.0), np.inf)
    return np.minimum(linear, quadratic)


def _lumped_terms(f: np.ndarray, g: np.ndarray, window_s: float, max_nodes: int,
                  method: _EigenMethod = "reduced"
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Terms of m: weights aₖ = 2λₖ/T and powers pₖ of (1 − aₖs)^(−pₖ), plus a shift.

    The last column is the gamma variable lumping the small eigenvalues and the band above
    the Nyström limit (shape p = μ²/v, scale a = v/μ; the first two cumulants are exact).
    """
    def summary(n: int) -> tuple[np.ndarray, ...]:
        if method == "reduced" and n <= REDUCED_MAX_NODES and f[0] <= n / (4.0 * window_s):
            return _reduced_summary(f, g, window_s, n)
        return _full_summary(f, g, window_s, n)

    n_nodes = _choose_nodes(f, g, window_s, max_nodes)
    kept, rest, rest_sq, sum_sq, var_high, sq_high = summary(n_nodes)
    if not np.all(_lump_trusted(sum_sq, var_high, sq_high, window_s)):
        # narrow-band content above n/(4T): resolve it with more nodes instead of lumping
        n_nodes = max(n_nodes, _choose_nodes(f, g, window_s, HARD_MAX_NODES))
        kept, rest, rest_sq, sum_sq, var_high, sq_high = summary(n_nodes)
        bad = ~_lump_trusted(sum_sq, var_high, sq_high, window_s)
        if np.any(bad):
            share = float(np.max(var_high[bad] / (g[bad] @ trapezoid_weights(f))))
            raise ParameterError(
                f"EN 12299 a_P95: {share:.3g} of the weighted variance is narrow-band content "
                f"above {n_nodes / (4.0 * window_s):.4g} Hz, beyond the window-quantile "
                f"engine ({HARD_MAX_NODES} Nyström nodes for a {window_s:g} s window); "
                f"expected a band whose upper limit is at most "
                f"{HARD_MAX_NODES / (4.0 * window_s):.4g} Hz")
    mu = rest / window_s + var_high
    var = 2.0 * rest_sq / window_s**2 + sq_high / window_s
    ok = (mu > 0.0) & (var > 1e-300)
    shape = np.where(ok, mu**2 / np.where(ok, var, 1.0), 0.0)
    scale = np.where(ok, var / np.where(ok, mu, 1.0), 0.0)
    shift = np.where(ok, 0.0, mu)
    a = np.concatenate([2.0 * kept / window_s, scale[..., None]], axis=-1)
    p = np.concatenate([np.full(kept.shape, 0.5), shape[..., None]], axis=-1)
    return a, p, shift


def _lump_trusted(sum_sq: np.ndarray, var_high: np.ndarray, sq_high: np.ndarray,
                  window_s: float) -> np.ndarray:
    """Whether the broad-band model of the content above the Nyström band can be trusted.

    That content enters m as a gamma term with variance ∫_{f>f_L} G² df / T, the limit for
    an equivalent bandwidth B_eq = (∫G df)²/∫G² df ≫ 1/T; for B_eq·T ≲ 1 the true variance
    is ≈ (∫G df)² (a nearly deterministic window RMS) and the model is wrong by the factor
    1/(B_eq·T). Trusted where B_eq·T >= _LUMP_MIN_DOF or that term carries at most
    _LUMP_VARIANCE_SHARE of var[m]; ``sum_sq`` is Σλₖ² over the Nyström eigenvalues.
    """
    lumped = sq_high / window_s
    resolved = 2.0 * sum_sq / window_s**2
    with np.errstate(divide="ignore", invalid="ignore"):
        dof = np.where(sq_high > 0.0, var_high**2 / np.where(sq_high > 0.0, sq_high, 1.0)
                       * window_s, np.inf)
    return (dof >= _LUMP_MIN_DOF) | (lumped <= _LUMP_VARIANCE_SHARE * (lumped + resolved))


def _cgf(s: np.ndarray, a: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, ...]:
    """Cumulant generating function K(s) = −Σ p log(1 − a s) and its two derivatives."""
    z = 1.0 - a * s[..., None]
    k0 = -(p * np.log(z)).sum(axis=-1)
    k1 = (p * a / z).sum(axis=-1)
    k2 = (p * a**2 / z**2).sum(axis=-1)
    return k0, k1, k2


def _lugannani_rice_tail(s: np.ndarray, a: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Saddle-point approximation of P(m > K'(s)) for s > 0 [6]."""
    k0, k1, k2 = _cgf(s, a, p)
    w = np.sqrt(np.clip(2.0 * (s * k1 - k0), 0.0, None))
    v = s * np.sqrt(k2)
    from scipy import special  # here, not at import: the record evaluation's start-up

    # the standard normal's sf and pdf as scipy.stats.norm evaluates them (ndtr(−w) and
    # exp(−w²/2)/√(2π), the same numbers), without its per-call argument handling: 60
    # bisection steps per batch made that overhead most of this function's cost
    with np.errstate(divide="ignore", invalid="ignore"):   # w = 0 at the mean: not bracketed
        pdf = np.exp(-w**2 / 2.0) / _SQRT_2PI
        return special.ndtr(-w) + pdf * (1.0 / v - 1.0 / w)


def _log_mgf(s: np.ndarray, a: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The log-MGF log M(s) = −Σ p log(1 − a s) at complex s (..., nt), terms (..., j)."""
    # the complex log as log|z| + i·arg z of z = 1 − a s (real logs and arctan2: the same
    # value to rounding, 3-4 times faster than numpy's complex log)
    re = 1.0 - a[..., None, :] * s.real[..., None]
    im = -a[..., None, :] * s.imag[..., None]
    return -(np.einsum("...j,...tj->...t", 0.5 * p, np.log(re * re + im * im))
             + 1j * np.einsum("...j,...tj->...t", p, np.arctan2(im, re)))


def quadratic_form_quantile(a: np.ndarray, p: np.ndarray, probability: float) -> np.ndarray:
    """Quantile of Σ aⱼ·Γⱼ, Γⱼ ~ Gamma(shape pⱼ, scale 1) independent, batch (...).

    An eigenvalue term (λ/T)·χ²(1) is a = 2λ/T, p = 1/2 (χ²(1)/2 ~ Gamma(1/2, 1)).
    """
    a_max = a.max(axis=-1)
    tail = 1.0 - probability
    # 1. Saddle-point (Lugannani-Rice) solve for s in (0, 1/a_max) by bisection on u = s·a_max.
    lo = np.zeros(a_max.shape)
    hi = np.ones(a_max.shape)
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        above = _lugannani_rice_tail(mid / a_max, a, p) > tail
        lo = np.where(above, mid, lo)
        hi = np.where(above, hi, mid)
    c = 0.5 * (lo + hi) / a_max
    _, x, k2 = _cgf(c, a, p)
    # 2. Exact inversion on the parabola s(t) = c + κt² + it through the saddle point:
    #    P(m > x) = (1/π)∫₀^∞ Im[M(s) e^{−sx} s'(t)/s] dt. It meets the real axis only at c,
    #    so no singularity (at 0 or at 1/aⱼ) is crossed, and e^{−sx} decays like
    #    e^{−κxt²}: the trapezoid rule then converges exponentially.
    tau0 = 1.0 / np.sqrt(k2)
    gap = 1.0 / a_max - c
    kappa = np.minimum(0.5 / (x * tau0**2), 0.25 / gap)
    t = tau0[..., None] * (_CONTOUR_STEP * np.arange(_CONTOUR_NODES))     # (..., nt)
    s = c[..., None] + kappa[..., None] * t**2 + 1j * t
    ds = 2.0 * kappa[..., None] * t + 1j
    # log M(s) on the first _CONTOUR_FIRST nodes; the rest only for the spectra whose
    # integrand has not yet decayed below _CONTOUR_NEGLIGIBLE of the tail probability there
    # (measured: never beyond node 112 over 9000 spectra of three vehicles, so the tail of
    # the 200 nodes is mostly exp(−40) or less and is skipped)
    first = min(_CONTOUR_FIRST, _CONTOUR_NODES)
    log_m = np.zeros(s.shape, dtype=complex)
    log_m[..., :first] = _log_mgf(s[..., :first], a, p)
    weight = np.full(t.shape, _CONTOUR_STEP) * tau0[..., None] / np.pi
    weight[..., 0] *= 0.5
    end = slice(first - 8, first)
    size = np.abs(np.exp(log_m[..., end] - s[..., end] * x[..., None]) * ds[..., end]
                  / s[..., end]) * weight[..., end]
    more = size.max(axis=-1, initial=0.0) > _CONTOUR_NEGLIGIBLE * tail
    if first < _CONTOUR_NODES:
        if np.any(more):
            log_m[more, first:] = _log_mgf(s[more, first:], a[more], p[more])
        weight[~more, first:] = 0.0
    for _ in range(3):
        e = np.exp(log_m - s * x[..., None]) * ds
        sf = ((e / s).imag * weight).sum(axis=-1)
        pdf = (e.imag * weight).sum(axis=-1)
        x = x + (sf - tail) / pdf
    return x


def window_rms_quantile(frequency_hz: ArrayLike, weighted_psd: ArrayLike, window_s: float,
                        probability: float, max_nodes: int = MAX_NODES) -> np.ndarray:
    """Quantile of the RMS over one window of a stationary Gaussian process (exact law).

    sqrt(q_p(m)) with m = (1/T)∫₀^T y² dt = Σ (λₖ/T) ξₖ² (module notes: Nyström
    eigenvalues, saddle-point start [6], exact contour inversion [7]).

    Parameters
    ----------
    frequency_hz : array_like
        Ascending frequency grid, shape (n_freq,) [Hz].
    weighted_psd : array_like
        One-sided PSD of the (already weighted) process, shape (..., n_freq)
        [(m s⁻²)² Hz⁻¹].
    window_s : float
        Window length T [s].
    probability : float
        Probability of the quantile, in (0, 1) [-].
    max_nodes : int, optional
        Cap on the Nyström size (the cost grows as its cube) [-].

    Returns
    -------
    numpy.ndarray
        The quantile of the window RMS, shape (...) [m s⁻²]; 0 where the variance is 0.
    """
    return _window_rms_quantile(frequency_hz, weighted_psd, window_s, probability, max_nodes)


def _window_rms_quantile(frequency_hz: ArrayLike, weighted_psd: ArrayLike, window_s: float,
                         probability: float, max_nodes: int = MAX_NODES,
                         method: _EigenMethod = "reduced") -> np.ndarray:
    """:func:`window_rms_quantile` with a choice of eigenvalue method (tests, reference)."""
    if method not in _EIGEN_METHODS:
        raise validation.error("method", method, "one of " + ", ".join(map(repr, _EIGEN_METHODS)))
    f, g = check_psd_grid(frequency_hz, weighted_psd)
    t, prob = check_window_s(window_s), check_probability(probability)
    var = g @ trapezoid_weights(f)
    out = np.zeros(var.shape)
    live = var > 0.0
    if np.any(live):
        if int(max_nodes) != max_nodes or max_nodes < MIN_NODES:
            raise validation.error("max_nodes", max_nodes, f"an integer >= {MIN_NODES}")
        a, p, shift = _lumped_terms(f, g[live], t, int(max_nodes), method)
        q = np.empty(shift.shape)

        def chunk(start: int) -> None:
            part = slice(start, start + _QUANTILE_CHUNK)
            q[part] = quadratic_form_quantile(a[part], p[part], prob)

        # the contour inversion holds (spectra, nodes, terms) complex arrays: bounded chunks
        for_each_in_two_threads(chunk, range(0, q.size, _QUANTILE_CHUNK))
        out[live] = np.sqrt(q + shift)
    return out


_LAG_COSINES: dict[tuple[bytes, float, int], np.ndarray] = {}
_LAG_COSINES_BYTES = 16_000_000
"""Bound on the cached cos(2πf·kh) tables of :func:`window_rms_quantile_gamma` [B]: a
comfort map or a sweep asks for the proxy on the same few nested grids hundreds of times,
and the table (frequencies × lags cosines) cost more than the product it feeds."""


_LAG_COSINES_LOCK = threading.Lock()


def _lag_cosines(f: np.ndarray, h: float, n: int) -> np.ndarray:
    """cos(2π f_i·k h), k = 0…n−1, shape (f.size, n), kept for the grids seen last [-]."""
    key = (f.tobytes(), h, n)
    with _LAG_COSINES_LOCK:
        table = _LAG_COSINES.get(key)
    if table is None:
        table = np.cos(2.0 * np.pi * np.outer(f, h * np.arange(n)))
        table.setflags(write=False)
        with _LAG_COSINES_LOCK:        # a sweep's values may ask from two threads
            while _LAG_COSINES and (sum(v.nbytes for v in _LAG_COSINES.values())
                                    + table.nbytes > _LAG_COSINES_BYTES):
                del _LAG_COSINES[next(iter(_LAG_COSINES))]      # the oldest first
            if table.nbytes <= _LAG_COSINES_BYTES:
                _LAG_COSINES[key] = table
    return table


def window_rms_quantile_gamma(frequency_hz: ArrayLike, weighted_psd: ArrayLike,
                              window_s: float, probability: float,
                              n_nodes: int | None = None) -> np.ndarray:
    """Moment-matched (Satterthwaite [8]) quantile of the RMS over one window.

    m is replaced by a gamma variable with its exact mean σ² and variance
    var[m] = (2/T²)∫₀^T∫₀^T R(t − s)² dt ds, evaluated on the Nyström grid of
    :func:`window_rms_quantile` without an eigen-decomposition.

    Parameters
    ----------
    frequency_hz : array_like
        Ascending frequency grid, shape (n_freq,) [Hz].
    weighted_psd : array_like
        One-sided PSD of the (already weighted) process, shape (..., n_freq)
        [(m s⁻²)² Hz⁻¹].
    window_s : float
        Window length T [s].
    probability : float
        Probability of the quantile, in (0, 1) [-].
    n_nodes : int, optional
        Nyström size (even, >= 2) of the lag grid of var[m]; chosen from the bandwidth of
        the whole batch when omitted. A fixed size makes each spectrum's value independent
        of the others in the batch (as :mod:`railride.comfort.p95_over_speed` needs) [-].

    Returns
    -------
    numpy.ndarray
        Approximate quantile of the window RMS, shape (...) [m s⁻²].
    """
    f, g = check_psd_grid(frequency_hz, weighted_psd)
    t, prob = check_window_s(window_s), check_probability(probability)
    if n_nodes is None:
        n = _choose_nodes(f, g, t)
    elif int(n_nodes) != n_nodes or n_nodes < 2 or n_nodes % 2:
        raise validation.error("n_nodes", n_nodes, "an even integer >= 2")
    else:
        n = int(n_nodes)
    h = t / n
    f_low = n / (4.0 * t)
    w = trapezoid_weights(f)
    low = f <= f_low
    cos = _lag_cosines(f[low], h, n)
    mult = np.concatenate([[n], 2.0 * (n - np.arange(1, n))])
    # one 2-D BLAS product on one thread: deterministic whatever the machine's thread count
    # (the proxy enters a_P95 only through the spline-corrected ratio of
    # railride.comfort.p95_over_speed, so a rounding difference from einsum is harmless),
    # and several times cheaper than a stacked product whose idle BLAS threads spin
    with one_blas_thread():
        r = ((g[..., low] * w[low]).reshape(-1, int(low.sum())) @ cos).reshape(
            *g.shape[:-1], n)
        var_m = 2.0 * h**2 * (r**2 @ mult) / t**2 + (g[..., ~low] ** 2 * w[~low]).sum(-1) / t
    mean = g @ w
    out = np.zeros(mean.shape)
    live = (mean > 0.0) & (var_m > 0.0)
    shape = mean[live] ** 2 / var_m[live]
    from scipy import special  # not scipy.stats: 0.4 s more of the command's start-up

    # the gamma quantile as scipy.stats.gamma.ppf computes it (gammaincinv(a, p)·scale)
    out[live] = np.sqrt(special.gammaincinv(shape, prob) * (var_m[live] / mean[live]))
    out[(mean > 0.0) & ~live] = np.sqrt(mean[(mean > 0.0) & ~live])
    return out

