"""EN 12299 a_P95 over many speeds: the exact estimate at a few, a corrected proxy at the rest.

The window-quantile engine (:mod:`railride.comfort.window_quantile`) costs one
Karhunen-Loève eigen-decomposition and one contour inversion per spectrum, about 0.6 ms;
a comfort map of 1000 speeds and three points needs 3000 of them. Its moment-matched
(Satterthwaite) approximation :func:`~railride.comfort.window_quantile.window_rms_quantile_gamma`
costs about 20 times less and carries the same two first cumulants of the window mean
square, so the ratio

    c(v) = a_P95(v) / a_P95,gamma(v)          [-]

(the exact quantile over its two-moment approximation) stays within about 1 % of one and
varies smoothly with the speed v, while a_P95 itself swings by 25 % as the geometric
filter of the wheelbase and the bogie spacing moves its notches across the carbody modes.
:func:`corrected_proxy` samples c at a subset of the requested speeds, one reference
point at a time, and interpolates it with a cubic spline in the inverse speed 1/v (in
which the geometric filter's oscillations are evenly spaced):

1. start from ``initial_nodes`` speeds evenly spread, plus as many as needed for no step
   in 1/v to exceed ``max_step``: :func:`max_inverse_speed_step` gives
   1/(NODES_PER_PERIOD·2(a+b)·f_c), the period in 1/v of the filter's phase 2πf·2(a+b)/v
   at the top f_c of the weighted content, so that no whole oscillation of c can hide
   between two first nodes;
2. compute the exact estimate at the midpoint (in index) of every open interval between
   nodes and compare it with the spline through the nodes so far: that held-out error is
   the interval's error estimate [1];
3. split the intervals whose estimate exceeds ``rtol`` and repeat; an interval with no
   speed left inside is exact by construction.

Where c does not become smooth at any sampling (a narrow-band feature, a jump of the
engine's node count) the refinement ends with every speed of those intervals computed
exactly: the method falls back to the exact estimate there instead of guessing. At the
sampled speeds the value *is* the exact estimate. The accepted estimate is that of the
coarser spline; the final spline has every node of it and more, so its error is smaller in
practice (measured in tests/pipeline/test_ride_p95_fast.py and docs/accuracy.md,
section 2). The same refinement runs along a parameter in a sweep, c then being a function
of the parameter value at each (speed, point) (:mod:`railride.pipeline.p95_over_values`).

References
----------
.. [1] C. de Boor, "A Practical Guide to Splines", rev. ed., Springer, 2001, ch. IV and
   ch. XII (error of cubic spline interpolation, O(h⁴), and adaptive knot placement).
.. [2] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from railride import validation
from railride.spline import cubic_spline_at

__all__ = ["CONTENT_FRACTION", "INITIAL_NODES", "NODES_PER_PERIOD", "P95_RTOL",
           "CorrectedProxy", "ExactAt", "corrected_proxy", "first_nodes",
           "max_inverse_speed_step"]

INITIAL_NODES = 17
"""Speeds sampled exactly before the first held-out check, per reference point [-]."""

P95_RTOL = 2e-4
"""Default held-out tolerance on the interpolated correction c(v) [-]: at most 5.7e-5 over
1000 speeds of three test vehicles and 1.0e-4 over a 10-value x 100-speed stiffness sweep
of the preset (docs/accuracy.md, section 2), a factor 10 inside the 1e-3 of issue 11."""

NODES_PER_PERIOD = 1.5
"""Initial nodes per oscillation of the geometric filter at the top of the content [-]
(1.0 saves 15 % of the exact spectra at 1000 speeds but reached 3.6e-4 on 100 speeds of
the stiffness sweep: measured, not kept)."""

CONTENT_FRACTION = 0.99
"""Share of the weighted variance below the frequency taken as the top of the content [-]."""

ExactAt = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""``exact_at(speed_index, point_index) -> values``: the exact estimate [m s⁻²] of the
given (speed, point) pairs, two int arrays of equal length, one value per pair."""


@dataclass(frozen=True)
class CorrectedProxy:
    """The corrected proxy at every node of x (a speed, a parameter value) and what it cost.

    Attributes
    ----------
    values : numpy.ndarray
        a_P95 at every (x, series), shape (n_x, n_series): series are the reference points
        over speed, the (speed, point) pairs over a parameter [m s⁻²].
    exact : numpy.ndarray
        Whether a value is the exact estimate (a sampled x), same shape [-].
    error_estimate : numpy.ndarray
        Largest held-out relative error of the accepted intervals, per series
        (n_series,); 0 where every x was computed exactly [-].
    n_exact : int
        Number of exact estimates computed (spectra) [-].
    """

    values: np.ndarray
    exact: np.ndarray
    error_estimate: np.ndarray
    n_exact: int


def max_inverse_speed_step(spread_m: float, frequency_hz: float,
                           nodes_per_period: float | None = None) -> float:
    """Largest step in 1/v between initial nodes, from the geometric filter's oscillation.

    The filter terms of the leading and trailing wheelsets have the phase 2πf·2(a+b)/v
    (eqs 30-33 of [2]: delays (a ± b)/v about the carbody centre), so at a frequency f a
    spectral feature completes one oscillation in speed per Δ(1/v) = 1/(2(a+b)·f); up to
    the frequency ``frequency_hz`` where the weighted content ends, the correction c cannot
    oscillate faster.

    Parameters
    ----------
    spread_m : float
        a + b, the bogie semi-spacing plus the semi-wheelbase [m].
    frequency_hz : float
        Upper frequency of the content that matters [Hz].
    nodes_per_period : float, optional
        Nodes per oscillation; :data:`NODES_PER_PERIOD` when omitted [-].

    Returns
    -------
    float
        The step [s m⁻¹]; infinite for no content (frequency 0).
    """
    if not frequency_hz > 0.0:
        return float("inf")
    per_period = NODES_PER_PERIOD if nodes_per_period is None else nodes_per_period
    return 1.0 / (per_period * 2.0 * spread_m * frequency_hz)


def _ratio(exact: np.ndarray, proxy: np.ndarray) -> np.ndarray:
    """The correction exact / proxy; 1 where the proxy is 0 (no variance: both are 0)."""
    safe = proxy > 0.0
    return np.where(safe, exact / np.where(safe, proxy, 1.0), 1.0)


def first_nodes(x: np.ndarray, count: int, max_step: float) -> np.ndarray:
    """First nodes of :func:`corrected_proxy`: ``count`` evenly spread, no step > max_step.

    Where two neighbouring points of x are already farther apart than ``max_step`` both
    are nodes.
    """
    n = x.size
    even = np.round(np.linspace(0, n - 1, min(count, n))).astype(int)
    if not np.isfinite(max_step):
        return np.unique(even)
    dense = [0]
    while dense[-1] < n - 1:
        i = dense[-1]
        j = int(np.searchsorted(x, x[i] + max_step, side="right")) - 1
        dense.append(min(max(j, i + 1), n - 1))
    return np.unique(np.concatenate([even, dense]))


def _splines_at(x: np.ndarray, ratio: np.ndarray, exact: np.ndarray, series: np.ndarray,
                at: np.ndarray) -> np.ndarray:
    """The spline through each series' nodes, at ``at`` (one x index per entry of series).

    The not-a-knot cubic spline (:func:`railride.spline.cubic_spline_at`,
    scipy's CubicSpline without its import); series with the same nodes share one solve
    over their columns.
    """
    out = np.empty(series.size)
    columns = np.unique(series)
    groups: dict[bytes, list[int]] = {}
    for j in columns:
        groups.setdefault(np.flatnonzero(exact[:, j]).tobytes(), []).append(int(j))
    group_of = np.empty(exact.shape[1], dtype=int)
    for g, cols in enumerate(groups.values()):
        group_of[cols] = g
    order = np.argsort(group_of[series], kind="stable")
    bounds = np.searchsorted(group_of[series][order], np.arange(len(groups) + 1))
    for g, (key, cols) in enumerate(groups.items()):
        here = order[bounds[g]:bounds[g + 1]]
        nodes = np.frombuffer(key, dtype=np.intp)
        if nodes.size < 2:
            out[here] = ratio[nodes[0], series[here]]
            continue
        cols_ = np.asarray(cols)
        points, where = np.unique(at[here], return_inverse=True)
        values = cubic_spline_at(x[nodes], ratio[np.ix_(nodes, cols_)], x[points])
        out[here] = values[where, np.searchsorted(cols_, series[here])]
    return out


def corrected_proxy(x: np.ndarray, proxy: np.ndarray, exact_at: ExactAt, *,
                    rtol: float = P95_RTOL, initial_nodes: int = INITIAL_NODES,
                    max_step: float = np.inf, first: np.ndarray | None = None,
                    confirm_wider_than: int | None = None) -> CorrectedProxy:
    """The exact estimate at sampled x, the spline-corrected proxy in between.

    Over speed (the pipeline's use) x is 1/v and the series are the reference points;
    over a parameter sweep (:mod:`railride.pipeline.p95_over_values`) x is the parameter
    value and the series are the (speed, point) pairs.

    Parameters
    ----------
    x : numpy.ndarray
        The interpolation variable, strictly ascending, shape (n_x,): over speed the
        pipeline passes the inverse speed 1/v [s m⁻¹], in which the geometric filter's
        oscillations are evenly spaced (phase ω·d/v for a wheelset spacing d).
    proxy : numpy.ndarray
        The cheap estimate (moment-matched gamma) at every (x, series), >= 0, shape
        (n_x, n_series) [m s⁻²].
    exact_at : callable
        The exact estimate of (x index, series index) pairs (:data:`ExactAt`) [m s⁻²].
    rtol : float, optional
        Held-out tolerance on the relative error of the interpolated correction [-].
    initial_nodes : int, optional
        x sampled before the first check, per series (>= 4) [-].
    max_step : float, optional
        Largest step in x between the initial nodes [unit of x]: a bound from the physics
        on how fast c can oscillate, so that the first held-out checks cannot be fooled by
        a whole oscillation between two nodes (see :func:`max_inverse_speed_step`).
    first : numpy.ndarray, optional
        The first nodes of each series, a boolean mask of the shape of ``proxy`` that holds
        the first and the last x of every series; replaces ``initial_nodes`` and
        ``max_step`` (a parameter sweep's first nodes depend on the speed) [-].
    confirm_wider_than : int, optional
        An interval wider than this many steps of x is accepted only when the checks of
        its two halves pass too (one more level of held-out checks): a single midpoint can
        fit by chance while a quarter point does not (measured along a parameter sweep,
        :mod:`railride.pipeline.p95_over_values`). None: one check per interval [-].

    Returns
    -------
    CorrectedProxy
    """
    v = np.asarray(x, dtype=float)
    proxy = np.asarray(proxy, dtype=float)
    if v.ndim != 1 or v.size == 0 or np.any(np.diff(v) <= 0.0):
        raise validation.error("x", v, "strictly ascending values (1-D)")
    if proxy.ndim != 2 or proxy.shape[0] != v.size or not np.all(proxy >= 0.0):
        raise validation.error("shape of proxy", proxy.shape,
                               f"({v.size}, n_points) and values >= 0")
    validation.in_range("rtol", rtol, None, 0.0, 1.0, low_closed=False, high_closed=False)
    if int(initial_nodes) != initial_nodes or initial_nodes < 4:
        raise validation.error("initial_nodes", initial_nodes, "an integer >= 4")
    n_points = proxy.shape[1]
    ratio = np.full(proxy.shape, np.nan)
    known = np.full(proxy.shape, np.nan)
    exact = np.zeros(proxy.shape, dtype=bool)
    estimate = np.zeros(n_points)
    if not max_step > 0.0:
        raise validation.error("max_step", max_step, "a step > 0")
    if first is None:
        first = np.zeros(proxy.shape, dtype=bool)
        first[first_nodes(v, int(initial_nodes), float(max_step))] = True
    elif (np.shape(first) != proxy.shape or not np.all(first[0])
          or not np.all(first[-1])):
        raise validation.error("first", np.shape(first), f"a boolean mask of shape "
                               f"{proxy.shape} holding the first and last x of each series")
    # per series: the open intervals (index pairs) whose midpoint is still to be checked
    # (a, b, confirming): confirming once the interval that held them passed its check
    open_intervals = [[(a, b, False) for a, b in itertools.pairwise(np.flatnonzero(first[:, j]))]
                      for j in range(n_points)]
    pairs_j, pairs_i = np.nonzero(np.asarray(first, dtype=bool).T)
    values = exact_at(pairs_i, pairs_j)
    known[pairs_i, pairs_j] = values
    ratio[pairs_i, pairs_j] = _ratio(values, proxy[pairs_i, pairs_j])
    exact[pairs_i, pairs_j] = True
    while True:
        todo = [[t for t in intervals if t[1] - t[0] > 1] for intervals in open_intervals]
        if not any(todo):
            break
        mid_i = np.array([(a + b) // 2 for intervals in todo for a, b, _ in intervals],
                         dtype=int)
        mid_j = np.array([j for j, intervals in enumerate(todo) for _ in intervals], dtype=int)
        # held-out prediction from the nodes known before this round
        predicted = _splines_at(v, ratio, exact, mid_j, mid_i)
        values = exact_at(mid_i, mid_j)
        known[mid_i, mid_j] = values
        ratio[mid_i, mid_j] = _ratio(values, proxy[mid_i, mid_j])
        exact[mid_i, mid_j] = True
        with np.errstate(divide="ignore", invalid="ignore"):
            error = np.abs(predicted / ratio[mid_i, mid_j] - 1.0)
        error = np.where(np.isfinite(error), error, np.inf)
        k = 0
        for j, intervals in enumerate(todo):
            refined = []
            for a, b, confirming in intervals:
                m, e = (a + b) // 2, float(error[k])
                k += 1
                if e > rtol:
                    refined += [(a, m, False), (m, b, False)]
                    continue
                estimate[j] = max(estimate[j], e)
                if confirm_wider_than is not None and not confirming and b - a > confirm_wider_than:
                    refined += [(a, m, True), (m, b, True)]
            open_intervals[j] = refined
    every_i = np.repeat(np.arange(v.size), n_points)
    every_j = np.tile(np.arange(n_points), v.size)
    c = _splines_at(v, ratio, exact, every_j, every_i).reshape(proxy.shape)
    out = np.where(exact, known, c * proxy)
    return CorrectedProxy(values=out, exact=exact, error_estimate=estimate,
                              n_exact=int(exact.sum()))
