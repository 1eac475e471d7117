"""The CLI on a general vehicle (issue 9): ``sweep`` over the new parameters with their
units, ``modes`` listing every mode with its label, in text and JSON."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.model.modal import modal_analysis
from railride.model.vehicle import load_vehicle, preset
from railride.pipeline.sweep import parameter_sweep

GENERAL = Path(__file__).parents[1] / "report" / "data" / "general.toml"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def read(path):
    with path.open(encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize(("parameter", "values", "si", "name", "vehicle"), [
    ("equipment.transformer.stiffness", "1 MN/m,2e6", [1e6, 2e6],
     "equipment__transformer__stiffness", GENERAL),
    ("equipment.tank.mass", "0.5 t,800", [500.0, 800.0], "equipment__tank__mass", GENERAL),
    ("secondary.vertical_damper_series_stiffness", "1.2 MN/m,5 MN/m", [1.2e6, 5e6],
     "secondary__vertical_damper_series_stiffness", None),
    ("carbody.bending_modes", "2,4", [2.0, 4.0], "carbody__bending_modes", None),
])
def test_sweep_over_the_general_parameters_matches_the_library(
        tmp_path, capsys, parameter, values, si, name, vehicle):
    out = tmp_path / "sweep.csv"
    args = ["sweep"] + ([vehicle] if vehicle else [])
    code, _stdout, err = run(capsys, *args, "--parameter", parameter, "--values", values,
                            "--speed", "100", "-o", out)
    assert code == 0, err
    header, data = read(out)
    unit = {"carbody.bending_modes": "dimensionless"}.get(
        parameter, "kg" if parameter.endswith("mass") else "N/m")
    assert header[0] == f"{parameter} [{unit}]"
    assert_allclose(np.unique(data[:, 0]), si, rtol=1e-12)
    base = load_vehicle(vehicle) if vehicle else preset()
    lib = parameter_sweep(base, name, si, [100 / 3.6])
    assert_allclose(data[:, header.index("a_rms_m_s2")],
                    lib.stack("a_rms_m_s2").reshape(-1), rtol=1e-10)


def test_sweep_bending_modes_changes_the_response(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    assert run(capsys, "sweep", "--parameter", "carbody.bending_modes", "--values", "2,6",
               "--speed", "200", "-o", out)[0] == 0
    header, data = read(out)
    a = data[:, header.index("a_rms_m_s2")].reshape(2, 3)
    assert np.all(a[0] != a[1])  # the extra modes enter, and change little
    assert_allclose(a[0], a[1], rtol=0.05)


@pytest.mark.parametrize(("vehicle", "parameter", "listed"), [
    (GENERAL, "equipment.pump.mass", "equipment.transformer.stiffness"),
    (GENERAL, "equipment.tank.colour", "equipment.tank.damping"),
    (None, "equipment.tank.mass", "the vehicle has no [[equipment]]"),
    (None, "secondary.series", "secondary.vertical_damper_series_stiffness"),
])
def test_sweep_unknown_parameter_lists_the_valid_names(tmp_path, capsys, vehicle, parameter,
                                                      listed):
    out = tmp_path / "sweep.csv"
    args = ["sweep"] + ([vehicle] if vehicle else [])
    code, _, err = run(capsys, *args, "--parameter", parameter, "--values", "1",
                       "--speed", "100", "-o", out)
    assert code == 2 and not out.exists()
    assert "unknown" in err and listed in err and "carbody.bending_modes" in err
    assert len(err.strip().splitlines()) == 1


def test_sweep_bad_value_of_a_general_parameter_is_one_line(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    code, _, err = run(capsys, "sweep", GENERAL, "--parameter", "equipment.tank.position",
                       "--values", "40 m", "--speed", "100", "-o", out)
    assert code == 2 and not out.exists()
    assert "position = 40.0 m" in err


def test_modes_lists_every_mode_with_its_label(capsys):
    vehicle = load_vehicle(GENERAL)
    expected = modal_analysis(vehicle)
    code, out, _ = run(capsys, "modes", GENERAL)
    assert code == 0
    lines = out.strip().splitlines()
    rows = [line for line in lines[1:] if not line.startswith("overdamped:")]
    assert len(rows) == len(expected) == 24
    labels = {m.dominant_coordinate for m in expected}
    for n in range(1, 11):  # every imported mode
        assert any(f"imported mode {n} (" in line for line in rows), n
    for name in ("equipment transformer bounce", "equipment tank bounce", "bogie 1 pitch"):
        assert any(name in line for line in rows), name
    assert all(any(label in line for line in rows) for label in labels)
    assert lines[-1].startswith("overdamped: real poles")

    code, out, _ = run(capsys, "modes", GENERAL, "--json")
    data = json.loads(out)
    assert [m["dominant_coordinate"] for m in data["modes"]] == \
        [m.dominant_coordinate for m in expected]
    assert_allclose([m["frequency_hz"] for m in data["modes"]],
                    [m.frequency_hz for m in expected], rtol=1e-12)
    assert len(data["coordinates"]) == len(data["modes"][0]["energy_share"]) == 18
    assert data["coordinates"][16] == "equipment transformer bounce [m]"


def test_modes_of_a_beam_vehicle_with_six_bending_modes(tmp_path, capsys):
    from railride.model.vehicle import preset_text

    path = tmp_path / "six.toml"
    path.write_text(preset_text().replace("first_bending_damping_ratio = 0.02",
                                          "first_bending_damping_ratio = 0.02\nbending_modes = 6"),
                    encoding="utf-8")
    code, out, _ = run(capsys, "modes", path)
    assert code == 0
    six = modal_analysis(load_vehicle(path))
    assert len(out.strip().splitlines()) == 1 + len(six) == 13
    for n in range(2, 8):  # every bending mode T2 … T7, each labelled
        assert f"bending T{n} [-]" in out, n
    code, out, _ = run(capsys, "modes", "--json")
    assert code == 0 and "coordinates" not in json.loads(out)  # paper: half systems, as before
