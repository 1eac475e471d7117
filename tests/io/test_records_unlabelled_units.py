"""A record column read in m/s² for want of a unit, whose RMS no carbody has, is refused.

Reference: the same samples evaluated in memory (railride.timedomain.evaluate
.evaluate_acceleration) in m/s², scaled by the unit the header states.
"""

from __future__ import annotations

import numpy as np
import pytest

from railride.errors import DataFileError
from railride.io.record_units import UNLABELLED_MAX_RMS_M_S2
from railride.io.records import evaluate_file
from railride.timedomain.evaluate import evaluate_acceleration

FS = 200.0


def _record(tmp_path, name, values, header):
    t = np.arange(values.size) / FS
    path = tmp_path / name
    np.savetxt(path, np.column_stack([t, values]), delimiter=",", header=f"time_s,{header}",
               comments="", fmt="%.17g")
    return path


@pytest.fixture(scope="module")
def vibration_mm_s2():
    """60 s of a 0.3 m/s² RMS vibration, written in mm/s²."""
    return 300.0 * np.random.default_rng(0).standard_normal(int(60 * FS))


def test_an_unlabelled_column_in_mm_s2_is_refused(tmp_path, vibration_mm_s2):
    path = _record(tmp_path, "mm.csv", vibration_mm_s2, "az")
    with pytest.raises(DataFileError, match=r"mm\.csv: column 'az': RMS = 29\d\.\d+ m/s\^2: "
                       r"expected at most 9\.80665 m/s\^2 \(1 g\) for a column read in m/s\^2 "
                       r"because its header names no unit; 30\.\d g RMS is beyond any "
                       r"carbody's ride: a record in mm/s\^2 or cm/s\^2\? Name the unit in the "
                       r"header, e\.g\. 'az \[mm/s\^2\]'"):
        evaluate_file(path, columns={"az": "az"})


def test_the_stated_unit_is_read_as_stated(tmp_path, vibration_mm_s2):
    reference = evaluate_acceleration(vibration_mm_s2 / 1000.0, FS).values
    labelled = evaluate_file(_record(tmp_path, "mm_lab.csv", vibration_mm_s2, "az [mm/s^2]"),
                             columns={"az": "az"}).result.values
    assert labelled["n_mvz"] == pytest.approx(reference["n_mvz"], rel=1e-12)
    # "m/s^2" written out: the user says so, the numbers are taken as they are
    stated = evaluate_file(_record(tmp_path, "m.csv", vibration_mm_s2, "az [m/s^2]"),
                           columns={"az": "az"})
    assert stated.result.values["a_rms_m_s2"] == pytest.approx(
        evaluate_acceleration(vibration_mm_s2, FS).values["a_rms_m_s2"], rel=1e-12)


def test_gravity_and_an_ordinary_ride_pass_unlabelled(tmp_path, vibration_mm_s2):
    # the RMS is about the mean: gravity (or a sensor bias) does not count
    ride = 9.81 + vibration_mm_s2 / 1000.0
    got = evaluate_file(_record(tmp_path, "g.csv", ride, "az"), columns={"az": "az"}).result.values
    assert got["n_mvz"] == pytest.approx(
        evaluate_acceleration(vibration_mm_s2 / 1000.0, FS).values["n_mvz"], rel=1e-9)
    # just below 1 g RMS still passes (the bound is the documented constant)
    near = vibration_mm_s2 / np.std(vibration_mm_s2) * 0.99 * UNLABELLED_MAX_RMS_M_S2
    near_path = _record(tmp_path, "near.csv", near, "az")
    assert evaluate_file(near_path, columns={"az": "az"}).result.values["a_rms_m_s2"] > 0
