"""The vehicle description: parameters, validation, TOML files and the built-in preset.

A vehicle is described by four groups of parameters that mirror the TOML schema:
``[carbody]``, ``[bogie]``, ``[secondary]`` (per bogie: two vertical springs and two
longitudinal links) and ``[primary]`` (per axle: two springs). Per-side values are given,
as in [1] §2: one secondary spring is kzc, one longitudinal link kxc, one primary spring
kzb. Internally every value is SI; files may give strings with units (``"300 kN/m"``),
converted by :func:`railride.units.to_si` and checked for dimension. The carbody's bending
is given either by EI or by its first bending frequency, and its structural damping either
by µI or by the damping ratio of the first bending mode; the object stores EI and µI and
derives the rest (eqs 2-4). Every symbol with its unit: docs/nomenclature.md.

The preset ``coach`` is a representative passenger coach made up for railride's examples
and tests; it is not taken from a publication.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from railride import validation as check
from railride.errors import ParameterError, VehicleFileError
from railride.model import beam, plausibility
from railride.model.components import (
    Equipment,
    TabulatedMode,
    check_components,
    component_changes,
    split_components,
)
from railride.units import to_si

__all__ = [
    "Rule", "FieldSpec", "SCHEMA", "EITHER_OR", "Carbody", "Bogie", "Secondary", "Primary",
    "Vehicle", "load_vehicle", "PRESETS", "preset_text", "preset", "vehicle_or_preset",
]

Rule = Literal["positive", "non-negative", "any"]


@dataclass(frozen=True)
class FieldSpec:
    """One key of the vehicle schema."""

    key: str
    unit: str
    rule: Rule
    symbol: str
    description: str


SCHEMA: dict[str, tuple[FieldSpec, ...]] = {
    "carbody": (
        FieldSpec("mass", "kg", "positive", "mc", "carbody mass"),
        FieldSpec("pitch_inertia", "kg*m**2", "positive", "Jc", "carbody pitch inertia"),
        FieldSpec("length", "m", "positive", "L", "carbody (beam) length"),
        FieldSpec("bogie_semi_spacing", "m", "positive", "ac",
                  "half the distance between the bogie pivots"),
        FieldSpec("bending_stiffness", "N*m**2", "positive", "EI", "beam bending stiffness"),
        FieldSpec("first_bending_frequency", "Hz", "positive", "f2",
                  "first (symmetric) bending frequency"),
        FieldSpec("bending_damping", "N*m**2*s", "non-negative", "µI",
                  "beam structural (Kelvin-Voigt) damping"),
        FieldSpec("first_bending_damping_ratio", "dimensionless", "non-negative", "ζ2",
                  "damping ratio of the first bending mode"),
    ),
    "bogie": (
        FieldSpec("mass", "kg", "positive", "mb", "bogie frame mass"),
        FieldSpec("pitch_inertia", "kg*m**2", "positive", "Jb", "bogie pitch inertia"),
        FieldSpec("semi_wheelbase", "m", "positive", "ab", "half the bogie wheelbase"),
    ),
    "secondary": (
        FieldSpec("vertical_stiffness", "N/m", "positive", "kzc", "one vertical spring"),
        FieldSpec("vertical_damping", "N*s/m", "non-negative", "czc", "one vertical damper"),
        FieldSpec("longitudinal_stiffness", "N/m", "positive", "kxc", "one longitudinal link"),
        FieldSpec("longitudinal_damping", "N*s/m", "non-negative", "cxc",
                  "one longitudinal link damping"),
        FieldSpec("link_height_carbody", "m", "any", "hc",
                  "link below the carbody neutral fibre"),
        FieldSpec("link_height_bogie", "m", "any", "hb",
                  "link above the bogie centre of gravity (may be negative)"),
    ),
    "primary": (
        FieldSpec("vertical_stiffness", "N/m", "positive", "kzb", "one primary spring"),
        FieldSpec("vertical_damping", "N*s/m", "non-negative", "czb", "one primary damper"),
    ),
}
"""The TOML schema: section → keys, SI unit, admissible range, paper symbol."""

EITHER_OR = {
    "carbody": (("bending_stiffness", "first_bending_frequency"),
                ("bending_damping", "first_bending_damping_ratio")),
}
"""Pairs of keys of which exactly one must be given."""


_RULE_CHECKS = {
    "positive": check.positive_finite,
    "non-negative": check.non_negative_finite,
    "any": check.finite,
}
"""The check of each :data:`Rule` (see :mod:`railride.validation`)."""


def _check_value(field: str, value: object, rule: Rule, unit: str) -> float:
    return plausibility.within_limits(field, _RULE_CHECKS[rule](field, value, unit))


def _spec(section: str, key: str) -> FieldSpec:
    return next(s for s in SCHEMA[section] if s.key == key)


def _validate_fields(obj: object, section: str) -> None:
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        spec = _spec(section, f.name)
        _check_value(f"{section}.{f.name}", getattr(obj, f.name), spec.rule, spec.unit)


@dataclass(frozen=True)
class Carbody:
    """Carbody parameters, as an Euler–Bernoulli free-free beam (§2 of [1]).

    Attributes
    ----------
    mass : float
        mc [kg].
    pitch_inertia : float
        Jc, about the transverse axis through the centre of gravity [kg m²].
    length : float
        L [m].
    bogie_semi_spacing : float
        ac; bogie 1 (leading) at x = L/2 + ac, bogie 2 at L/2 − ac [m].
    bending_stiffness : float
        EI [N m²].
    bending_damping : float
        µI (Kelvin–Voigt) [N m² s].
    """

    mass: float
    pitch_inertia: float
    length: float
    bogie_semi_spacing: float
    bending_stiffness: float
    bending_damping: float

    def __post_init__(self) -> None:
        _validate_fields(self, "carbody")
        if self.bogie_semi_spacing >= self.length / 2:
            raise check.error(
                "carbody.bogie_semi_spacing", self.bogie_semi_spacing,
                f"less than half the carbody length, {self.length / 2!r} m", unit="m",
                hint="the bogies must be under the carbody")

    @property
    def first_bending_frequency(self) -> float:
        """First (symmetric) bending frequency f₂ [Hz]."""
        return beam.natural_frequency(2, self.bending_stiffness, self.mass, self.length)

    @property
    def first_bending_damping_ratio(self) -> float:
        """Damping ratio of the first bending mode ζ₂ = (µI/EI)·ω₂/2 [-]."""
        omega = 2 * math.pi * self.first_bending_frequency
        return self.bending_damping / self.bending_stiffness * omega / 2


@dataclass(frozen=True)
class Bogie:
    """Bogie frame parameters (rigid body, §2 of [1]).

    Attributes
    ----------
    mass : float
        mb [kg].
    pitch_inertia : float
        Jb [kg m²].
    semi_wheelbase : float
        ab; the bogie wheelbase is 2ab [m].
    """

    mass: float
    pitch_inertia: float
    semi_wheelbase: float

    def __post_init__(self) -> None:
        _validate_fields(self, "bogie")


@dataclass(frozen=True)
class Secondary:
    """Secondary suspension, per bogie (two of each element; §2 of [1]).

    Attributes
    ----------
    vertical_stiffness : float
        kzc, one vertical spring [N/m].
    vertical_damping : float
        czc, one vertical damper [N s/m].
    longitudinal_stiffness : float
        kxc, one longitudinal link [N/m].
    longitudinal_damping : float
        cxc, one longitudinal link [N s/m].
    link_height_carbody : float
        hc, the link's distance below the carbody neutral fibre [m].
    link_height_bogie : float
        hb, the link's height above the bogie centre of gravity; may be negative [m].
    """

    vertical_stiffness: float
    vertical_damping: float
    longitudinal_stiffness: float
    longitudinal_damping: float
    link_height_carbody: float
    link_height_bogie: float

    def __post_init__(self) -> None:
        _validate_fields(self, "secondary")


@dataclass(frozen=True)
class Primary:
    """Primary suspension, per axle (two springs; §2 of [1]).

    Attributes
    ----------
    vertical_stiffness : float
        kzb, one spring [N/m].
    vertical_damping : float
        czb, one damper [N s/m].
    """

    vertical_stiffness: float
    vertical_damping: float

    def __post_init__(self) -> None:
        _validate_fields(self, "primary")


@dataclass(frozen=True)
class Vehicle:
    """A four-axle, two-bogie vehicle with a flexible carbody (§2 of [1]).

    Build one with :func:`load_vehicle`, :func:`preset`, :meth:`from_mapping` or directly;
    every construction (including :func:`dataclasses.replace`) is validated.

    The fields after ``primary`` are the optional components of
    :mod:`railride.model.components`; their defaults give the paper's vehicle:
    ``bending_modes`` beam modes kept (n = 2 … bending_modes + 1), ``carbody_modes``
    imported FE modes (used instead of the beam when given), ``equipment`` items, and the
    series stiffness of each vertical damper [N m⁻¹] (infinite: an ideal damper).
    """

    name: str
    carbody: Carbody
    bogie: Bogie
    secondary: Secondary
    primary: Primary
    bending_modes: int = 2
    carbody_modes: tuple[TabulatedMode, ...] = ()
    equipment: tuple[Equipment, ...] = ()
    secondary_damper_series_stiffness: float = math.inf
    primary_damper_series_stiffness: float = math.inf

    def __post_init__(self) -> None:
        self._check_components()
        if not isinstance(self.name, str) or not self.name.strip():
            raise check.error("name", self.name, "a non-empty string")
        if self.bogie.semi_wheelbase >= self.carbody.bogie_semi_spacing:
            raise check.error(
                "bogie.semi_wheelbase", self.bogie.semi_wheelbase,
                f"less than carbody.bogie_semi_spacing = {self.carbody.bogie_semi_spacing!r} m",
                unit="m")
        plausibility.check(self)

    def replace(self, **changes: float) -> Vehicle:
        """Return a copy with parameters changed, named ``section__key``.

        Example: ``vehicle.replace(secondary__vertical_stiffness=4e5)``. The special keys
        ``carbody__first_bending_frequency`` [Hz] and
        ``carbody__first_bending_damping_ratio`` [-] set EI or µI. Validated like any
        construction; unknown names raise :class:`ParameterError`. The components of
        :mod:`railride.model.components` are named as in
        :func:`~railride.model.components.component_changes`.
        """
        changes, components = component_changes(self.equipment, changes)
        if components:
            return dataclasses.replace(self, **components).replace(**changes)
        sections: dict[str, dict[str, float]] = {}
        for name, value in changes.items():
            section, _, key = name.partition("__")
            valid = {f"{s}__{f.key}" for s, specs in SCHEMA.items() for f in specs}
            if name not in valid:
                raise check.error("parameter", name,
                                  "one of " + ", ".join(map(repr, sorted(valid))),
                                  hint=f"{name!r}: unknown vehicle parameter")
            sections.setdefault(section, {})[key] = value
        new = self
        for section, values in sections.items():
            old = getattr(new, section)
            if section == "carbody":
                data = dataclasses.asdict(old)
                freq = values.pop("first_bending_frequency", None)
                ratio = values.pop("first_bending_damping_ratio", None)
                data.update(values)
                if freq is not None:
                    data["bending_stiffness"] = beam.bending_stiffness_from_frequency(
                        _check_value("carbody.first_bending_frequency", freq, "positive", "Hz"),
                        data["mass"], data["length"])
                if ratio is None and freq is not None:
                    ratio = old.first_bending_damping_ratio
                if ratio is not None:
                    data["bending_damping"] = beam.bending_damping_from_ratio(
                        _check_value("carbody.first_bending_damping_ratio", ratio,
                                     "non-negative", "-"),
                        data["bending_stiffness"], data["mass"], data["length"])
                new = dataclasses.replace(new, carbody=Carbody(**data))
            else:
                new = dataclasses.replace(new, **{section: dataclasses.replace(old, **values)})
        return new

    def _check_components(self) -> None:
        check_components(self)

    @property
    def is_paper_vehicle(self) -> bool:
        """True if the paper's decoupled ± systems (eqs 21–22) describe the vehicle.

        That is: beam modes (any number of them), no equipment, ideal dampers.
        """
        return (not self.carbody_modes and not self.equipment
                and math.isinf(self.secondary_damper_series_stiffness)
                and math.isinf(self.primary_damper_series_stiffness))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "vehicle") -> Vehicle:
        """Build a vehicle from a mapping with the TOML schema (see :data:`SCHEMA`).

        Every key is required (one of each either/or pair); unknown keys are errors.

        Parameters
        ----------
        data : Mapping
            Top-level ``name`` and the four sections.
        source : str
            Where the data came from, for error messages (a file name).
        """
        prefix = f"{source}: "
        try:
            base, components = split_components(data)
            vehicle = _from_mapping(cls, base)
            return dataclasses.replace(vehicle, **components) if components else vehicle
        except ParameterError as exc:
            raise VehicleFileError(prefix + str(exc)) from None


def _from_mapping(cls: type[Vehicle], data: Mapping[str, Any]) -> Vehicle:
    if not isinstance(data, Mapping):
        raise check.error("vehicle", data, "a table of sections")
    allowed = {"name", *SCHEMA}
    for key in data:
        if key not in allowed:
            raise check.error(str(key), data[key], "one of the top-level keys "
                              + _listed(allowed), hint=f"unknown key {key!r} at top level")
    for key in ("name", *SCHEMA):
        if key not in data:
            what = "a string" if key == "name" else f"a [{key}] table"
            raise check.error(key, check.MISSING, what)
    values: dict[str, dict[str, float]] = {}
    for section, specs in SCHEMA.items():
        table = data[section]
        if not isinstance(table, Mapping):
            raise check.error(section, table, f"a [{section}] table")
        known = {s.key for s in specs}
        for key in table:
            if key not in known:
                raise check.error(f"{section}.{key}", table[key], f"one of the [{section}] keys "
                                  + _listed(known), hint=f"unknown key {section}.{key}")
        optional = {k for pair in EITHER_OR.get(section, ()) for k in pair}
        for pair in EITHER_OR.get(section, ()):
            present = [k for k in pair if k in table]
            if len(present) != 1:
                given = "both" if present else "neither"
                first = f"{section}.{pair[0]}"
                unit = _spec(section, pair[0]).unit
                raise check.error(
                    first, table.get(pair[0], check.MISSING),
                    f"exactly one of {first} and {section}.{pair[1]}", unit=unit,
                    hint=f"{given} {'are' if present else 'is'} given")
        out: dict[str, float] = {}
        for spec in specs:
            field = f"{section}.{spec.key}"
            if spec.key not in table:
                if spec.key in optional:
                    continue
                unit = check.unit_label(spec.unit)
                raise check.error(field, check.MISSING, f"a value in {unit}" if unit else
                                  "a pure number")
            raw = table[spec.key]
            number = to_si(field, raw, spec.unit)
            # A number is checked as given (-1, not -1.0); a string as read in SI.
            shown = raw if isinstance(raw, (int, float)) else number
            out[spec.key] = _check_value(field, shown, spec.rule, spec.unit)
        values[section] = out
    name = data["name"]
    if not isinstance(name, str):
        raise check.error("name", name, "a string")
    body = values["carbody"]
    if "first_bending_frequency" in body:
        body["bending_stiffness"] = beam.bending_stiffness_from_frequency(
            body.pop("first_bending_frequency"), body["mass"], body["length"])
    if "first_bending_damping_ratio" in body:
        body["bending_damping"] = beam.bending_damping_from_ratio(
            body.pop("first_bending_damping_ratio"), body["bending_stiffness"],
            body["mass"], body["length"])
    return cls(
        name=name,
        carbody=Carbody(**body),
        bogie=Bogie(**values["bogie"]),
        secondary=Secondary(**values["secondary"]),
        primary=Primary(**values["primary"]),
    )


def _listed(keys: set[str]) -> str:
    return ", ".join(repr(k) for k in sorted(keys))


def load_vehicle(path: str | Path) -> Vehicle:
    """Read and validate a vehicle TOML file.

    Parameters
    ----------
    path : str or Path
        The file. Keys as in :data:`SCHEMA`; values SI numbers or strings with units.

    Raises
    ------
    VehicleFileError
        If the file is missing, is not TOML, or breaks the schema (the message names the
        key, the value and what was expected).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a UTF-8 BOM (Windows editors) is accepted
    except FileNotFoundError:
        raise VehicleFileError(f"{path}: no such vehicle file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise VehicleFileError(f"{path}: cannot read the vehicle file ({exc})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleFileError(f"{path}: not a valid TOML file ({exc})") from None
    return Vehicle.from_mapping(data, source=str(path))


PRESETS = ("coach",)
"""Names of the built-in vehicles."""


def preset_text(name: str = "coach") -> str:
    """Return the commented TOML text of a built-in vehicle."""
    if name not in PRESETS:
        check.one_of("preset", name, PRESETS)
    return resources.files("railride").joinpath(f"data/{name}.toml").read_text(encoding="utf-8")


def preset(name: str = "coach") -> Vehicle:
    """Return a built-in vehicle (``"coach"``: representative, not from a publication)."""
    data = tomllib.loads(preset_text(name))
    return Vehicle.from_mapping(data, source=f"preset {name!r}")


def vehicle_or_preset(path: str | Path | None) -> Vehicle:
    """Load ``path`` or, when it is None, return the preset ``coach``."""
    return preset() if path is None else load_vehicle(path)
