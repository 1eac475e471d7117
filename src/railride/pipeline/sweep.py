"""Speed and parameter sweeps of the ride comfort.

A speed sweep is one call of :func:`railride.pipeline.ride.ride_comfort` with an array of speeds:
the partial response functions are solved once and shared. A parameter sweep changes the
vehicle, so each value needs its own solve; :func:`sweep_results` runs them one value at a
time. Two ways to collect them:

- :func:`parameter_sweep` keeps every result in a :class:`ParameterSweep` (arrays with a
  leading parameter axis), for moderate sizes in a session;
- :func:`write_sweep` writes each value's rows to a CSV stream as soon as they are computed
  and keeps nothing, with the speeds in chunks of :data:`SPEED_CHUNK`, so that its memory
  does not grow with the number of values or speeds (``railride sweep`` uses it).
"""

from __future__ import annotations

import dataclasses
import inspect
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import ArrayLike

from railride import validation
from railride.comfort import registry
from railride.frequency.geometric_filter import check_speed
from railride.frequency.psd import track_wavenumber_warning
from railride.io.files import safe_output, write_csv, write_table
from railride.model.vehicle import SCHEMA, Vehicle
from railride.pipeline.ride import RideComfort, ride_comfort
from railride.progress import progress_bar
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum

__all__ = ["INTEGER_PARAMETERS", "LEGACY_COLUMNS", "SPEED_CHUNK", "ParameterSweep",
           "SweepWritten", "parameter_label", "parameter_sweep", "sweep_results", "write_sweep",
           "write_sweep_csv"]

INTEGER_PARAMETERS = frozenset({"carbody__bending_modes"})
"""Parameters that count something; their whole-number values are passed as integers."""

LEGACY_COLUMNS: tuple[str, ...] = (
    "a_rms_m_s2", "a_w_rms_m_s2", "n_mv", "n_mv_en12299", "wz", "a_w_iso2631_m_s2")
"""Measure columns of the railride 0.1 sweep CSV (``railride sweep``), in order."""

SPEED_CHUNK = 100
"""Most speeds per call of :func:`~railride.pipeline.ride.ride_comfort` in :func:`write_sweep`
[-]. Its memory grows with the speeds of one call (about 0.2 GB at 100 speeds with the
EN 12299 estimate, 0.33 GB at 200, measured); 100 keeps a sweep under 300 MB and costs
nothing for sweeps of up to 100 speeds, which run in one call as before."""


def parameter_label(parameter: str) -> str:
    """A parameter as ``section.key [unit]``, e.g. ``secondary.vertical_stiffness [N/m]``.

    Parameters
    ----------
    parameter : str
        ``section__key`` as :meth:`railride.model.vehicle.Vehicle.replace` takes it.

    Returns
    -------
    str
        The column name of the parameter (no unit for a name outside
        :data:`railride.model.vehicle.SCHEMA`).
    """
    section, _, key = parameter.partition("__")
    spec = next((f for f in SCHEMA.get(section, ()) if f.key == key), None)
    unit = f" [{spec.unit}]" if spec is not None else ""
    return f"{section}.{key}{unit}"


def _measure_names(legacy_names: bool) -> tuple[str, ...]:
    """The measure columns of a sweep table, as written (legacy or canonical names)."""
    return (LEGACY_COLUMNS if legacy_names
            else tuple(m.name for m in registry.ride_measures()))


@dataclass(frozen=True)
class ParameterSweep:
    """Ride comfort over a vehicle parameter and speed.

    Attributes
    ----------
    parameter : str
        Name as accepted by :meth:`railride.model.vehicle.Vehicle.replace`, e.g.
        ``"secondary__vertical_stiffness"``.
    values : numpy.ndarray
        Parameter values, in the parameter's SI unit (see :data:`railride.model.vehicle.SCHEMA`).
    results : tuple of RideComfort
        One result per value, each over all speeds.
    """

    parameter: str
    values: np.ndarray
    results: tuple[RideComfort, ...]

    def stack(self, field: str) -> np.ndarray:
        """A measure as an array (n_values, n_speeds, n_points), e.g. ``stack("n_mv")``."""
        if field in self.results[0].values:
            return np.stack([r.values[field] for r in self.results])
        if not hasattr(self.results[0], field) or field in ("vehicle_name", "track_name"):
            raise validation.error("field", field, "an array field of RideComfort")
        return np.stack([getattr(r, field) for r in self.results])

    @property
    def parameter_label(self) -> str:
        """The parameter as ``section.key [unit]``, e.g. ``secondary.vertical_stiffness [N/m]``."""
        return parameter_label(self.parameter)

    def to_table(self, *, legacy_names: bool = False) -> dict[str, np.ndarray]:
        """Long-format table: one row per (value, speed, point), value-major.

        Columns: the parameter (:attr:`parameter_label`, in its SI unit), ``speed_kmh``,
        ``point_x_m``, then every measure of
        :func:`railride.comfort.registry.ride_measures` by canonical name; with
        ``legacy_names`` the measure columns are the six of :data:`LEGACY_COLUMNS`, the
        layout ``railride sweep`` writes.

        Parameters
        ----------
        legacy_names : bool, optional
            Use the railride 0.1 layout.

        Returns
        -------
        dict of str to numpy.ndarray
            Equal-length columns in order [unit in the column name].
        """
        first = self.results[0]
        n_values = self.values.size
        n_speeds, n_points = first.a_rms_m_s2.shape
        point = np.tile(np.arange(n_points), n_values * n_speeds)
        table = {
            self.parameter_label: np.repeat(self.values, n_speeds * n_points),
            "speed_kmh": np.tile(np.repeat(first.speed_m_s * 3.6, n_points), n_values),
            "point_x_m": first.x_m[point],
        }
        for name in _measure_names(legacy_names):
            table[name] = self.stack(registry.measure(name, "ride").name).ravel()
        return table

    def to_csv(self, path: str | Path, *, overwrite: bool = False,
               legacy_names: bool = False) -> None:
        """Write :meth:`to_table` as CSV (:func:`railride.io.files.write_csv`, %.12g).

        Parameters
        ----------
        path : str or Path
            Output file; must not exist unless ``overwrite``.
        overwrite : bool, optional
            Replace an existing file.
        legacy_names : bool, optional
            As in :meth:`to_table`.
        """
        table = self.to_table(legacy_names=legacy_names)
        write_csv(path, table, overwrite=overwrite)


def parameter_sweep(vehicle: Vehicle, parameter: str, values: Sequence[float],
                    speeds_m_s: ArrayLike, *, progress: bool = False,
                    **options: Any) -> ParameterSweep:
    """Ride comfort for each value of one vehicle parameter, at every speed.

    Every result is kept; for a sweep too large for memory, :func:`write_sweep_csv` writes
    the same table without keeping any.

    Parameters
    ----------
    vehicle : Vehicle
        The base vehicle.
    parameter : str
        ``section__key`` of the parameter (e.g. ``"carbody__first_bending_frequency"``).
    values : sequence of float
        Values in the parameter's SI unit.
    speeds_m_s : array_like
        Speeds [m s⁻¹].
    progress : bool, optional
        Progress bar over the values (on a terminal only).
    **options
        Passed to :func:`railride.pipeline.ride.ride_comfort`.

    Returns
    -------
    ParameterSweep
    """
    vals = _check_values(values)
    results = tuple(result for _, result in sweep_results(
        vehicle, parameter, vals, speeds_m_s, progress=progress, **options))
    return ParameterSweep(parameter=parameter, values=vals, results=results)


def _check_values(values: Sequence[float] | np.ndarray) -> np.ndarray:
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size == 0:
        raise validation.error("values", values, "a non-empty list of numbers")
    return vals


def sweep_results(vehicle: Vehicle, parameter: str, values: Sequence[float] | np.ndarray,
                  speeds_m_s: ArrayLike, *, speed_chunk: int | None = None,
                  progress: bool = False,
                  **options: Any) -> Iterator[tuple[float, RideComfort]]:
    """Ride comfort at every speed for one value of the parameter after another.

    Every value is validated (``Vehicle.replace``) before the first is computed.

    Parameters
    ----------
    vehicle : Vehicle
        The base vehicle.
    parameter : str
        ``section__key`` of the parameter.
    values : sequence of float
        Values in the parameter's SI unit.
    speeds_m_s : array_like
        Speeds [m s⁻¹].
    speed_chunk : int, optional
        Compute at most this many speeds per call of
        :func:`~railride.pipeline.ride.ride_comfort` (bounds its memory); None: all speeds
        in one call. Each speed's grid is refined on its own, so a chunk changes a result
        by round-off only (tests/pipeline/test_sweep_stream.py: within 1e-12).
    progress : bool, optional
        Progress bar over the values (on a terminal only).
    **options
        Passed to :func:`railride.pipeline.ride.ride_comfort`.

    Yields
    ------
    value : float
        The parameter value [its SI unit].
    result : RideComfort
        The ride comfort over all speeds for that value.
    """
    vals = _check_values(values)
    if speed_chunk is not None and (isinstance(speed_chunk, bool)
                                    or not isinstance(speed_chunk, int) or speed_chunk < 1):
        raise validation.error("speed_chunk", speed_chunk, "a positive integer or None")
    # a count (carbody__bending_modes) is an integer parameter: pass whole numbers as int
    as_value = int if parameter in INTEGER_PARAMETERS else float
    vehicles = [vehicle.replace(**{parameter: as_value(v) if float(v).is_integer() else float(v)})
                for v in vals]  # validates all first
    speeds = np.atleast_1d(check_speed(speeds_m_s)).astype(float).ravel()
    from railride.pipeline import p95_over_values as over_values

    if over_values.shares_over_values(parameter, vals, speeds.size, options):
        # the EN 12299 estimate sampled across the values, a block of them at a time
        size = over_values.block_size(speeds.size, 3 + np.size(options.get("x_m", ())))
        size = -(-vals.size // -(-vals.size // size))        # equal blocks
        bar = progress_bar(vals.size, progress, unit="value", desc=parameter)
        for start in range(0, vals.size, size):
            block = slice(start, start + size)

            def compute(part: np.ndarray, opts: dict[str, Any],
                        block: slice = block) -> list[RideComfort]:
                return over_values.sweep_block(vehicles[block], vals[block], part, opts)

            # speeds in chunks as for one value at a time (the passes' memory), the values
            # of the block together in each
            chunk = speeds.size if speed_chunk is None else speed_chunk
            results = _over_speed_chunks(compute, speeds, chunk, options)
            bar.update(len(results))
            yield from zip((float(v) for v in vals[block]), results, strict=True)
        bar.close()
        return
    bar = progress_bar(vals.size, progress, unit="value", desc=parameter)
    for value, v in zip(vals, vehicles, strict=True):
        if speed_chunk is None or speeds.size <= speed_chunk:
            yield float(value), ride_comfort(v, speeds_m_s if speed_chunk is None else speeds,
                                             **options)
        else:
            yield float(value), _chunked(v, speeds, speed_chunk, options)
        bar.update(1)
    bar.close()


def _chunked(vehicle: Vehicle, speeds: np.ndarray, chunk: int,
             options: dict[str, Any]) -> RideComfort:
    """:func:`ride_comfort` over ``speeds`` in calls of at most ``chunk`` speeds, joined."""
    def compute(part: np.ndarray, opts: dict[str, Any]) -> list[RideComfort]:
        return [ride_comfort(vehicle, part, **opts)]

    return _over_speed_chunks(compute, speeds, chunk, options)[0]


def _over_speed_chunks(compute: Callable[[np.ndarray, dict[str, Any]], list[RideComfort]],
                       speeds: np.ndarray, chunk: int,
                       options: dict[str, Any]) -> list[RideComfort]:
    """``compute(speeds, options)`` over chunks of at most ``chunk`` speeds, each result joined.

    ``compute`` returns one :class:`RideComfort` per value. The track-coverage warning is the
    one for all the speeds (as one call would give), not one per chunk; other warnings (an
    accuracy not reached) pass through.
    """
    track = options.get("track", inspect.signature(ride_comfort).parameters["track"].default)
    spectrum = track if isinstance(track, TrackSpectrum) else track_spectrum(track)
    options = {**options, "track": spectrum}
    parts: list[list[RideComfort]] = []
    for start in range(0, speeds.size, chunk):
        part = speeds[start:start + chunk]
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            parts.append(compute(part, options))
        band = parts[-1][0].band_hz  # as ride_comfort checked it
        per_chunk = spectrum.band_coverage_warning(band, part)
        for w in caught:
            if per_chunk is not None and str(w.message) == per_chunk:
                continue
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    track_wavenumber_warning(spectrum, parts[0][0].band_hz, speeds)
    if len(parts) == 1:
        return parts[0]
    joined = []
    for k, first in enumerate(parts[0]):
        of_value = [p[k] for p in parts]
        joined.append(dataclasses.replace(
            first,
            speed_m_s=np.concatenate([p.speed_m_s for p in of_value]),
            values={n: np.concatenate([p.values[n] for p in of_value]) for n in first.values},
            error_estimate=np.concatenate([p.error_estimate for p in of_value]),
            n_frequencies=np.concatenate([p.n_frequencies for p in of_value])))
    return joined


@dataclass(frozen=True)
class SweepWritten:
    """What :func:`write_sweep` wrote.

    Attributes
    ----------
    parameter : str
        ``section__key`` of the parameter.
    values : numpy.ndarray
        Parameter values [the parameter's SI unit].
    speed_m_s : numpy.ndarray
        Speeds [m s⁻¹].
    x_m : numpy.ndarray
        Abscissae of the points from the rear end [m].
    point_names : tuple of str
        Names of the points ("centre", "bogie1", "bogie2", …).
    rows : int
        Table rows written (values × speeds × points) [-].
    """

    parameter: str
    values: np.ndarray
    speed_m_s: np.ndarray
    x_m: np.ndarray
    point_names: tuple[str, ...]
    rows: int


def _value_rows(label: str, value: float, result: RideComfort,
                names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The rows of one value in :meth:`ParameterSweep.to_table`'s layout (same numbers)."""
    n_speeds, n_points = result.a_rms_m_s2.shape
    table = {
        label: np.full(n_speeds * n_points, value),
        "speed_kmh": np.repeat(result.speed_m_s * 3.6, n_points),
        "point_x_m": np.tile(result.x_m, n_speeds),
    }
    for name in names:
        table[name] = result.values[registry.measure(name, "ride").name].ravel()
    return table


def write_sweep(handle: IO[str], vehicle: Vehicle, parameter: str,
                values: Sequence[float] | np.ndarray, speeds_m_s: ArrayLike, *,
                legacy_names: bool = False, label: str | None = None,
                speed_chunk: int | None = SPEED_CHUNK, progress: bool = False,
                **options: Any) -> SweepWritten:
    """Compute a parameter sweep and write its table to a text stream, value by value.

    The text is that of :meth:`ParameterSweep.to_csv` (same columns, ``%.12g``); each
    value's rows are written when computed and then dropped, so memory stays that of one
    call of :func:`~railride.pipeline.ride.ride_comfort` over ``speed_chunk`` speeds.

    Parameters
    ----------
    handle : text stream
        Where to write (an open file, ``sys.stdout``).
    vehicle, parameter, values, speeds_m_s
        As in :func:`parameter_sweep` (values in SI [the parameter's unit], speeds
        [m s⁻¹]).
    legacy_names : bool, optional
        The railride 0.1 measure columns (:data:`LEGACY_COLUMNS`), as ``railride sweep``.
    label : str, optional
        Name of the parameter column; default :func:`parameter_label`.
    speed_chunk : int or None, optional
        As in :func:`sweep_results`; default :data:`SPEED_CHUNK`.
    progress : bool, optional
        Progress bar over the values (on a terminal only).
    **options
        Passed to :func:`railride.pipeline.ride.ride_comfort`.

    Returns
    -------
    SweepWritten
    """
    vals = _check_values(values)
    names = _measure_names(legacy_names)
    column = parameter_label(parameter) if label is None else label
    first: RideComfort | None = None
    rows = 0
    for value, result in sweep_results(vehicle, parameter, vals, speeds_m_s,
                                       speed_chunk=speed_chunk, progress=progress, **options):
        table = _value_rows(column, value, result, names)
        write_table(handle, table, header_line=first is None)
        rows += table[column].size
        first = first or result
    assert first is not None  # values is not empty
    return SweepWritten(parameter=parameter, values=vals, speed_m_s=first.speed_m_s,
                        x_m=first.x_m, point_names=first.point_names, rows=rows)


def write_sweep_csv(path: str | Path, vehicle: Vehicle, parameter: str,
                    values: Sequence[float] | np.ndarray, speeds_m_s: ArrayLike, *,
                    overwrite: bool = False, **options: Any) -> SweepWritten:
    """:func:`write_sweep` to a file, through :func:`railride.io.files.safe_output`.

    The file appears only when complete; a failure leaves no file and no existing one
    replaced.

    Parameters
    ----------
    path : str or Path
        Output file; must not exist unless ``overwrite``.
    vehicle, parameter, values, speeds_m_s
        As in :func:`write_sweep`.
    overwrite : bool, optional
        Replace an existing file.
    **options
        Passed to :func:`write_sweep` (``legacy_names``, ``label``, ``speed_chunk``,
        ``progress``) and on to :func:`railride.pipeline.ride.ride_comfort`.

    Returns
    -------
    SweepWritten
    """
    with safe_output(path, overwrite=overwrite) as handle:
        return write_sweep(handle, vehicle, parameter, values, speeds_m_s, **options)
