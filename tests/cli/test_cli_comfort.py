"""The comfort and psd commands (issue 3, item 7)."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.comfort import registry
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import parameter_sweep
from railride.track.registry import track_spectrum


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_comfort_json_matches_the_library(capsys):
    code, out, _ = run(capsys, "comfort", "--speed", "80,160", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["vehicle"] == "coach" and data["track"] == "ore-b176-high"
    assert data["band_hz"] == [0.0, 20.0]
    ref = ride_comfort(preset(), np.array([80, 160]) / 3.6)
    for i, row in enumerate(data["results"]):
        assert row["speed_kmh"] == pytest.approx([80, 160][i])
        for j, name in enumerate(("centre", "bogie1", "bogie2")):
            p = row["points"][name]
            assert p["x_m"] == pytest.approx(ref.x_m[j])
            assert p["a_rms_m_s2"] == pytest.approx(ref.a_rms_m_s2[i, j], rel=1e-12)
            assert p["n_mv"] == pytest.approx(ref.n_mv[i, j], rel=1e-12)
            assert p["n_mv_en12299"] == pytest.approx(ref.n_mv_en12299[i, j], rel=1e-12)
            assert p["wz"] == pytest.approx(ref.wz[i, j], rel=1e-12)
            assert p["a_w_iso2631_m_s2"] == pytest.approx(ref.a_w_iso2631_m_s2[i, j], rel=1e-12)


def test_comfort_speed_range_and_table(capsys):
    code, out, _ = run(capsys, "comfort", "--speeds", "100:120:10", "--track", "fra-5",
                       "--fmax", "15")
    assert code == 0
    rows = [line for line in out.splitlines() if line.strip().startswith(("100.0", "110.0",
                                                                          "120.0"))]
    assert len(rows) == 9
    assert "fra-5" in out and "0-15 Hz" in out


@pytest.mark.parametrize(("args", "message"), [
    (["--speed", "0"], "'--speed': 0 km/h: expected a positive number"),
    (["--speed", "80,x"], "'x' in '80,x': expected numbers in km/h"),
    (["--speeds", "100:50:10"], "expected finite START <= STOP and STEP > 0"),
    (["--speeds", "10:50"], "expected START:STOP:STEP"),
    ([], "give exactly one of --speed"),
    (["--speed", "80", "--speeds", "1:2:1"], "give exactly one of --speed"),
    # band and accuracy are checked by the library (ride_comfort), not again by the CLI
    (["--speed", "80", "--fmax", "0"], "band_hz = (0.0, 0.0): expected 0 <= fmin < fmax"),
    (["--speed", "80", "--rtol", "2"], "rtol = 2.0: expected a relative accuracy in (0, 1)"),
    (["--speed", "80", "--track", "ore"], "track spectrum 'ore' is neither a known name"),
])
def test_comfort_bad_input(capsys, args, message):
    code, _, err = run(capsys, "comfort", *args)
    assert code == 2 and err.count("\n") == 1 and message in err


def test_psd_file(tmp_path, capsys):
    out = tmp_path / "psd.csv"
    code, stdout, _ = run(capsys, "psd", "--speed", "160", "--n", "201", "-o", str(out))
    assert code == 0 and "(m/s^2)^2/Hz" in stdout
    header = out.read_text().splitlines()[0].split(",")
    assert header == ["frequency_hz", "track_psd_m2_per_hz", "centre_acc_psd_m2_s4_per_hz",
                      "bogie1_acc_psd_m2_s4_per_hz", "bogie2_acc_psd_m2_s4_per_hz"]
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    f = np.linspace(0, 20, 201)
    ref = acceleration_psd(partial_response(preset(), f).carbody(160 / 3.6),
                           track_spectrum("ore-b176-high"))
    assert_allclose(data[:, 2:].T, ref.acceleration_psd_m2_s4_hz, rtol=1e-10, atol=0)
    code, _, err = run(capsys, "psd", "--speed", "160", "-o", str(out))
    assert code == 2 and "refusing to overwrite" in err


def test_sweep_csv_matches_the_library(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    code, stdout, _ = run(capsys, "sweep", "--parameter", "secondary.vertical_stiffness",
                          "--values", "250 kN/m,0.35e6", "--speed", "120,200", "-o", str(out))
    assert code == 0 and "2 values" in stdout
    header = out.read_text().splitlines()[0].split(",")
    assert header[:3] == ["secondary.vertical_stiffness [N/m]", "speed_kmh", "point_x_m"]
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape == (2 * 2 * 3, 9)
    assert_allclose(np.unique(data[:, 0]), [2.5e5, 3.5e5], rtol=1e-12)
    ref = ride_comfort(preset().replace(secondary__vertical_stiffness=3.5e5),
                       np.array([120.0, 200.0]) / 3.6)
    rows = data[data[:, 0] == 3.5e5]
    assert_allclose(rows[:, 5], ref.n_mv.ravel(), rtol=1e-10)
    assert_allclose(rows[:, 6], ref.n_mv_en12299.ravel(), rtol=1e-10)


@pytest.mark.parametrize(("args", "message"), [
    (["--parameter", "secondary.stiffness", "--values", "1"], "'secondary.stiffness': unknown"),
    (["--parameter", "secondary.vertical_stiffness", "--values", "3 kg"],
     "has units of kg"),
    (["--parameter", "secondary.vertical_stiffness", "--values", "-1"],
     "secondary.vertical_stiffness = -1.0 N/m: expected a positive"),
])
def test_sweep_bad_input(tmp_path, capsys, args, message):
    out = tmp_path / "s.csv"
    code, _, err = run(capsys, "sweep", *args, "--speed", "100", "-o", str(out))
    assert code == 2 and err.count("\n") == 1 and message in err
    assert not out.exists()


def test_psd_and_sweep_files_are_the_library_tables(tmp_path, capsys):
    # the CLI only calls the result objects' exporters: same header, same bytes
    out = tmp_path / "psd.csv"
    assert run(capsys, "psd", "--speed", "160", "--n", "201", "-o", str(out))[0] == 0
    f = np.linspace(0, 20, 201)
    lib = tmp_path / "psd_lib.csv"
    acceleration_psd(partial_response(preset(), f).carbody(160 / 3.6),
                     track_spectrum("ore-b176-high")).to_csv(lib)
    assert out.read_bytes() == lib.read_bytes()
    out = tmp_path / "sweep.csv"
    assert run(capsys, "sweep", "--parameter", "carbody.first_bending_frequency", "--values",
               "8,10", "--speed", "150", "-o", str(out))[0] == 0
    lib = tmp_path / "sweep_lib.csv"
    parameter_sweep(preset(), "carbody__first_bending_frequency", [8.0, 10.0],
                    [150 / 3.6]).to_csv(lib, legacy_names=True)
    assert out.read_bytes() == lib.read_bytes()
    assert out.read_text().splitlines()[0] == (
        "carbody.first_bending_frequency [Hz],speed_kmh,point_x_m,a_rms_m_s2,a_w_rms_m_s2,"
        "n_mv,n_mv_en12299,wz,a_w_iso2631_m_s2")


def test_comfort_json_has_canonical_names_beside_the_old_keys(capsys):
    _code, out, _ = run(capsys, "comfort", "--speed", "120", "--json")
    point = json.loads(out)["results"][0]["points"]["centre"]
    assert list(point)[:9] == ["x_m", "a_rms_m_s2", "a_w_rms_m_s2", "n_mv", "a_zp95_m_s2",
                               "n_mv_en12299", "comfort_en12299", "wz", "a_w_iso2631_m_s2"]
    assert point["a_wb_rms_m_s2"] == point["a_w_rms_m_s2"]
    assert point["n_mv_eq72"] == point["n_mv"]
    assert point["n_mvz"] == point["n_mv_en12299"]


def test_help_lists_the_measures_of_the_registry(capsys):
    for command, measures in (("comfort", registry.ride_measures()),
                              ("evaluate", registry.MEASURES)):
        code, out, _ = run(capsys, command, "--help")
        assert code == 0
        assert all(m.name in out for m in measures), command


def test_a_long_range_above_the_plausible_speeds_warns_once(capsys):
    # 700 speeds up to 1200 km/h: the pipeline checks them again block by block, under two
    # field names (speed, speed_m_s); the line, once, names the largest
    code, out, err = run(capsys, "comfort", "--speed", "500:1200:1", "--json")
    assert code == 0 and json.loads(out)
    lines = [line for line in err.splitlines() if line.startswith("railride: warning:")]
    assert len(lines) == 1, lines
    assert lines[0].startswith("railride: warning: speed = 333.333") and "1200 km/h" in lines[0]
