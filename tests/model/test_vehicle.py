"""Vehicle schema: the preset, units, and every validation error (issue 2, item 2)."""

import copy
import tomllib

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from railride.errors import ParameterError, VehicleFileError
from railride.model import beam
from railride.model.vehicle import Vehicle, load_vehicle, preset, preset_text

ISSUE_VALUES = {
    # The preset's values as listed in issue 2 (independent of the data file).
    ("carbody", "mass"): 34000.0, ("carbody", "pitch_inertia"): 1.97e6,
    ("carbody", "length"): 26.4, ("carbody", "bogie_semi_spacing"): 9.5,
    ("bogie", "mass"): 3200.0, ("bogie", "pitch_inertia"): 2500.0,
    ("bogie", "semi_wheelbase"): 1.28,
    ("secondary", "vertical_stiffness"): 0.3e6, ("secondary", "vertical_damping"): 15e3,
    ("secondary", "longitudinal_stiffness"): 5e6, ("secondary", "longitudinal_damping"): 20e3,
    ("secondary", "link_height_carbody"): 1.3, ("secondary", "link_height_bogie"): 0.2,
    ("primary", "vertical_stiffness"): 1.0e6, ("primary", "vertical_damping"): 10e3,
}


def base_data():
    return tomllib.loads(preset_text())


def test_preset_carries_the_issue_values():
    v = preset()
    assert v.name == "coach"
    for (section, key), value in ISSUE_VALUES.items():
        assert getattr(getattr(v, section), key) == value
    assert_allclose(v.carbody.first_bending_frequency, 10.0, rtol=1e-12)
    assert_allclose(v.carbody.first_bending_damping_ratio, 0.02, rtol=1e-12)


def test_either_or_forms_give_the_same_vehicle():
    a = preset()
    data = base_data()
    body = data["carbody"]
    del body["first_bending_frequency"], body["first_bending_damping_ratio"]
    body["bending_stiffness"] = a.carbody.bending_stiffness
    body["bending_damping"] = a.carbody.bending_damping
    b = Vehicle.from_mapping(data)
    assert_allclose(b.carbody.first_bending_frequency, 10.0, rtol=1e-12)
    assert_allclose(b.carbody.first_bending_damping_ratio, 0.02, rtol=1e-12)
    # EI from f2 = 10 Hz by hand: EI = ρ ω² L⁴ / (β2 L)⁴, with β2L the first root of
    # cos z cosh z = 1 computed here from its symmetric factor tan(z/2) + tanh(z/2) = 0
    rho = 34000 / 26.4
    beta2_l = brentq(lambda z: np.tan(z / 2) + np.tanh(z / 2), 1.5 * np.pi - 0.5,
                     1.5 * np.pi + 0.5, xtol=1e-15)
    ei = rho * (2 * np.pi * 10) ** 2 * 26.4**4 / beta2_l**4
    assert_allclose(a.carbody.bending_stiffness, ei, rtol=1e-9)


def test_strings_with_units(tmp_path):
    text = preset_text().replace("vertical_stiffness = 0.3e6", 'vertical_stiffness = "300 kN/m"')
    text = text.replace("pitch_inertia = 1.97e6", 'pitch_inertia = "1.97e6 kg m^2"')
    text = text.replace("first_bending_frequency = 10.0",
                        'first_bending_frequency = "600 / minute"')
    p = tmp_path / "v.toml"
    p.write_text(text)
    v = load_vehicle(p)
    assert v.secondary.vertical_stiffness == pytest.approx(3e5, rel=1e-12)
    assert v.carbody.pitch_inertia == pytest.approx(1.97e6, rel=1e-12)
    assert v.carbody.first_bending_frequency == pytest.approx(10.0, rel=1e-12)


def test_replace_is_validated():
    v = preset()
    w = v.replace(secondary__vertical_stiffness=4e5, carbody__first_bending_frequency=12.0)
    assert w.secondary.vertical_stiffness == 4e5
    assert_allclose(w.carbody.first_bending_frequency, 12.0, rtol=1e-12)
    assert_allclose(w.carbody.first_bending_damping_ratio, 0.02, rtol=1e-12)
    with pytest.raises(ParameterError, match="'secondary__vertical_stifness': unknown"):
        v.replace(secondary__vertical_stifness=1.0)
    with pytest.raises(ParameterError, match=r"secondary.vertical_stiffness = -1.0 N/m: expected "
                                             r"a positive, finite value in N/m"):
        v.replace(secondary__vertical_stiffness=-1.0)


def mutate(path, value):
    data = base_data()
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


CASES = [
    (("carbody", "mass"), KeyError, r"carbody.mass = \(missing\): expected a value in kg"),
    (("bogie", "semi_wheelbase"), KeyError, r"bogie.semi_wheelbase = \(missing\): expected a "
                                            r"value in m"),
    (("name",), KeyError, r"name = \(missing\): expected a string"),
    (("primary",), KeyError, r"primary = \(missing\): expected a \[primary\] table"),
    (("carbody", "mas"), 3.0, r"carbody.mas = 3.0: expected one of the \[carbody\] keys "
                             r"'bending_damping', 'bending_stiffness'"),
    (("extra",), 1, r"extra = 1: expected one of the top-level keys 'bogie', 'carbody'"),
    (("carbody", "mass"), 0.0, r"carbody.mass = 0.0 kg: expected a positive, finite value in kg"),
    (("carbody", "mass"), -5.0, r"carbody.mass = -5.0 kg: expected a positive"),
    (("bogie", "pitch_inertia"), 0.0, r"bogie.pitch_inertia = 0.0 kg m\^2: expected a positive"),
    (("carbody", "length"), -1.0, r"carbody.length = -1.0 m: expected a positive"),
    (("primary", "vertical_stiffness"), 0.0, r"primary.vertical_stiffness = 0.0 N/m: expected a"),
    (("carbody", "first_bending_frequency"), 0.0,
     r"carbody.first_bending_frequency = 0.0 Hz: expected a positive, finite value in Hz"),
    (("secondary", "vertical_damping"), -1.0,
     r"secondary.vertical_damping = -1.0 N s/m: expected a non-negative, finite value"),
    (("carbody", "first_bending_damping_ratio"), -0.1,
     r"first_bending_damping_ratio = -0.1: expected a non-negative"),
    (("carbody", "mass"), float("nan"), r"carbody.mass = nan kg: expected a finite value in kg"),
    (("secondary", "link_height_bogie"), float("inf"),
     r"link_height_bogie = inf m: expected a finite value in m"),
    (("secondary", "vertical_stiffness"), "300 kg",
     r"secondary.vertical_stiffness = '300 kg': expected a quantity convertible to N/m; "
     r"it has units of kg"),
    (("secondary", "vertical_stiffness"), "three hundred",
     r"secondary.vertical_stiffness = 'three hundred': expected a number with an optional "
     r"unit convertible to N/m"),
    (("secondary", "vertical_stiffness"), True, r"vertical_stiffness = True: expected a number"),
    (("bogie", "semi_wheelbase"), 9.5,
     r"bogie.semi_wheelbase = 9.5 m: expected less than carbody.bogie_semi_spacing = 9.5 m"),
    (("carbody", "bogie_semi_spacing"), 13.2,
     r"carbody.bogie_semi_spacing = 13.2 m: expected less than half the carbody length"),
    (("carbody", "bending_stiffness"), 5e9,
     r"carbody.bending_stiffness = 5000000000.0 N m\^2: expected exactly one of "
     r"carbody.bending_stiffness and carbody.first_bending_frequency; both are given"),
    (("carbody", "first_bending_frequency"), KeyError,
     r"carbody.bending_stiffness = \(missing\): expected exactly one of "
     r"carbody.bending_stiffness and carbody.first_bending_frequency; neither is given"),
    (("carbody", "bending_damping"), 1e6,
     r"expected exactly one of carbody.bending_damping and "
     r"carbody.first_bending_damping_ratio; both are given"),
    (("name",), 5, r"name = 5: expected a string"),
    (("bogie",), 3.0, r"bogie = 3.0: expected a \[bogie\] table"),
]


@pytest.mark.parametrize(("path", "value", "message"), CASES,
                         ids=[".".join(c[0]) + f"={c[1]!r}" for c in CASES])
def test_invalid_vehicle_is_rejected(path, value, message):
    with pytest.raises(VehicleFileError, match=message):
        Vehicle.from_mapping(mutate(path, value), source="test.toml")


def test_error_names_the_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(preset_text().replace("mass = 3200.0", "mass = -1"))
    with pytest.raises(VehicleFileError,
                       match=r"bad.toml: bogie.mass = -1 kg: expected a positive"):
        load_vehicle(p)


def test_not_toml_and_missing_file(tmp_path):
    p = tmp_path / "junk.toml"
    p.write_text("this is = = not toml")
    with pytest.raises(VehicleFileError, match=r"junk\.toml: not a valid TOML file"):
        load_vehicle(p)
    with pytest.raises(VehicleFileError, match="no such vehicle file"):
        load_vehicle(tmp_path / "absent.toml")


def test_errors_are_value_errors():
    with pytest.raises(ValueError, match=r"carbody\.mass"):
        Vehicle.from_mapping(mutate(("carbody", "mass"), -1.0))


def test_template_round_trip_is_the_preset(tmp_path):
    p = tmp_path / "t.toml"
    p.write_text(preset_text())
    assert load_vehicle(p) == preset()
    data = copy.deepcopy(base_data())
    assert beam.natural_frequency(2, Vehicle.from_mapping(data).carbody.bending_stiffness,
                                  34000.0, 26.4) == pytest.approx(10.0, rel=1e-12)
