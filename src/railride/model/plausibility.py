"""Plausibility ranges of the vehicle parameters and the cross-field rules between them.

Every key of the vehicle schema (:data:`railride.model.vehicle.SCHEMA`) has an entry in
:data:`RANGES`, keyed ``section.key`` as in the TOML file, with two intervals in SI:

- the **hard** range: outside it the value is physically impossible for a rail vehicle or
  numerically unsafe for the model (an overflow, a singular system): a
  :class:`~railride.errors.ParameterError`;
- the **plausible** range: what any rail vehicle has; outside it (but inside the hard
  range) a :class:`~railride.errors.PlausibilityWarning`, because a study may mean it
  (a parameter varied beyond practice, an idealised link).

The hard range is checked for each value as it is read, before anything is derived from
it (:func:`within_limits`, called by the vehicle's field check); the plausible ranges,
the derived values and the rules between fields once per built vehicle (:func:`check`).
Each range's justification is in its entry and in docs/plausibility.md. A new schema key
needs an entry here (a test fails otherwise).

Messages follow the grammar of :mod:`railride.validation`, e.g.
``carbody.mass = 1e-300 kg: expected a value in [1, 1e+06] kg; <why>``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

from railride import validation
from railride.errors import PlausibilityWarning

if TYPE_CHECKING:
    from railride.model.vehicle import Vehicle

__all__ = [
    "MIN_WHEEL_DIAMETER_M",
    "RANGES",
    "Range",
    "check",
    "within_limits",
]

MIN_WHEEL_DIAMETER_M = 0.3
"""Smallest wheel diameter of a rail vehicle, with margin (low-floor trams: 0.33 m) [m].

Two axles cannot be closer than one wheel diameter: 2ab and 2(ac − ab) are at least this.
"""


@dataclass(frozen=True)
class Range:
    """The admissible values of one vehicle parameter [SI unit of the field].

    Attributes
    ----------
    unit : str
        SI unit, as in the schema (``"kg"``, ``"N/m"``).
    hard : tuple of float
        Closed interval outside which the value is an error.
    plausible : tuple of float
        Closed interval outside which the value is a warning.
    hard_why : str
        Why values outside ``hard`` are refused (ends the error message).
    plausible_why : str
        What rail vehicles have (ends the warning).
    """

    unit: str
    hard: tuple[float, float]
    plausible: tuple[float, float]
    hard_why: str
    plausible_why: str


_NUMERIC = "beyond it the model's matrices overflow or become singular"
_STATIC = "a static deflection of 10 m under 1 t"

RANGES: dict[str, Range] = {
    "carbody.mass": Range(
        "kg", (1.0, 1e6), (5e3, 1.5e5),
        "no carbody weighs less than 1 kg or more than 1000 t",
        "carbodies weigh 5 t (tram module) to 150 t (loaded heavy locomotive or wagon)"),
    "carbody.pitch_inertia": Range(
        "kg*m**2", (1.0, 1e10), (1e4, 5e7),
        _NUMERIC,
        "a uniform 5 t, 5 m body has 1e4 kg m^2, a 150 t, 50 m body 3e7 kg m^2"),
    "carbody.length": Range(
        "m", (1.0, 500.0), (5.0, 50.0),
        "longer than any train set, " + _NUMERIC,
        "rail carbodies are 5 m (tram module) to 50 m long (UIC coaches 26.4 m)"),
    "carbody.bogie_semi_spacing": Range(
        "m", (0.1, 250.0), (1.5, 20.0),
        "half the distance between bogie pivots is shorter than the carbody",
        "bogie pivots are 3 m to 40 m apart (UIC coaches 19 m)"),
    "carbody.bending_stiffness": Range(
        "N*m**2", (1e-2, 1e25), (1e-2, 1e25),
        _NUMERIC,
        "judged through carbody.first_bending_frequency"),
    "carbody.first_bending_frequency": Range(
        "Hz", (0.1, 1e5), (3.0, 30.0),
        "below 0.1 Hz the body is a mechanism; 1e5 Hz is rigid for any comfort band",
        "carbodies bend first at 3 Hz (long light coaches) to 30 Hz; designs aim at 8 to 12 Hz"),
    "carbody.bending_damping": Range(
        "N*m**2*s", (0.0, 1e26), (0.0, 1e26),
        _NUMERIC,
        "judged through carbody.first_bending_damping_ratio"),
    "carbody.first_bending_damping_ratio": Range(
        "dimensionless", (0.0, 1.0), (0.0, 0.2),
        "a structure damped beyond critical (1) does not vibrate in bending",
        "measured carbody structural damping ratios are 0.01 to 0.1"),
    "bogie.mass": Range(
        "kg", (1.0, 1e5), (300.0, 2e4),
        "no bogie frame weighs less than 1 kg or more than 100 t",
        "bogie frames weigh 0.3 t (light tram) to 20 t (motor bogie with traction motors)"),
    "bogie.pitch_inertia": Range(
        "kg*m**2", (1e-2, 1e7), (50.0, 5e4),
        _NUMERIC,
        "bogie frames have 50 to 5e4 kg m^2 in pitch"),
    "bogie.semi_wheelbase": Range(
        "m", (MIN_WHEEL_DIAMETER_M / 2, 25.0), (0.7, 2.0),
        f"two axles are at least one wheel diameter ({MIN_WHEEL_DIAMETER_M:g} m) apart",
        "bogie wheelbases are 1.4 m (tram) to 4 m (three-axle locomotive bogie)"),
    "secondary.vertical_stiffness": Range(
        "N/m", (1e3, 1e10), (5e4, 1e7),
        f"{_STATIC} or a spring stiffer than a steel block; " + _NUMERIC,
        "secondary springs per side are 50 kN/m (air spring) to 10 MN/m (freight coil)"),
    "secondary.vertical_damping": Range(
        "N*s/m", (0.0, 1e9), (0.0, 5e5),
        _NUMERIC,
        "secondary dampers are 0 to 100 kN s/m"),
    "secondary.longitudinal_stiffness": Range(
        "N/m", (1e-15, 1e10), (1e-15, 1e8),
        _NUMERIC,
        "traction links are 0 (no link) to 100 MN/m"),
    "secondary.longitudinal_damping": Range(
        "N*s/m", (0.0, 1e9), (0.0, 1e6),
        _NUMERIC,
        "longitudinal dampers are 0 to 1 MN s/m"),
    "secondary.link_height_carbody": Range(
        "m", (-10.0, 10.0), (-0.5, 2.5),
        "higher than any loading gauge (US Plate H: 6.15 m above the rail)",
        "traction links sit 0 to 2.5 m below the carbody's neutral fibre"),
    "secondary.link_height_bogie": Range(
        "m", (-10.0, 10.0), (-1.0, 1.0),
        "higher than any loading gauge (US Plate H: 6.15 m above the rail)",
        "traction links sit within 1 m of the bogie's centre of gravity"),
    "primary.vertical_stiffness": Range(
        "N/m", (1e3, 1e10), (1e5, 2e7),
        f"{_STATIC} or a spring stiffer than a steel block; " + _NUMERIC,
        "primary springs per side are 0.1 to 20 MN/m"),
    "primary.vertical_damping": Range(
        "N*s/m", (0.0, 1e9), (0.0, 5e5),
        _NUMERIC,
        "primary dampers are 0 to 50 kN s/m"),
}
"""Hard and plausible range of every schema key, ``section.key`` → :class:`Range`."""


def _interval(bounds: tuple[float, float], unit: str) -> str:
    label = validation.unit_label(unit)
    return f"[{bounds[0]:g}, {bounds[1]:g}]{' ' + label if label else ''}"


def within_limits(field: str, value: float) -> float:
    """Return ``value`` after checking it lies in the hard range of ``field``.

    Called on every value as it is read, before anything is derived from it.

    Parameters
    ----------
    field : str
        ``section.key`` as in the vehicle file; a field without an entry passes.
    value : float
        The value in the field's SI unit.

    Raises
    ------
    ParameterError
        Outside the hard range; the message says the range and why.
    """
    spec = RANGES.get(field)
    if spec is not None and not spec.hard[0] <= value <= spec.hard[1]:
        raise validation.error(field, value, "a value in " + _interval(spec.hard, spec.unit),
                          unit=spec.unit, hint=spec.hard_why)
    return value


def _warn(field: str, value: float, expected: str, unit: str, why: str) -> None:
    shown = validation.error(field, value, expected, unit=unit, hint=f"{why}; computed anyway")
    warnings.warn(str(shown), PlausibilityWarning, stacklevel=4)


def check(vehicle: Vehicle) -> Vehicle:
    """Check a built vehicle: hard and plausible ranges, derived values, cross-field rules.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its sections already checked field by field).

    Returns
    -------
    Vehicle
        ``vehicle``, unchanged.

    Raises
    ------
    ParameterError
        A value outside its hard range, or axles outside the carbody, overlapping wheels,
        a radius of gyration beyond the carbody's half length.

    Warns
    -----
    PlausibilityWarning
        A value outside its plausible range (see :data:`RANGES`).
    """
    values = {field: float(getattr(getattr(vehicle, field.partition(".")[0]),
                                   field.partition(".")[2])) for field in RANGES}
    for field, value in values.items():
        within_limits(field, value)
    _cross_field(vehicle)
    for field, value in values.items():
        spec = RANGES[field]
        if not spec.plausible[0] <= value <= spec.plausible[1]:
            _warn(field, value, "a value in " + _interval(spec.plausible, spec.unit)
                  + " for a rail vehicle", spec.unit, spec.plausible_why)
    _gyration_warning(vehicle)
    return vehicle


def _cross_field(vehicle: Vehicle) -> None:
    """The rules between fields (error: impossible; warning: implausible)."""
    body, bogie = vehicle.carbody, vehicle.bogie
    half = body.length / 2
    if body.bogie_semi_spacing + bogie.semi_wheelbase >= half:
        raise validation.error(
            "bogie.semi_wheelbase", bogie.semi_wheelbase,
            f"less than carbody.length/2 - carbody.bogie_semi_spacing = "
            f"{half - body.bogie_semi_spacing:g} m", unit="m",
            hint="the outer axles must be under the carbody")
    gap = 2 * (body.bogie_semi_spacing - bogie.semi_wheelbase)
    if gap < MIN_WHEEL_DIAMETER_M:
        raise validation.error(
            "bogie.semi_wheelbase", bogie.semi_wheelbase,
            f"at most carbody.bogie_semi_spacing - {MIN_WHEEL_DIAMETER_M / 2:g} m = "
            f"{body.bogie_semi_spacing - MIN_WHEEL_DIAMETER_M / 2:g} m", unit="m",
            hint=f"the inner axles of the two bogies are {gap:g} m apart, less than a wheel "
                 "diameter")
    gyration = math.sqrt(body.pitch_inertia / body.mass)
    if gyration > half:
        raise validation.error(
            "carbody.pitch_inertia", body.pitch_inertia,
            f"at most carbody.mass * (carbody.length/2)^2 = {body.mass * half**2:g} kg m^2",
            unit="kg*m**2", hint="the radius of gyration would exceed the half length")


def _gyration_warning(vehicle: Vehicle) -> None:
    body = vehicle.carbody
    gyration = math.sqrt(body.pitch_inertia / body.mass)
    if not 0.15 * body.length <= gyration <= 0.4 * body.length:
        _warn("carbody.pitch_inertia", body.pitch_inertia,
              f"a radius of gyration sqrt(Jc/mc) of 0.15 to 0.4 carbody lengths (it is "
              f"{gyration / body.length:.3g})", "kg*m**2",
              "a uniform body has 0.29 lengths")
