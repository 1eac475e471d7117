"""Tests of the record writer's block structure (railride.io.files.write_record_csv).

Reference: the record formatter applied to the whole table at once in the calling thread
(:func:`railride.io.files.format_record_rows`, whose digits are tested against Python's
float parsing in tests/timedomain/test_simulate_fast.py): cutting the rows into blocks,
formatting half of them on a helper thread and writing them in batches must give the same
bytes, in the same order.
"""

from __future__ import annotations

import io

import numpy as np
import pytest

from railride import threads
from railride.io import files
from railride.io.files import format_record_rows, write_record_csv, write_record_table


@pytest.mark.parametrize("cores", [1, 2])
@pytest.mark.parametrize("rows", [1, 2, 4096, 4097, 8 * 4096 + 5, 17 * 4096 + 3])
def test_blocks_and_threads_write_the_table_in_order(tmp_path, monkeypatch, cores, rows):
    monkeypatch.setattr(threads, "available_cores", lambda: cores)
    rng = np.random.default_rng(rows)
    table = {"time_s": np.arange(rows) / 200.0,
             "a_m_s2": rng.normal(size=rows) * 10.0 ** rng.integers(-5, 5, size=rows),
             "b_m": -rng.random(rows)}
    expected = b"time_s,a_m_s2,b_m\n" + format_record_rows(np.column_stack(list(
        table.values())))
    path = tmp_path / "r.csv"
    write_record_csv(path, table)
    assert path.read_bytes() == expected
    stream = io.StringIO()
    write_record_table(stream, table)
    assert stream.getvalue() == expected.decode("ascii")


def test_an_error_on_the_helper_thread_reaches_the_caller(tmp_path, monkeypatch):
    monkeypatch.setattr(threads, "available_cores", lambda: 2)
    def failing(block: np.ndarray) -> bytes:
        if block[0, 0] == 5 * 4096:  # block 5 of 8: the second half, on the helper thread
            raise MemoryError("block")
        return b""

    monkeypatch.setattr(files, "format_record_rows", failing)
    path = tmp_path / "r.csv"
    with pytest.raises(MemoryError, match="block"):
        write_record_csv(path, {"x": np.arange(8 * 4096.0)})
    assert not path.exists()  # safe_output removed its temporary file, wrote nothing
    assert list(tmp_path.iterdir()) == []
