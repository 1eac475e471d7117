"""Tests of the record writer (railride.io.files.write_record_csv, format_record_rows).

References: Python's own correctly rounded formatting (``format(v, ".12e")``, trailing
zeros dropped) for the text of each number; and the record formatter applied to the whole
table at once in the calling thread: cutting the rows into blocks, formatting batches of
them on two threads and writing them must give the same bytes, in the same order.
"""

from __future__ import annotations

import io
from decimal import Decimal

import numpy as np
import pytest

from railride import threads
from railride.io.files import format_record_rows, write_record_csv, write_record_table


def _python_text(value: float) -> str:
    """13 significant digits by Python's correctly rounded e-format, zeros dropped."""
    if value == 0.0:
        return "0"
    mantissa, exponent = f"{value:.12e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{exponent}"


def test_numbers_are_pythons_correctly_rounded_text_except_at_near_ties():
    rng = np.random.default_rng(1)
    values = rng.normal(size=(20000, 4)) * 10.0 ** rng.integers(-300, 300, size=(20000, 4))
    values[::5, 1] = np.round(values[::5, 1], 2)          # short mantissas: zeros dropped
    values[::7, 2] = rng.integers(-9, 10, size=values[::7, 2].size)  # integers, zero
    edges = [1.0, -1.0, 5e-3, 1e100, -1e-100, 1e-99, 1.7976931348623157e308, 0.1, 1e22,
             -2.2250738585072014e-308, 123456789012.5, 1 / 3, 9.99999999999949e-5, 1e-5,
             99.0, 100.0, 1e-10]
    data = np.vstack([values, np.reshape(edges + [0.0] * (-len(edges) % 4), (-1, 4))])
    ours = [cell for line in format_record_rows(data).decode("ascii").splitlines()
            for cell in line.split(",")]
    assert len(ours) == data.size
    differ = 0
    for text, value in zip(ours, data.ravel(), strict=True):
        expected = _python_text(float(value))
        if text == expected:
            continue
        # a different last digit only where the exact value is half-way between two
        # 13-digit numbers to within the round-off of the scaling by 10^k before the rint:
        # a few ulp of the scaled mantissa M < 10^13, here 4 eps M (< 0.009 of a unit)
        differ += 1
        exact = Decimal(float(value))
        unit = Decimal(10) ** (Decimal(abs(exact)).adjusted() - 12)
        scaled = abs(exact) / unit
        tolerance = 4 * Decimal(np.finfo(float).eps) * scaled
        assert abs(scaled % 1 - Decimal("0.5")) <= tolerance, (text, expected, value)
        assert abs(Decimal(text.replace("e", "E")) - Decimal(expected.replace("e", "E"))) \
            <= unit * Decimal("1.000001"), (text, expected)
    assert differ <= data.size // 1000


@pytest.mark.parametrize("cores", [1, 2])
@pytest.mark.parametrize("rows", [1, 2, 4096, 4097, 8 * 4096 + 5, 17 * 4096 + 3])
def test_blocks_write_the_table_in_order(tmp_path, monkeypatch, rows, cores):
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


@pytest.mark.parametrize("writer", ["csv", "stream", "parquet"])
@pytest.mark.parametrize(("column", "message"), [
    (np.full(5, np.nan), r"column 'a_m_s2' = nan at index 0: expected finite"),  # all NaN
    (np.array([0.0, 1.0, np.inf, np.nan, 2.0]), r"column 'a_m_s2' = inf at index 2"),
    (np.array([0.0, -np.inf, 1.0, 1.0, 1.0]), r"column 'a_m_s2' = -inf at index 1"),
    (np.ones((5, 2)), r"column shapes = \[\(5,\), \(5, 2\)\]: expected one 1-D array"),
])
def test_a_record_with_a_nan_an_infinity_or_a_2d_column_is_refused_unwritten(
        tmp_path, writer, column, message):
    # an all-NaN column once reached the formatter (an IndexError from a NaN exponent):
    # the record formats have no "not computed" column, every value must be finite
    from railride.errors import ParameterError
    from railride.io.files import write_parquet

    table = {"time_s": np.arange(5) / 200.0, "a_m_s2": column}
    path = tmp_path / ("r.parquet" if writer == "parquet" else "r.csv")
    stream = io.StringIO()
    write = {"csv": lambda: write_record_csv(path, table),
             "stream": lambda: write_record_table(stream, table),
             "parquet": lambda: write_parquet(path, table)}[writer]
    with pytest.raises(ParameterError, match=message):
        write()
    assert not path.exists() and stream.getvalue() == ""
    assert list(tmp_path.iterdir()) == []
