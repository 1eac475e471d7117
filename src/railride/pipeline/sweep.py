"""Speed and parameter sweeps of the ride comfort.

A speed sweep is one call of :func:`railride.pipeline.ride.ride_comfort` with an array of speeds:
the partial response functions are solved once and shared. A parameter sweep changes the
vehicle, so each value needs its own solve; :func:`parameter_sweep` runs them and stacks
the results along a leading parameter axis.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from tqdm.auto import tqdm

from railride import validation
from railride.comfort import registry
from railride.io.files import write_csv
from railride.model.vehicle import SCHEMA, Vehicle
from railride.pipeline.ride import RideComfort, ride_comfort

__all__ = ["INTEGER_PARAMETERS", "LEGACY_COLUMNS", "ParameterSweep", "parameter_sweep"]

INTEGER_PARAMETERS = frozenset({"carbody__bending_modes"})
"""Parameters that count something; their whole-number values are passed as integers."""

LEGACY_COLUMNS: tuple[str, ...] = (
    "a_rms_m_s2", "a_w_rms_m_s2", "n_mv", "n_mv_en12299", "wz", "a_w_iso2631_m_s2")
"""Measure columns of the railride 0.1 sweep CSV (``railride sweep``), in order."""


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
        section, _, key = self.parameter.partition("__")
        spec = next((f for f in SCHEMA.get(section, ()) if f.key == key), None)
        unit = f" [{spec.unit}]" if spec is not None else ""
        return f"{section}.{key}{unit}"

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
        names = (LEGACY_COLUMNS if legacy_names
                 else tuple(m.name for m in registry.ride_measures()))
        for name in names:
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

    Parameters
    ----------
    vehicle : Vehicle
        The base vehicle.
    parameter : str
        ``section__key`` of the parameter (e.g. ``"carbody__first_bending_frequency"``).
    values : sequence of float
        Values in the parameter's SI unit.
    speeds_m_s : array_like
        Speeds [m/s].
    progress : bool, optional
        Progress bar over the values (on a terminal only).
    **options
        Passed to :func:`railride.pipeline.ride.ride_comfort`.

    Returns
    -------
    ParameterSweep
    """
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size == 0:
        raise validation.error("values", values, "a non-empty list of numbers")
    # a count (carbody__bending_modes) is an integer parameter: pass whole numbers as int
    as_value = int if parameter in INTEGER_PARAMETERS else float
    vehicles = [vehicle.replace(**{parameter: as_value(v) if float(v).is_integer() else float(v)})
                for v in vals]  # validates all first
    results = tuple(ride_comfort(v, speeds_m_s, **options)
                    for v in tqdm(vehicles, disable=None if progress else True,
                                  desc=parameter, unit="value"))
    return ParameterSweep(parameter=parameter, values=vals, results=results)
