"""One option means the same on every command (issue 8, item 7).

Walks every command of the click group: each has --help; each that writes one file
accepts ``-o -`` (standard output); each that prints a table accepts --json; --speed
takes one speed, a list or a range; --track and the measures' help come from the
registries; warnings and errors are one line; bare ``railride`` prints its help.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import click
import numpy as np
import pytest
from numpy.testing import assert_allclose

import railride
from railride.cli import COMMANDS, cli, common, main
from railride.errors import ParameterError
from railride.model.vehicle import preset
from railride.pipeline.ride import MEASURES, ride_comfort
from railride.pipeline.sweep import LEGACY_COLUMNS
from railride.track.registry import TRACK_NAMES

CTX = click.Context(cli, info_name="railride")
NAMES = cli.list_commands(CTX)

# The cheapest call of each command that writes one file, with `-o -` appended.
WRITES_ONE_FILE = {
    "frf": ["--speed", "120", "--n", "5"],
    "psd": ["--speed", "120", "--n", "5"],
    "sweep": ["--parameter", "secondary.vertical_stiffness", "--values", "3e5", "--speed",
              "120", "--fmax", "2"],
    "simulate": ["--speed", "80", "--duration", "0.05", "--seed", "1"],
    "vehicle": [],  # its file option is --template
    "track-psd": [Path(__file__).parents[2] / "examples" / "measured-profile.csv"],
    "evaluate": [str(Path(__file__).resolve().parents[1] / "io" / "data" / "record_7s.csv"),
                 "--column", "az=az"],
}
WRITES_A_FOLDER = {"report", "optimize"}
# Binary files written incrementally (a sidecar folder of parts until the end): standard
# output cannot take them, so `-o -` is refused with a usage error (checked below).
WRITES_A_FILE_ONLY = {"study"}


def command(name: str) -> click.Command:
    cmd = cli.get_command(CTX, name)
    assert cmd is not None
    return cmd


def option(name: str, opt: str) -> click.Option | None:
    return next((p for p in command(name).params
                 if isinstance(p, click.Option) and opt in p.opts), None)


def file_outputs(name: str) -> list[click.Option]:
    """The options of a command that name one file to write."""
    return [p for p in command(name).params if isinstance(p, click.Option)
            and p.name in ("output", "template") and isinstance(p.type, click.Path)
            and p.type.file_okay]


def run(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_command_list_is_complete_and_its_summaries_current():
    assert list(COMMANDS) == NAMES
    for name in NAMES:
        assert command(name).get_short_help_str(limit=1000) == COMMANDS[name][1], name


@pytest.mark.parametrize("name", NAMES)
def test_every_command_has_help(capsys, name):
    code, out, err = run(capsys, name, "--help")
    assert code == 0 and err == ""
    assert out.startswith(f"Usage: railride {name}") and "--help" in out
    assert run(capsys, name, "-h")[1] == out


@pytest.mark.parametrize("name", NAMES)
def test_every_command_writing_one_file_accepts_dash(name):
    outputs = file_outputs(name)
    if name in WRITES_A_FOLDER:
        assert not outputs
        return
    if name in WRITES_A_FILE_ONLY:
        assert len(outputs) == 1 and not outputs[0].type.allow_dash, name
        return
    if name not in WRITES_ONE_FILE:
        assert not outputs, f"{name} writes a file: add it to WRITES_ONE_FILE"
        return
    assert len(outputs) == 1 and outputs[0].type.allow_dash, name


@pytest.mark.parametrize("name", sorted(WRITES_A_FILE_ONLY))
def test_dash_is_refused_where_standard_output_cannot_take_the_file(tmp_path, capsys, name):
    study = tmp_path / "study.toml"
    study.write_text('speeds = "80"\n[[parameter]]\nname = "bogie.mass"\nvalues = [3000]\n')
    code, out, err = run(capsys, name, study, "-o", "-")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "'-': expected a Parquet file name" in err
    assert list(tmp_path.iterdir()) == [study]


@pytest.mark.parametrize("name", sorted(WRITES_ONE_FILE))
def test_dash_writes_to_standard_output(tmp_path, monkeypatch, capsys, name):
    monkeypatch.chdir(tmp_path)
    flag = "--template" if name == "vehicle" else "-o"
    code, out, err = run(capsys, name, *WRITES_ONE_FILE[name], flag, "-")
    assert code == 0, err
    assert len(out.splitlines()) >= 2 and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []  # no file named "-"
    # the same bytes as the file
    code, _, _ = run(capsys, name, *WRITES_ONE_FILE[name], flag, "out.txt")
    assert code == 0 and (tmp_path / "out.txt").read_text() == out


@pytest.mark.parametrize("name", NAMES)
def test_every_command_printing_a_table_has_json(name):
    if name in WRITES_A_FOLDER or (file_outputs(name) and name != "vehicle"):
        return  # its product is a file; it prints one summary line
    json_option = option(name, "--json")
    assert json_option is not None and json_option.is_flag, f"{name} prints a table: add --json"


def test_json_of_modes_and_vehicle(capsys):
    code, out, _ = run(capsys, "modes", "--json")
    assert code == 0 and len(json.loads(out)["modes"]) == 8
    code, out, _ = run(capsys, "vehicle", "--json")
    data = json.loads(out)
    assert code == 0 and data["vehicle"] == "coach"
    assert data["parameters"]["carbody"]["mass"] == {"symbol": "mc", "value": 34000.0,
                                                    "unit": "kg"}
    assert data["derived"]["epsilon_sym"]["unit"] == "-"


def _speed_commands():
    return [n for n in NAMES if option(n, "--speed") is not None]


@pytest.mark.parametrize("name", _speed_commands())
def test_speed_takes_one_a_list_or_a_range(name):
    param = option(name, "--speed")
    assert isinstance(param.type, common.SpeedType), name
    ctx = click.Context(command(name), info_name=name)
    if param.type.single:
        assert param.type.convert("160", param, ctx) == 160.0
        assert param.type.convert("160:160:10", param, ctx) == 160.0
        with pytest.raises(click.BadParameter, match="'fast' in 'fast': expected numbers"):
            param.type.convert("fast", param, ctx)
        with pytest.raises(click.BadParameter, match=f"2 speeds: {name} runs at one speed"):
            param.type.convert("80,160", param, ctx)
        return
    assert option(name, "--speeds") is not None  # the old spelling
    for text, kmh in (("160", [160]), ("80,160,200", [80, 160, 200]),
                      ("80:200:60", [80, 140, 200])):
        assert_allclose(param.type.convert(text, param, ctx), np.array(kmh) / 3.6, rtol=1e-15)
    with pytest.raises(click.BadParameter, match="0 km/h: expected a positive number"):
        param.type.convert("0,80", param, ctx)


def test_frf_at_several_speeds_is_long_format(capsys):
    code, out, _ = run(capsys, "frf", "--speed", "80:160:80", "--n", "3", "--x", "3", "-o", "-")
    assert code == 0
    lines = out.splitlines()
    assert lines[0].split(",") == ["speed_kmh", "frequency_hz", "centre_re", "centre_im",
                                   "bogie1_re", "bogie1_im", "bogie2_re", "bogie2_im",
                                   "x3_re", "x3_im"]
    data = np.array([line.split(",") for line in lines[1:]], dtype=float)
    assert_allclose(data[:, 0], [80, 80, 80, 160, 160, 160], rtol=1e-12)
    from railride.frequency.response import carbody_response

    r = carbody_response(preset(), np.linspace(0, 20, 3), 160 / 3.6)
    assert_allclose(data[3:, 2] + 1j * data[3:, 3], r.centre, rtol=1e-10, atol=1e-13)
    assert_allclose(data[3:, 8] + 1j * data[3:, 9], r.at(3.0), rtol=1e-10, atol=1e-13)


def test_old_speeds_spelling_and_exactly_one(capsys):
    assert run(capsys, "frf", "--speeds", "100", "--n", "3", "-o", "-")[0] == 0
    code, _, err = run(capsys, "frf", "--speed", "100", "--speeds", "100", "-o", "-")
    assert code == 2 and "give exactly one of --speed and its old spelling --speeds" in err
    code, _, err = run(capsys, "frf", "-o", "-")
    assert code == 2 and "missing --speed" in err and err.count("\n") == 1


@pytest.mark.parametrize("name", [n for n in NAMES if option(n, "--track") is not None])
def test_track_help_comes_from_the_registry(name):
    param = option(name, "--track")
    assert param.default == common.DEFAULT_TRACK
    assert all(track in param.help for track in TRACK_NAMES)
    assert param.help == common.track_help()


def test_measure_help_lists_every_measure_the_library_reports():
    # The help comes from the registry (railride.comfort.registry): every measure
    # ride_comfort reports, under its canonical name or its 0.1 key, is listed in it.
    epilog = command("comfort").epilog
    for measure in MEASURES:  # every measure ride_comfort computes is listed
        assert measure in epilog, measure
    point = ride_comfort(preset(), 100 / 3.6, band_hz=(0.0, 2.0)).as_dict()["results"][0]
    reported = set(point["points"]["centre"]) - {"x_m", "comfort_en12299"}
    assert reported
    for key in reported:
        assert key in epilog, key
    for column in LEGACY_COLUMNS:  # sweep lists the 0.1 columns it writes
        assert column in command("sweep").epilog, column


@pytest.mark.parametrize(("args", "library_call"), [
    (["--rtol", "2"], {"rtol": 2.0}),
    (["--fmin", "5", "--fmax", "5"], {"band_hz": (5.0, 5.0)}),
])
def test_the_cli_shows_the_library_check(capsys, args, library_call):
    with pytest.raises(ParameterError) as exc:
        ride_comfort(preset(), 100 / 3.6, **library_call)
    code, _, err = run(capsys, "comfort", "--speed", "100", *args)
    assert code == 2 and err == f"railride: error: {common.one_line(str(exc.value))}\n"


@pytest.mark.filterwarnings("always::UserWarning")
def test_a_warning_is_one_readable_line(capsys):
    code, _, err = run(capsys, "comfort", "--speed", "20", "--track", "fra-6", "--fmax", "5",
                       "--json")
    assert code == 0
    lines = err.splitlines()
    assert lines and lines[0].startswith("railride: warning: track spectrum 'fra-6'")
    assert ".py:" not in err and "AccuracyWarning" not in err
    # the command line restores Python's own warning display afterwards
    assert warnings.showwarning is not common.show_warning


def test_bare_railride_prints_the_help(capsys):
    code, out, err = run(capsys)
    assert code == 2 and out == ""
    assert err.startswith("Usage: railride [OPTIONS] COMMAND") and "Commands:" in err
    assert len(err.splitlines()) > 10 and "-h, --help" in err
    assert all(f"  {name} " in err for name in NAMES)


def test_version_names_the_package_version(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out == f"railride, version {railride.__version__}\n"


def test_python_m_railride_runs_a_command(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(Path(railride.__file__).parent.parent)}
    result = subprocess.run([sys.executable, "-m", "railride", "frf", "--speed", "100",
                             "--n", "2", "-o", "-"], capture_output=True, text=True, env=env,
                            cwd=tmp_path, timeout=120, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("frequency_hz,centre_re")
    assert result.stderr.startswith("wrote standard output: 2 frequencies")


def test_json_text_names_the_path_of_a_non_finite_value() -> None:
    from railride.cli.common import json_text
    from railride.errors import ParameterError

    assert json_text({"a": [1.0, None]}) == '{\n  "a": [\n    1.0,\n    null\n  ]\n}'
    with pytest.raises(ParameterError, match=r"results\[1\]\.points\.centre\.wz = nan"):
        json_text({"results": [{"points": {}}, {"points": {"centre": {"wz": float("nan")}}}]})
