"""Reading acceleration CSV files (railride.io.records) and the accuracy of the weighting.

Independent references: sinusoids of known amplitude, whose weighted RMS must be
A/√2·|W_analog(f)| (the analog weighting of railride.comfort.weighting, itself tested against the
standards' tables) within the error bounds below (reported in docs/accuracy.md, section 4);
hand-written files
with one defect each, whose error messages must name file, line, column and value.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.comfort import digital_weighting as dw
from railride.comfort import registry
from railride.comfort import weighting as wt
from railride.errors import DataFileError, ParameterError
from railride.io import records as measured
from railride.timedomain import evaluate


def write(tmp_path, text: str, name: str = "rec.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def sine_file(tmp_path, fs: float, duration: float, amp: float = 0.3, f0: float = 2.0,
              header: str = "time_s,acc_z", with_time: bool = True):
    t = np.arange(int(round(duration * fs))) / fs
    a = amp * np.sin(2 * np.pi * f0 * t)
    lines = [header] + [(f"{ti:.9g},{ai:.12g}" if with_time else f"{ai:.12g}")
                        for ti, ai in zip(t, a, strict=True)]
    return write(tmp_path, "\n".join(lines) + "\n")


# ----------------------------------------------------------------------------- accuracy
# End-to-end error bounds [dB], max over 0.5 Hz .. min(80 Hz, 0.4 fs), as measured with this
# test when the oversampled weighting was introduced; this test is their specification and
# docs/accuracy.md (section 4) reports them. + 0.005 dB for their printed precision.
DOCUMENTED_DB = {("wb", 100): 0.085, ("wb", 200): 0.096, ("wb", 500): 0.106,
                 ("wd", 100): 0.102, ("wd", 200): 0.104, ("wd", 500): 0.114,
                 ("wk", 100): 0.091, ("wk", 200): 0.098, ("wk", 500): 0.109}
# frequencies with a whole number of cycles per 5 s window (exact window RMS), 0.6-80 Hz
FREQS = (0.6, 1.0, 2.0, 5.0, 10.0, 16.0, 20.0, 40.0, 80.0)


@pytest.mark.parametrize("fs", [100.0, 200.0, 500.0])
@pytest.mark.parametrize("name", ["wb", "wd", "wk"])
def test_sine_through_weighting_matches_analog(name, fs):
    amp = 0.7
    t = np.arange(int(20 * fs)) / fs
    freqs = [f for f in FREQS if f <= 0.4 * fs]
    m = evaluate.oversampling_factor(fs)
    n = m * int(5 * fs)
    tol_db = DOCUMENTED_DB[(name, int(fs))] + 0.005
    for f0 in freqs:
        y = evaluate.weight_signal(amp * np.sin(2 * np.pi * f0 * t), fs, name)
        rms = np.sqrt(np.mean(y[n:-n] ** 2))          # skip the filter's start-up window
        analog = amp / np.sqrt(2) * abs(wt.weighting_response(name, [f0])[0])
        assert_allclose(rms, analog, rtol=10 ** (tol_db / 20) - 1)
        # the end-to-end response used for the error table is the one applied (the
        # interior of a record is a steady state: 1e-4 covers window edges)
        eff = amp / np.sqrt(2) * abs(evaluate.effective_weighting_response(name, fs, [f0])[0])
        assert_allclose(rms, eff, rtol=1e-4)


def test_old_path_was_worse_at_200hz():
    # the brief's premise: without oversampling Wb at 200 Hz is ~2 dB off at 20 Hz; the
    # sine test above would have failed on it
    f = np.array([20.0])
    direct = abs(dw.digital_weighting("wb", 200.0).response(f)[0]
                 / wt.weighting_response("wb", f)[0])
    assert abs(20 * np.log10(direct)) > 1.0


def test_sine_file_through_evaluate_file(tmp_path):
    fs, amp, f0 = 200.0, 0.3, 2.0
    path = sine_file(tmp_path, fs, 60.0, amp, f0)
    rep = measured.evaluate_file(path, columns={"az": "acc_z"})
    assert_allclose(rep.record.fs_hz, fs, rtol=1e-9)
    wb = abs(wt.weighting_response("wb", [f0])[0])
    # 0.064 dB measured over 0.5-20 Hz at 200 Hz (docs/accuracy.md, section 4) -> rtol 0.75 %
    assert_allclose(rep.result.a_zp95_m_s2, amp / np.sqrt(2) * wb, rtol=7.5e-3)
    assert_allclose(rep.result.n_mvz, 6 * rep.result.a_zp95_m_s2, rtol=1e-15)
    d = rep.as_dict()
    assert {"n_mvz", "n_mv", "a_zp95_m_s2", "wz", "a_w_m_s2", "file"} <= d.keys()


def test_index_only_file_needs_fs(tmp_path):
    path = sine_file(tmp_path, 100.0, 10.0, header="acc", with_time=False)
    with pytest.raises(DataFileError, match=r"rec.csv: no time column .* expected a time "
                                            r"column in seconds or the sampling rate"):
        measured.read_acceleration_csv(path)
    rec = measured.read_acceleration_csv(path, fs_hz=100.0)
    assert rec.fs_hz == 100.0 and rec.time_column is None and rec.n_samples == 1000


def test_time_header_prefix_semicolon_and_comments(tmp_path):
    text = "# logger 7\nTime [s];az\n0.00;1\n0.01;2\n\n# gap-free\n0.02;3\n"
    rec = measured.read_acceleration_csv(write(tmp_path, text))
    assert rec.time_column == "Time [s]" and rec.names == ("Time [s]", "az")
    assert_allclose(rec.fs_hz, 100.0, rtol=1e-12)
    assert_allclose(rec.column("az"), [1.0, 2.0, 3.0], rtol=0)


# ----------------------------------------------------------------------------- bad files
GOOD = "time_s,az\n0.0,1\n0.01,2\n0.02,3\n0.03,4\n"


@pytest.mark.parametrize(("text", "pattern"), [
    ("time_s,az\n0.0,1\n0.01,abc\n0.02,3\n",
     r"rec.csv: line 3, column 'az': 'abc' is not a number; expected a finite number"),
    ("time_s,az\n0.0,1\n0.01,nan\n0.02,3\n",
     r"rec.csv: line 3, column 'az': 'nan'; expected a finite number \(no NaN or inf\)"),
    ("time_s,az\n0.0,1\n0.02,2\n0.01,3\n",
     r"line 4, column 'time_s': time 0.01 s after 0.02 s; expected strictly increasing"),
    ("time_s,az\n0.0,1\n0.01,2\n0.03,3\n0.04,4\n0.05,5\n",
     r"line 4, column 'time_s': time 0.03 s is 0.4 steps off the uniform grid"),
    ("time_s,az\n0.0,1\n0.01\n",
     r"rec.csv: line 3: 1 fields; expected 2 as in the header"),
    ("", r"rec.csv: empty; expected a header line"),
    ("time_s,az\n", r"rec.csv: header only, no data lines"),
    ("0.0,1\n0.01,2\n", r"header cell '0.0' is a number; expected a header line"),
    ("time_s,az,az\n0,1,1\n", r"repeated column name\(s\) 'az'"),
])
def test_bad_file_messages(tmp_path, text, pattern):
    with pytest.raises(DataFileError, match=pattern):
        measured.read_acceleration_csv(write(tmp_path, text))


def test_missing_file(tmp_path):
    with pytest.raises(DataFileError, match=r"nothere.csv: file not found"):
        measured.read_acceleration_csv(tmp_path / "nothere.csv")


def test_fs_disagreeing_with_time_column(tmp_path):
    with pytest.raises(DataFileError, match=r"fs_hz = 200 Hz but column 'time_s' gives 100 Hz"):
        measured.read_acceleration_csv(write(tmp_path, GOOD), fs_hz=200.0)
    assert measured.read_acceleration_csv(write(tmp_path, GOOD), fs_hz=100.0).fs_hz == 100.0


def test_missing_named_column(tmp_path):
    path = sine_file(tmp_path, 200.0, 6.0)
    with pytest.raises(DataFileError, match=r"no column 'acc_y'; expected one of 'time_s', "
                                            r"'acc_z'"):
        measured.evaluate_file(path, columns={"az": "acc_z", "ax": "acc_z", "ay": "acc_y"})


def test_non_simulation_file_needs_az(tmp_path):
    path = sine_file(tmp_path, 200.0, 6.0)
    with pytest.raises(DataFileError, match=r"not a 'railride simulate' output .* expected "
                                            r"--column az=NAME with NAME one of 'acc_z'"):
        measured.evaluate_file(path)


def test_bad_column_keys(tmp_path):
    path = sine_file(tmp_path, 200.0, 6.0)
    with pytest.raises(ParameterError, match=r"column key 'aw': expected one of 'az', 'ax', 'ay'"):
        measured.evaluate_file(path, columns={"aw": "acc_z"})
    with pytest.raises(ParameterError, match=r"give both 'ax' and 'ay'"):
        measured.evaluate_file(path, columns={"az": "acc_z", "ax": "acc_z"})
    with pytest.raises(DataFileError, match=r"--column az=time_s is the time column"):
        measured.evaluate_file(path, columns={"az": "time_s"})


def test_too_short_and_too_slow(tmp_path):
    path = sine_file(tmp_path, 200.0, 4.0)
    with pytest.raises(DataFileError, match=r"800 samples \(4 s at 200 Hz\); expected at least "
                                            r"one 5 s window = 1000 samples"):
        measured.evaluate_file(path, columns={"az": "acc_z"})
    path = sine_file(tmp_path, 50.0, 20.0)
    with pytest.raises(DataFileError, match=r"sampling rate 50 Hz \(from column 'time_s'\) is "
                                            r"too low .* expected fs >= 100 Hz"):
        measured.evaluate_file(path, columns={"az": "acc_z"})


def test_file_evaluation_table_and_csv(tmp_path):
    fs = 200.0
    t = np.arange(int(12 * fs)) / fs
    path = tmp_path / "rec.csv"
    np.savetxt(path, np.column_stack([t, 0.2 * np.sin(2 * np.pi * 1.5 * t)]), delimiter=",",
               header="time_s,acc", comments="")
    ev = measured.evaluate_file(path, columns={"az": "acc"})
    table = ev.to_table()
    assert list(table)[:len(registry.MEASURES)] == [m.name for m in registry.MEASURES]
    assert np.isnan(table["n_mv_xyz"][0]) and table["n_mvz"][0] == ev.result.n_mvz
    assert table["a_w_iso2631_m_s2"][0] == ev.result.a_w_m_s2
    ev.to_csv(tmp_path / "out.csv")
    with open(tmp_path / "out.csv", newline="") as handle:
        header = next(csv.reader(handle))
    data = np.loadtxt(tmp_path / "out.csv", delimiter=",", skiprows=1, ndmin=2)
    assert header == list(table)
    # %.12g: relative rounding at most 5e-12
    assert_allclose(data[0], [v[0] for v in table.values()], rtol=1e-11, equal_nan=True)
    data = ev.as_dict()
    assert data["n_mv"] is None and data["n_mv_xyz"] is None
    assert data["a_w_m_s2"] == data["a_w_iso2631_m_s2"]
