"""Tests of the fast simulate path (issue 11 item 5): what it imports, its writers, its parts.

References: scipy.linalg.expm of the augmented 5×5 matrix (the φ-functions' definition as
the exponential of [[μ, 1, 0…], [0, 0, 1…], …]) and scipy.signal.lfilter (the first-order
recursion), both independent implementations; pandas and pyarrow read the files back;
the start-up test inspects sys.modules of a real ``railride simulate`` subprocess.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.linalg import expm
from scipy.signal import lfilter

from railride import __version__
from railride.cli import main
from railride.errors import ParameterError
from railride.io.files import format_record_rows
from railride.io.records import read_acceleration_csv
from railride.model.vehicle import preset
from railride.timedomain.integrator import first_order_recursion, phi_functions
from railride.timedomain.random_track import simulate_on_track

SRC = Path(__file__).resolve().parents[2] / "src"

HEAVY = ("scipy", "pint", "matplotlib", "pandas", "tqdm", "railride.comfort.measures",
         "railride.report", "railride.timedomain.evaluate", "dask")
"""Modules ``railride simulate`` must not import (start-up time, issue 11 item 5)."""


@pytest.fixture(scope="module")
def result():
    return simulate_on_track(preset(), "ore-b176-high", 40.0, duration_s=6.0, seed=2,
                             run_in_s=1.0)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_simulate_imports_no_heavy_module(tmp_path, suffix):
    # the CLI runs in a fresh interpreter, which then prints what it imported
    code = ("import runpy, sys, json\n"
            "sys.argv = ['railride', 'simulate', '--speed', '160', '--duration', '2', "
            f"'--seed', '1', '-o', {str(tmp_path / ('r' + suffix))!r}]\n"
            "from railride.cli import main\n"
            "status = main(sys.argv[1:])\n"
            "print(json.dumps([status, sorted(sys.modules)]))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"PYTHONPATH": str(SRC), "PATH": ""}, check=True, timeout=60)
    status, modules = json.loads(out.stdout.splitlines()[-1])
    assert status == 0
    loaded = [m for m in modules if any(m == h or m.startswith(h + ".") for h in HEAVY)]
    assert loaded == []
    assert (tmp_path / ("r" + suffix)).stat().st_size > 0


def test_phi_functions_equal_the_augmented_matrix_exponential():
    rng = np.random.default_rng(3)
    scale = np.logspace(-8, 1.5, 300)
    mu = np.concatenate([(rng.normal(size=300) + 1j * rng.normal(size=300)) * scale,
                         [0.0, 1.0, -1.0, 1j, 0.999999, -1.000001, -30.0 + 2.0j]])
    aug = np.zeros((mu.size, 5, 5), dtype=complex)
    aug[:, 0, 0] = mu
    aug[:, 0, 1] = aug[:, 1, 2] = aug[:, 2, 3] = aug[:, 3, 4] = 1.0
    expected = expm(aug)[:, 0, 1:]
    # both are accurate to a few ulp; the recurrence above |μ| = 1 loses at most ~5 bits
    assert_allclose(phi_functions(mu), expected, rtol=2e-14, atol=0)


@pytest.mark.parametrize("lam", [-0.68 + 6.28j, -15 + 50j, -3 + 300j, -1000.0, -60.0, -400.0,
                                 -0.01 + 3j, 5j, -1e5, 0.3 + 2j])
@pytest.mark.parametrize("m", [1, 2, 17, 4097, 40000])
def test_first_order_recursion_equals_lfilter(lam, m):
    rng = np.random.default_rng(m)
    a = complex(np.exp(lam / 200.0))
    f = rng.normal(size=m) + 1j * rng.normal(size=m)
    start = 0.3 - 0.2j
    expected = lfilter([1.0], [1.0, -a], f, zi=[a * start])[0]
    got = first_order_recursion(a, f, start)
    # Both round once or a few times per step, and a rounding error is carried over the
    # recursion's memory N = min(m, 1/(1 − |a|)) steps: a random walk of N roundings,
    # bounded here by 10 ε √N max|y|.
    memory = min(m, 1.0 / max(1.0 - abs(a), 1e-300)) + 1.0
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(got - expected)) <= 10 * np.finfo(float).eps * np.sqrt(memory) * scale


def test_record_format_round_trips_within_half_a_unit():
    rng = np.random.default_rng(0)
    values = rng.normal(size=(20000, 3)) * 10.0 ** rng.integers(-300, 300, size=(20000, 3))
    edges = np.array([[0.0, -0.0, 1.0], [-1.0, 9.9999999999995, 9.99999999999949],
                      [5e-324, 1.7976931348623157e308, -2.5e-5], [0.1, 1e22, 123456.789]])
    data = np.vstack([values, edges])
    text = format_record_rows(data).decode("ascii")
    rows = [line.split(",") for line in text.splitlines()]
    back = np.array(rows, dtype=float)
    normal = np.abs(data) >= np.finfo(float).tiny
    # half a unit of the 13th digit, plus the scaling's round-off; subnormals keep fewer
    assert np.all(np.abs(back - data)[normal] <= (5e-13 + 1e-15) * np.abs(data)[normal])
    assert back[-2, 0] == 5e-324 and back[-4, 0] == 0.0
    assert rows[-1] == ["1e-01", "1e+22", "1.23456789e+05"]


def test_csv_read_back_by_railride_and_pandas(result, tmp_path):
    path = tmp_path / "run.csv"
    result.to_csv(path)
    table = result.to_table()
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(table)
    for name, column in table.items():
        assert_allclose(frame[name].to_numpy(), column, rtol=5e-13 + 1e-15, atol=0)
    record = read_acceleration_csv(path)
    assert record.n_samples == result.time_s.size
    assert_allclose(record.fs_hz, 200.0, rtol=1e-12)


def test_parquet_round_trip_is_bit_exact_with_metadata(result, tmp_path):
    path = tmp_path / "run.parquet"
    result.to_parquet(path, metadata={"vehicle": "preset coach"})
    read = pq.read_table(path)
    table = result.to_table()
    assert read.column_names == list(table)
    for name, column in table.items():
        assert_array_equal(read.column(name).to_numpy(), column)
    meta = {k.decode(): v.decode() for k, v in read.schema.metadata.items()}
    assert meta["railride_version"] == __version__
    assert meta["vehicle"] == "preset coach"
    assert float(meta["speed_m_s"]) == 40.0
    assert_allclose(float(meta["fs_hz"]), 200.0, rtol=1e-12)
    assert meta["track"] == "ore-b176-high" and meta["seed"] == "2"
    assert meta["wavelength_band_m"] == "1.0:200.0"
    with pytest.raises(ParameterError, match=r"exists already"):
        result.to_parquet(path)


def test_cli_parquet_equals_cli_csv_and_never_clobbers(tmp_path, capsys):
    csv_path, pq_path = tmp_path / "r.csv", tmp_path / "r.parquet"
    args = ["simulate", "--speed", "120", "--duration", "3", "--seed", "5"]
    assert main([*args, "-o", str(csv_path)]) == 0
    assert main([*args, "-o", str(pq_path)]) == 0
    read = pq.read_table(pq_path)
    frame = pd.read_csv(csv_path)
    for name in frame.columns:
        assert_allclose(frame[name].to_numpy(), read.column(name).to_numpy(),
                        rtol=5e-13 + 1e-15, atol=0)
    meta = read.schema.metadata
    assert meta[b"vehicle"] == b"preset coach" and meta[b"seed"] == b"5"
    assert meta[b"fs_hz"] == b"200.0"  # as given on the command line
    before = pq_path.read_bytes()
    capsys.readouterr()
    assert main([*args, "-o", str(pq_path)]) == 2
    assert "exists" in capsys.readouterr().err
    assert pq_path.read_bytes() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_missing_speed_is_a_usage_error(capsys):
    assert main(["simulate", "--duration", "2", "-o", "-"]) == 2
    assert "--speed" in capsys.readouterr().err
