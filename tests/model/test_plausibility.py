"""Plausibility ranges of the vehicle parameters (issue 10: implausible vehicles)."""

import warnings
from pathlib import Path

import pytest
from tests.vehicles import variants

from railride.errors import ParameterError, PlausibilityWarning, VehicleFileError
from railride.model import plausibility
from railride.model.vehicle import SCHEMA, Vehicle, preset, preset_text

DOCS = Path(__file__).resolve().parents[2] / "docs" / "plausibility.md"


def test_every_schema_field_has_a_range():
    fields = {f"{section}.{spec.key}" for section, specs in SCHEMA.items() for spec in specs}
    assert fields - set(plausibility.RANGES) == set(), "add the new keys to RANGES"
    assert set(plausibility.RANGES) - fields == set()


def test_ranges_are_documented_and_consistent():
    text = DOCS.read_text(encoding="utf-8")
    for field, spec in plausibility.RANGES.items():
        assert f"`{field}`" in text, field
        assert spec.hard[0] <= spec.plausible[0] <= spec.plausible[1] <= spec.hard[1], field
        assert spec.hard_why and spec.plausible_why


def test_preset_and_test_vehicles_pass_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert set(variants()) == {"coach", "stiff-long-links-negative-hb", "short-car"}


def _file(tmp_path, section, key, value):
    lines, current = [], None
    for line in preset_text().splitlines():
        if line.startswith("["):
            current = line.split("]")[0].strip("[")
        if current == section and line.split("=")[0].strip() == key:
            line = f"{key} = {value}"
        lines.append(line)
    path = tmp_path / "car.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


@pytest.mark.parametrize(("section", "key", "value", "match"), [
    ("carbody", "mass", "1e-300", r"carbody\.mass = 1e-300 kg: expected a value in \[1, "),
    ("carbody", "mass", "5e-324", r"carbody\.mass = 5e-324 kg"),
    ("carbody", "mass", "1" + "0" * 308, r"carbody\.mass = "),
    ("carbody", "length", "1e15", r"carbody\.length = 1000000000000000\.0 m: .*\[1, 500\]"),
    ("carbody", "length", "1e300", r"carbody\.length = 1e\+300 m"),
    ("bogie", "semi_wheelbase", "1e-9", r"bogie\.semi_wheelbase = 1e-09 m: .*wheel diameter"),
    ("carbody", "bogie_semi_spacing", "13.0", r"bogie\.semi_wheelbase = 1\.28 m: .*outer axles"),
    ("carbody", "bogie_semi_spacing", "1.4", r"bogie\.semi_wheelbase = 1\.28 m: .*inner axles"),
    ("secondary", "link_height_carbody", "1e6", r"secondary\.link_height_carbody = 1000000\.0 m"),
    ("carbody", "first_bending_damping_ratio", "1.5", r"first_bending_damping_ratio = 1\.5"),
    ("secondary", "vertical_stiffness", "1e25", r"secondary\.vertical_stiffness = 1e\+25 N/m"),
    ("primary", "vertical_stiffness", "1e-12", r"primary\.vertical_stiffness = 1e-12 N/m"),
    ("carbody", "pitch_inertia", "1e10", r"carbody\.pitch_inertia = .*radius of gyration"),
])
def test_impossible_values_are_errors(tmp_path, section, key, value, match):
    with pytest.raises(VehicleFileError, match=match) as info:
        Vehicle.from_mapping(__import__("tomllib").loads(
            _file(tmp_path, section, key, value).read_text()), source="car.toml")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(("change", "match"), [
    ({"carbody__mass": 4000.0, "carbody__pitch_inertia": 2.3e5},
     r"carbody\.mass = 4000\.0 kg: expected a value in \[5000, "),
    ({"carbody__first_bending_frequency": 50.0}, r"first_bending_frequency = 50\.0.* Hz"),
    ({"carbody__first_bending_damping_ratio": 0.5}, r"first_bending_damping_ratio = 0\.5"),
    ({"secondary__link_height_carbody": 4.0}, r"link_height_carbody = 4\.0 m"),
    ({"carbody__pitch_inertia": 2e5}, r"radius of gyration"),
])
def test_implausible_values_warn(change, match):
    with pytest.warns(PlausibilityWarning, match=match):
        preset().replace(**change)


def test_replace_checks_the_hard_ranges():
    with pytest.raises(ParameterError, match=r"carbody\.mass = 1e-300 kg"):
        preset().replace(carbody__mass=1e-300)
    with pytest.raises(ParameterError, match=r"bogie\.semi_wheelbase = 1e-09 m"):
        preset().replace(bogie__semi_wheelbase=1e-9)
