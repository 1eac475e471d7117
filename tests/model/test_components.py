"""Vehicle schema additions of issue 9: bending_modes, [[carbody.mode]], equipment, series
stiffness — parsing with units, and one clear message per invalid value."""

import math
import tomllib

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import VehicleFileError
from railride.model import beam
from railride.model.vehicle import Vehicle, load_vehicle, preset, preset_text

L = 26.4


def beam_mode_table(n, stations=41):
    x = np.linspace(0.0, L, stations)
    return {"frequency": "9.8 Hz", "damping_ratio": 0.02, "modal_mass": "1 kg",
            "x": x.tolist(), "shape": beam.mode_shape(n, x, L).tolist()}


def data_with(**changes):
    data = tomllib.loads(preset_text())
    for path, value in changes.items():
        section, _, key = path.partition("__")
        if key:
            data[section][key] = value
        else:
            data[section] = value
    return data


def test_defaults_are_the_paper_vehicle(coach):
    assert coach.bending_modes == 2 and coach.carbody_modes == () and coach.equipment == ()
    assert math.isinf(coach.secondary_damper_series_stiffness)
    assert math.isinf(coach.primary_damper_series_stiffness)
    assert coach.is_paper_vehicle


def test_every_new_key_with_units(tmp_path):
    text = preset_text() + """
[[equipment]]
name = "transformer"
mass = "2.5 t"
position = "10.0 m"
stiffness = "2.0 MN/m"
damping = "15 kN*s/m"
"""
    text = text.replace("[primary]", 'vertical_damper_series_stiffness = "1.2 MN/m"\n\n[primary]')
    text = text.replace("first_bending_damping_ratio = 0.02",
                        "first_bending_damping_ratio = 0.02\nbending_modes = 6")
    text = text.replace("vertical_damping = 10e3",
                        'vertical_damping = 10e3\nvertical_damper_series_stiffness = "5 MN/m"')
    path = tmp_path / "v.toml"
    path.write_text(text, encoding="utf-8")
    v = load_vehicle(path)
    assert v.bending_modes == 6
    assert v.secondary_damper_series_stiffness == 1.2e6
    assert v.primary_damper_series_stiffness == 5e6
    (item,) = v.equipment
    assert (item.name, item.mass, item.position, item.stiffness, item.damping) == (
        "transformer", 2500.0, 10.0, 2e6, 15e3)
    assert not v.is_paper_vehicle


def test_tabulated_modes_replace_the_beam_keys():
    data = data_with()
    for key in ("first_bending_frequency", "first_bending_damping_ratio"):
        del data["carbody"][key]
    data["carbody"]["mode"] = [beam_mode_table(2), beam_mode_table(3)]
    v = Vehicle.from_mapping(data)
    assert len(v.carbody_modes) == 2
    assert v.carbody_modes[0].frequency == 9.8 and v.carbody_modes[0].modal_mass == 1.0
    # the equivalent beam (paper-specific quantities only) has the first mode's frequency
    assert_allclose(v.carbody.first_bending_frequency, 9.8, rtol=1e-12)


def tabulated(**mode_changes):
    data = data_with()
    for key in ("first_bending_frequency", "first_bending_damping_ratio"):
        del data["carbody"][key]
    table = beam_mode_table(2)
    table.update(mode_changes)
    data["carbody"]["mode"] = [table]
    return data


def equipment(**changes):
    item = {"name": "tank", "mass": 800.0, "position": 5.0, "stiffness": 1e6,
            "damping": 5e3}
    item.update(changes)
    return data_with(equipment=[item])


x41 = np.linspace(0, L, 41)
BAD = {
    "beam-and-modes": (data_with(carbody__mode=[beam_mode_table(2)]),
                       "both [[carbody.mode]] and the beam key carbody.first_bending_frequency"),
    "bending-modes-zero": (data_with(carbody__bending_modes=0), "carbody.bending_modes = 0"),
    "bending-modes-float": (data_with(carbody__bending_modes=2.5),
                            "carbody.bending_modes = 2.5"),
    "not-ascending": (tabulated(x=[0.0, 5.0, 4.0, 12.0, 26.4], shape=[1, 0, 0, 0, 1]),
                      "carbody.mode[0].x[2] = 4.0: expected stations in strictly ascending"),
    "too-few": (tabulated(x=[0.0, 13.0, 26.4], shape=[1.0, -0.5, 1.0]),
                "carbody.mode[0].x: 3 stations; expected at least 4"),
    "not-covering-pivot": (tabulated(x=np.linspace(4.0, 26.4, 20).tolist(),
                                     shape=np.ones(20).tolist()),
                           "expected stations covering the bogie pivot at x = 3.7"),
    "outside-carbody": (tabulated(x=np.linspace(0, 27.0, 20).tolist(),
                                  shape=np.ones(20).tolist()),
                        "expected stations on the carbody, between 0 and 26.4 m"),
    "nan-shape": (tabulated(shape=[*np.ones(40), math.nan]),
                  "carbody.mode[0].shape[40] = nan: expected a finite number"),
    "shape-length": (tabulated(shape=np.ones(40).tolist()),
                     "carbody.mode[0].shape: 40 values; expected one per station (41)"),
    "modal-mass": (tabulated(modal_mass="-1 kg"),
                   "carbody.mode[0].modal_mass = -1.0: expected a positive value [kg]"),
    "frequency": (tabulated(frequency=0.0),
                  "carbody.mode[0].frequency = 0.0: expected a positive value [Hz]"),
    "mode-unknown-key": (tabulated(slope=[0.0] * 41), "unknown key carbody.mode[0].slope"),
    "equipment-outside": (equipment(position=30.0),
                          "equipment[0].position = 30.0 m: expected an abscissa on the carbody"),
    "equipment-mass": (equipment(mass=0.0), "equipment[0].mass = 0.0: expected a positive"),
    "equipment-stiffness": (equipment(stiffness=-1.0),
                            "equipment[0].stiffness = -1.0: expected a positive value [N/m]"),
    "equipment-missing": (data_with(equipment=[{"name": "a", "mass": 1.0}]),
                          "missing key equipment[0].position"),
    "equipment-name": (equipment(name=""), "equipment[0].name = '': expected a non-empty"),
    "series-zero": (data_with(secondary__vertical_damper_series_stiffness=0.0),
                    "secondary.vertical_damper_series_stiffness = 0.0: expected a positive"),
    "series-negative": (data_with(primary__vertical_damper_series_stiffness="-5 MN/m"),
                        "primary.vertical_damper_series_stiffness = '-5 MN/m': expected a "
                        "positive value [N/m]"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_one_clear_message_per_invalid_value(case):
    data, message = BAD[case]
    with pytest.raises(VehicleFileError) as err:
        Vehicle.from_mapping(data, source="v.toml")
    text = str(err.value)
    assert text.startswith("v.toml: ") and message in text, text
    assert "\n" not in text


def test_equipment_names_must_differ():
    item = {"name": "tank", "mass": 800.0, "position": 5.0, "stiffness": 1e6, "damping": 0.0}
    with pytest.raises(VehicleFileError, match=r"equipment\[1\]\.name = 'tank'"):
        Vehicle.from_mapping(data_with(equipment=[item, dict(item)]))


def test_direct_construction_is_validated_too():
    import dataclasses

    with pytest.raises(ValueError, match="expected a positive value"):
        dataclasses.replace(preset(), primary_damper_series_stiffness=-1.0)
    with pytest.raises(ValueError, match="bending_modes = 0"):
        dataclasses.replace(preset(), bending_modes=0)


def test_replace_reaches_the_new_components():
    item = {"name": "tank", "mass": 800.0, "position": 5.0, "stiffness": 1e6, "damping": 5e3}
    v = Vehicle.from_mapping(data_with(equipment=[item]))
    w = v.replace(equipment__tank__stiffness=2e6, secondary__vertical_damper_series_stiffness=3e6,
                  carbody__bending_modes=4, primary__vertical_stiffness=1.1e6)
    assert w.equipment[0].stiffness == 2e6 and w.equipment[0].mass == 800.0
    assert w.secondary_damper_series_stiffness == 3e6 and w.bending_modes == 4
    assert w.primary.vertical_stiffness == 1.1e6
    with pytest.raises(ValueError, match="unknown equipment parameter"):
        v.replace(equipment__pump__mass=1.0)
    with pytest.raises(ValueError, match=r"equipment\[0\].position = 40.0 m"):
        v.replace(equipment__tank__position=40.0)
