"""Tests of the record writer's block structure (railride.io.files.write_record_csv).

Reference: the record formatter applied to the whole table at once in the calling thread
(:func:`railride.io.files.format_record_rows`, whose digits are tested against Python's
float parsing in tests/timedomain/test_simulate_fast.py): cutting the rows into blocks
and writing them in batches must give the same bytes, in the same order.
"""

from __future__ import annotations

import io

import numpy as np
import pytest

from railride.io.files import format_record_rows, write_record_csv, write_record_table


@pytest.mark.parametrize("rows", [1, 2, 4096, 4097, 8 * 4096 + 5, 17 * 4096 + 3])
def test_blocks_write_the_table_in_order(tmp_path, rows):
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
