"""Speed and parameter sweeps of the ride comfort.

A speed sweep is one call of :func:`railride.pipeline.ride.ride_comfort` with an array of speeds:
the partial response functions are solved once and shared. A parameter sweep changes the
vehicle, so each value needs its own solve; :func:`parameter_sweep` runs them and stacks
the results along a leading parameter axis.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from tqdm.auto import tqdm

from railride.errors import ParameterError, describe
from railride.model.vehicle import Vehicle
from railride.pipeline.ride import RideComfort, ride_comfort

__all__ = [
    "ParameterSweep", "parameter_sweep",
]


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
        if not hasattr(self.results[0], field) or field in ("vehicle_name", "track_name"):
            raise ParameterError(f"field = {field!r}: not an array field of RideComfort")
        return np.stack([getattr(r, field) for r in self.results])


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
        raise ParameterError(f"values = {describe(values)}: expected a non-empty list of numbers")
    vehicles = [vehicle.replace(**{parameter: float(v)}) for v in vals]  # validates all first
    results = tuple(ride_comfort(v, speeds_m_s, **options)
                    for v in tqdm(vehicles, disable=None if progress else True,
                                  desc=parameter, unit="value"))
    return ParameterSweep(parameter=parameter, values=vals, results=results)
