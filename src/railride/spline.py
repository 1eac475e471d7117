"""The not-a-knot cubic spline through nodes: scipy's CubicSpline, without its import.

Three parts of railride interpolate with the not-a-knot cubic spline of
``scipy.interpolate.CubicSpline`` (its default ``bc_type``): the EN 12299 correction over
speed or a parameter (:mod:`railride.comfort.p95_over_speed`), the shapes of modes imported
from an FE model (:mod:`railride.model.carbody`) and a measured track profile
(:mod:`railride.timedomain.measured_track`). Importing ``scipy.interpolate`` loads
scipy.optimize, scipy.sparse, scipy.linalg and scipy.special too: 0.25-0.5 s of a command
(measured, issue 11). :class:`NotAKnotSpline` computes the same spline with numpy, following
the same construction [1]_: the first derivatives sᵢ at the nodes from the tridiagonal
system of C² continuity with the not-a-knot end conditions (C³ at the second and the
last-but-one node), the three-node case as a 3 × 3 system, two nodes as the straight line;
then each interval's cubic in Hermite form. Up to :data:`DENSE_SOLVE_NODES` nodes the
system is solved by ``numpy.linalg.solve``; beyond, by ``scipy.linalg.solve_banded``
(imported then: 0.17 s). tests/test_spline.py checks values and first derivatives against
``scipy.interpolate.CubicSpline`` to rounding.

References
----------
.. [1] C. de Boor, "A Practical Guide to Splines", rev. ed., Springer, 2001, ch. IV
   (cubic spline interpolation, the not-a-knot condition).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["DENSE_SOLVE_NODES", "NotAKnotSpline", "cubic_spline_at"]

DENSE_SOLVE_NODES = 512
"""Most nodes whose slope system is solved as a dense matrix (numpy; 2 MB, < 10 ms) [-]."""


def _slopes(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """First derivatives at the nodes of the not-a-knot spline, shape of y."""
    n = x.size
    dx = np.diff(x)
    dxr = dx.reshape(-1, *([1] * (y.ndim - 1)))
    slope = np.diff(y, axis=0) / dxr
    if n == 2:
        return np.concatenate([slope, slope])
    if n == 3:
        a = np.array([[1.0, 1.0, 0.0],
                      [dx[1], 2.0 * (dx[0] + dx[1]), dx[0]],
                      [0.0, 1.0, 1.0]])
        b = np.stack([2.0 * slope[0], 3.0 * (dxr[0] * slope[1] + dxr[1] * slope[0]),
                      2.0 * slope[1]])
        return np.asarray(np.linalg.solve(a, b))
    ab = np.zeros((3, n))                                # banded: upper, diagonal, lower
    b = np.empty(y.shape)
    ab[1, 1:-1] = 2.0 * (dx[:-1] + dx[1:])
    ab[0, 2:] = dx[:-1]
    ab[-1, :-2] = dx[1:]
    b[1:-1] = 3.0 * (dxr[1:] * slope[:-1] + dxr[:-1] * slope[1:])
    d = x[2] - x[0]
    ab[1, 0], ab[0, 1] = dx[1], d
    b[0] = ((dxr[0] + 2.0 * d) * dxr[1] * slope[0] + dxr[0] ** 2 * slope[1]) / d
    d = x[-1] - x[-3]
    ab[1, -1], ab[-1, -2] = dx[-2], d
    b[-1] = (dxr[-1] ** 2 * slope[-2] + (2.0 * d + dxr[-1]) * dxr[-2] * slope[-1]) / d
    if n > DENSE_SOLVE_NODES:
        from scipy.linalg import solve_banded  # many nodes only: 0.17 s to import

        return np.asarray(solve_banded((1, 1), ab, b, check_finite=False))
    dense = np.diag(ab[1])
    dense[np.arange(n - 1), np.arange(1, n)] = ab[0, 1:]   # above the diagonal
    dense[np.arange(1, n), np.arange(n - 1)] = ab[-1, :-1]  # below it
    return np.asarray(np.linalg.solve(dense, b))


class NotAKnotSpline:
    """The not-a-knot cubic spline through (x, y), as ``scipy.interpolate.CubicSpline``.

    Parameters
    ----------
    x : array_like
        Nodes, finite and strictly ascending, (n,), n >= 2 [unit of x] (the callers check).
    y : array_like
        Values at the nodes, (n,) or (n, m) for m curves on the same nodes [unit of y].

    Attributes
    ----------
    x : numpy.ndarray
        The nodes (read-only) [unit of x].
    """

    def __init__(self, x: ArrayLike, y: ArrayLike) -> None:
        nodes = np.array(x, dtype=np.float64)
        values = np.asarray(y, dtype=np.float64)
        s = _slopes(nodes, values)
        dxr = np.diff(nodes).reshape(-1, *([1] * (values.ndim - 1)))
        slope = np.diff(values, axis=0) / dxr
        t = (s[:-1] + s[1:] - 2.0 * slope) / dxr
        # the cubic of interval i in h = at − x_i: ((c0 h + c1) h + c2) h + c3
        self._c = (t / dxr, (slope - s[:-1]) / dxr - t, s[:-1], values[:-1])
        nodes.setflags(write=False)
        self.x = nodes

    def __call__(self, at: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Values (``nu=0``) or first derivatives (``nu=1``) at ``at``.

        Parameters
        ----------
        at : array_like
            Where to evaluate, any shape [unit of x]; outside the nodes the end cubics
            extend (as CubicSpline's default ``extrapolate=True``).
        nu : {0, 1}
            Order of the derivative [-].

        Returns
        -------
        numpy.ndarray
            Shape ``at.shape`` (+ (m,) for m curves) [unit of y, per unit of x for nu=1].
        """
        if nu not in (0, 1):
            raise ValueError(f"nu = {nu!r}: expected 0 or 1")
        where = np.asarray(at, dtype=np.float64)
        flat = where.ravel()
        c0, c1, c2, c3 = self._c
        i = np.clip(np.searchsorted(self.x, flat, side="right") - 1, 0, self.x.size - 2)
        h = (flat - self.x[i]).reshape(-1, *([1] * (c0.ndim - 1)))
        if nu == 0:
            out = ((c0[i] * h + c1[i]) * h + c2[i]) * h + c3[i]
        else:
            out = (3.0 * c0[i] * h + 2.0 * c1[i]) * h + c2[i]
        return out.reshape(where.shape + c0.shape[1:])


def cubic_spline_at(x: ArrayLike, y: ArrayLike, at: ArrayLike) -> NDArray[np.float64]:
    """Values at ``at`` of the not-a-knot cubic spline through (x, y), column by column.

    Parameters
    ----------
    x : array_like
        Nodes, strictly ascending, (n,), n >= 2 [unit of x].
    y : array_like
        Values at the nodes, (n,) or (n, m) for m curves on the same nodes [unit of y].
    at : array_like
        Where to evaluate, (k,) [unit of x]; outside the nodes the end cubics extend.

    Returns
    -------
    numpy.ndarray
        (k,) or (k, m) [unit of y].
    """
    return NotAKnotSpline(x, y)(at)
