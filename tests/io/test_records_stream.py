"""evaluate_file: header units, unused columns, a UTF-8 BOM, and streaming in blocks.

References: the in-memory evaluation (railride.timedomain.evaluate.evaluate_acceleration)
of the same samples in m s⁻², which the file evaluation must reproduce whatever the unit,
the unused columns, the BOM or the block size; g = 9.80665 m s⁻² (standard gravity).
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from railride.errors import DataFileError
from railride.io import records
from railride.model.vehicle import load_vehicle, preset_text
from railride.timedomain import evaluate

FS = 200.0
G = 9.80665


def signal(duration_s: float, seed: int = 1, rms: float = 0.05) -> np.ndarray:
    rng = np.random.default_rng(seed)
    sos = butter(2, [0.5, 20.0], btype="bandpass", fs=FS, output="sos")
    x = sosfilt(sos, rng.standard_normal(int(round(duration_s * FS))))
    return rms * x / np.std(x) + 9.81                       # gravity in, as measured


def write(tmp_path, header: str, columns: list, name: str = "rec.csv", bom: bool = False,
          fmt: str = "%.17g") -> object:
    path = tmp_path / name
    rows = np.column_stack(columns)
    body = "\n".join(",".join(fmt % v for v in row) for row in rows)
    path.write_text(("\ufeff" if bom else "") + header + "\n" + body + "\n", encoding="utf-8")
    return path


def reference(z: np.ndarray):
    return evaluate.evaluate_acceleration(z, FS)


def assert_same(result, ref, rtol: float = 1e-12):
    for name, value in ref.values.items():
        if value is not None:
            assert result.values[name] == pytest.approx(value, rel=rtol), name


@pytest.fixture(scope="module")
def z():
    return signal(30.0)


def t_of(n: int) -> np.ndarray:
    return np.arange(n) / FS


@pytest.mark.parametrize(("header", "scale"), [
    ("az [m/s^2]", 1.0), ("az [m/s²]", 1.0), ("az (m s^-2)", 1.0), ("az [g]", 1.0 / G),
    ("az [mm/s^2]", 1e3), ("acc_z_m_s2", 1.0), ("acc_z_mm_s2", 1e3), ("az_g", 1.0 / G)])
def test_acceleration_unit_in_the_header_is_converted(tmp_path, z, header, scale):
    path = write(tmp_path, f"time_s,{header}", [t_of(z.size), z * scale])
    rep = records.evaluate_file(path, columns={"az": header})
    # %.17g round-trips the scaled value; the division by the scale costs ≤ 1 ulp
    assert_same(rep.result, reference(z), rtol=1e-12)
    assert rep.record.units[header] == pytest.approx(1.0 / scale, rel=1e-15)


def test_column_named_without_its_unit(tmp_path, z):
    path = write(tmp_path, "time [s],az [g]", [t_of(z.size), z / G])
    rep = records.evaluate_file(path, columns={"az": "az"})
    assert rep.record.time_column == "time [s]"
    assert_same(rep.result, reference(z))


@pytest.mark.parametrize(("header", "scale"), [("t [ms]", 1e3), ("time_ms", 1e3),
                                                ("time [s]", 1.0), ("t [us]", 1e6)])
def test_time_unit_in_the_header_is_converted(tmp_path, z, header, scale):
    path = write(tmp_path, f"{header},az", [t_of(z.size) * scale, z])
    rep = records.evaluate_file(path, columns={"az": "az"})
    assert rep.record.fs_hz == pytest.approx(FS, rel=1e-9)
    assert rep.record.time_column == header
    assert_same(rep.result, reference(z))


@pytest.mark.parametrize(("header", "match"), [
    ("az [m/s]", r"column 'az \[m/s\]': unit = 'm/s': expected an acceleration unit"),
    ("az [N]", r"unit = 'n': expected an acceleration unit: m/s\^2, mm/s\^2, cm/s\^2 or g"),
    ("eta1_m", r"column 'eta1_m': unit = 'm': expected an acceleration unit"),
    ("az [s]", r"'s' is not an acceleration")])
def test_a_unit_that_is_not_an_acceleration_is_refused(tmp_path, z, header, match):
    path = write(tmp_path, f"time_s,{header}", [t_of(z.size), z])
    with pytest.raises(DataFileError, match=match):
        records.evaluate_file(path, columns={"az": header})


def test_a_time_unit_that_is_not_a_time_is_refused(tmp_path, z):
    path = write(tmp_path, "time [m],az", [t_of(z.size), z])
    with pytest.raises(DataFileError, match=r"column 'time \[m\]': unit = 'm': expected a "
                                            "time unit"):
        records.evaluate_file(path, columns={"az": "az"})


def test_an_unused_text_column_is_ignored(tmp_path, z):
    path = tmp_path / "rec.csv"
    lines = ["time_s,station,az,comment"] + [
        f"{t:.17g},KM {k // 100},{v:.17g},ok; fine" if k % 7 else f"{t:.17g},,{v:.17g},"
        for k, (t, v) in enumerate(zip(t_of(z.size), z, strict=True))]
    path.write_text("\n".join(lines) + "\n")
    rep = records.evaluate_file(path, columns={"az": "az"})
    assert_same(rep.result, reference(z))


def test_a_selected_text_column_is_refused_naming_line_and_column(tmp_path, z):
    path = tmp_path / "rec.csv"
    lines = ["time_s,az,note"] + [f"{t:.17g},{v:.17g},x" for t, v in zip(t_of(z.size), z,
                                                                          strict=True)]
    lines[1234] = lines[1234].replace(lines[1234].split(",")[1], "n/a")
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DataFileError, match=r"line 1235, column 'az': 'n/a' is not a number"):
        records.evaluate_file(path, columns={"az": "az"})
    with pytest.raises(DataFileError, match=r"line 2, column 'note': 'x' is not a number"):
        records.evaluate_file(path, columns={"az": "note"})


def test_a_records_csv_with_a_bom(tmp_path, z):
    path = write(tmp_path, "time_s,az", [t_of(z.size), z], bom=True)
    rep = records.evaluate_file(path, columns={"az": "az"})
    assert rep.record.time_column == "time_s"
    assert_same(rep.result, reference(z))
    assert records.read_acceleration_csv(path).names == ("time_s", "az")


def test_a_vehicle_file_with_a_bom(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("\ufeff" + preset_text("coach"), encoding="utf-8")
    plain = tmp_path / "plain.toml"
    plain.write_text(preset_text("coach"), encoding="utf-8")
    assert load_vehicle(path) == load_vehicle(plain)


@pytest.mark.parametrize(("chunk_bytes", "duration_s"), [(64, 12.0), (4096, 180.0),
                                                        (65536, 180.0)])
def test_streaming_in_small_blocks_equals_the_in_memory_evaluation(tmp_path, monkeypatch,
                                                                   chunk_bytes, duration_s):
    # 64 bytes: about one line per block (every block boundary case); three minutes else
    z3 = signal(duration_s, seed=3)
    x3 = signal(duration_s, seed=4, rms=0.03) - 9.81
    y3 = signal(duration_s, seed=5, rms=0.04) - 9.81
    path = write(tmp_path, "time_s,ax,ay,az,text_unused", [t_of(z3.size), x3, y3, z3,
                                                           np.zeros(z3.size)])
    path.write_text(path.read_text().replace(",0\n", ",n/a\n"))
    monkeypatch.setattr(records, "CHUNK_BYTES", chunk_bytes)
    rep = records.evaluate_file(path, columns={"az": "az", "ax": "ax", "ay": "ay"})
    ref = evaluate.evaluate_acceleration(z3, FS, ax=x3, ay=y3)
    assert_same(rep.result, ref, rtol=1e-12)
    np.testing.assert_allclose(rep.result.window_rms_z_m_s2, ref.window_rms_z_m_s2,
                               rtol=1e-12)
    assert rep.record.n_samples == z3.size


def test_streamed_memory_does_not_grow_with_the_record(tmp_path, monkeypatch):
    monkeypatch.setattr(records, "CHUNK_BYTES", 1 << 16)
    peaks = []
    for minutes in (1.0, 4.0):
        z4 = signal(60.0 * minutes, seed=6)
        path = write(tmp_path, "time_s,az", [t_of(z4.size), z4], name=f"r{minutes:g}.csv")
        records.evaluate_file(path, columns={"az": "az"})        # warm the filter design
        tracemalloc.start()
        records.evaluate_file(path, columns={"az": "az"})
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    # a 4× longer file: the peak grows only by the window list (8 bytes per 5 s)
    assert peaks[1] < 1.25 * peaks[0]
    assert peaks[1] < 3 * 2**20


def test_an_absurd_acceleration_is_refused_naming_line_and_column(tmp_path, z):
    values = z.copy()
    values[99] = 1e300                               # its square would overflow
    path = write(tmp_path, "time_s,az", [t_of(z.size), values])
    with pytest.raises(DataFileError, match=r"line 101, column 'az' = 1e\+300 m/s\^2: "
                                            r"expected an acceleration within"):
        records.evaluate_file(path, columns={"az": "az"})
