"""A record file without line breaks is refused after 1 MiB (found by hand-fuzzing).

``railride evaluate /dev/zero`` never answered: the reader kept appending blocks while
looking for the end of the header line, copying an ever longer buffer (quadratic time,
unbounded memory). A binary file without a newline byte took the same path. Now a "line"
longer than :data:`railride.io.records.MAX_LINE_BYTES` (1 MiB) is refused naming its line.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from railride.errors import DataFileError
from railride.io.records import MAX_LINE_BYTES, evaluate_file

SRC = str(Path(__file__).resolve().parents[2] / "src")


def test_a_file_without_line_breaks_is_refused(tmp_path):
    path = tmp_path / "binary.csv"
    path.write_bytes(b"x" * (3 * MAX_LINE_BYTES))
    with pytest.raises(DataFileError, match=r"binary\.csv: line 1: no line break in 2097152 "
                                            r"bytes; expected a CSV text file"):
        evaluate_file(path, columns={"az": "a"})


def test_an_endless_line_after_the_header_names_its_line(tmp_path):
    path = tmp_path / "tail.csv"
    path.write_bytes(b"time_s,az_m_s2\n0,1\n" + b"1" * (2 * MAX_LINE_BYTES))
    with pytest.raises(DataFileError, match=r"tail\.csv: line 3: no line break"):
        evaluate_file(path, columns={"az": "az_m_s2"})


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_is_refused_not_read_forever():
    proc = subprocess.run([sys.executable, "-m", "railride", "evaluate", "/dev/zero",
                           "--column", "az=a"], env=dict(os.environ, PYTHONPATH=SRC),
                          capture_output=True, text=True, timeout=60, check=False)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == ("railride: error: /dev/zero: line 1: no line break in "
                                   "2097152 bytes; expected a CSV text file")
