"""Bad and unbounded inputs give one line and exit status 2 (issue 10: crashes, hangs)."""

import pytest

from railride.cli import main
from railride.model.vehicle import preset_text


def _car(tmp_path, section, key, value):
    lines, current = [], None
    for line in preset_text().splitlines():
        if line.startswith("["):
            current = line.split("]")[0].strip("[")
        if current == section and line.split("=")[0].strip() == key:
            line = f"{key} = {value}"
        lines.append(line)
    path = tmp_path / "car.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    return str(path)


def _one_line_error(capsys, args, match):
    code = main(args)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("railride: error: "), err
    assert match in lines[0], lines[0]


VEHICLE_CASES = [
    ("carbody", "mass", "1e-300", "carbody.mass = 1e-300 kg: expected a value in [1, 1e+06] kg"),
    ("carbody", "mass", "5e-324", "carbody.mass = 5e-324 kg"),
    ("carbody", "mass", "1" + "0" * 308, "carbody.mass = "),
    ("carbody", "mass", '"9**9**9 kg"', "carbody.mass = '9**9**9 kg'"),
    ("carbody", "mass", '"' + "1" * 100_000 + ' kg"', "at most 200"),
    ("carbody", "length", "1e15", "carbody.length = "),
    ("carbody", "length", "1e300", "carbody.length = 1e+300 m"),
    ("bogie", "semi_wheelbase", "1e-9", "bogie.semi_wheelbase = 1e-09 m"),
    ("carbody", "bogie_semi_spacing", "13.0", "outer axles must be under the carbody"),
    ("bogie", "semi_wheelbase", "9.5", "bogie.semi_wheelbase = 9.5 m"),
    ("secondary", "link_height_carbody", "1e6", "secondary.link_height_carbody = "),
    ("carbody", "first_bending_damping_ratio", "1.5", "first_bending_damping_ratio = 1.5"),
    ("secondary", "vertical_stiffness", "1e25", "secondary.vertical_stiffness = 1e+25 N/m"),
    ("primary", "vertical_stiffness", "1e-12", "primary.vertical_stiffness = 1e-12 N/m"),
]


@pytest.mark.parametrize(("section", "key", "value", "match"), VEHICLE_CASES)
def test_impossible_vehicle_is_one_line(tmp_path, capsys, section, key, value, match):
    _one_line_error(capsys, ["modes", _car(tmp_path, section, key, value)], match)


def test_deeply_nested_toml_is_one_line(tmp_path, capsys):
    path = tmp_path / "deep.toml"
    path.write_text(preset_text() + "\nx = " + "[" * 1000 + "]" * 1000 + "\n")
    _one_line_error(capsys, ["modes", str(path)], "nested too deeply")


@pytest.mark.parametrize(("args", "match"), [
    (["comfort", "--speed", "1e-320"], "expected 1 to 1200 km/h"),
    (["comfort", "--speed", "5000"], "5000 km/h: expected 1 to 1200 km/h"),
    (["comfort", "--speed", "1e300"], "expected 1 to 1200 km/h"),
    (["comfort", "--speed", "1:1200:0.001"], "expected at most 10000"),
    (["frf", "--speed", "160", "--n", "1000000000", "-o", "f.csv"], "at most 1000000 points"),
    (["frf", "--speed", "20:300:1", "--n", "1000000", "-o", "f.csv"], "rows: expected at most"),
    (["psd", "--speed", "160", "--n", "1000000000", "-o", "p.csv"], "at most 1000000 points"),
    (["simulate", "--speed", "160", "--duration", "1e7", "-o", "s.csv"],
     "split the record into runs"),
    (["simulate", "--speed", "160", "--duration", "86400", "-o", "s.csv"],
     "split the record into runs"),
    (["simulate", "--speed", "160", "--length", "1e12", "-o", "s.csv"], "samples"),
    (["simulate", "--speed", "160", "--duration", "10", "--fs", "1e9", "-o", "s.csv"],
     "samples"),
    (["simulate", "--speed", "1e-320", "--duration", "1", "-o", "s.csv"], "1 to 1200 km/h"),
    (["sweep", "--parameter", "carbody.mass", "--values", "9**9**9 kg", "--speed", "160",
      "-o", "w.csv"], "'9**9**9 kg'"),
    (["sweep", "--parameter", "carbody.mass", "--values", "34,5 t", "--speed", "160",
      "-o", "w.csv"], "did you mean '34.5 t'"),
    (["sweep", "--parameter", "carbody.mass", "--values", ",".join(["34000"] * 1001),
      "--speed", "160", "-o", "w.csv"], "expected at most 1000"),
])
def test_unbounded_or_bad_options_are_one_line(tmp_path, monkeypatch, capsys, args, match):
    monkeypatch.chdir(tmp_path)
    _one_line_error(capsys, args, match)
    assert not list(tmp_path.iterdir())


def test_semicolon_separates_sweep_values(tmp_path, capsys):
    out = tmp_path / "w.csv"
    code = main(["sweep", "--parameter", "carbody.mass", "--values", "34 t; 36000",
                 "--speed", "160", "-o", str(out)])
    assert code == 0, capsys.readouterr().err
    assert "2 values" in capsys.readouterr().out


@pytest.mark.filterwarnings("always::railride.errors.PlausibilityWarning")
def test_implausible_speed_warns_and_runs(capsys):
    code = main(["comfort", "--speed", "700"])
    err = capsys.readouterr().err
    assert code == 0
    assert "railride: warning: speed = " in err and "574.8 km/h" in err
