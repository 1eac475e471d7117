"""The not-a-knot cubic spline through nodes, evaluated at points: scipy's CubicSpline, light.

:mod:`railride.comfort.p95_over_speed` interpolates the EN 12299 correction with
``scipy.interpolate.CubicSpline`` (bc_type "not-a-knot"); importing ``scipy.interpolate``
loads scipy.optimize, scipy.sparse and scipy.special's array-API layer too, 0.3-0.6 s of a
``railride comfort`` run that computes in about a second (measured, issue 11). This module
computes the same spline with what railride already loads (numpy and
``scipy.linalg.solve_banded``), following the same construction [1]: the first
derivatives sᵢ at the nodes from the tridiagonal system of C² continuity with the
not-a-knot end conditions (C³ at the second and the last-but-one node), the three-node
case as a dense 3 × 3 system, two nodes as the straight line; then each interval's cubic
in Hermite form. tests/comfort/test_cubic_spline.py checks it against
``scipy.interpolate.CubicSpline`` to rounding.

References
----------
.. [1] C. de Boor, "A Practical Guide to Splines", rev. ed., Springer, 2001, ch. IV
   (cubic spline interpolation, the not-a-knot condition).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve, solve_banded

__all__ = ["cubic_spline_at"]


def _slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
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
        return np.asarray(solve(a, b, check_finite=False))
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
    return np.asarray(solve_banded((1, 1), ab, b, check_finite=False))


def cubic_spline_at(x: np.ndarray, y: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Values at ``at`` of the not-a-knot cubic spline through (x, y), column by column.

    Parameters
    ----------
    x : numpy.ndarray
        Nodes, strictly ascending, (n,), n >= 2 [unit of x].
    y : numpy.ndarray
        Values at the nodes, (n,) or (n, m) for m curves on the same nodes [unit of y].
    at : numpy.ndarray
        Where to evaluate, (k,) [unit of x]; outside the nodes the end cubics extend.

    Returns
    -------
    numpy.ndarray
        (k,) or (k, m) [unit of y].
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    at = np.asarray(at, dtype=float)
    s = _slopes(x, y)
    dxr = np.diff(x).reshape(-1, *([1] * (y.ndim - 1)))
    slope = np.diff(y, axis=0) / dxr
    t = (s[:-1] + s[1:] - 2.0 * slope) / dxr
    c0, c1, c2, c3 = t / dxr, (slope - s[:-1]) / dxr - t, s[:-1], y[:-1]
    i = np.clip(np.searchsorted(x, at, side="right") - 1, 0, x.size - 2)
    h = (at - x[i]).reshape(-1, *([1] * (y.ndim - 1)))
    return ((c0[i] * h + c1[i]) * h + c2[i]) * h + c3[i]
