"""Measured longitudinal-level profiles: reading, checking and cutting into segments.

A track recording car gives the longitudinal level (the vertical irregularity of
EN 13848-1) sampled at a constant distance step, e.g. 0.25 m. :func:`read_profile_csv`
reads such a file, :func:`measured_profile` takes the same samples as arrays; both return a
:class:`MeasuredProfile`, the profile cut into *segments* of contiguous, finite samples.

Rules (docs/measured-track.md):

- **Spacing**: the step ``Δ`` is the median distance difference; every difference must be
  ``k Δ`` for an integer ``k >= 1`` within :data:`SPACING_RTOL` of ``Δ`` (room for the
  rounding of distances written with a few decimals and for accumulated float error, far
  below any real spacing error). ``k = 1``: the next sample; ``k > 1``: missing samples,
  a *gap*; anything else is refused as non-uniform spacing.
- **Gaps**: a gap (missing distances or NaN / empty level cells) ends a segment; nothing
  is ever interpolated across it.
- **Trend**: a least-squares straight line is removed from each segment (a grade or a
  reference offset is not an irregularity).
- **Plausibility**: a level whose magnitude exceeds :data:`MAX_LEVEL_M` is refused (a unit
  mistake, an absolute elevation, a gravity value), as are a profile that does not vary and
  a spacing outside :data:`SPACING_RANGE_M` (a distance unit mistake).
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railride import units
from railride import validation as check
from railride.errors import DataFileError, ParameterError
from railride.io.files import read_text_file
from railride.io.records import column_unit

__all__ = [
    "DISTANCE_COLUMN",
    "LEVEL_COLUMN",
    "MAX_LEVEL_M",
    "SPACING_RANGE_M",
    "SPACING_RTOL",
    "MeasuredProfile",
    "measured_profile",
    "read_profile_csv",
]

DISTANCE_COLUMN = "distance"
"""Base name of the distance column (``distance_m`` or ``distance [unit]``)."""

LEVEL_COLUMN = "longitudinal_level"
"""Base name of the level column (``longitudinal_level_m`` or ``longitudinal_level [mm]``)."""

SPACING_RTOL = 1e-3
"""Relative tolerance of each distance step against a whole multiple of the median step:
0.25 mm at 0.25 m, far beyond float round-off and the rounding of distances written with
4 decimals, far below a real spacing error [-]."""

MAX_LEVEL_M = 0.25
"""Largest magnitude of a longitudinal level accepted [m]. EN 13848-5's immediate-action
limits of the longitudinal level are tens of mm (D1, any speed: at most 35 mm mean to
peak); 250 mm is 7 times that. A value above it is a unit mistake (mm read as m), an
absolute elevation instead of a level, or not a level at all."""

SPACING_RANGE_M: tuple[float, float] = (1e-3, 1.5)
"""Sample spacings accepted [m]: below 1 mm no recording car samples (a distance in m
read as mm); from 1.5 m on, the 3 m wavelengths of EN 13848-5's D1 are not resolved (two
samples per wavelength; recording cars sample every 0.25-0.5 m). Outside: a unit mistake."""

_SPLIT = ","
_FLAT_M = 1e-12  # a level within a picometre of its straight line does not vary [m]


@dataclass(frozen=True, eq=False)
class MeasuredProfile:
    """A measured longitudinal-level profile cut into segments of contiguous samples.

    Attributes
    ----------
    spacing_m : float
        Distance step ``Δ`` between samples [m].
    segment_start_m : tuple of float
        Distance of each segment's first sample [m].
    segment_level_m : tuple of numpy.ndarray
        Each segment's level with its least-squares straight line removed [m].
    source : str
        Where the samples came from (the file path, or ``"arrays"``) [-].
    n_missing : int
        Samples missing in the gaps (missing distances and NaN levels) [-].
    """

    spacing_m: float
    segment_start_m: tuple[float, ...]
    segment_level_m: tuple[NDArray[np.float64], ...] = field(repr=False)
    source: str
    n_missing: int

    @property
    def n_segments(self) -> int:
        """Number of segments [-]."""
        return len(self.segment_level_m)

    @property
    def segment_length_m(self) -> tuple[float, ...]:
        """Length covered by each segment, ``n Δ`` for n samples [m]."""
        return tuple(level.size * self.spacing_m for level in self.segment_level_m)

    @property
    def total_length_m(self) -> float:
        """Length covered by the samples of all segments [m]."""
        return float(sum(self.segment_length_m))

    def segment_distance_m(self, index: int) -> NDArray[np.float64]:
        """Distances of the samples of segment ``index`` [m].

        Parameters
        ----------
        index : int
            Segment number, 0-based [-].

        Returns
        -------
        numpy.ndarray
            ``start + Δ k``, k = 0 .. n−1 [m].
        """
        i = check.integer("index", index, minimum=0)
        if i >= self.n_segments:
            raise check.error("index", index, f"a segment number below {self.n_segments}")
        level = self.segment_level_m[i]
        out: NDArray[np.float64] = self.segment_start_m[i] + self.spacing_m * np.arange(
            level.size, dtype=np.float64)
        return out


def _detrend(level: NDArray[np.float64]) -> NDArray[np.float64]:
    """The level minus its least-squares straight line (the mean for fewer than 2 samples)."""
    if level.size < 2:
        centred: NDArray[np.float64] = level - level.mean()
        return centred
    x = np.arange(level.size, dtype=float)
    slope, intercept = np.polyfit(x, level, 1)
    out: NDArray[np.float64] = level - (slope * x + intercept)
    return out


def measured_profile(distance_m: ArrayLike, level_m: ArrayLike, *, source: str = "arrays",
                     rows: ArrayLike | None = None) -> MeasuredProfile:
    """Check uniformly spaced level samples, cut them at the gaps and detrend each segment.

    Parameters
    ----------
    distance_m : array_like
        Distances of the samples, finite and strictly increasing, shape (n,) [m].
    level_m : array_like
        Longitudinal level at those distances; NaN marks a missing sample, shape (n,) [m].
    source : str, optional
        Name of the data in messages (a file path) [-].
    rows : array_like of int, optional
        The file line of each sample, for messages [-].

    Returns
    -------
    MeasuredProfile
        The segments, each with its linear trend removed [m].

    Raises
    ------
    ParameterError
        (DataFileError for a file) Fewer than 2 samples, non-finite or non-increasing
        distances, a spacing outside :data:`SPACING_RANGE_M`, a step that is not a whole
        multiple of the spacing (tolerance :data:`SPACING_RTOL`), an infinite level, a
        level above :data:`MAX_LEVEL_M`, no two contiguous samples, or a profile that
        does not vary (every segment within 1e-12 m of its straight line).
    """
    kind = ParameterError if rows is None else DataFileError
    s = _float_array("distance_m", distance_m)
    z = _float_array("level_m", level_m)
    line = np.arange(s.size) + 1 if rows is None else np.asarray(rows, dtype=int)

    def where(i: int, column: str) -> str:
        return (f"{source}: line {line[i]}, {column}" if rows is not None
                else f"{column}[{i}]")

    if s.shape != z.shape:
        raise check.error("level_m", f"{z.size} values", f"one level per distance ({s.size})")
    if s.size < 2:
        raise check.error(f"{source}: samples", s.size, "at least 2", kind=kind)
    bad = ~np.isfinite(s)
    if bad.any():
        i = int(np.argmax(bad))
        raise check.error(where(i, "distance"), float(s[i]), "a finite distance in m",
                          kind=kind)
    step = np.diff(s)
    if (step <= 0).any():
        i = int(np.argmax(step <= 0)) + 1
        raise check.error(where(i, "distance"), float(s[i]), "strictly increasing distances",
                          unit="m", hint=f"the previous one is {float(s[i - 1])!r} m",
                          kind=kind)
    spacing = float(np.median(step))
    low, high = SPACING_RANGE_M
    if not low <= spacing < high:
        raise check.error(f"{source}: sample spacing (median distance step)", spacing,
                          f"a spacing of {low:g} m to below {high:g} m (recording cars sample "
                          "every 0.25-0.5 m; 1.5 m leaves the 3 m wavelengths of D1 "
                          "unresolved)", unit="m", hint="check the unit of the distance column",
                          kind=kind)
    multiple = np.rint(step / spacing)
    off = np.abs(step - multiple * spacing) > SPACING_RTOL * spacing
    if off.any():
        i = int(np.argmax(off)) + 1
        raise check.error(
            where(i, "distance"), float(s[i]),
            f"uniformly spaced distances: a step of {spacing:.6g} m (the median step) or a "
            f"whole multiple of it (a gap), within {SPACING_RTOL:g} of the step",
            unit="m", hint=f"the step from {float(s[i - 1])!r} m is {float(step[i - 1]):.6g} m",
            kind=kind)
    if np.isinf(z).any():
        i = int(np.argmax(np.isinf(z)))
        raise check.error(where(i, "longitudinal level"), float(z[i]),
                          "a finite level in m, or NaN / an empty cell for a missing sample",
                          kind=kind)
    big = np.abs(z) > MAX_LEVEL_M
    if big.any():
        i = int(np.argmax(big))
        raise check.error(
            where(i, "longitudinal level"), float(z[i]),
            f"a longitudinal level of at most {MAX_LEVEL_M:g} m in magnitude (EN 13848-5 "
            "limits are tens of mm)", unit="m",
            hint="check the unit of the column (mm read as m?) and that it is a level, "
            "not an absolute elevation", kind=kind)
    finite = np.isfinite(z)
    # A segment starts at every finite sample that does not follow a finite neighbour
    # one step before.
    joined = np.concatenate([[False], (multiple == 1) & finite[:-1] & finite[1:]])
    starts = np.flatnonzero(finite & ~joined)
    ends = np.concatenate([starts[1:], [s.size]])
    segments: list[NDArray[np.float64]] = []
    seg_start: list[float] = []
    for a, b in zip(starts, ends, strict=True):
        run = z[a:b]
        ok = np.isfinite(run)
        keep = run if ok.all() else run[: int(np.argmin(ok))]  # up to the first NaN
        segments.append(_detrend(keep.copy()))
        seg_start.append(float(s[a]))
    if not segments or max(seg.size for seg in segments) < 2:
        raise check.error(f"{source}: longitudinal level", "no 2 contiguous finite samples",
                          "at least one segment of 2 or more finite samples", kind=kind)
    if all(float(np.max(np.abs(seg))) <= _FLAT_M for seg in segments):
        raise check.error(f"{source}: longitudinal level", "a straight line",
                          "a level that varies about its linear trend", kind=kind)
    for seg in segments:
        seg.setflags(write=False)
    expected = int(round((s[-1] - s[0]) / spacing)) + 1
    n_missing = expected - sum(seg.size for seg in segments)
    return MeasuredProfile(spacing_m=spacing, segment_start_m=tuple(seg_start),
                           segment_level_m=tuple(segments), source=source,
                           n_missing=int(n_missing))


def _float_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """A 1-D float array, NaN and inf kept (checked with the file's line numbers later)."""
    if isinstance(value, (str, bytes)):
        raise check.error(name, value, "numbers in m")
    try:
        out = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise check.error(name, value, "numbers in m") from None
    if out.ndim != 1:
        raise check.error(name, value, "a 1-D array of numbers in m",
                          hint=f"got shape {out.shape}")
    return out


def _unit_factor(path: Path, line_no: int, cell: str, base: str) -> float:
    """Factor to metres of a header cell ``base_m``, ``base [unit]`` or ``base (unit)``."""
    name, unit = column_unit(cell)
    example = f"'{base}_m' or '{base} [{'m' if base == DISTANCE_COLUMN else 'mm'}]'"
    if name.lower().removesuffix(f"_{unit}" if unit else "") != base:
        raise check.error(f"{path}: line {line_no} (header)", cell,
                          f"the column {example}", kind=DataFileError)
    if unit is None:
        raise check.error(f"{path}: line {line_no} (header), column {cell!r}: unit",
                          check.MISSING, f"a length unit, e.g. {example}", kind=DataFileError)
    try:
        return units.parse_quantity(f"{path}: column {cell!r}: unit", f"1 {unit}", "m")
    except ParameterError as exc:
        raise DataFileError(str(exc)) from None


def read_profile_csv(path: str | os.PathLike[str]) -> MeasuredProfile:
    """Read a longitudinal-level profile from a CSV file and cut it into segments.

    Format (docs/measured-track.md): lines starting with ``#`` and blank lines are
    ignored; the first other line is the header ``distance_m,longitudinal_level_m``, or with
    units in brackets, e.g. ``distance [m],longitudinal_level [mm]`` (any length unit
    :mod:`railride.units` reads: m, mm, cm, km, um, in, ft; converted, never ignored);
    then one row ``distance,level`` per sample. An empty or ``nan`` level is a missing
    sample. The checks and the segmentation are those of :func:`measured_profile`.

    Parameters
    ----------
    path : str or os.PathLike
        CSV file [-].

    Returns
    -------
    MeasuredProfile
        The detrended segments [m].

    Raises
    ------
    DataFileError
        Missing or unreadable file; a header other than the two columns with length
        units; a row that is not two numbers; and every check of
        :func:`measured_profile`. The message names the file, the line, the value and
        what was expected.
    """
    file, text = read_text_file(path, "CSV file of a profile")
    factors: tuple[float, float] | None = None
    data: list[str] = []
    rows: list[int] = []
    for line_no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if factors is not None:
            data.append(line)
            rows.append(line_no)
            continue
        cells = [c.strip() for c in line.split(_SPLIT)]
        if len(cells) != 2:
            raise check.error(f"{file}: line {line_no} (header)", line,
                              "2 columns, e.g. 'distance_m,longitudinal_level_m' or "
                              "'distance [m],longitudinal_level [mm]'",
                              hint=f"it has {len(cells)}", kind=DataFileError)
        factors = (_unit_factor(file, line_no, cells[0], DISTANCE_COLUMN),
                   _unit_factor(file, line_no, cells[1], LEVEL_COLUMN))
    if factors is None:
        raise check.error(f"{file}: header line", check.MISSING,
                          "a header 'distance_m,longitudinal_level_m' (or with units in "
                          "brackets)", kind=DataFileError)
    values = _parse_rows(file, data, rows)
    return measured_profile(values[:, 0] * factors[0], values[:, 1] * factors[1],
                            source=str(file), rows=rows)


def _parse_rows(file: Path, data: list[str], rows: list[int]) -> NDArray[np.float64]:
    """The rows as an (n, 2) array: numpy's C parser, or cell by cell to name a bad cell."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # e.g. numpy's warning on an empty input
            fast: NDArray[np.float64] = np.loadtxt(data, delimiter=_SPLIT, dtype=np.float64,
                                                   ndmin=2)
        if fast.shape == (len(data), 2) and not np.isnan(fast[:, 0]).any():
            return fast
    except (ValueError, UserWarning):
        pass  # an empty cell, a bad cell or row: read cell by cell for the message
    out = np.empty((len(data), 2))
    for i, (line_no, line) in enumerate(zip(rows, data, strict=True)):
        cells = [c.strip() for c in line.split(_SPLIT)]
        if len(cells) != 2:
            raise check.error(f"{file}: line {line_no}", line, "2 cells (distance, level)",
                              hint=f"it has {len(cells)}", kind=DataFileError)
        out[i, 0] = _cell(file, line_no, "distance", cells[0], missing_ok=False)
        out[i, 1] = _cell(file, line_no, "longitudinal level", cells[1], missing_ok=True)
    return out


def _cell(file: Path, line_no: int, column: str, cell: str, *, missing_ok: bool) -> float:
    if missing_ok and cell.lower() in ("", "nan"):
        return math.nan
    expected = "a number" + (", or empty / nan for a missing sample" if missing_ok else "")
    try:
        value = float(cell)
    except ValueError:
        raise check.error(f"{file}: line {line_no}, {column}", cell, expected,
                          hint="it is not a number", kind=DataFileError) from None
    if math.isnan(value) and not missing_ok:
        raise check.error(f"{file}: line {line_no}, {column}", cell, "a finite distance",
                          kind=DataFileError)
    return value
