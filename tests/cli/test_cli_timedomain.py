"""The time-domain commands: simulate and evaluate (issue 4, item 1).

References: railride.timedomain.simulate.simulate on the same seeded profile (the file must hold its
numbers to the 12 digits written), and railride.io.records.evaluate_file.
"""

from __future__ import annotations

import csv
import json
import os
import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.io.records import SIMULATION_COLUMNS, evaluate_file
from railride.model.vehicle import preset
from railride.timedomain.simulate import default_run_in, simulate
from railride.track.profile import synthesize_profile
from railride.track.registry import track_spectrum


def run(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sim") / "run.csv"
    code = main(["simulate", "--speed", "160", "--duration", "12", "--seed", "7",
                 "-o", str(path)])
    assert code == 0
    return path


def test_simulate_columns_and_values(run_file):
    with run_file.open() as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == SIMULATION_COLUMNS
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (2400, 8)
    # the same run through the library: profile and start position as documented in
    # railride.cli.timedomain (rearmost axle at s = 1 m when the run-in starts)
    vehicle = preset()
    v = 160 / 3.6
    run_in = default_run_in(vehicle)
    spread = vehicle.carbody.bogie_semi_spacing + vehicle.bogie.semi_wheelbase
    profile = synthesize_profile(track_spectrum("ore-b176-high"),
                                 v * (run_in + 12) + 2 * (spread + 1), seed=7)
    res = simulate(vehicle, profile, v, duration_s=12, fs_hz=200, start_position_m=1 + spread
                   + v * run_in)
    assert_allclose(data[:, 0], res.time_s, rtol=1e-11, atol=1e-14)
    # 12 significant digits in the file
    assert_allclose(data[:, 1:5], res.axle_irregularity_m.T, rtol=1e-10, atol=1e-15)
    assert_allclose(data[:, 5:], res.acceleration_m_s2[:3].T, rtol=1e-10, atol=1e-13)
    # axle 1 leads: axle 4 sees what axle 1 saw 2(ac+ab)/V earlier (to the sample rate,
    # 2·spread/V = 0.9 s = 180 samples exactly only if 2·spread·fs/V is whole: compare the
    # profile itself instead)
    assert_allclose(data[:, 4], profile.elevation(1 + spread + v * run_in + v * res.time_s
                                                  - spread), rtol=1e-10, atol=1e-15)


def test_simulate_length_and_refusals(tmp_path, capsys):
    out = tmp_path / "len.csv"
    code, stdout, _ = run(capsys, "simulate", "--speed", "100", "--length", "250", "--seed",
                          "1", "-o", out)
    assert code == 0 and "seed 1" in stdout
    assert len(out.read_text().splitlines()) == 1 + 1800          # 250 m at 100 km/h = 9 s
    code, _, err = run(capsys, "simulate", "--speed", "100", "--length", "250", "-o", out)
    assert code == 2 and "exists already" in err and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, "simulate", "--speed", "100", "--duration", "5", "--length",
                       "50", "-o", tmp_path / "x.csv")
    assert code == 2 and "exactly one of --duration S and --length M" in err
    code, _, err = run(capsys, "simulate", "--speed", "300", "--fs", "100", "--duration", "5",
                       "-o", tmp_path / "x.csv")
    assert code == 2 and "fs_hz = 100.0 Hz: expected a rate above 166.7 Hz" in err
    code, _, err = run(capsys, "simulate", "--speed", "100", "--duration", "5",
                       "--wavelengths", "5-10", "-o", tmp_path / "x.csv")
    assert code == 2 and "expected MIN:MAX in metres" in err
    assert not (tmp_path / "x.csv").exists()


def test_simulate_to_stdout(capsys):
    code, stdout, err = run(capsys, "simulate", "--speed", "80", "--duration", "2",
                            "--seed", "3")
    assert code == 0 and "simulated 400 samples" in err
    lines = stdout.splitlines()
    assert lines[0] == ",".join(SIMULATION_COLUMNS) and len(lines) == 401


def test_simulate_dash_writes_the_file_text_to_stdout(tmp_path, capsys):
    args = ["simulate", "--speed", "90", "--duration", "3", "--seed", "11"]
    code, stdout, err = run(capsys, *args, "-o", "-")
    assert code == 0 and "simulated 600 samples" in err and "seed 11" in err
    assert not (tmp_path / "-").exists()
    path = tmp_path / "r.csv"
    assert run(capsys, *args, "-o", path)[0] == 0
    assert stdout == path.read_text(encoding="utf-8")


def test_simulate_prints_the_seed_it_drew_and_it_reproduces(tmp_path, capsys):
    first, again = tmp_path / "a.csv", tmp_path / "b.csv"
    code, stdout, _ = run(capsys, "simulate", "--speed", "90", "--duration", "1", "-o", first)
    assert code == 0
    seed = re.search(r"seed (\d+)", stdout).group(1)
    code, _, _ = run(capsys, "simulate", "--speed", "90", "--duration", "1", "--seed", seed,
                     "-o", again)
    assert code == 0 and first.read_bytes() == again.read_bytes()


def test_simulate_refuses_a_special_file_even_with_force(tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "simulate", "--speed", "90", "--duration", "1", "--seed", "1",
                       "-o", fifo, "--force")
    assert code == 2 and "is a named pipe (FIFO), not a regular file" in err
    assert len(err.strip().splitlines()) == 1 and ".part" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_evaluate_simulation_file(run_file, capsys):
    code, stdout, _ = run(capsys, "evaluate", run_file, "--json")
    assert code == 0
    d = json.loads(stdout)
    ref = evaluate_file(run_file).result
    for key in ("n_mvz", "a_zp95_m_s2", "wz", "a_w_m_s2"):
        assert_allclose(d[key], getattr(ref, key), rtol=1e-15)
    assert d["n_mv"] is None and d["columns"] == {"az": "centre_acc_m_s2"}
    code, stdout, _ = run(capsys, "evaluate", run_file)
    assert code == 0 and "N_MVZ" in stdout and "a_ZP95" in stdout and "Wz" in stdout


def test_evaluate_three_axes_and_index_only(tmp_path, capsys):
    fs, n = 200.0, 2400
    t = np.arange(n) / fs
    z, x, y = (a * np.sin(2 * np.pi * f * t) for a, f in ((0.3, 2.0), (0.1, 1.0), (0.2, 1.0)))
    path = tmp_path / "m.csv"
    path.write_text("az,ax,ay\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(z, x, y,
                                                                               strict=True)))
    code, stdout, _ = run(capsys, "evaluate", path, "--fs", "200", "--column", "az=az",
                          "--column", "ax=ax", "--column", "ay=ay", "--json")
    assert code == 0
    d = json.loads(stdout)
    expected = 6 * np.sqrt(d["a_xp95_m_s2"] ** 2 + d["a_yp95_m_s2"] ** 2 + d["a_zp95_m_s2"] ** 2)
    assert_allclose(d["n_mv"], expected, rtol=1e-12)
    code, _, err = run(capsys, "evaluate", path, "--column", "az=az")
    assert code == 2 and "no time column" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(("text", "args", "message"), [
    ("time_s,az\n0,1\n0.01,x\n", ["--column", "az=az"], "line 3, column 'az': 'x' is not a number"),
    ("time_s,az\n0,1\n0.01,nan\n", ["--column", "az=az"], "'nan'; expected a finite number"),
    ("time_s,az\n0,1\n0.02,1\n0.01,1\n", ["--column", "az=az"], "strictly increasing"),
    ("time_s,az\n0,1\n0.01,1\n0.03,1\n0.04,1\n0.05,1\n", ["--column", "az=az"],
     "uniform grid"),
    ("az\n1\n2\n", ["--column", "az=az"], "no time column"),
    ("time_s,az\n0,1\n0.01,1\n", ["--column", "az=bz"], "no column 'bz'"),
    ("time_s,az\n0,1\n0.01,1\n", ["--column", "az=az"], "expected at least one 5 s window"),
    ("time_s,az\n0,1\n0.05,1\n", ["--column", "az=az"], "too low for the comfort weightings"),
    ("time_s,az\n0,1\n0.01,1\n", ["--column", "aq=az"], "axis 'aq' unknown; expected one of "
                                                       "az, ax, ay"),
])
def test_evaluate_bad_input_one_line_exit_2(tmp_path, capsys, text, args, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    code, stdout, err = run(capsys, "evaluate", path, *args)
    assert code == 2 and stdout == ""
    assert len(err.strip().splitlines()) == 1 and message in err
