"""Optional vehicle components: more bending modes, imported FE modes, equipment, series dampers.

The schema additions of issue 9 to the vehicle file of :mod:`railride.model.vehicle`:

- ``carbody.bending_modes``: number of free–free beam modes kept (paper numbering
  n = 2 … bending_modes + 1); default 2, the paper's model;
- ``[[carbody.mode]]``: instead of the beam keys, modal data of the carbody's flexible modes
  from a finite-element model (frequency, damping ratio, modal mass, stations ``x`` from the
  rear end and the vertical ``shape`` at each station);
- ``vertical_damper_series_stiffness`` in ``[secondary]`` and ``[primary]``: each vertical
  damper in series with this stiffness (a Maxwell element in parallel with the spring);
- ``[[equipment]]``: elastically mounted under-floor equipment, one rigid mass each.

Values are SI inside; files may give strings with units, as for every other key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from railride.errors import ParameterError, describe
from railride.units import to_si

__all__ = [
    "BEAM_KEYS",
    "MAX_BENDING_MODES",
    "MIN_STATIONS",
    "Equipment",
    "TabulatedMode",
    "check_components",
    "check_coverage",
    "component_changes",
    "split_components",
]

MAX_BENDING_MODES = 50
"""Most free–free beam modes a carbody may keep [-]. Mode n has βₙL ≈ (n − ½)π (eq 3) and a
frequency ((n − ½)π / 4.730)² times the first one's (eq 11): the 50th mode kept (n = 51) of
a carbody bending first at 3 Hz lies at 3.4 kHz, far beyond any comfort band, while each
mode adds quadrature work growing with n (100 modes did not finish in 20 s; 10**300,
from a sweep value of 1e300, overflowed range())."""

BEAM_KEYS = ("bending_stiffness", "first_bending_frequency", "bending_damping",
             "first_bending_damping_ratio", "bending_modes")
"""``[carbody]`` keys of the uniform beam, exclusive with ``[[carbody.mode]]``."""

MIN_STATIONS = 4
"""Fewest stations of a tabulated mode: a cubic spline needs four points [-]."""

MODE_KEYS = ("frequency", "damping_ratio", "modal_mass", "x", "shape")
EQUIPMENT_KEYS = ("name", "mass", "position", "stiffness", "damping")
SERIES_KEY = "vertical_damper_series_stiffness"


def _number(field: str, value: object, unit: str, rule: str) -> float:
    number = to_si(field, value, unit)
    if not isinstance(number, (int, float)) or isinstance(number, bool):
        raise ParameterError(f"{field} = {describe(value)}: expected a number [{unit}]")
    number = float(number)
    if not math.isfinite(number):
        raise ParameterError(f"{field} = {describe(value)}: expected a finite number [{unit}]")
    if rule == "positive" and number <= 0:
        raise ParameterError(f"{field} = {describe(value)}: expected a positive value [{unit}]")
    if rule == "non-negative" and number < 0:
        raise ParameterError(
            f"{field} = {describe(value)}: expected a non-negative value [{unit}]")
    return number


@dataclass(frozen=True)
class TabulatedMode:
    """One flexible carbody mode imported from a finite-element model.

    The shape is relative to the carbody's rigid motion (the rigid bounce and pitch stay in
    ``carbody.mass`` and ``carbody.pitch_inertia``) and is interpolated by a cubic spline.

    Attributes
    ----------
    frequency : float
        Undamped natural frequency of the free carbody [Hz].
    damping_ratio : float
        Modal damping ratio [-].
    modal_mass : float
        Generalised mass of the shape as tabulated [kg].
    x : tuple of float
        Stations from the rear end, strictly ascending, at least :data:`MIN_STATIONS` [m].
    shape : tuple of float
        Vertical displacement of the mode at each station [-].
    """

    frequency: float
    damping_ratio: float
    modal_mass: float
    x: tuple[float, ...]
    shape: tuple[float, ...]

    def __post_init__(self) -> None:
        self.validate("carbody.mode")

    def validate(self, field: str) -> None:
        """Check the values; ``field`` names the mode in messages."""
        _number(f"{field}.frequency", self.frequency, "Hz", "positive")
        _number(f"{field}.damping_ratio", self.damping_ratio, "dimensionless", "non-negative")
        _number(f"{field}.modal_mass", self.modal_mass, "kg", "positive")
        x, shape = np.asarray(self.x, dtype=float), np.asarray(self.shape, dtype=float)
        if x.ndim != 1 or x.size < MIN_STATIONS:
            raise ParameterError(f"{field}.x: {x.size} stations; expected at least "
                                 f"{MIN_STATIONS} for a cubic spline [m]")
        if shape.shape != x.shape:
            raise ParameterError(f"{field}.shape: {shape.size} values; expected one per "
                                 f"station ({x.size}) [-]")
        for name, values in (("x", x), ("shape", shape)):
            bad = ~np.isfinite(values)
            if np.any(bad):
                raise ParameterError(f"{field}.{name}[{int(np.argmax(bad))}] = "
                                     f"{float(values[bad][0])!r}: expected a finite number")
        if np.any(np.diff(x) <= 0):
            i = int(np.argmax(np.diff(x) <= 0))
            raise ParameterError(f"{field}.x[{i + 1}] = {float(x[i + 1])!r}: expected "
                                 f"stations in strictly ascending order (previous "
                                 f"{float(x[i])!r} m)")
        if not np.any(shape != 0):
            raise ParameterError(f"{field}.shape: all zero; expected a mode shape [-]")


@dataclass(frozen=True)
class Equipment:
    """Under-floor equipment on an elastic mount: one rigid mass, vertical motion only.

    Attributes
    ----------
    name : str
        Label (used for the mode's name in the modal analysis).
    mass : float
        Equipment mass, not included in ``carbody.mass`` [kg].
    position : float
        Abscissa of its mounts from the rear end [m].
    stiffness : float
        Total vertical stiffness of the mounts [N m⁻¹].
    damping : float
        Total vertical damping of the mounts [N s m⁻¹].
    """

    name: str
    mass: float
    position: float
    stiffness: float
    damping: float

    def __post_init__(self) -> None:
        self.validate("equipment")

    def validate(self, field: str) -> None:
        """Check the values; ``field`` names the item in messages."""
        if not isinstance(self.name, str) or not self.name.strip():
            raise ParameterError(f"{field}.name = {describe(self.name)}: expected a "
                                 "non-empty string")
        _number(f"{field}.mass", self.mass, "kg", "positive")
        _number(f"{field}.position", self.position, "m", "any")
        _number(f"{field}.stiffness", self.stiffness, "N/m", "positive")
        _number(f"{field}.damping", self.damping, "N*s/m", "non-negative")


def _table(field: str, value: object) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ParameterError(f"{field} = {describe(value)}: expected a table")
    return value


def _only(field: str, table: Mapping[str, Any], keys: Sequence[str]) -> None:
    for key in table:
        if key not in keys:
            raise ParameterError(f"unknown key {field}.{key}; expected one of {sorted(keys)}")
    for key in keys:
        if key not in table:
            raise ParameterError(f"missing key {field}.{key}")


def _floats(field: str, value: object, unit: str) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise ParameterError(f"{field} = {describe(value)}: expected an array of numbers "
                             f"[{unit}]")
    out = []
    for i, item in enumerate(value):
        if not isinstance(item, (int, float)) or isinstance(item, bool):
            raise ParameterError(f"{field}[{i}] = {describe(item)}: expected a number [{unit}]")
        out.append(float(item))
    return tuple(out)


def _build(cls: type, field: str, values: dict[str, Any]) -> Any:
    """Construct ``cls`` with messages naming ``field`` (e.g. ``carbody.mode[2]``)."""
    try:
        return cls(**values)
    except ParameterError as exc:
        prefix = "carbody.mode" if cls is TabulatedMode else "equipment"
        raise ParameterError(str(exc).replace(prefix, field, 1)) from None


def _mode(field: str, value: object) -> TabulatedMode:
    table = _table(field, value)
    _only(field, table, MODE_KEYS)
    values: dict[str, Any] = {
        key: to_si(f"{field}.{key}", table[key], unit)
        for key, unit in (("frequency", "Hz"), ("damping_ratio", "dimensionless"),
                          ("modal_mass", "kg"))}
    values["x"] = _floats(f"{field}.x", table["x"], "m")
    values["shape"] = _floats(f"{field}.shape", table["shape"], "-")
    return _build(TabulatedMode, field, values)


def _equipment(field: str, value: object) -> Equipment:
    table = _table(field, value)
    _only(field, table, EQUIPMENT_KEYS)
    values: dict[str, Any] = {"name": table["name"]}
    for key, unit in (("mass", "kg"), ("position", "m"), ("stiffness", "N/m"),
                      ("damping", "N*s/m")):
        values[key] = to_si(f"{field}.{key}", table[key], unit)
    return _build(Equipment, field, values)


def split_components(data: Any) -> tuple[Any, dict[str, Any]]:
    """Separate the keys of issue 9 from a vehicle mapping and parse them.

    Parameters
    ----------
    data : Mapping
        The whole vehicle table (TOML schema).

    Returns
    -------
    base : dict
        ``data`` without the new keys; for a tabulated carbody the beam keys are filled
        with the equivalent uniform beam (the first tabulated mode's frequency and damping
        ratio), used only by the paper-specific quantities.
    fields : dict
        Keyword arguments of :class:`railride.model.vehicle.Vehicle` for the new fields.
    """
    if not isinstance(data, Mapping):
        return data, {}
    base = {key: (dict(value) if isinstance(value, Mapping) else value)
            for key, value in data.items()}
    fields: dict[str, Any] = {}
    body = base.get("carbody")
    if isinstance(body, dict):
        modes = body.pop("mode", None)
        if modes is not None:
            beam = [k for k in BEAM_KEYS if k in body]
            if beam:
                raise ParameterError(
                    f"carbody: both [[carbody.mode]] and the beam key carbody.{beam[0]} "
                    "given; expected either the uniform beam or the tabulated modes")
            if not isinstance(modes, list) or not modes:
                raise ParameterError(f"carbody.mode = {describe(modes)}: expected one or "
                                     "more [[carbody.mode]] tables")
            parsed = tuple(_mode(f"carbody.mode[{i}]", m) for i, m in enumerate(modes))
            fields["carbody_modes"] = parsed
            body["first_bending_frequency"] = parsed[0].frequency
            body["first_bending_damping_ratio"] = parsed[0].damping_ratio
        if "bending_modes" in body:
            count = body.pop("bending_modes")
            if (isinstance(count, bool) or not isinstance(count, int)
                    or not 1 <= count <= MAX_BENDING_MODES):
                raise ParameterError(f"carbody.bending_modes = {describe(count)}: expected "
                                     f"an integer from 1 to {MAX_BENDING_MODES} "
                                     "(2 = the paper's model)")
            fields["bending_modes"] = count
    for section in ("secondary", "primary"):
        table = base.get(section)
        if isinstance(table, dict) and SERIES_KEY in table:
            fields[f"{section}_damper_series_stiffness"] = _number(
                f"{section}.{SERIES_KEY}", table.pop(SERIES_KEY), "N/m", "positive")
    if "equipment" in base:
        items = base.pop("equipment")
        if not isinstance(items, list):
            raise ParameterError(f"equipment = {describe(items)}: expected [[equipment]] "
                                 "tables")
        fields["equipment"] = tuple(_equipment(f"equipment[{i}]", e)
                                    for i, e in enumerate(items))
    return base, fields


def check_components(vehicle: Any) -> None:
    """Check a vehicle's component fields (the vehicle's own checks come from its schema).

    Parameters
    ----------
    vehicle : Vehicle
        With ``bending_modes``, the series stiffnesses, ``carbody_modes`` and ``equipment``.
    """
    count = vehicle.bending_modes
    if (isinstance(count, bool) or not isinstance(count, int)
            or not 1 <= count <= MAX_BENDING_MODES):
        raise ParameterError(f"bending_modes = {describe(count)}: expected an integer from 1 "
                             f"to {MAX_BENDING_MODES} (2 = the paper's model)")
    for section in ("secondary", "primary"):
        ks = getattr(vehicle, f"{section}_damper_series_stiffness")
        if not isinstance(ks, (int, float)) or isinstance(ks, bool) or not ks > 0:
            raise ParameterError(f"{section}.{SERIES_KEY} = {describe(ks)}: expected a "
                                 "positive value [N/m]")
    length, ac = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing
    check_coverage(length, (length / 2 + ac, length / 2 - ac), vehicle.carbody_modes,
                   vehicle.equipment)


def check_coverage(length: float, pivots: tuple[float, float],
                   modes: Sequence[TabulatedMode], equipment: Sequence[Equipment]) -> None:
    """Check that equipment lies on the carbody and the stations cover every point needed.

    Parameters
    ----------
    length : float
        Carbody length L [m].
    pivots : (float, float)
        Bogie pivot abscissae [m].
    modes : sequence of TabulatedMode
        Imported modes.
    equipment : sequence of Equipment
        Equipment items.
    """
    names = set()
    for i, item in enumerate(equipment):
        if not 0.0 <= item.position <= length:
            raise ParameterError(f"equipment[{i}].position = {item.position!r} m: expected "
                                 f"an abscissa on the carbody, between 0 and {length!r} m")
        if item.name in names:
            raise ParameterError(f"equipment[{i}].name = {item.name!r}: expected a name not "
                                 "used by another item")
        names.add(item.name)
    needed = [("the bogie pivot", p) for p in pivots] + [("the carbody centre", length / 2)]
    needed += [(f"equipment {e.name!r}", e.position) for e in equipment]
    for i, mode in enumerate(modes):
        lo, hi = mode.x[0], mode.x[-1]
        if lo < 0.0 or hi > length:
            raise ParameterError(
                f"carbody.mode[{i}].x = [{lo!r} … {hi!r}] m: expected stations on the "
                f"carbody, between 0 and {length!r} m")
        for what, point in needed:
            if not lo <= point <= hi:
                raise ParameterError(
                    f"carbody.mode[{i}].x = [{lo!r} … {hi!r}] m: expected stations covering "
                    f"{what} at x = {point:.6g} m")


def component_changes(equipment: Sequence[Equipment], changes: Mapping[str, Any]
                      ) -> tuple[dict[str, Any], dict[str, Any]]:
    """Separate the changes of :meth:`Vehicle.replace` that address the new components.

    Names: ``carbody__bending_modes``, ``secondary__vertical_damper_series_stiffness``,
    ``primary__vertical_damper_series_stiffness`` and ``equipment__<name>__<key>`` with
    ``<key>`` one of mass, position, stiffness, damping (SI values).

    Returns
    -------
    rest : dict
        The other changes, for the schema's sections.
    fields : dict
        Keyword arguments for :func:`dataclasses.replace` of the vehicle.
    """
    rest: dict[str, Any] = {}
    fields: dict[str, Any] = {}
    items = {e.name: e for e in equipment}
    for name, value in changes.items():
        if name == "carbody__bending_modes":
            fields["bending_modes"] = value
        elif name in ("secondary__" + SERIES_KEY, "primary__" + SERIES_KEY):
            fields[f"{name.split('__')[0]}_damper_series_stiffness"] = value
        elif name.startswith("equipment__"):
            _, item, key = ([*name.split("__"), "", ""])[:3]
            if item not in items or key not in EQUIPMENT_KEYS[1:]:
                raise ParameterError(
                    f"{name!r}: unknown equipment parameter; expected equipment__<name>__<key> "
                    f"with <name> in {sorted(items)} and <key> in {list(EQUIPMENT_KEYS[1:])}")
            old = items[item]
            items[item] = Equipment(**{**{k: getattr(old, k) for k in EQUIPMENT_KEYS},
                                       key: value})
            fields["equipment"] = tuple(items[e.name] for e in equipment)
        else:
            rest[name] = value
    return rest, fields
