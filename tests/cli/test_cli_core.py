"""The core commands: frf, modes, vehicle (issue 2, item 5)."""

import csv
import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.frequency.response import carbody_response
from railride.model.vehicle import preset, preset_text


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_frf_writes_the_response_functions(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    code, stdout, _ = run(capsys, "frf", "--speed", "160", "--x", "3.5", "--x", "20",
                          "--fmax", "15", "--n", "301", "-o", str(out))
    assert code == 0 and "m/m" in stdout
    with out.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["frequency_hz", "centre_re", "centre_im", "bogie1_re", "bogie1_im",
                       "bogie2_re", "bogie2_im", "x3.5_re", "x3.5_im", "x20_re", "x20_im"]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (301, 11)
    f = np.linspace(0, 15, 301)
    r = carbody_response(preset(), f, 160 / 3.6)
    assert_allclose(data[:, 0], f, rtol=1e-12)
    # the file carries 12 significant digits
    assert_allclose(data[:, 1] + 1j * data[:, 2], r.centre, rtol=1e-10, atol=1e-13)
    assert_allclose(data[:, 3] + 1j * data[:, 4], r.bogie1, rtol=1e-10, atol=1e-13)
    assert_allclose(data[:, 9] + 1j * data[:, 10], r.at(20.0), rtol=1e-10, atol=1e-13)


def test_frf_on_a_vehicle_file(tmp_path, capsys):
    vfile = tmp_path / "car.toml"
    vfile.write_text(preset_text().replace("mass = 34000.0", "mass = 40000.0"))
    out = tmp_path / "frf.csv"
    assert run(capsys, "frf", str(vfile), "--speed", "100", "--n", "11", "-o", str(out))[0] == 0
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    # the file keeps f2 = 10 Hz and ζ2 = 0.02, so EI and µI follow the new mass
    heavier = preset().replace(carbody__mass=40000.0, carbody__first_bending_frequency=10.0)
    r = carbody_response(heavier, data[:, 0], 100 / 3.6)
    assert_allclose(data[:, 1] + 1j * data[:, 2], r.centre, rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize(("args", "message"), [
    (["--speed", "0"], "Invalid value for '--speed': 0 km/h: expected a positive number"),
    (["--speed", "-10"], "'--speed': -10 km/h: expected a positive number"),
    (["--speed", "100", "--fmin", "5", "--fmax", "5"], "'--fmax': 5 Hz: expected a value greater"),
    (["--speed", "100", "--n", "1"], "'--n': 1: expected at least 2 points"),
    (["--speed", "nan"], "'--speed': nan km/h"),
    (["--speed", "100", "--x", "30"], "x = 30.0 m: expected an abscissa between 0"),
])
def test_frf_bad_values(tmp_path, capsys, args, message):
    out = tmp_path / "frf.csv"
    code, _, err = run(capsys, "frf", *args, "-o", str(out))
    assert code == 2
    assert err.count("\n") == 1 and message in err
    assert not out.exists()


def test_frf_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    out.write_text("precious")
    code, _, err = run(capsys, "frf", "--speed", "100", "-o", str(out))
    assert code == 2 and "refusing to overwrite" in err
    assert out.read_text() == "precious"
    assert run(capsys, "frf", "--speed", "100", "--n", "5", "-o", str(out), "--force")[0] == 0
    assert out.read_text().startswith("frequency_hz")


def test_bad_vehicle_file_is_one_line(tmp_path, capsys):
    vfile = tmp_path / "car.toml"
    vfile.write_text(preset_text().replace("vertical_damping = 15e3", "vertical_dampng = 15e3"))
    code, _, err = run(capsys, "modes", str(vfile))
    assert code == 2 and err.count("\n") == 1
    assert "unknown key secondary.vertical_dampng" in err


def test_modes_table_and_json(capsys):
    code, out, _ = run(capsys, "modes", "--json")
    assert code == 0
    modes = json.loads(out)["modes"]
    assert len(modes) == 8
    bending = [m for m in modes if m["dominant_coordinate"].startswith("symmetric bending")]
    assert len(bending) == 1 and 9.5 < bending[0]["frequency_hz"] < 11
    code, out, _ = run(capsys, "modes")
    assert code == 0 and "carbody bounce" in out and "carbody pitch" in out


def test_vehicle_prints_derived_values(capsys):
    code, out, _ = run(capsys, "vehicle")
    assert code == 0
    assert "EI = 4.93391e+09" in out and "[N*m**2]" in out and "mm2" in out and "km3" in out


def test_vehicle_template(tmp_path, capsys):
    t = tmp_path / "mine.toml"
    assert run(capsys, "vehicle", "--template", str(t))[0] == 0
    assert t.read_text() == preset_text()
    code, _, err = run(capsys, "vehicle", "--template", str(t))
    assert code == 2 and "refusing to overwrite" in err
    assert run(capsys, "modes", str(t))[0] == 0


def test_vehicle_template_to_standard_output(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "vehicle", "--template", "-")
    assert code == 0 and out == preset_text()
    assert err == "wrote standard output: the preset 'coach' as a commented vehicle file\n"
    assert list(tmp_path.iterdir()) == []


def test_vehicle_json_matches_the_table(capsys):
    code, table, _ = run(capsys, "vehicle")
    code_json, out, _ = run(capsys, "vehicle", "--json")
    assert code == code_json == 0
    data = json.loads(out)
    for section, rows in data["parameters"].items():
        assert f"[{section}]" in table
        for key, row in rows.items():
            assert f"  {key:<24} {row['symbol']:>4} = {row['value']:<14.6g} [{row['unit']}]" \
                in table
    assert len(data["derived"]) == table.split("[derived]")[1].count(" = ")


def test_frf_to_standard_output_is_the_file(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    assert run(capsys, "frf", "--speed", "160", "--n", "21", "--x", "3.5", "-o", str(out))[0] == 0
    code, stdout, err = run(capsys, "frf", "--speed", "160", "--n", "21", "--x", "3.5", "-o", "-")
    assert code == 0 and stdout == out.read_text()
    assert err.startswith("wrote standard output: 21 frequencies 0-20 Hz at 160 km/h")
