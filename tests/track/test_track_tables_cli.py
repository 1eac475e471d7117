"""Every command runs on a CSV track with its default options (issue 10).

The table is eq. 62 of Dumitriu (2015), high-quality track, sampled one-sided per rad/m
at 200 log-spaced nodes over 0.02-6 rad/m (tests/track/test_track_tables.py). Reference:
the closed-form spectrum "ore-b176-high" over the same band. The log-log interpolant's
error on S is <= 1.1e-4 (h = ln 300/199, curvature of ln S <= 2), so <= 0.6e-4 on an RMS,
plus the two integrations' rtol 1e-4 each: 2.6e-4.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.track.registry import track_spectrum
from track.test_track_tables import TABLE_BAND_RAD_M, ore_paper, write_table

RMS_RTOL = 2.6e-4


@pytest.fixture(scope="module")
def table(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_table(tmp_path_factory.mktemp("track") / "ore.csv", "one-sided")


def run(capsys: pytest.CaptureFixture[str], *args: object) -> tuple[int, str, str]:
    """Run the CLI; warnings go into the returned stderr text, whether the CLI prints them
    itself (``railride: warning: ...``) or leaves them to Python."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err + "".join(f"\n{w.message}" for w in caught)


def same_band_reference(speed_m_s: float) -> object:
    """ORE B176 over the table's band at this speed: f from V * 0.02 / (2 pi) up."""
    return ride_comfort(preset(), speed_m_s, track="ore-b176-high",
                        band_hz=(speed_m_s * TABLE_BAND_RAD_M[0] / (2 * math.pi), 20.0))


def test_comfort_defaults(capsys: pytest.CaptureFixture[str], table: Path) -> None:
    code, out, _ = run(capsys, "comfort", "--speed", "80,300", "--track", table, "--json")
    assert code == 0
    data = json.loads(out)
    for row in data["results"]:
        ref = same_band_reference(row["speed_kmh"] / 3.6)
        for j, point in enumerate(row["points"].values()):
            for key in ("a_rms_m_s2", "n_mv", "n_mv_en12299", "wz", "a_w_iso2631_m_s2"):
                assert_allclose(point[key], getattr(ref, key)[0, j], rtol=RMS_RTOL)


def test_comfort_warns_of_the_band_above_the_table(table: Path) -> None:
    # 20 km/h: 6 rad/m is 5.31 Hz; the band 0-20 Hz reaches past the table.
    with pytest.warns(match=r"the part above 5\.31 Hz at 20 km/h lies outside the table, "
                            r"where the spectrum is taken as zero"):
        ride_comfort(preset(), 20 / 3.6, track=track_spectrum(table))


def test_psd_defaults(capsys: pytest.CaptureFixture[str], table: Path, tmp_path: Path) -> None:
    out = tmp_path / "psd.csv"
    assert run(capsys, "psd", "--speed", "160", "--track", table, "-o", out)[0] == 0
    data = np.genfromtxt(out, delimiter=",", names=True)
    v = 160 / 3.6
    f = data["frequency_hz"]
    omega = 2 * np.pi * f / v
    inside = (omega >= TABLE_BAND_RAD_M[0]) & (omega <= TABLE_BAND_RAD_M[1])
    # One-sided per Hz: 2 S(2 pi f / V) / V inside the table, 0 outside (the first rows).
    expected = np.where(inside, 2 * ore_paper(omega) / v, 0.0)
    assert not inside[0] and inside[-1]
    assert_allclose(data["track_psd_m2_per_hz"], expected, rtol=1.1e-4, atol=0)
    named = acceleration_psd(partial_response(preset(), f).carbody(v),
                             track_spectrum("ore-b176-high"))
    assert_allclose(data["centre_acc_psd_m2_s4_per_hz"],
                    np.where(inside, named.acceleration_psd_m2_s4_hz[0], 0.0), rtol=1.1e-4)


def test_sweep_defaults(capsys: pytest.CaptureFixture[str], table: Path, tmp_path: Path) -> None:
    out = tmp_path / "sweep.csv"
    mass = preset().carbody.mass  # the preset's own value: the sweep is the comfort run
    code, _, _ = run(capsys, "sweep", "--parameter", "carbody.mass", "--values", f"{mass!r}",
                     "--speed", "160", "--track", table, "-o", out)
    assert code == 0
    data = np.genfromtxt(out, delimiter=",", names=True)
    library = ride_comfort(preset(), 160 / 3.6, track=track_spectrum(table))
    assert_allclose(data["n_mv"], library.n_mv[0], rtol=1e-10)  # CSV written to 12 digits
    assert_allclose(data["n_mv"], same_band_reference(160 / 3.6).n_mv[0], rtol=RMS_RTOL)


def test_simulate_defaults(capsys: pytest.CaptureFixture[str], table: Path,
                           tmp_path: Path) -> None:
    runs = {}
    for name, track in (("table", table), ("named", "ore-b176-high")):
        out = tmp_path / f"{name}.csv"
        code, _, err = run(capsys, "simulate", "--speed", "160", "--duration", "20",
                           "--seed", "1", "--track", track, "-o", out)
        assert code == 0
        assert ("6.001..6.283 rad/m outside it, where the spectrum is taken as zero" in err) \
            == (name == "table")
        runs[name] = np.genfromtxt(out, delimiter=",", names=True)
    # Same seed and band: the same components; the amplitudes differ by the interpolant
    # (<= 1.1e-4 on each bin's variance) and by the bins above 6 rad/m (lambda < 1.05 m),
    # which the table leaves at zero.
    for column in ("eta1_m", "centre_acc_m_s2", "bogie1_acc_m_s2"):
        rms = {k: math.sqrt(float(np.mean(r[column] ** 2))) for k, r in runs.items()}
        assert_allclose(rms["table"], rms["named"], rtol=RMS_RTOL)


def test_report_defaults(capsys: pytest.CaptureFixture[str], table: Path,
                         tmp_path: Path) -> None:
    out = tmp_path / "report"
    code, _, err = run(capsys, "report", "--speeds", "20,200", "--response-speeds", "160",
                       "--track", table, "-o", out)
    assert code == 0 and "lies outside the table" in err
    html = (out / "index.html").read_text(encoding="utf-8")
    # The report states what the table leaves out (at 20 km/h, above 5.31 Hz).
    assert "the part above 5.31 Hz at 20 km/h lies outside the table" in html

