"""EN 12299 a_P95 over a parameter sweep: exact at sampled values, a corrected proxy between.

A parameter sweep computes the EN 12299 estimate for every value × speed × point; at 100
speeds nearly every spectrum needs the exact window-quantile engine when the values are
taken one at a time, because the interpolation over speed of
:mod:`railride.comfort.p95_over_speed` needs about 1.5 exact speeds per oscillation of
the geometric filter, more than 100 speeds over 20-317 km/h hold. Across the values of a
suspension or carbody parameter, at a fixed speed and point, the correction

    c(p) = a_P95(p) / a_P95,gamma(p)          [-]

(the exact estimate over its moment-matched proxy) is smooth: over 100 values of the
secondary stiffness of the preset (200-398 kN/m), 12 speeds and 3 points, a cubic spline
through 5 evenly spread values is within 1.4e-4 of it, through 9 within 2.5e-5; over the
secondary damping (3-60 kN s/m) and the bending stiffness (2-8 GN m²), where the
resonances sharpen and the bending frequency crosses the filter's notches, within 2.3e-3
and 4.8e-3 through 9 values but 1.7e-6 and 5.3e-5 in the median (measured, issue 11). So
:func:`sweep_block` runs the pass over every speed of every value with the proxy only,
the exact estimate besides at the values that are sure to be sampled (the first nodes
and the first held-out midpoints), and then
:func:`railride.comfort.p95_over_speed.corrected_proxy` along the parameter, each (speed,
point) on its own: nodes where the held-out error exceeds the tolerance are added one
midpoint at a time, down to every value computed exactly where c is not smooth. At the
sampled values the estimate is the exact one.

Not used (every value then takes :func:`railride.pipeline.ride.ride_comfort`'s own
method) for a count (:data:`railride.pipeline.sweep.INTEGER_PARAMETERS`), for the
parameters that move the wheelsets (:data:`MOVES_WHEELSETS`: the geometric filter then
oscillates along the parameter as it does along 1/v), for fewer than :data:`MIN_VALUES`
distinct values, with ``en12299_method="exact"``, and without the EN 12299 measure.
"""

from __future__ import annotations

import inspect
import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from railride.comfort import p95_over_speed
from railride.model.vehicle import Vehicle
from railride.pipeline.ride import RideComfort, _RidePass, ride_comfort
from railride.threads import for_each_in_two_threads, one_blas_thread
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum

__all__ = ["BLOCK_ELEMENTS", "CONFIRM_WIDER_THAN", "INITIAL_VALUE_NODES", "MAX_SPEEDS",
           "MIN_VALUES", "MOVES_WHEELSETS", "block_size", "first_value_nodes", "shares_over_values",
           "sweep_block"]

INITIAL_VALUE_NODES = 3
"""Values sampled exactly before the first held-out check, per (speed, point), beside
those of :func:`first_value_nodes`' bound [-]. Measured over 100 values × 100 speeds of five
parameters of the preset, against the exact estimate at every value: 3 gives at most
4.6e-4 (secondary damping; 6.9e-5 on the secondary stiffness at 11 % exact spectra), 5
gives 4.2e-4 at up to twice the exact spectra (17 % there), 2 gives 1.15e-3."""

CONFIRM_WIDER_THAN = 8
"""An interval of more values than this passes only when its halves pass too [-]: one
check per interval left 1.25e-3 over 100 values of the bending stiffness (2-8 GN m²) × 100
speeds, over the 1e-3 of issue 11; two levels above 8 values 4.2e-4 (measured)."""

MIN_VALUES = 10
"""Fewer distinct values than this: each value on its own (sampling would save little) [-]."""

MOVES_WHEELSETS = frozenset({"carbody__bogie_semi_spacing", "bogie__semi_wheelbase"})
"""Parameters that move the wheelsets: the geometric filter's notches sweep along them."""

MAX_SPEEDS = 2048
"""More speeds than this: each value on its own (the sweep's speed chunks bound memory) [-]."""

BLOCK_ELEMENTS = 300_000
"""Bound on values × speeds × points of one block of values held together (their results
and proxies, some 30 MB; the speeds are computed in the sweep's chunks) [-]."""


_PASS_OPTIONS = ("track", "band_hz", "rtol", "x_m", "measures", "max_points")


def shares_over_values(parameter: str, values: np.ndarray, n_speeds: int,
                       options: dict[str, Any]) -> bool:
    """Whether :func:`sweep_block` applies (module notes) to this sweep.

    Parameters
    ----------
    parameter : str
        ``section__key`` of the parameter.
    values : numpy.ndarray
        Its values [its SI unit].
    n_speeds : int
        Number of speeds [-].
    options : dict
        The keyword arguments for :func:`~railride.pipeline.ride.ride_comfort`.

    Returns
    -------
    bool
    """
    from railride.pipeline.sweep import INTEGER_PARAMETERS

    measures = options.get("measures", inspect.signature(ride_comfort)
                           .parameters["measures"].default)
    return (options.get("en12299_method", "interpolated") == "interpolated"
            and "n_mv_en12299" in measures
            and parameter not in INTEGER_PARAMETERS and parameter not in MOVES_WHEELSETS
            and np.unique(values).size >= MIN_VALUES and 0 < n_speeds <= MAX_SPEEDS
            and not options.get("progress", False)
            and set(options) <= {*_PASS_OPTIONS, "en12299_method"})


def block_size(n_speeds: int, n_points: int) -> int:
    """Values per block: within :data:`BLOCK_ELEMENTS`, never fewer than MIN_VALUES [-]."""
    return max(MIN_VALUES, BLOCK_ELEMENTS // max(1, n_speeds * n_points))


def first_value_nodes(vehicles: Sequence[Vehicle], speeds_m_s: np.ndarray,
                      band_top_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """First nodes along the (sorted) values, per speed, from the modes' frequencies.

    Over speed the correction cannot oscillate faster than the geometric filter's phase
    2πf·2(a+b)/v turns (:func:`~railride.comfort.p95_over_speed.max_inverse_speed_step`);
    along a parameter the filter stays, and the spectrum changes shape as the modes move
    across its notches, one period per shift of a natural frequency by v/(2(a+b)). So
    between two first nodes no mode below the band's top may move by more than
    1/NODES_PER_PERIOD of that period (modes paired in frequency order; a change in their
    number makes both values nodes), besides the :data:`INITIAL_VALUE_NODES` evenly spread.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        One per value, in ascending order of the values.
    speeds_m_s : numpy.ndarray
        Speeds [m s⁻¹].
    band_top_hz : float
        Upper limit of the integration band [Hz].

    Returns
    -------
    first, planned : numpy.ndarray
        Boolean (n_values, n_speeds): the first nodes, and those with the values every
        point samples at that speed whatever the checks give (the first midpoints, and
        the quarter points of the intervals wider than :data:`CONFIRM_WIDER_THAN`) [-].
    """
    from railride.model.modal import modal_analysis

    freqs = [np.sort([m.frequency_hz for m in modal_analysis(v)]) for v in vehicles]
    spread = vehicles[0].carbody.bogie_semi_spacing + vehicles[0].bogie.semi_wheelbase
    step = 1.0 / p95_over_speed.NODES_PER_PERIOD
    shift = np.empty(max(len(freqs) - 1, 0))             # largest move of a mode [Hz]
    for i, (a, b) in enumerate(itertools.pairwise(freqs)):
        inside = (a <= band_top_hz) | (b <= band_top_hz) if a.size == b.size else None
        shift[i] = (np.inf if inside is None
                    else float(np.max(np.abs(b - a)[inside], initial=0.0)))
    first = np.zeros((len(freqs), speeds_m_s.size), dtype=bool)
    planned = np.zeros_like(first)
    for s, v in enumerate(speeds_m_s):
        # periods of the filter crossed, capped: one step above `step` already makes
        # both ends nodes
        periods = np.minimum(shift * 2.0 * spread / v, 10.0 * step) if v > 0 else shift + np.inf
        x = np.concatenate([[0.0], np.cumsum(np.nan_to_num(periods, posinf=10.0 * step))])
        start = p95_over_speed.first_nodes(x, INITIAL_VALUE_NODES, step)
        first[start, s] = True
        planned[start, s] = True
        for a, b in itertools.pairwise(start):
            # the midpoint; and the quarter points of an interval that must be confirmed
            # (CONFIRM_WIDER_THAN: needed whether the midpoint passes or not)
            m = (a + b) // 2
            wide = b - a > CONFIRM_WIDER_THAN
            planned[[m, (a + m) // 2, (m + b) // 2] if wide else [m], s] = True
    return first, planned


def sweep_block(vehicles: Sequence[Vehicle], values: np.ndarray, speeds_m_s: np.ndarray,
                options: dict[str, Any]) -> list[RideComfort]:
    """The ride comfort of a block of parameter values, EN 12299 shared across them.

    Parameters
    ----------
    vehicles : sequence of Vehicle
        One vehicle per value, in the order of ``values``.
    values : numpy.ndarray
        The parameter values [its SI unit], (n_values,); repeats allowed.
    speeds_m_s : numpy.ndarray
        Speeds [m s⁻¹].
    options : dict
        Keyword arguments of :func:`~railride.pipeline.ride.ride_comfort` (those of
        :func:`shares_over_values`).

    Returns
    -------
    list of RideComfort
        One per value, in order; every measure but the EN 12299 one as
        :func:`~railride.pipeline.ride.ride_comfort` gives it.
    """
    defaults = inspect.signature(ride_comfort).parameters
    kw = {k: options.get(k, defaults[k].default) for k in _PASS_OPTIONS}
    track = kw["track"]
    kw["track"] = track if isinstance(track, TrackSpectrum) else track_spectrum(track)
    unique, index, inverse = np.unique(values, return_index=True, return_inverse=True)
    ordered = [vehicles[int(k)] for k in index]
    first, planned = first_value_nodes(ordered, speeds_m_s, float(kw["band_hz"][1]))
    passes: list[_RidePass | None] = [None] * len(ordered)

    def first_pass(k: int) -> None:
        one = _RidePass(ordered[k], speeds_m_s, progress=False, en12299="both",
                        exact_speeds=planned[k], **kw)
        one.release()
        passes[k] = one

    # the values' passes are independent: alternate values on a helper thread where two
    # cores are free (numpy releases the GIL in its array work; measured 1.4 times faster
    # on a 100 × 100 sweep), BLAS on one thread throughout so that no pass sees another's
    # thread setting (each value's numbers are those of a serial run)
    with one_blas_thread():
        for_each_in_two_threads(first_pass, range(len(ordered)))
    done = [run for run in passes if run is not None]
    assert len(done) == len(ordered)
    p95: list[dict[str, np.ndarray]] = [{} for _ in passes]
    for m in done[0].quantiles:
        n_speeds, n_points = done[0].p95[m.name].shape
        proxy = np.stack([run.p95[m.name].ravel() for run in done])
        known = np.stack([run.p95_exact[m.name].ravel() if m.name in run.p95_exact
                          else np.full(proxy.shape[1], np.nan) for run in done])

        def exact_at(value_index: np.ndarray, series: np.ndarray,
                     m: Any = m, known: np.ndarray = known,
                     n_points: int = n_points) -> np.ndarray:
            out = known[value_index, series]
            missing = np.flatnonzero(np.isnan(out))

            def new_pass(value: int) -> None:  # a value's missing pairs in one new pass
                here = missing[value_index[missing] == value]
                speed, point = np.divmod(series[here], n_points)
                out[here] = done[value].exact_window_p95(m, speed, point)

            with one_blas_thread():           # two values at a time, as the first passes
                for_each_in_two_threads(new_pass, np.unique(value_index[missing]).tolist())
            return out

        corrected = p95_over_speed.corrected_proxy(
            unique, proxy, exact_at, first=np.repeat(first, n_points, axis=1),
            confirm_wider_than=CONFIRM_WIDER_THAN)
        for k in range(unique.size):
            p95[k][m.name] = corrected.values[k].reshape(n_speeds, n_points)
    results = [run.result(p95[k]) for k, run in enumerate(done)]
    return [results[int(k)] for k in inverse]
