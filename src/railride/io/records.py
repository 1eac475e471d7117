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
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, get_args

import numpy as np

from railride.comfort import constants as cc
from railride.comfort import digital_weighting as digital
from railride.errors import DataFileError, ParameterError, describe
from railride.io.files import write_csv
from railride.timedomain.evaluate import EvaluationResult, evaluate_acceleration

__all__ = ["AXES", "FS_AGREEMENT_TOLERANCE", "SIMULATION_COLUMNS", "SIMULATION_VERTICAL_COLUMN",
           "TIME_UNIFORMITY_TOLERANCE", "AccelerationRecord", "Axis", "FileEvaluation",
           "evaluate_file", "read_acceleration_csv"]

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
    record : AccelerationRecord
        The record read.
    result : EvaluationResult
        The measures (:func:`railride.timedomain.evaluate.evaluate_acceleration`).
    """

    path: Path
    columns: Mapping[str, str]
    record: AccelerationRecord
    result: EvaluationResult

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
        write_csv(path, list(table), list(table.values()), overwrite=overwrite)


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


def evaluate_file(path: str | Path, *, fs_hz: float | None = None,
                  columns: Mapping[str, str] | None = None) -> FileEvaluation:
    """Read a CSV record and compute its comfort measures (EN 12299 [1], [2], [3]).

    Parameters
    ----------
    path : str or Path
        CSV file (module notes).
    fs_hz : float, optional
        Sampling rate for a file without a time column [Hz].
    columns : mapping of str to str, optional
        Column names for "az" (vertical), "ax" and "ay" (longitudinal, lateral: both or
        neither) [-]. "az" defaults to ``centre_acc_m_s2`` for a ``railride simulate``
        file and is required otherwise.

    Returns
    -------
    FileEvaluation
        The measures with the columns used.

    Raises
    ------
    DataFileError
        Any problem of :func:`read_acceleration_csv`, a named column that does not exist,
        fewer samples than one 5 s window, or a sampling rate too low for the weighting.
    ParameterError
        An unknown column key, or only one of "ax" and "ay".

    References
    ----------
    .. [1] EN 12299:2009, Railway applications - Ride comfort for passengers, clause 5.2.
    .. [2] E. Sperling and C. Betzhold, Glasers Annalen 80 (1956) 314-320.
    .. [3] ISO 2631-1:1997, Mechanical vibration and shock, clause 6.4.2.
    """
    chosen = _check_columns(columns)
    record = read_acceleration_csv(path, fs_hz=fs_hz)
    if "az" not in chosen:
        if SIMULATION_VERTICAL_COLUMN not in record.names:
            raise DataFileError(
                f"{record.path}: which column is the vertical acceleration? The file is not "
                f"a 'railride simulate' output (no {SIMULATION_VERTICAL_COLUMN!r}); expected "
                "--column az=NAME with NAME one of "
                + ", ".join(repr(n) for n in record.names if n != record.time_column))
        chosen["az"] = SIMULATION_VERTICAL_COLUMN
    for axis, name in chosen.items():
        if name == record.time_column:
            raise DataFileError(f"{record.path}: --column {axis}={name} is the time column; "
                                "expected an acceleration column")
    arrays = {axis: record.column(name) for axis, name in chosen.items()}
    fs = record.fs_hz
    fs_min = max(digital.minimum_sample_rate_hz(w) for w in ("wb", "wd", "wk"))
    if fs < fs_min:
        source = (f"from column {record.time_column!r}" if record.time_column else "given")
        raise DataFileError(
            f"{record.path}: sampling rate {fs:.6g} Hz ({source}) is too low for the "
            f"comfort weightings; expected fs >= {fs_min:g} Hz (Wb/Wd/Wk reach 40 Hz = "
            "0.4 fs)")
    n_window = int(round(cc.EN12299_WINDOW_S * fs))
    if record.n_samples < n_window:
        raise DataFileError(
            f"{record.path}: {record.n_samples} samples ({record.duration_s:.4g} s at "
            f"{fs:.6g} Hz); expected at least one {cc.EN12299_WINDOW_S:g} s window = "
            f"{n_window} samples")
    result = evaluate_acceleration(arrays["az"], fs, ax=arrays.get("ax"), ay=arrays.get("ay"))
    return FileEvaluation(path=record.path, columns=chosen, record=record, result=result)
