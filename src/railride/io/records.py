"""Reading acceleration records from CSV files and evaluating their ride comfort.

File format (measured records and :func:`railride.timedomain.simulate.simulate` output
alike): optional ``#`` comment lines and blank lines, ignored; one header line of column
names separated by ``,``, ``;`` or a tab (detected from the header); then one line of
numbers per sample, all lines with the same number of fields. The time column [s] is
``time_s``, else the first column whose name starts with ``time`` (case-insensitive); it
must be strictly increasing and uniform (every time within 5 % of a step of the line
t₀ + k·Δt through the first and last samples), and the sampling rate is 1/Δt. Without a
time column the caller gives the rate (``fs_hz``, ``--fs``); with both, they must agree to
0.1 %. Every failure raises :class:`railride.errors.DataFileError` (a ParameterError, hence
a ValueError) naming the file, line and column where it can, the value found and what was
expected.

:func:`evaluate_file` streams the file (two passes, a block of :data:`CHUNK_BYTES` at a
time; memory bounded by the block, not the file) and reads only the time column and the
selected columns, so other columns may hold anything (text, empty cells). A unit in a
selected column's header is converted to m s⁻² (``az [g]``, ``az [mm/s^2]``,
``acc_z_m_s2``; :data:`ACCELERATION_UNITS`, g = 9.80665 m s⁻²) or to s for the time column
(``time [s]``, ``t [ms]``, ``time_ms``; :data:`TIME_UNITS`), and any other unit is refused;
a header without a unit is read in m s⁻² (s), refused above 1 g RMS; a UTF-8 BOM is accepted.
:func:`read_acceleration_csv` reads a whole file into memory as it is (no conversion).

:func:`evaluate_file` sends the vertical column (default ``centre_acc_m_s2``, as written by
``railride simulate``) and optionally the longitudinal and lateral ones to
:func:`railride.timedomain.evaluate.evaluate_acceleration`: EN 12299 [1] N_MVZ / N_MV,
Sperling's Wz [2], ISO 2631-1 a_w [3] (docs/theory.md, "The same measures from a record").

References
----------
.. [1] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009, clause 5.2.
.. [2] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen," Glasers Annalen, vol. 80, pp. 314-320, 1956.
.. [3] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 1: General Requirements, ISO 2631-1:1997, ISO, 1997, clause 6.4.2.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO, Literal, get_args

import numpy as np

from railride import validation
from railride.comfort import constants as cc
from railride.comfort import digital_weighting as digital
from railride.errors import DataFileError, ParameterError, describe
from railride.io.files import write_csv
from railride.io.parquet_records import parquet_chunks, parquet_layout
from railride.io.record_units import (
    ACCELERATION_UNITS,
    STANDARD_GRAVITY_M_S2,
    TIME_UNITS,
    check_unlabelled_rms,
    column_unit,
    factor_to_si,
    is_time_column,
)
from railride.timedomain.continuous_comfort import ContinuousComfort, continuous_comfort
from railride.timedomain.evaluate import (
    MAX_ABS_ACCELERATION_M_S2,
    EvaluationResult,
    RecordAccumulator,
)

__all__ = ["ACCELERATION_UNITS", "AXES", "CHUNK_BYTES", "FS_AGREEMENT_TOLERANCE",
           "MAX_LINE_BYTES", "MAX_SAMPLE_RATE_HZ",
           "SIMULATION_COLUMNS", "SIMULATION_VERTICAL_COLUMN", "STANDARD_GRAVITY_M_S2",
           "TIME_UNIFORMITY_TOLERANCE", "TIME_UNITS", "AccelerationRecord", "Axis",
           "FileEvaluation", "RecordInfo", "column_unit", "evaluate_file",
           "read_acceleration_csv"]

Axis = Literal["az", "ax", "ay"]
AXES: tuple[str, ...] = get_args(Axis)
"""Keys of the column mapping: vertical, longitudinal, lateral acceleration."""

SIMULATION_COLUMNS: tuple[str, ...] = (
    "time_s", "eta1_m", "eta2_m", "eta3_m", "eta4_m",
    "centre_acc_m_s2", "bogie1_acc_m_s2", "bogie2_acc_m_s2",
)
"""Columns written by ``railride simulate`` (axle 1 leading)."""

SIMULATION_VERTICAL_COLUMN = "centre_acc_m_s2"
"""Default vertical column of a file written by ``railride simulate``."""

TIME_UNIFORMITY_TOLERANCE = 0.05
"""Largest deviation of a time from the uniform grid, as a fraction of the step [-]."""

FS_AGREEMENT_TOLERANCE = 1e-3
"""Largest relative difference between a given fs and the time column's rate [-]."""

_DELIMITERS = (",", ";", "\t")


@dataclass(frozen=True)
class AccelerationRecord:
    """A uniformly sampled multi-column record read from a CSV file.

    Attributes
    ----------
    path : pathlib.Path
        File it was read from.
    names : tuple of str
        Column names in file order (the time column included, if any).
    data : numpy.ndarray
        Values, shape (n_samples, n_columns), finite [column units; SI expected].
    fs_hz : float
        Sampling rate, from the time column or given [Hz].
    time_column : str or None
        Name of the time column, None for an index-only file.
    """

    path: Path
    names: tuple[str, ...]
    data: np.ndarray
    fs_hz: float
    time_column: str | None

    @property
    def n_samples(self) -> int:
        """Number of samples (data lines) [-]."""
        return int(self.data.shape[0])

    @property
    def duration_s(self) -> float:
        """Record length n_samples / fs [s]."""
        return self.n_samples / self.fs_hz

    @property
    def is_simulation(self) -> bool:
        """True when the columns are exactly those of ``railride simulate``."""
        return self.names == SIMULATION_COLUMNS

    def column(self, name: str) -> np.ndarray:
        """Values of the column ``name``.

        Parameters
        ----------
        name : str
            Column name as in the header.

        Returns
        -------
        numpy.ndarray
            The column, shape (n_samples,) [column unit].

        Raises
        ------
        DataFileError
            If there is no such column (the message lists the columns).
        """
        if name not in self.names:
            raise DataFileError(
                f"{self.path}: no column {name!r}; expected one of "
                + ", ".join(repr(n) for n in self.names))
        return self.data[:, self.names.index(name)]


def _split(line: str, delimiter: str) -> list[str]:
    return [cell.strip() for cell in line.split(delimiter)]


def _content_lines(path: Path) -> list[tuple[int, str]]:
    try:
        with path.open(encoding="utf-8-sig") as handle:
            text = handle.read()
    except FileNotFoundError:
        raise DataFileError(f"{path}: file not found; expected a CSV file of accelerations"
                            ) from None
    except IsADirectoryError:
        raise DataFileError(f"{path}: is a folder; expected a CSV file") from None
    except UnicodeDecodeError as exc:
        raise DataFileError(f"{path}: not a text file ({exc.reason} at byte {exc.start}); "
                            "expected a UTF-8 CSV file") from None
    except OSError as exc:
        raise DataFileError(f"{path}: cannot be read ({exc.strerror}); expected a readable "
                            "CSV file") from None
    return [(i, line) for i, line in enumerate(text.splitlines(), start=1)
            if line.strip() and not line.lstrip().startswith("#")]


def _parse(path: Path, lines: list[tuple[int, str]]) -> tuple[tuple[str, ...], np.ndarray,
                                                             list[int]]:
    if not lines:
        raise DataFileError(f"{path}: empty; expected a header line and data lines")
    header_no, header = lines[0]
    names, delimiter = _header(path, header_no, header)
    body = lines[1:]
    if not body:
        raise DataFileError(f"{path}: header only, no data lines; expected one line per "
                            "sample")
    line_nos = [n for n, _ in body]
    try:  # fast path; on any failure the slow scan below finds and names the culprit
        data = np.loadtxt([line for _, line in body], delimiter=delimiter, ndmin=2,
                          dtype=float)
    except ValueError:
        data = None
    if data is not None and data.shape == (len(body), len(names)):
        bad = ~np.isfinite(data)
        if not np.any(bad):
            return names, data, line_nos
        row, j = (int(i) for i in np.argwhere(bad)[0])
        cell = _split(body[row][1], delimiter)[j]
        raise DataFileError(
            f"{path}: line {line_nos[row]}, column {names[j]!r}: {cell!r}; expected a "
            "finite number (no NaN or inf)")
    data = np.empty((len(body), len(names)))
    for row, (line_no, line) in enumerate(body):
        cells = _split(line, delimiter)
        if len(cells) != len(names):
            raise DataFileError(f"{path}: line {line_no}: {len(cells)} fields; expected "
                                f"{len(names)} as in the header")
        for j, cell in enumerate(cells):
            try:
                value = float(cell)
            except ValueError:
                raise DataFileError(
                    f"{path}: line {line_no}, column {names[j]!r}: {cell!r} is not a "
                    "number; expected a finite number") from None
            if not math.isfinite(value):
                raise DataFileError(
                    f"{path}: line {line_no}, column {names[j]!r}: {cell!r}; expected a "
                    "finite number (no NaN or inf)")
            data[row, j] = value
    return names, data, line_nos


def _time_column(names: tuple[str, ...]) -> int | None:
    lowered = [n.lower() for n in names]
    if "time_s" in lowered:
        return lowered.index("time_s")
    return next((j for j, n in enumerate(lowered) if n.startswith("time")), None)


def _rate_from_time(path: Path, name: str, t: np.ndarray, line_nos: list[int]) -> float:
    if t.size < 2:
        raise DataFileError(f"{path}: column {name!r} has {t.size} sample; expected at least "
                            "two samples to give a sampling rate")
    steps = np.diff(t)
    bad = np.flatnonzero(steps <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise DataFileError(
            f"{path}: line {line_nos[k]}, column {name!r}: time {float(t[k]):.9g} s after "
            f"{float(t[k - 1]):.9g} s; expected strictly increasing times (sorted, no repeats)")
    step = (t[-1] - t[0]) / (t.size - 1)
    deviation = np.abs(t - (t[0] + step * np.arange(t.size)))
    k = int(np.argmax(deviation))
    if deviation[k] > TIME_UNIFORMITY_TOLERANCE * step:
        raise DataFileError(
            f"{path}: line {line_nos[k]}, column {name!r}: time {float(t[k]):.9g} s is "
            f"{deviation[k] / step:.3g} steps off the uniform grid of step {step:.6g} s; "
            "expected uniformly sampled times (a missing or repeated sample?)")
    return 1.0 / step


def read_acceleration_csv(path: str | Path, *, fs_hz: float | None = None
                          ) -> AccelerationRecord:
    """Read a uniformly sampled record (module notes: format and checks).

    Parameters
    ----------
    path : str or Path
        CSV file.
    fs_hz : float, optional
        Sampling rate; required for a file without a time column, checked against it
        otherwise [Hz].

    Returns
    -------
    AccelerationRecord
        Column names, values and sampling rate.

    Raises
    ------
    DataFileError
        Missing or unreadable file, bad header, a non-numeric, NaN or inf value, a ragged
        line, an unsorted or non-uniform time column, no time column and no ``fs_hz``, or
        ``fs_hz`` disagreeing with the time column.
    ParameterError
        Non-positive or non-finite ``fs_hz``.
    """
    path = Path(path)
    given = None
    if fs_hz is not None:
        try:
            given = float(fs_hz)
        except (TypeError, ValueError):
            raise ParameterError(f"fs_hz = {describe(fs_hz)}: expected a sampling rate [Hz]"
                                 ) from None
        if not math.isfinite(given) or given <= 0:
            raise ParameterError(f"fs_hz = {describe(fs_hz)}: expected a finite rate > 0 [Hz]")
    names, data, line_nos = _parse(path, _content_lines(path))
    j_time = _time_column(names)
    if j_time is None:
        if given is None:
            raise DataFileError(
                f"{path}: no time column (none of {', '.join(map(repr, names))} is 'time_s' "
                "or starts with 'time'); expected a time column in seconds or the sampling "
                "rate (--fs)")
        fs = given
    else:
        fs = _rate_from_time(path, names[j_time], data[:, j_time], line_nos)
        if given is not None and abs(given - fs) > FS_AGREEMENT_TOLERANCE * fs:
            raise DataFileError(
                f"{path}: fs_hz = {given:g} Hz but column {names[j_time]!r} gives "
                f"{fs:.6g} Hz; expected agreement within {FS_AGREEMENT_TOLERANCE:.1%} (or "
                "omit --fs)")
    data.setflags(write=False)
    return AccelerationRecord(path=path, names=names, data=data, fs_hz=fs,
                              time_column=None if j_time is None else names[j_time])


@dataclass(frozen=True)
class FileEvaluation:
    """Comfort measures of a CSV record and where they came from.

    Attributes
    ----------
    path : pathlib.Path
        The file.
    columns : dict of str to str
        Which column was used for each of "az", "ax", "ay".
    record : RecordInfo
        What was read: columns, sampling rate, number of samples, units.
    result : EvaluationResult
        The measures (:func:`railride.timedomain.evaluate.evaluate_acceleration`).
    series : ContinuousComfort or None
        EN 12299 continuous comfort series, when asked for (``evaluate_file(series=True)``).
    """

    path: Path
    columns: Mapping[str, str]
    record: RecordInfo
    result: EvaluationResult
    series: ContinuousComfort | None = None

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict: the result's keys plus file, columns and n_samples.

        Returns
        -------
        dict
            Keys of :meth:`railride.timedomain.evaluate.EvaluationResult.as_dict` (n_mvz, n_mv,
            a_zp95_m_s2, wz, a_w_m_s2, ...) plus file, columns, time_column, n_samples.
        """
        out = self.result.as_dict()
        out.update(file=str(self.path), columns=dict(self.columns),
                   time_column=self.record.time_column, n_samples=self.record.n_samples)
        return out

    def to_table(self) -> dict[str, np.ndarray]:
        """One-row table of the measures (:meth:`EvaluationResult.to_table`) plus n_samples.

        Returns
        -------
        dict of str to numpy.ndarray
            Columns of length 1 [unit in the column name].
        """
        table = self.result.to_table()
        table["n_samples"] = np.array([float(self.record.n_samples)])
        return table

    def to_csv(self, path: str | Path, *, overwrite: bool = False) -> None:
        """Write :meth:`to_table` as CSV (:func:`railride.io.files.write_csv`, %.12g).

        Parameters
        ----------
        path : str or Path
            Output file; must not exist unless ``overwrite``.
        overwrite : bool, optional
            Replace an existing file.
        """
        table = self.to_table()
        write_csv(path, table, overwrite=overwrite)


def _check_columns(columns: Mapping[str, str] | None) -> dict[str, str]:
    chosen = dict(columns or {})
    unknown = [k for k in chosen if k not in AXES]
    if unknown:
        raise ParameterError(f"column key {unknown[0]!r}: expected one of "
                             + ", ".join(repr(a) for a in AXES))
    if ("ax" in chosen) != ("ay" in chosen):
        raise ParameterError("columns: give both 'ax' and 'ay' (N_MV needs x and y) or "
                             f"neither; got {sorted(chosen)}")
    return chosen


_AXIS_OF = {"az": "z", "ax": "x", "ay": "y"}


@dataclass(frozen=True)
class RecordInfo:
    """What :func:`evaluate_file` read from a CSV record (the samples are not kept).

    Attributes
    ----------
    path : pathlib.Path
        The file.
    names : tuple of str
        Column names in file order.
    fs_hz : float
        Sampling rate, from the time column or given [Hz].
    time_column : str or None
        Name of the time column, None for an index-only file.
    n_samples : int
        Number of data lines [-].
    units : dict of str to float
        For the time and each evaluated column, the factor its header unit was converted
        with, to s or m s⁻² (1.0 when the header names no unit) [-].
    """

    path: Path
    names: tuple[str, ...]
    fs_hz: float
    time_column: str | None
    n_samples: int
    units: Mapping[str, float]

    @property
    def duration_s(self) -> float:
        """Record length n_samples / fs [s]."""
        return self.n_samples / self.fs_hz


def _open(path: Path) -> BinaryIO:
    try:
        return path.open("rb")
    except FileNotFoundError:
        raise DataFileError(f"{path}: file not found; expected a CSV file of accelerations"
                            ) from None
    except IsADirectoryError:
        raise DataFileError(f"{path}: is a folder; expected a CSV file") from None
    except OSError as exc:
        raise DataFileError(f"{path}: cannot be read ({exc.strerror}); expected a readable "
                            "CSV file") from None


CHUNK_BYTES = 1 << 20
"""Bytes of the file decoded and parsed at a time by :func:`evaluate_file` (1 MiB) [-]."""
MAX_LINE_BYTES = 1 << 20
"""Longest line read (1 MiB) [-]: beyond it the file is not a CSV text (/dev/zero)."""

_UNCLEAN_BYTES = (b"#", b"\r", b"\f", b"\v")
"""Bytes that send a block to the slow path: a comment, a CR, a form feed, a vertical tab."""

_SPACE, _TAB, _NEWLINE = 32, 9, 10


def _clean_lines(data: bytes) -> int | None:
    """Number of lines of a clean block; None for any other block.

    Clean: no comment, CR, blank line or white space at a line's ends (the slow path
    strips and skips those). One vectorised pass over the bytes (newline positions, then
    the first and last byte of every line).
    """
    if not data or any(token in data for token in _UNCLEAN_BYTES):
        return None
    arr = np.frombuffer(data, dtype=np.uint8)
    newlines = np.flatnonzero(arr == _NEWLINE)
    ends = newlines if data.endswith(b"\n") else np.append(newlines, arr.size)
    starts = np.concatenate([[0], newlines + 1])[: ends.size]
    if np.any(ends <= starts):
        return None
    for edge in (arr[starts], arr[ends - 1]):
        if np.any((edge == _SPACE) | (edge == _TAB)):
            return None
    return int(ends.size)


class _Block:
    """Content lines of one block of the file: raw bytes when clean, else the kept lines.

    A clean block (no comment, blank or CR line) keeps its bytes, which the fast parser
    reads directly; its line numbers and text lines are made only when asked for (the
    slow path and the error messages).
    """

    def __init__(self, first: int, raw: bytes | None, text: str | None,
                 numbers: np.ndarray | None = None, lines: list[str] | None = None,
                 n_lines: int | None = None) -> None:
        self.first, self.raw, self.text = first, raw, text
        self._numbers, self._lines, self._n_lines = numbers, lines, n_lines

    @property
    def n_lines(self) -> int:
        if self._lines is not None:
            return len(self._lines)
        if self._n_lines is None:
            assert self.raw is not None
            self._n_lines = self.raw.count(b"\n") + (0 if self.raw.endswith(b"\n") else 1)
        return self._n_lines

    def numbered(self) -> tuple[np.ndarray, list[str]]:
        if self._lines is None:
            assert self.text is not None
            lines = self.text.split("\n")
            if lines and lines[-1] == "":
                lines.pop()
            self._lines = lines
            self._numbers = np.arange(self.first, self.first + len(lines))
        assert self._numbers is not None
        return self._numbers, self._lines

    def first_line(self) -> tuple[int, str]:
        if self.raw is not None:
            cut = self.raw.find(b"\n")
            return self.first, (self.raw if cut < 0 else self.raw[:cut]).decode()
        numbers, lines = self.numbered()
        return int(numbers[0]), lines[0]

    def last_line(self) -> tuple[int, str]:
        if self.raw is not None:
            body = self.raw[:-1] if self.raw.endswith(b"\n") else self.raw
            return self.first + self.n_lines - 1, body[body.rfind(b"\n") + 1:].decode()
        numbers, lines = self.numbered()
        return int(numbers[-1]), lines[-1]

    def without_first(self) -> _Block | None:
        """The block after its first content line (the header), None if nothing is left."""
        if self.raw is not None and self.text is not None:
            cut = self.raw.find(b"\n")
            if cut < 0 or cut + 1 == len(self.raw):
                return None
            return _Block(self.first + 1, self.raw[cut + 1:], self.text[self.text.find("\n") + 1:],
                          n_lines=None if self._n_lines is None else self._n_lines - 1)
        numbers, lines = self.numbered()
        if len(lines) < 2:
            return None
        return _Block(int(numbers[1]), None, None, numbers[1:], lines[1:])


def _blocks(path: Path) -> Iterator[_Block]:
    """Content lines of the file, streamed in blocks of about CHUNK_BYTES bytes.

    Comment and blank lines are skipped. A block without comments, CR or blank lines is
    kept as bytes (:class:`_Block`); the others as their numbered, stripped lines.
    """
    handle = _open(path)
    with handle:
        line_no, offset, rest = 1, 0, b""
        while True:
            try:
                raw = handle.read(CHUNK_BYTES)
            except OSError as exc:
                raise DataFileError(f"{path}: cannot be read ({exc.strerror}); expected a "
                                    "readable CSV file") from None
            data = rest + raw
            if raw:
                cut = data.rfind(b"\n") + 1
                if cut == 0:
                    if len(data) > MAX_LINE_BYTES:  # /dev/zero, a binary file: no line ends
                        raise DataFileError(f"{path}: line {line_no}: no line break in "
                                            f"{len(data)} bytes; expected a CSV text file")
                    rest = data
                    continue
                data, rest = data[:cut], data[cut:]
            elif not data:
                return
            else:
                rest = b""
            if offset == 0 and data.startswith(b"\xef\xbb\xbf"):    # a UTF-8 BOM
                data, offset = data[3:], 3
            try:
                text = data.decode("utf-8")
            except UnicodeDecodeError as exc:
                raise DataFileError(f"{path}: not a text file ({exc.reason} at byte "
                                    f"{offset + exc.start}); expected a UTF-8 CSV file"
                                    ) from None
            offset += len(data)
            n_clean = _clean_lines(data)
            if n_clean is not None:
                n_newlines = n_clean - (0 if data.endswith(b"\n") else 1)
                block: _Block | None = _Block(line_no, data, text, n_lines=n_clean)
            else:
                n_newlines = data.count(b"\n")
                lines = text.split("\n")
                if lines and lines[-1] == "":
                    lines.pop()
                kept = [(i, line.strip()) for i, line in enumerate(lines, start=line_no)
                        if line.strip() and not line.lstrip().startswith("#")]
                block = None
                if kept:
                    block = _Block(kept[0][0], None, None,
                                   np.array([i for i, _ in kept], dtype=int),
                                   [line for _, line in kept])
            line_no += n_newlines + (0 if text.endswith("\n") else 1)
            if block is not None:
                yield block
            if not raw:
                return


def _cell_value(path: Path, line_no: int, line: str, delimiter: str, names: tuple[str, ...],
                j: int) -> float:
    cells = _split(line, delimiter)
    if len(cells) != len(names):
        raise DataFileError(f"{path}: line {line_no}: {len(cells)} fields; expected "
                            f"{len(names)} as in the header")
    try:
        value = float(cells[j])
    except ValueError:
        raise DataFileError(f"{path}: line {line_no}, column {names[j]!r}: {cells[j]!r} is "
                            "not a number; expected a finite number") from None
    if not math.isfinite(value):
        raise DataFileError(f"{path}: line {line_no}, column {names[j]!r}: {cells[j]!r}; "
                            "expected a finite number (no NaN or inf)")
    return value


@dataclass
class _Layout:
    names: tuple[str, ...]
    delimiter: str
    n: int
    first: tuple[int, str] | None
    last: tuple[int, str] | None


def _scan(path: Path) -> _Layout:
    """First pass: header, delimiter, number of data lines, first and last data line."""
    names: tuple[str, ...] = ()
    delimiter, n = ",", 0
    first: tuple[int, str] | None = None
    last: tuple[int, str] | None = None
    for whole in _blocks(path):
        block: _Block | None = whole
        if not names:
            header_no, header = whole.first_line()
            names, delimiter = _header(path, header_no, header)
            block = whole.without_first()
            if block is None:
                continue
        assert block is not None
        if first is None:
            first = block.first_line()
        last = block.last_line()
        n += block.n_lines
    if not names:
        raise DataFileError(f"{path}: empty; expected a header line and data lines")
    if not n:
        raise DataFileError(f"{path}: header only, no data lines; expected one line per "
                            "sample")
    return _Layout(names, delimiter, n, first, last)


def _header(path: Path, header_no: int, header: str) -> tuple[tuple[str, ...], str]:
    """Column names and delimiter of the header line, checked."""
    delimiter = next((d for d in _DELIMITERS if d in header), ",")
    names = tuple(_split(header, delimiter))
    for j, name in enumerate(names, start=1):
        if not name:
            raise DataFileError(f"{path}: line {header_no}: column {j} of the header is "
                                "empty; expected a column name")
        try:
            float(name)
        except ValueError:
            pass
        else:
            raise DataFileError(f"{path}: line {header_no}: header cell {name!r} is a number; "
                                "expected a header line of column names first")
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise DataFileError(f"{path}: line {header_no}: repeated column name(s) "
                            f"{', '.join(map(repr, duplicates))}; expected unique names")
    return names, delimiter


def _chunks(path: Path, layout: _Layout, usecols: list[int]
            ) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Second pass: (line numbers, values of ``usecols``), a block of lines at a time."""
    header = True
    for whole in _blocks(path):
        block: _Block | None = whole
        if header:
            block, header = whole.without_first(), False
            if block is None:
                continue
        assert block is not None
        data = _parse_fast(layout, usecols, block) if block.raw is not None else None
        if data is not None:
            yield np.arange(block.first, block.first + data.shape[0]), data
            continue
        numbers, lines = block.numbered()
        yield numbers, _parse_batch(path, layout, usecols, numbers, lines)


def _parse_fast(layout: _Layout, usecols: list[int], block: _Block) -> np.ndarray | None:
    """Selected columns of a clean block by pyarrow's CSV reader; None if it cannot.

    Accepted only when every line has the header's number of fields and every selected
    cell is a finite number (pyarrow's float parsing is correctly rounded, as Python's
    ``float``); otherwise the slow path re-reads the block and names the culprit.
    """
    from pyarrow import ArrowInvalid
    from pyarrow import csv as pacsv

    raw = block.raw
    assert raw is not None
    names, delimiter = layout.names, layout.delimiter
    n_lines = block.n_lines
    if b"\n" in raw[:-1] and len(names) > 1 and raw.find(delimiter.encode()) < 0:
        return None
    keys = [f"c{j}" for j in range(len(names))]
    try:
        table = pacsv.read_csv(
            _pa_buffer(raw),
            read_options=pacsv.ReadOptions(column_names=keys, use_threads=True,
                                           block_size=max(1 << 20, len(raw) + 1)),
            parse_options=pacsv.ParseOptions(delimiter=delimiter, quote_char=False,
                                              double_quote=False, ignore_empty_lines=False),
            convert_options=pacsv.ConvertOptions(
                include_columns=[keys[j] for j in usecols],
                column_types={keys[j]: "float64" for j in usecols},
                null_values=[], strings_can_be_null=False, quoted_strings_can_be_null=False))
    except (ArrowInvalid, ValueError):
        return None
    if table.num_rows != n_lines:
        return None
    data = np.empty((n_lines, len(usecols)))
    for c, j in enumerate(usecols):
        data[:, c] = np.concatenate([_float_values(a) for a in table.column(keys[j]).chunks])
    if not np.all(np.isfinite(data)):
        return None
    return data


def _float_values(array: Any) -> np.ndarray:
    """The values of a pyarrow float64 array without nulls, zero-copy.

    Read from its data buffer: pyarrow's own ``to_numpy`` imports pandas (0.4 s).
    """
    if array.null_count:
        return np.full(len(array), np.nan)
    return np.frombuffer(array.buffers()[1], dtype=np.float64, count=len(array),
                         offset=8 * array.offset)


def _pa_buffer(raw: bytes) -> Any:
    """A pyarrow input stream over ``raw`` (no copy)."""
    import pyarrow as pa

    return pa.BufferReader(pa.py_buffer(raw))


def _parse_batch(path: Path, layout: _Layout, usecols: list[int], numbers: np.ndarray,
                 lines: list[str]) -> np.ndarray:
    """Values of the selected columns; a cell elsewhere is not read (may be text)."""
    names, delimiter = layout.names, layout.delimiter
    expected = len(lines) * (len(names) - 1)
    data = None
    if sum(line.count(delimiter) for line in lines) == expected:
        try:
            data = np.loadtxt(lines, delimiter=delimiter, usecols=usecols, ndmin=2,
                              dtype=float, comments=None)
        except ValueError:
            data = None
    if data is None or data.shape != (len(lines), len(usecols)):
        for line_no, line in zip(numbers, lines, strict=True):
            for j in usecols:
                _cell_value(path, int(line_no), line, delimiter, names, j)
        raise DataFileError(f"{path}: lines {int(numbers[0])}-{int(numbers[-1])}: cannot be "
                            "read as numbers; expected one finite number per selected column")
    bad = ~np.isfinite(data)
    if np.any(bad):
        row, col = (int(i) for i in np.argwhere(bad)[0])
        _cell_value(path, int(numbers[row]), lines[row], delimiter, names, usecols[col])
    return data


def _check_magnitude(path: Path, name: str, values: np.ndarray, numbers: np.ndarray) -> None:
    """Accelerations (m s⁻²) within ±MAX_ABS_ACCELERATION_M_S2, naming the first line beyond."""
    big = np.flatnonzero(~(np.abs(values) <= MAX_ABS_ACCELERATION_M_S2))
    if big.size:
        k = int(big[0])
        raise validation.error(
            f"{path}: line {int(numbers[k])}, column {name!r}", float(values[k]),
            f"an acceleration within ±{MAX_ABS_ACCELERATION_M_S2:g} m/s^2", unit="m/s^2",
            hint="check the column and its unit", kind=DataFileError)


def _resolve(path: Path, names: tuple[str, ...], name: str) -> int:
    """Index of the column ``name``: the exact header, else the one whose base name it is."""
    if name in names:
        return names.index(name)
    matches = [j for j, n in enumerate(names) if column_unit(n)[0] == name]
    if len(matches) == 1:
        return matches[0]
    raise DataFileError(f"{path}: no column {name!r}; expected one of "
                        + ", ".join(repr(n) for n in names))


def evaluate_file(path: str | Path, *, fs_hz: float | None = None,
                  columns: Mapping[str, str] | None = None,
                  series: bool = False) -> FileEvaluation:
    """Read a CSV or Parquet record in chunks and compute its comfort measures ([1]-[3]).

    A file whose name ends in ``.parquet`` is read with pyarrow.parquet
    (:mod:`railride.io.parquet_records`, the same columns and checks); any other as CSV.

    The file is read twice, a block of :data:`CHUNK_BYTES` bytes at a time: a first pass
    counts the data lines and reads the first and last times (the sampling rate), the
    second parses only the time and the selected columns (other columns may hold
    anything, e.g. text) and feeds them to
    :class:`railride.timedomain.evaluate.RecordAccumulator`; memory is bounded by the chunk,
    not the file. A unit in a selected column's header is converted (``az [g]``,
    ``az [mm/s^2]``, ``acc_z_m_s2``, ``time [s]``, ``t [ms]``; :data:`ACCELERATION_UNITS`,
    :data:`TIME_UNITS`, g = 9.80665 m s⁻²) or refused; a header without a unit is read in
    m s⁻² (time in s).

    Parameters
    ----------
    path : str or Path
        CSV file (module notes).
    fs_hz : float, optional
        Sampling rate for a file without a time column [Hz].
    columns : mapping of str to str, optional
        Column names for "az" (vertical), "ax" and "ay" (longitudinal, lateral: both or
        neither), as in the header or without their unit [-]. "az" defaults to
        ``centre_acc_m_s2`` for a ``railride simulate`` file and is required otherwise.
    series : bool, optional
        Also compute the EN 12299 continuous comfort series
        (:mod:`railride.timedomain.continuous_comfort`) into ``FileEvaluation.series``.

    Returns
    -------
    FileEvaluation
        The measures with the columns used.

    Raises
    ------
    DataFileError
        An unreadable or malformed file, a selected value that is not a finite number
        (naming line and column), a header unit that is not an acceleration (time) unit,
        an unsorted or non-uniform time column, a named column that does not exist, fewer
        samples than one 5 s window, or a sampling rate too low for the weighting.
    ParameterError
        An unknown column key, only one of "ax" and "ay", or a bad ``fs_hz``.

    References
    ----------
    .. [1] EN 12299:2009, Railway applications - Ride comfort for passengers, clause 5.2.
    .. [2] E. Sperling and C. Betzhold, Glasers Annalen 80 (1956) 314-320.
    .. [3] ISO 2631-1:1997, Mechanical vibration and shock, clause 6.4.2.
    """
    chosen = _check_columns(columns)
    path = Path(path)
    given = None if fs_hz is None else validation.positive_finite("fs_hz", fs_hz, "Hz")
    parquet = path.suffix.lower() == ".parquet"
    if parquet:
        names, n_rows = parquet_layout(path)
        layout = _Layout(names, ",", n_rows, None, None)
    else:
        layout = _scan(path)
    names = layout.names
    j_time = next((j for j, n in enumerate(names) if n.lower() == "time_s"), None)
    if j_time is None:
        j_time = next((j for j, n in enumerate(names) if is_time_column(n)), None)
    if "az" not in chosen:
        if SIMULATION_VERTICAL_COLUMN not in names:
            raise DataFileError(
                f"{path}: which column is the vertical acceleration? The file is not "
                f"a 'railride simulate' output (no {SIMULATION_VERTICAL_COLUMN!r}); expected "
                "--column az=NAME with NAME one of "
                + ", ".join(repr(n) for j, n in enumerate(names) if j != j_time))
        chosen["az"] = SIMULATION_VERTICAL_COLUMN
    index = {axis: _resolve(path, names, name) for axis, name in chosen.items()}
    for axis, j in index.items():
        if j == j_time:
            raise DataFileError(f"{path}: --column {axis}={chosen[axis]} is the time column; "
                                "expected an acceleration column")
    factor = {axis: factor_to_si(path, names[j], "acceleration") for axis, j in index.items()}
    units = {names[j]: factor[axis] for axis, j in index.items()}
    n = layout.n
    if j_time is None:
        if given is None:
            raise DataFileError(
                f"{path}: no time column (none of {', '.join(map(repr, names))} is 'time_s' "
                "or starts with 'time'); expected a time column in seconds or the sampling "
                "rate (--fs)")
        fs, t_first, step, t_factor = given, 0.0, 1.0 / given, 1.0
    else:
        t_factor = factor_to_si(path, names[j_time], "time")
        units[names[j_time]] = t_factor
        if n < 2:
            raise DataFileError(f"{path}: column {names[j_time]!r} has {n} sample; expected "
                                "at least two samples to give a sampling rate")
        if parquet:
            t_first, t_last = _parquet_end_times(path, names, j_time, t_factor)
        else:
            assert layout.first is not None and layout.last is not None
            t_first, t_last = (t_factor * _cell_value(path, ln, line, layout.delimiter, names,
                                                      j_time)
                               for ln, line in (layout.first, layout.last))
        step = (t_last - t_first) / (n - 1)
        fs = 1.0 / step if step > 0 else math.inf
    axes_order = ("az",) if "ax" not in index else ("az", "ax", "ay")
    usecols = [index[a] for a in axes_order] + ([] if j_time is None else [j_time])
    accumulator = None
    k, previous = 0, None
    chunks = (parquet_chunks(path, names, usecols) if parquet
              else _chunks(path, layout, usecols))
    for line_nos, data in chunks:
        if j_time is not None:       # content and times are checked before the rate
            t = t_factor * data[:, -1]
            _check_times(path, names[j_time], t, line_nos, previous, k, t_first,
                         step if step > 0 else 1.0)
            previous = float(t[-1])
        if accumulator is None:
            if step <= 0:           # unreachable: the check above names the bad line
                continue
            _check_rate(path, names, j_time, given, fs, n)
            accumulator = RecordAccumulator(fs, tuple(_AXIS_OF[a] for a in axes_order))
        chunk = {a: factor[a] * data[:, c] for c, a in enumerate(axes_order)}
        for a, values in chunk.items():
            _check_magnitude(path, names[index[a]], values, line_nos)
        accumulator.feed({_AXIS_OF[a]: v for a, v in chunk.items()})
        k += len(line_nos)
    if accumulator is None:
        raise DataFileError(f"{path}: column {names[j_time or 0]!r}: the last time is not "
                            "after the first; expected strictly increasing times")
    check_unlabelled_rms(path, {names[j]: accumulator.weighted_mean_square(_AXIS_OF[a], None)
                                for a, j in index.items()})  # a unit mistake refused here
    info = RecordInfo(path=path, names=names, fs_hz=fs,
                      time_column=None if j_time is None else names[j_time], n_samples=n,
                      units=units)
    result = accumulator.finish()
    return FileEvaluation(path=path, columns=chosen, record=info, result=result,
                          series=continuous_comfort(accumulator) if series else None)


def _parquet_end_times(path: Path, names: tuple[str, ...], j_time: int, t_factor: float
                       ) -> tuple[float, float]:
    """First and last time of a Parquet record (first pass over its time column) [s]."""
    first = last = None
    for _, data in parquet_chunks(path, names, [j_time]):
        if first is None:
            first = float(data[0, 0])
        last = float(data[-1, 0])
    assert first is not None and last is not None
    return t_factor * first, t_factor * last


MAX_SAMPLE_RATE_HZ = 100_000.0
"""Highest sampling rate of a record [Hz]; above it the rate is surely a slip (a time
column in ms read as s, say) and the 5 s window would not fit in memory."""


def _check_rate(path: Path, names: tuple[str, ...], j_time: int | None, given: float | None,
                fs: float, n: int) -> None:
    """The rate agrees with --fs, suits the weightings, and gives one 5 s window."""
    if j_time is not None and given is not None and abs(given - fs) > FS_AGREEMENT_TOLERANCE * fs:
        raise DataFileError(
            f"{path}: fs_hz = {given:g} Hz but column {names[j_time]!r} gives {fs:.6g} Hz; "
            f"expected agreement within {FS_AGREEMENT_TOLERANCE:.1%} (or omit --fs)")
    fs_min = max(digital.minimum_sample_rate_hz(w) for w in ("wb", "wd", "wk"))
    if fs < fs_min:
        source = f"from column {names[j_time]!r}" if j_time is not None else "given"
        raise DataFileError(
            f"{path}: sampling rate {fs:.6g} Hz ({source}) is too low for the comfort "
            f"weightings; expected fs >= {fs_min:g} Hz (Wb/Wd/Wk reach 40 Hz = 0.4 fs)")
    if fs > MAX_SAMPLE_RATE_HZ:
        source = f"from column {names[j_time]!r}" if j_time is not None else "given"
        raise DataFileError(
            f"{path}: sampling rate {fs:.6g} Hz ({source}); expected at most "
            f"{MAX_SAMPLE_RATE_HZ:g} Hz (ride comfort ends at 80 Hz; an accelerometer "
            "record of vehicle vibration is sampled at a few hundred Hz)")
    n_window = int(round(cc.EN12299_WINDOW_S * fs))
    if n < n_window:
        raise DataFileError(
            f"{path}: {n} samples ({n / fs:.4g} s at {fs:.6g} Hz); expected at least one "
            f"{cc.EN12299_WINDOW_S:g} s window = {n_window} samples")


def _check_times(path: Path, name: str, t: np.ndarray, line_nos: np.ndarray,
                 previous: float | None, k0: int, t_first: float, step: float) -> None:
    """Strictly increasing and within 5 % of a step of t₀ + k·Δt, for one chunk."""
    before = np.concatenate([[previous], t[:-1]]) if previous is not None else t[:-1]
    after = t if previous is not None else t[1:]
    bad = np.flatnonzero(after - before <= 0)
    if bad.size:
        i = int(bad[0]) + (0 if previous is not None else 1)
        prior = float(before[int(bad[0])])
        raise DataFileError(
            f"{path}: line {line_nos[i]}, column {name!r}: time {float(t[i]):.9g} s after "
            f"{prior:.9g} s; expected strictly increasing times (sorted, no repeats)")
    deviation = np.abs(t - (t_first + step * np.arange(k0, k0 + t.size)))
    i = int(np.argmax(deviation))
    if deviation[i] > TIME_UNIFORMITY_TOLERANCE * step:
        raise DataFileError(
            f"{path}: line {line_nos[i]}, column {name!r}: time {float(t[i]):.9g} s is "
            f"{deviation[i] / step:.3g} steps off the uniform grid of step {step:.6g} s; "
            "expected uniformly sampled times (a missing or repeated sample?)")
