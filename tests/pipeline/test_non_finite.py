"""Nothing non-finite escapes ride_comfort, acceleration_psd or the CLI (issue 10).

Each case either raises a one-line ParameterError (exit status 2 on the command line) or
gives finite, plausible numbers.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railride
from railride.cli import main
from railride.comfort.measures import weighted_rms
from railride.errors import ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response

COACH = (Path(railride.__file__).parent / "data" / "coach.toml").read_text()


def run(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def _vehicle_file(tmp_path, old, new):
    assert old in COACH
    path = tmp_path / "car.toml"
    path.write_text(COACH.replace(old, new))
    return path


@pytest.mark.parametrize("band", [(19.99, 20.0), (19.9999, 20.0), (20.0 - 1e-6, 20.0),
                                  (5.0, 5.0 + 1e-6)])
def test_narrow_band_en12299_is_finite_and_plausible(coach, band):
    # issue 10: 19.99-20 Hz gave a_ZP95 = 3560 m/s² for an RMS of 1e-5 m/s², narrower NaN
    r = railride.ride_comfort(coach, 160 / 3.6, band_hz=band)
    a95, rms = r.a_zp95_m_s2, r.a_rms_m_s2
    assert np.all(np.isfinite(a95)) and np.all(a95 > 0)
    # Wb gain <= 1.2 and the 95 % window RMS of a narrow band is sqrt(ln 20)·RMS at most
    assert np.all(a95 <= 1.2 * np.sqrt(np.log(20.0)) * 1.01 * rms)


def test_narrow_band_en12299_matches_its_limit(coach):
    # B·T = 5e-6: the Wb-weighted window RMS is σ_w·sqrt(χ²(2)/2), a_ZP95 = σ_w·sqrt(ln 20)
    band = (20.0 - 1e-6, 20.0)
    r = railride.ride_comfort(coach, 160 / 3.6, band_hz=band)
    f = np.linspace(*band, 257)
    spectra = acceleration_psd(partial_response(coach, f).carbody(160 / 3.6),
                               railride.track_spectrum("ore-b176-high"))
    sigma_w = weighted_rms(f, spectra.acceleration_psd_m2_s4_hz, "wb")
    np.testing.assert_allclose(r.a_zp95_m_s2[0], sigma_w * np.sqrt(np.log(20.0)), rtol=1e-2)


def test_speed_near_zero_is_refused(coach):
    # Refused where the speed enters (the plausible range 1-1200 km/h, issue 10), before any
    # PSD could overflow to NaN; the writers' and the PSD's own finite guards are tested in
    # tests/io/test_files.py and below.
    expected = r"speed = 1e-320 m/s: expected a speed in \[0.2778, 333.3\] m/s"
    with pytest.raises(ParameterError, match=expected):
        railride.ride_comfort(coach, 1e-320, measures=["a_rms"])
    f = np.linspace(0.0, 20.0, 11)
    with pytest.raises(ParameterError, match=expected):
        partial_response(coach, f).carbody(1e-320)


def test_singular_vehicle_is_refused(tmp_path):
    # 1e25 N/m beside 1e-12 N/m: refused as the file is read (plausibility, issue 10); a
    # singular solve reached through the Python API is refused by model/solve.py
    # (tests/model/test_solve.py).
    path = _vehicle_file(tmp_path, "vertical_stiffness = 0.3e6 ", "vertical_stiffness = 1e25 ")
    path.write_text(path.read_text().replace("vertical_stiffness = 1.0e6 ",
                                             "vertical_stiffness = 1e-12 "))
    with pytest.raises(ParameterError, match=r"secondary.vertical_stiffness = 1e\+25 N/m: "
                                             r"expected a value in"):
        railride.load_vehicle(path)


def test_cli_refuses_non_finite_output(tmp_path, capsys):
    out = tmp_path / "frf.csv"
    code, _, err = run(capsys, "frf", "--speed", "1e-320", "-o", out)
    assert code == 2 and "expected 1 to 1200 km/h" in err and err.count("\n") == 1
    assert not out.exists()
    code, stdout, err = run(capsys, "psd", "--speed", "1e-320", "-o", "-")
    assert code == 2 and "expected 1 to 1200 km/h" in err and stdout == ""
    path = _vehicle_file(tmp_path, "vertical_stiffness = 0.3e6 ", "vertical_stiffness = 1e25 ")
    path.write_text(path.read_text().replace("vertical_stiffness = 1.0e6 ",
                                             "vertical_stiffness = 1e-12 "))
    for args in (["modes", path], ["modes", path, "--json"]):
        code, stdout, err = run(capsys, *args)
        assert code == 2, err
        assert "secondary.vertical_stiffness = 1e+25 N/m: expected a value in" in err
        assert stdout == ""


def test_cli_narrow_band_json_is_finite(capsys):
    code, stdout, err = run(capsys, "comfort", "--speed", "160", "--fmin", "19.99",
                            "--fmax", "20", "--json")
    assert code == 0, err
    data = json.loads(stdout)
    for point in data["results"][0]["points"].values():
        assert 0 < point["a_zp95_m_s2"] < 1e-3


def test_track_psd_diverging_at_0_hz_is_written_as_inf(capsys):
    code, stdout, err = run(capsys, "psd", "--speed", "160", "--track", "fra-1", "-o", "-")
    assert code == 0, err
    assert stdout.splitlines()[1] == "0,inf,0,0,0"


_SCRIPT = """
import numpy as np
from railride.comfort import window_quantile as wq
f = np.linspace(0.0, 20.0, 1025)
rng = np.random.default_rng(1)
g = rng.uniform(0.0, 1.0, (60, f.size)) * np.exp(-f / 4.0)
print(repr(wq.window_rms_quantile(f, g, 5.0, 0.95).tolist()))
"""


def test_en12299_independent_of_blas_threads():
    # issue 10: the last digit changed between one and two BLAS threads (the covariance
    # matmul); the engine now sums without BLAS there
    out = []
    for threads in ("1", "2"):
        env = {"OPENBLAS_NUM_THREADS": threads, "OMP_NUM_THREADS": threads,
               "MKL_NUM_THREADS": threads, "PYTHONPATH": str(Path(railride.__file__).parents[1])}
        out.append(subprocess.run([sys.executable, "-c", _SCRIPT], env=env, check=True,
                                  capture_output=True, text=True).stdout)
    assert out[0] == out[1]
