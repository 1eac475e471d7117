"""Results export themselves: to_table columns and a CSV round trip (issue 8, item 4)."""

import csv

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.comfort import registry
from railride.errors import ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import LEGACY_COLUMNS, parameter_sweep
from railride.track.registry import track_spectrum

# write_csv prints %.12g: a relative rounding error of at most 5e-12
CSV_RTOL = 1e-11


def read_csv(path):
    with open(path, newline="") as handle:
        header = next(csv.reader(handle))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def assert_round_trip(table, path):
    header, data = read_csv(path)
    assert header == list(table)
    for k, name in enumerate(header):
        assert_allclose(data[:, k], table[name], rtol=CSV_RTOL, atol=0, err_msg=name,
                        equal_nan=True)


def test_ride_comfort_table_and_csv(coach, tmp_path):
    speeds = np.array([100.0, 160.0]) / 3.6
    r = ride_comfort(coach, speeds, x_m=[5.0])
    table = r.to_table()
    names = [m.name for m in registry.ride_measures()]
    assert list(table) == ["speed_kmh", "point_x_m", *names]
    assert all(v.shape == (2 * 4,) for v in table.values())
    # speed-major, then point: row 5 is the second speed at the second point
    assert table["speed_kmh"][5] == pytest.approx(160.0)
    assert table["point_x_m"][5] == r.x_m[1]
    assert table["n_mvz"][5] == r.n_mvz[1, 1]
    legacy = r.to_table(legacy_names=True)
    assert "n_mv_en12299" in legacy and "n_mvz" not in legacy
    assert_allclose(legacy["n_mv"], table["n_mv_eq72"], rtol=0)
    r.to_csv(tmp_path / "ride.csv")
    assert_round_trip(table, tmp_path / "ride.csv")
    with pytest.raises(ParameterError, match="refusing to overwrite"):
        r.to_csv(tmp_path / "ride.csv")


def test_ride_comfort_value_and_aliases(coach):
    r = ride_comfort(coach, 30.0, measures=["a_rms", "n_mv"])
    assert np.array_equal(r.value("n_mv"), r.n_mv_eq72)
    assert np.array_equal(r.value("n_mv_en12299"), r.n_mvz, equal_nan=True)
    assert np.array_equal(r.a_w_rms_m_s2, r.a_wb_rms_m_s2)
    assert np.all(np.isnan(r.n_mvz)) and np.all(np.isnan(r.n_mv_en12299))
    with pytest.raises(ParameterError, match="not computed by ride_comfort"):
        r.value("n_mv_xyz")


def test_sweep_table_and_csv(coach, tmp_path):
    sweep = parameter_sweep(coach, "secondary__vertical_damping", [10e3, 30e3],
                            np.array([100.0, 200.0]) / 3.6, measures=["a_rms", "n_mv"])
    table = sweep.to_table()
    first = list(table)[:3]
    assert first == ["secondary.vertical_damping [N*s/m]", "speed_kmh", "point_x_m"]
    assert list(table)[3:] == [m.name for m in registry.ride_measures()]
    assert_allclose(table["n_mv_eq72"], sweep.stack("n_mv").ravel(), rtol=0)
    assert_allclose(table["secondary.vertical_damping [N*s/m]"][:6], 10e3, rtol=0)
    legacy = sweep.to_table(legacy_names=True)
    assert list(legacy)[3:] == list(LEGACY_COLUMNS)
    sweep.to_csv(tmp_path / "sweep.csv")
    assert_round_trip(table, tmp_path / "sweep.csv")


def test_response_psd_table_and_csv(coach, tmp_path):
    f = np.linspace(0.0, 20.0, 101)
    spectra = acceleration_psd(partial_response(coach, f).carbody(120 / 3.6),
                               track_spectrum("ore-b176-high"))
    table = spectra.to_table()
    assert list(table) == ["frequency_hz", "track_psd_m2_per_hz", "centre_acc_psd_m2_s4_per_hz",
                           "bogie1_acc_psd_m2_s4_per_hz", "bogie2_acc_psd_m2_s4_per_hz"]
    assert_allclose(table["bogie1_acc_psd_m2_s4_per_hz"], spectra.acceleration_psd_m2_s4_hz[1],
                    rtol=0)
    spectra.to_csv(tmp_path / "psd.csv")
    assert_round_trip(table, tmp_path / "psd.csv")
    several = acceleration_psd(partial_response(coach, f).carbody(np.array([30.0, 40.0])),
                               track_spectrum("ore-b176-high"))
    with pytest.raises(ParameterError, match="expected a single speed"):
        several.to_table()
