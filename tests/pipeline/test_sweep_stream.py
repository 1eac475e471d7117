"""The streamed sweep (write_sweep): same table as ParameterSweep, memory bounded."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import AccuracyWarning, ParameterError
from railride.model.vehicle import Vehicle
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import (
    parameter_sweep,
    sweep_results,
    write_sweep,
    write_sweep_csv,
)

SRC = str(Path(__file__).resolve().parents[2] / "src")
RMS = ("a_rms", "n_mv", "wz", "a_w_iso2631")


def test_streamed_text_is_the_parameter_sweep_csv(coach: Vehicle, tmp_path: Path) -> None:
    speeds = np.array([80.0, 160.0, 230.0]) / 3.6
    values = [250e3, 350e3]
    # the EN 12299 estimate left out (time): its columns are written as "nan" both ways
    whole = parameter_sweep(coach, "secondary__vertical_stiffness", values, speeds,
                            measures=RMS)
    whole.to_csv(tmp_path / "whole.csv", legacy_names=True)
    written = write_sweep_csv(tmp_path / "streamed.csv", coach,
                              "secondary__vertical_stiffness", values, speeds,
                              legacy_names=True, measures=RMS)
    assert ((tmp_path / "streamed.csv").read_bytes()
            == (tmp_path / "whole.csv").read_bytes())
    assert written.rows == 2 * 3 * 3
    assert_allclose(written.x_m, whole.results[0].x_m, rtol=0)
    # canonical names too, to a stream
    buffer = io.StringIO()
    write_sweep(buffer, coach, "secondary__vertical_stiffness", values, speeds, measures=RMS)
    whole.to_csv(tmp_path / "canonical.csv")
    assert buffer.getvalue() == (tmp_path / "canonical.csv").read_text(encoding="utf-8")


def test_speed_chunks_change_round_off_only(coach: Vehicle) -> None:
    speeds = np.linspace(40.0, 300.0, 7) / 3.6
    (_, one), = sweep_results(coach, "secondary__vertical_damping", [12e3], speeds,
                              measures=RMS)
    (_, chunked), = sweep_results(coach, "secondary__vertical_damping", [12e3], speeds,
                                  speed_chunk=3, measures=RMS)
    assert_allclose(chunked.speed_m_s, speeds, rtol=0)
    for name in ("a_rms_m_s2", "n_mv_eq72", "wz", "a_w_iso2631_m_s2"):
        assert_allclose(chunked.values[name], one.values[name], rtol=1e-12, err_msg=name)
    assert np.array_equal(chunked.n_frequencies, one.n_frequencies)


def test_chunks_give_one_track_warning_for_all_speeds(coach: Vehicle) -> None:
    speeds = np.array([20.0, 60.0, 100.0, 250.0]) / 3.6  # fra-1 ends at 4.12 rad/m
    with warnings.catch_warnings(record=True) as one_call:
        warnings.simplefilter("always")
        ride_comfort(coach, speeds, track="fra-1", measures=["a_rms"])
    with warnings.catch_warnings(record=True) as chunks:
        warnings.simplefilter("always")
        list(sweep_results(coach, "secondary__vertical_damping", [12e3], speeds,
                           speed_chunk=2, track="fra-1", measures=["a_rms"]))
    expected = [str(w.message) for w in one_call if w.category is AccuracyWarning]
    assert len(expected) == 1
    assert [str(w.message) for w in chunks if w.category is AccuracyWarning] == expected


def test_a_failure_leaves_no_file(coach: Vehicle, tmp_path: Path) -> None:
    out = tmp_path / "s.csv"
    out.write_text("mine\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="exists"):
        write_sweep_csv(out, coach, "secondary__vertical_damping", [12e3], [30.0])
    assert out.read_text(encoding="utf-8") == "mine\n"
    with pytest.raises(ParameterError, match="speed_chunk"):
        write_sweep_csv(tmp_path / "t.csv", coach, "secondary__vertical_damping", [12e3],
                        [30.0], speed_chunk=0)
    with pytest.raises(ParameterError, match=r"secondary\.vertical_damping = -1\.0"):
        write_sweep_csv(tmp_path / "t.csv", coach, "secondary__vertical_damping", [1e4, -1.0],
                        [30.0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]  # no file, no .part


_PEAK = """
import io, sys
import numpy as np
from railride.model.vehicle import preset
from railride.pipeline.sweep import write_sweep

class Sink(io.TextIOBase):
    def write(self, text):
        return len(text)

def peak_mb():
    # VmHWM, the peak of this process's own memory: ru_maxrss would also count the
    # parent's at fork (kept across exec), i.e. the test runner's
    with open("/proc/self/status") as status:
        line = next(x for x in status if x.startswith("VmHWM:"))
    return float(line.split()[1]) / 1024

def sweep(n_values, repeats):
    # each chunk of 100 speeds spans 20-350 km/h, so every chunk needs the same grids
    speeds = np.tile(np.linspace(20.0, 350.0, 100), repeats) / 3.6
    write_sweep(Sink(), preset(), "secondary__vertical_stiffness",
                np.linspace(2e5, 4e5, n_values), speeds, measures=["a_rms"])

sweep(1, 1)  # imports, first-call allocations: one chunk
small = peak_mb()
sweep(int(sys.argv[1]), int(sys.argv[2]))
print(small, peak_mb())
"""


def _peaks_mb(script: str, n_values: int, repeats: int, cwd: Path) -> tuple[float, float]:
    """Run a peak script in a fresh interpreter: its peaks after one chunk and after all [MB]."""
    if sys.platform != "linux":
        pytest.skip("reads VmHWM from /proc/self/status (Linux)")
    env = {**os.environ, "PYTHONPATH": SRC}
    run = subprocess.run([sys.executable, "-c", textwrap.dedent(script), str(n_values),
                          str(repeats)], capture_output=True, text=True, env=env, cwd=cwd,
                         timeout=300, check=True)
    small, large = (float(x) for x in run.stdout.split())
    return small, large


def test_peak_memory_does_not_grow_with_speeds_or_values(tmp_path: Path) -> None:
    # 2 values x 500 speeds after 1 value x 100: in one ride_comfort call per value the peak
    # rises by about 100 MB (measured: 0.2 MB per speed for a_rms); in chunks of
    # SPEED_CHUNK speeds by under 1 MB (measured 0.6 MB), whatever the values and speeds.
    # The 300 MB bound for large sweeps with every measure is measured by
    # benchmarks/bench_startup_sweep.py --memory (minutes, too long for a test).
    small, large = _peaks_mb(_PEAK, 2, 5, tmp_path)
    assert large - small < 20.0, (small, large)
    assert large < 300.0, (small, large)


_PEAK_SHARED = _PEAK.replace('measures=["a_rms"]', "").replace(
    "def sweep(n_values, repeats):",
    "from railride.cli.common import reuse_freed_memory\n"
    "reuse_freed_memory()  # as the railride sweep command\n\n"
    "def sweep(n_values, repeats):").replace("sweep(1, 1)  # imports", "sweep(12, 1)  # imports")


def test_the_shared_en12299_sweep_keeps_its_memory_bounded_too(tmp_path: Path) -> None:
    # every measure, 12 values: the EN 12299 estimate sampled across the values, two
    # values' passes at a time on two threads; 12 x 400 speeds after 12 x 100. Measured:
    # the peak grows by 8-30 MB in chunks of SPEED_CHUNK speeds (the heap's fragmentation;
    # 30 under CI's load) and by 83-117 MB with all speeds in one pass per value (to 296-329
    # MB); 12 x 2000 speeds peaked at 404 MB before the chunks and glibc's single arena,
    # 254-261 MB since
    small, large = _peaks_mb(_PEAK_SHARED, 12, 4, tmp_path)
    assert large - small < 60.0, (small, large)
    assert large < 300.0, (small, large)
