"""Integration over a frequency band to a requested accuracy, for many cases at once.

:func:`integrate_band` applies the composite Simpson rule on nested uniform grids of
2ᵏ + 1 points (:func:`grid`) and halves the step for each case (a speed, say) until the
values on h and 2h agree to ``rtol``; cases refine independently and the integrand is asked
only for the unconverged ones, in chunks. The error estimate |S_h − S_2h| / |S_h| and why
it is conservative (about 15 times the actual error of S_h) are in docs/accuracy.md,
section 1 [1].

References
----------
.. [1] P. J. Davis and P. Rabinowitz, Methods of Numerical Integration, 2nd ed. Orlando,
   FL, USA: Academic Press, 1984, §2.2 (Simpson's rule) and §6.3 (error estimates from
   nested rules).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from railride.errors import ParameterError

__all__ = [
    "Integrand", "Hook", "Weights", "BandIntegrals", "grid", "simpson_with_error",
    "weighted_simpson_with_error", "integrate_band",
]

Integrand = Callable[[int, np.ndarray, np.ndarray], np.ndarray]
"""``integrand(level, frequency_hz, cases) -> array (len(cases), n_quantities, nf)``."""

Hook = Callable[[np.ndarray, np.ndarray, np.ndarray], None]
"""``hook(cases, frequency_hz, y)`` called with the converged cases' integrands."""

Weights = Callable[[int], np.ndarray]
"""``weights(level) -> array (n_weights, nf)`` on the whole grid of that level."""


@dataclass(frozen=True)
class BandIntegrals:
    """Integrals over the band, per case and quantity.

    Attributes
    ----------
    values : numpy.ndarray
        Simpson values on the final grid, shape (n_cases, n_quantities) [integrand·Hz].
    rel_error : numpy.ndarray
        Error estimate |S_h − S_2h|/|S_h|, maximum over quantities, (n_cases,) [-].
    n_points : numpy.ndarray
        Size of the final grid per case (n_cases,) [-].
    converged : numpy.ndarray
        Whether rel_error <= rtol, (n_cases,) [-].
    """

    values: np.ndarray
    rel_error: np.ndarray
    n_points: np.ndarray
    converged: np.ndarray


def grid(band_hz: tuple[float, float], level: int) -> np.ndarray:
    """The uniform grid of level ``level``: 2**level + 1 points over the band [Hz]."""
    return np.linspace(band_hz[0], band_hz[1], 2**level + 1)


def _simpson_weights(frequency_hz: np.ndarray) -> np.ndarray:
    """Composite Simpson weights h/3·(1, 4, 2, …, 4, 1) on a uniform grid of 2ᵏ + 1 points [Hz]."""
    n = frequency_hz.size
    w = np.full(n, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    return w * ((frequency_hz[-1] - frequency_hz[0]) / (n - 1) / 3.0)


def simpson_with_error(y: np.ndarray, frequency_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Composite Simpson value on h and its relative error estimate against 2h.

    Parameters
    ----------
    y : numpy.ndarray
        Integrand, shape (..., nf) with nf = 2ᵏ + 1, k >= 2.
    frequency_hz : numpy.ndarray
        Uniform grid [Hz].

    Returns
    -------
    value, rel_error : numpy.ndarray
        S_h and |S_h − S_2h|/|S_h| (0 where S_h = 0), shape (...).
    """
    # the composite rule as a weight vector (scipy.integrate.simpson gives the same sums to
    # rounding but spends 25x longer slicing); einsum, not BLAS, so that the last digit does
    # not depend on the number of BLAS threads
    s_h = np.einsum("...n,n->...", y, _simpson_weights(frequency_hz))
    s_2h = np.einsum("...n,n->...", y[..., ::2], _simpson_weights(frequency_hz[::2]))
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(s_h != 0, np.abs(s_h - s_2h) / np.abs(s_h), 0.0)
    return s_h, rel


def weighted_simpson_with_error(base: np.ndarray, weights: np.ndarray,
                                frequency_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`simpson_with_error` of y[c, w·nb + b, n] = weights[w, n]·base[n, b, c].

    The products are not formed: S_h and S_2h of every (weight, b, case) are one matrix
    product of ``base`` with the weights times the Simpson weights on h and on 2h (zero at
    the odd points).

    Parameters
    ----------
    base : numpy.ndarray
        Shape (nf, nb, n_cases), nf = 2ᵏ + 1, k >= 2 [integrand unit / weight unit].
    weights : numpy.ndarray
        Shape (n_weights, nf) [weight unit].
    frequency_hz : numpy.ndarray
        Uniform grid [Hz].

    Returns
    -------
    value, rel_error : numpy.ndarray
        S_h and |S_h − S_2h|/|S_h| (0 where S_h = 0), shape (n_cases, n_weights·nb),
        weight-major.
    """
    nf, nb, n_cases = base.shape
    nw = weights.shape[0]
    coarse = np.zeros(nf)
    coarse[::2] = _simpson_weights(frequency_hz[::2])
    both = np.concatenate([weights * _simpson_weights(frequency_hz), weights * coarse])
    sums = base.reshape(nf, nb * n_cases).T @ both.T          # (nb·cases, 2·nw)
    sums = sums.reshape(nb, n_cases, 2, nw).transpose(2, 1, 3, 0).reshape(2, n_cases, nw * nb)
    s_h, s_2h = sums
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(s_h != 0, np.abs(s_h - s_2h) / np.abs(s_h), 0.0)
    return s_h, rel


def _weighted_values(base: np.ndarray, weights: np.ndarray,
                     done: np.ndarray | None = None) -> np.ndarray:
    """y[c, w·nb + b, n] = weights[w, n]·base[n, b, c], shape (n_cases, n_weights·nb, nf).

    Only the cases where ``done`` is true, when given.
    """
    cases_first = base.transpose(2, 1, 0)                       # (cases, nb, nf), a view
    if done is not None:
        cases_first = cases_first[done]                         # one copy, by whole rows
    n_cases, nb, nf = cases_first.shape
    y = np.empty((n_cases, weights.shape[0], nb, nf))
    np.multiply(weights[None, :, None, :], cases_first[:, None], out=y)
    return y.reshape(n_cases, weights.shape[0] * nb, nf)


def _non_finite_message(y: np.ndarray, frequency_hz: np.ndarray, cases: np.ndarray) -> str:
    """Name the first case, quantity and frequency where the integrand is NaN or infinite."""
    case, quantity, k = (int(i[0]) for i in np.nonzero(~np.isfinite(y)))
    return (f"integrand = {float(y[case, quantity, k])!r} at {frequency_hz[k]:.6g} Hz (case "
            f"{int(cases[case])}, quantity {quantity}): expected a finite value; the response "
            "or the spectrum overflowed or is undefined there (a singular or extreme vehicle)")


def integrate_band(integrand: Integrand, initial_level: np.ndarray,
                   band_hz: tuple[float, float], *, rtol: float, max_level: int,
                   max_elements: int = 6_000_000, on_converged: Hook | None = None,
                   on_progress: Callable[[int], object] | None = None,
                   midpoints: Integrand | None = None,
                   max_kept: int | None = None, weights: Weights | None = None
                   ) -> BandIntegrals:
    """Integrate many cases over a band, refining each case's grid until ``rtol``.

    Parameters
    ----------
    integrand : callable
        ``integrand(level, frequency_hz, cases)`` returning the integrands of the given
        cases on the grid of that level, shape (len(cases), n_quantities, nf); with
        ``weights``, their common factor ``base`` instead, shape (nf, nb, len(cases)).
    initial_level : numpy.ndarray
        Starting level per case (n_cases,), >= 2 [-].
    band_hz : (float, float)
        Band [Hz].
    rtol : float
        Relative accuracy asked of every integral [-].
    max_level : int
        Finest level allowed; cases not converged there are returned with their estimate.
    max_elements : int, optional
        Bound on len(cases)·nf per call of ``integrand`` (memory) [-].
    on_converged : callable, optional
        Called as ``on_converged(cases, frequency_hz, y)`` for cases as they converge.
    on_progress : callable, optional
        Called with the number of cases just finished.
    midpoints : callable, optional
        ``midpoints(level, frequency_hz, cases)``: the same integrand at the odd points
        ``grid(band_hz, level)[1::2]`` only, the points not on the grid of ``level − 1``
        (which are the even points exactly: a power-of-two step). When given, a case that
        refines keeps its values of the coarser level (up to ``max_kept`` cases × points
        of them at a time: bounded memory) and is asked only for the new points; the values
        must not depend on which other points or cases are asked for at the same time.
    max_kept : int, optional
        Bound on len(kept cases)·nf of the coarser values kept for ``midpoints``;
        ``max_elements`` when omitted, 0 keeps none [-].
    weights : callable, optional
        ``weights(level)``, shape (n_weights, nf) on the whole grid of ``level``: the
        integrands are then the products y[c, w·nb + b, n] = weights[w, n]·base[n, b, c]
        (n_quantities = n_weights·nb, weight-major), integrated without forming them
        (:func:`weighted_simpson_with_error`) and formed only for ``on_converged``; the
        coarser values kept for ``midpoints`` are those of ``base``.

    Returns
    -------
    BandIntegrals

    Raises
    ------
    ParameterError
        At once, if the integrand holds a NaN or an infinity (no refinement can fix it).

    Notes
    -----
    Each pass either finishes a case or raises its level by one, and a case at
    ``max_level`` always finishes, so the loop ends after at most
    (max_level − min(initial_level) + 1) passes.
    """
    level = np.asarray(initial_level, dtype=int).copy()
    if level.ndim != 1 or level.size == 0 or level.min() < 2 or max_level < level.max():
        raise ParameterError(f"initial_level: expected levels in [2, max_level={max_level}]")
    n = level.size
    values: np.ndarray | None = None
    rel_error = np.full(n, np.nan)
    n_points = np.zeros(n, dtype=int)
    finished_mask = np.zeros(n, dtype=bool)
    pending = np.arange(n)
    kept: dict[int, np.ndarray] = {}       # case -> its integrand on its last (coarser) grid
    kept_points = 0
    kept_bound = max_elements if max_kept is None else max_kept
    while pending.size:
        current = int(level[pending].min())
        batch = pending[level[pending] == current]
        f = grid(band_hz, current)
        layout: _Plain | _Weighted = (_Plain() if weights is None
                                      else _Weighted(weights(current)))
        chunk = max(1, max_elements // f.size)
        for start in range(0, batch.size, chunk):
            cases = batch[start:start + chunk]
            held = np.array([int(c) in kept for c in cases], dtype=bool)
            if layout.held_first and np.any(held) and not np.all(held):
                # the kept cases first, so that the merge is by slices (the values do not
                # depend on the order in which the cases are asked for)
                cases = np.concatenate([cases[held], cases[~held]])
                held = np.sort(held)[::-1]
            if np.any(held):
                assert midpoints is not None
                coarse = [kept.pop(int(c)) for c in cases[held]]
                kept_points -= int(held.sum()) * ((f.size - 1) // 2 + 1)
                y = layout.assemble(coarse, midpoints(current, f[1::2], cases[held]), held,
                                    None if np.all(held) else integrand(current, f,
                                                                         cases[~held]))
            else:
                y = integrand(current, f, cases)
            s_h, rel = layout.simpson(y, f, cases)
            if not np.all(np.isfinite(s_h)):
                raise ParameterError(f"band integral over {band_hz[0]:g}-{band_hz[1]:g} Hz "
                                     "overflowed: expected a finite value (an extreme vehicle)")
            worst = rel.max(axis=1)
            done = (worst <= rtol) | (current >= max_level)
            if values is None:
                values = np.full((n, s_h.shape[1]), np.nan)
            finished = cases[done]
            values[finished] = s_h[done]
            rel_error[finished] = worst[done]
            n_points[finished] = f.size
            finished_mask[finished] = True
            if on_converged is not None and finished.size:
                on_converged(finished, f, layout.values(y, done))
            level[cases[~done]] += 1
            if midpoints is not None:
                room = max(0, (kept_bound - kept_points) // f.size)
                keep = np.flatnonzero(~done)[:room]
                kept.update(zip((int(c) for c in cases[keep]), layout.cases(y, keep),
                                strict=True))
                kept_points += keep.size * f.size
            if on_progress is not None:
                on_progress(int(done.sum()))
        pending = pending[~finished_mask[pending]]
    assert values is not None
    return BandIntegrals(values=values, rel_error=rel_error, n_points=n_points,
                         converged=rel_error <= rtol)


class _Plain:
    """The integrands themselves, (cases, n_quantities, nf)."""

    held_first = False

    @staticmethod
    def assemble(items: list[np.ndarray], fine: np.ndarray, held: np.ndarray,
                 rest: np.ndarray | None) -> np.ndarray:
        coarse = np.stack(items)
        y = np.empty((held.size, coarse.shape[1], coarse.shape[-1] + fine.shape[-1]))
        y[held, :, ::2], y[held, :, 1::2] = coarse, fine
        if rest is not None:
            y[~held] = rest
        return y

    @staticmethod
    def simpson(y: np.ndarray, f: np.ndarray, cases: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        if not np.all(np.isfinite(y)):
            raise ParameterError(_non_finite_message(y, f, cases))
        return simpson_with_error(y, f)

    @staticmethod
    def values(y: np.ndarray, done: np.ndarray) -> np.ndarray:
        return y[done]

    @staticmethod
    def cases(y: np.ndarray, k: np.ndarray) -> list[np.ndarray]:
        return [y[i].copy() for i in k]


class _Weighted:
    """The common factor ``base`` of weighted integrands, (nf, nb, cases)."""

    held_first = True

    def __init__(self, weights: np.ndarray) -> None:
        self.weights = weights  # (n_weights, nf) on the level's grid

    @staticmethod
    def assemble(items: list[np.ndarray], fine: np.ndarray, held: np.ndarray,
                 rest: np.ndarray | None) -> np.ndarray:
        # the held cases come first (held_first)
        n_held = len(items)
        base = np.empty((items[0].shape[0] + fine.shape[0], items[0].shape[1], held.size))
        np.stack(items, axis=-1, out=base[::2, :, :n_held])
        base[1::2, :, :n_held] = fine
        if rest is not None:
            base[:, :, n_held:] = rest
        return base

    def simpson(self, base: np.ndarray, f: np.ndarray, cases: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        s_h, rel = weighted_simpson_with_error(base, self.weights, f)
        if not np.all(np.isfinite(s_h)):  # a NaN or infinity anywhere shows in a sum
            y = _weighted_values(base, self.weights)
            if not np.all(np.isfinite(y)):
                raise ParameterError(_non_finite_message(y, f, cases))
        return s_h, rel

    def values(self, base: np.ndarray, done: np.ndarray) -> np.ndarray:
        return _weighted_values(base, self.weights, done)

    @staticmethod
    def cases(base: np.ndarray, k: np.ndarray) -> list[np.ndarray]:
        block = base[:, :, k]  # one copy of the kept cases, then a view per case
        return [block[:, :, i] for i in range(k.size)]
