"""A fixed band-limited basis that shrinks the Karhunen-Loève eigenproblem without error.

The window-quantile engine (:mod:`railride.comfort.window_quantile`) discretises the
covariance operator of the window [0, T] by the midpoint (Nyström) rule on n nodes and
splits it by centrosymmetry into an even and an odd half, m = n/2 each. With the node
offsets uᵢ = tᵢ − T/2 from the window centre and the part of the PSD below f_L = n/(4T)
on a trapezoid grid fⱼ with weights wⱼ, the two halves are exactly

    P = C diag(G) Cᵀ,   C_ij = cos(2π fⱼ uᵢ)·√(2h wⱼ),
    M = S diag(G) Sᵀ,   S_ij = sin(2π fⱼ uᵢ)·√(2h wⱼ),                      (1)

h = T/n, since h[R((i − j)h) ± R((i + j + 1 − n)h)] with R(τ) = Σ wⱼGⱼ cos(2πfⱼτ)
expands by cos(a − b) ± cos(a + b) = 2 cos a cos b, 2 sin a sin b (a = 2πfuᵢ,
b = 2πfuⱼ). The factors C and S depend on the grid only, not on the spectrum G. Their
columns are sequences band-limited to f_L over the window T, so their singular values
fall off a cliff after about the Shannon number 2f_L·T = n/2 shared by the two parities,
m/2 each (the prolate spheroidal behaviour [1]): for n = 256 and T = 5 s, 72 of the 128
singular values of either factor exceed 10⁻⁶ of the largest, 74 exceed 10⁻⁸ and 78
exceed 10⁻¹². With the thin SVD
C = U Σ Wᵀ and its first r columns U_r, the r × r matrix U_rᵀ P U_r has the same leading
eigenvalues as P to within

    ε = sqrt(tr(A)·(G·ν)) + G·ν,   νⱼ = Σ_{i>r} σᵢ² W_ji²,                    (2)

by Weyl's inequality [2, sect. 4.3] applied to Uᵀ P U = [[U_rᵀPU_r, E], [Eᵀ, F]] with
‖E‖ ≤ ‖G^½WΣ_r‖·‖G^½W_⊥Σ_⊥‖ ≤ sqrt(λ₁)·sqrt(G·ν), ‖F‖ ≤ G·ν and λ₁ ≤ tr(A) (A the whole
Nyström matrix, tr(A) = tr(P) + tr(M)); the Ritz values are moreover lower bounds of the
leading eigenvalues (Cauchy interlacing, [2, sect. 4.3]). This module builds U_r once per
(n, T) and ν once per grid, and caches them; the engine computes the bound (2) per spectrum and
solves the few spectra where it is not small enough in full. U_r depends only on (n, T) — it
spans the band-limited sequences whatever the grid — and is computed once on a reference
grid; ν is evaluated on each caller's grid.

References
----------
.. [1] D. Slepian, "Prolate spheroidal wave functions, Fourier analysis, and
   uncertainty - V: the discrete case", Bell Syst. Tech. J. 57 (1978) 1371-1430.
.. [2] R. A. Horn and C. R. Johnson, "Matrix Analysis", 2nd ed., Cambridge University
   Press, 2013.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from railride.threads import one_blas_thread

__all__ = ["BASIS_RTOL", "REDUCED_MAX_NODES", "BandLimitedBasis", "band_limited_basis"]

BASIS_RTOL = 1e-6
"""Singular values of C and S below this share of the largest are dropped [-]: r = 72 of
128 at n = 256, T = 5 s; the dropped block's coupling is then ~10⁻⁶ and enters the kept
eigenvalues quadratically (``_reduction_bound`` of :mod:`railride.comfort.window_quantile`);
their error is measured at 1e-15 of the trace."""

REDUCED_MAX_NODES = 256
"""Largest Nyström size with a cached basis: its projected lag matrices take
n·r(r + 1) doubles, 11 MB at n = 256 (r = 72), growing as n³; larger sizes, which the
engine only uses for narrow-band content above n/(4T), are solved in full [-]."""

_CACHE_SIZE = 4
"""Grids (and Nyström sizes) kept: a comfort map uses up to four quadrature levels [-]."""
_REFERENCE_POINTS = 1025
"""Trapezoid points on [0, f_L] of the reference grid the basis U_r is computed on [-]."""


@dataclass(frozen=True)
class BandLimitedBasis:
    """Orthonormal bases of the band-limited even and odd node sequences of one grid.

    Attributes
    ----------
    n_nodes : int
        Nyström size n [-].
    window_s : float
        Window length T [s].
    cos_lags : numpy.ndarray
        cos(2π fⱼ k h) for the grid frequencies fⱼ <= n/(4T) and lags k = 0..n−1,
        shape (n_low, n) [-].
    even_t : numpy.ndarray
        U_rᵀ of C in (1): orthonormal rows, shape (r_even, n/2) [-].
    odd_t : numpy.ndarray
        The same for S, shape (r_odd, n/2) [-].
    even_tail : numpy.ndarray
        νⱼ of (2) for C, shape (n_low,); G·ν, with G the PSD [(m s⁻²)² Hz⁻¹] on the same
        frequencies, bounds the dropped part [-].
    odd_tail : numpy.ndarray
        The same for S, shape (n_low,) [-].
    even_lags : numpy.ndarray
        U_rᵀ(E_k + F_k)U_r for each lag k = 0..n−1, packed as the lower triangle
        (numpy.tril_indices(r_even) order), shape (n, r_even(r_even + 1)/2), with
        E_k = [|a − b| = k] and F_k = [a + b = n − 1 − k] the Toeplitz and Hankel patterns
        of the even half: U_rᵀPU_r = Σₖ h·R(kh)·(this row k), a single product per batch [-].
    odd_lags : numpy.ndarray
        The same with E_k − F_k (the odd half M), shape (n, r_odd(r_odd + 1)/2) [-].
    """

    n_nodes: int
    window_s: float
    cos_lags: np.ndarray
    even_t: np.ndarray
    odd_t: np.ndarray
    even_tail: np.ndarray
    odd_tail: np.ndarray
    even_lags: np.ndarray
    odd_lags: np.ndarray


def _factor(f: np.ndarray, w: np.ndarray, window_s: float, n_nodes: int,
            parity: str) -> np.ndarray:
    """C (parity "even") or S ("odd") of eq (1) on the grid f with weights w."""
    h = window_s / n_nodes
    u = (np.arange(n_nodes // 2) + 0.5) * h - window_s / 2.0      # node offsets uᵢ [s]
    phase = 2.0 * np.pi * np.outer(u, f)
    return (np.cos(phase) if parity == "even" else np.sin(phase)) * np.sqrt(2.0 * h * w)


def _leading_left_vectors(factor: np.ndarray) -> np.ndarray:
    """U_rᵀ of a factor: r the number of singular values above BASIS_RTOL of the largest."""
    with one_blas_thread():   # threads: up to 20 times the CPU (measured)
        u, s, _ = np.linalg.svd(factor, full_matrices=False)
    r = int(np.count_nonzero(s > BASIS_RTOL * s[0])) if s.size and s[0] > 0.0 else 0
    return np.ascontiguousarray(u[:, :r].T)


def _lag_matrices(ut: np.ndarray, n_nodes: int, sign: float) -> np.ndarray:
    """The packed U_rᵀ(E_k ± F_k)U_r for every lag k (see BandLimitedBasis.even_lags).

    With uₐ the rows of U_r: U_rᵀE_kU_r = Σ_{|a−b|=k} uₐu_bᵀ = D_k + D_kᵀ (D_0 = U_rᵀU_r / 2),
    D_k = U_r[:m−k]ᵀU_r[k:], and U_rᵀF_kU_r = Σ_{a+b=n−1−k} uₐu_bᵀ, the same shifted products
    with the rows of U_r reversed: one small product per lag, no m × m pattern formed.
    """
    m = n_nodes // 2
    u = ut.T                                                      # (m, r)
    v = u[::-1]
    lower = np.tril_indices(ut.shape[0])
    out = np.empty((n_nodes, lower[0].size))
    with one_blas_thread():
        for k in range(n_nodes):
            if k < m:
                d = u[: m - k].T @ u[k:]
                total = d + d.T if k else d + d.T - np.diag(np.diag(d))
            else:
                total = np.zeros((ut.shape[0], ut.shape[0]))
            shift = k - m                                          # Hankel: b = n − 1 − k − a
            if shift >= 0:
                total += sign * (u[: m - shift].T @ v[shift:])
            elif shift > -m:
                total += sign * (u[-shift:].T @ v[: m + shift])
            out[k] = total[lower]
    return out


@lru_cache(maxsize=_CACHE_SIZE)
def _projections(n_nodes: int, window_s: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """U_rᵀ and the packed lag matrices of both halves for one (n, T), any grid.

    U_r spans the band-limited sequences up to f_L = n/(4T) whatever the grid that samples
    the band, so it is taken from a fixed reference grid (_REFERENCE_POINTS trapezoid
    points on [0, f_L]); the bound (2) is then evaluated on the caller's own grid, with
    νⱼ = ‖(I − U_rU_rᵀ)cⱼ‖² for its columns cⱼ (the same ν as from that grid's own SVD when
    U_r is its own leading subspace, and a valid bound for any orthonormal U_r).
    """
    f_low = n_nodes / (4.0 * window_s)
    f = np.linspace(0.0, f_low, _REFERENCE_POINTS)
    w = np.full(f.size, f[1] - f[0])
    w[[0, -1]] *= 0.5
    even = _leading_left_vectors(_factor(f, w, window_s, n_nodes, "even"))
    odd = _leading_left_vectors(_factor(f, w, window_s, n_nodes, "odd"))
    out = (even, odd, _lag_matrices(even, n_nodes, 1.0), _lag_matrices(odd, n_nodes, -1.0))
    for a in out:
        a.setflags(write=False)
    return out


def _outside(ut: np.ndarray, factor: np.ndarray) -> np.ndarray:
    """νⱼ = ‖(I − U_rU_rᵀ)cⱼ‖², per column of the factor (shape (n_low,)) [-]."""
    with one_blas_thread():
        residual = factor - ut.T @ (ut @ factor)
    return (residual**2).sum(axis=0)


@lru_cache(maxsize=_CACHE_SIZE)
def _cached(n_nodes: int, window_s: float, f_bytes: bytes, w_bytes: bytes
            ) -> BandLimitedBasis:
    f = np.frombuffer(f_bytes)
    w = np.frombuffer(w_bytes)
    even, odd, even_lags, odd_lags = _projections(n_nodes, window_s)
    even_tail = _outside(even, _factor(f, w, window_s, n_nodes, "even"))
    odd_tail = _outside(odd, _factor(f, w, window_s, n_nodes, "odd"))
    h = window_s / n_nodes
    cos_lags = np.cos(2.0 * np.pi * np.outer(f, h * np.arange(n_nodes)))
    for a in (cos_lags, even_tail, odd_tail):
        a.setflags(write=False)
    return BandLimitedBasis(n_nodes, window_s, cos_lags, even, odd, even_tail, odd_tail,
                            even_lags, odd_lags)


def band_limited_basis(frequency_hz: np.ndarray, weights_hz: np.ndarray, window_s: float,
                       n_nodes: int) -> BandLimitedBasis:
    """The truncated bases of (1) for one grid, cached (the last few grids are kept).

    Parameters
    ----------
    frequency_hz : numpy.ndarray
        The grid frequencies at or below n/(4T), ascending, shape (n_low,) [Hz].
    weights_hz : numpy.ndarray
        Their trapezoid weights on the whole grid, shape (n_low,) [Hz].
    window_s : float
        Window length T [s].
    n_nodes : int
        Nyström size n, even [-].

    Returns
    -------
    BandLimitedBasis
        Read-only arrays, shared between calls with the same grid.
    """
    f = np.ascontiguousarray(frequency_hz, dtype=float)
    w = np.ascontiguousarray(weights_hz, dtype=float)
    return _cached(int(n_nodes), float(window_s), f.tobytes(), w.tobytes())
