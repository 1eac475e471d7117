"""User track spectra read from CSV tables.

The table is converted once, on reading, to railride's convention (eqs 62-64 of the paper;
see :mod:`railride.track.spectra` and docs/theory.md "Track irregularities"): spatial PSD
S(Ω) [m² (rad m⁻¹)⁻¹] with variance (1/π)∫₀^∞ S dΩ.
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np

from railride import validation as check
from railride.errors import DataFileError
from railride.track import constants as const
from railride.track.spectra import (
    FrequencyUnit,
    TabulatedSpectrum,
    psd_to_railride,
    to_wavenumber_rad_m,
)

__all__ = ["read_track_spectrum_csv"]

_FREQ_UNITS: dict[str, FrequencyUnit] = {
    "rad/m": "rad/m",
    "cycle/m": "cycle/m",
    "1/m": "cycle/m",
    "m^-1": "cycle/m",
}
_LENGTH2_UNITS: dict[str, float] = {"m^2": 1.0, "mm^2": const.MM2_TO_M2}
_PSD_UNIT_RE = re.compile(r"^(?P<len>m\^2|mm\^2)/\((?P<freq>rad/m|cycle/m|1/m)\)$")
_HEADER_CELL_RE = re.compile(r"^(?P<label>[^\[\]]*)\[(?P<unit>[^\[\]]+)\]\s*$")
_SPLIT_RE = re.compile(r"\s*[,;\t]\s*")
_VALID_FREQ = "'rad/m', 'cycle/m' (or 'cycles/m', '1/m')"
_VALID_PSD = (
    "'m^2/(rad/m)', 'm^2/(cycle/m)', 'mm^2/(rad/m)', 'mm^2/(cycle/m)' (cycle/m may be "
    "written 1/m)"
)


def _normalise_unit(unit: str) -> str:
    text = unit.strip().lower().replace(" ", "").replace("**", "^").replace("²", "^2")
    return text.replace("cycles", "cycle").replace("m2", "m^2").replace("^^", "^")


def _read_header(path: Path, line_no: int, line: str) -> tuple[FrequencyUnit, FrequencyUnit, float]:
    cells = _SPLIT_RE.split(line.strip())
    example = "e.g. 'wavenumber [rad/m], psd [m^2/(rad/m)]'"
    if len(cells) != 2:
        raise check.error(f"{path}: line {line_no} (header)", line.strip(),
                          f"2 columns naming their units, {example}",
                          hint=f"it has {len(cells)} column(s)", kind=DataFileError)
    units = []
    for column, cell in enumerate(cells, start=1):
        match = _HEADER_CELL_RE.match(cell)
        if match is None:
            raise check.error(f"{path}: line {line_no}, column {column} (header)", cell,
                              f"a column name with its unit in square brackets, {example}",
                              kind=DataFileError)
        units.append(_normalise_unit(match["unit"]))
    freq_unit = _FREQ_UNITS.get(units[0])
    if freq_unit is None:
        raise check.error(f"{path}: line {line_no}, column 1 (spatial-frequency unit)",
                          units[0], f"one of {_VALID_FREQ}", kind=DataFileError)
    psd_match = _PSD_UNIT_RE.match(units[1])
    if psd_match is None:
        raise check.error(f"{path}: line {line_no}, column 2 (PSD unit)", units[1],
                          f"one of {_VALID_PSD}", kind=DataFileError)
    return freq_unit, _FREQ_UNITS[psd_match["freq"]], _LENGTH2_UNITS[psd_match["len"]]


def read_track_spectrum_csv(
    path: str | os.PathLike[str], *, extrapolate: bool = False
) -> TabulatedSpectrum:
    """Read a user track spectrum from a CSV table and convert it to railride's convention.

    File format: lines starting with ``#`` and blank lines are ignored. The first other
    line is a header of two cells, each naming its unit in square brackets, e.g.
    ``wavenumber [rad/m], psd [m^2/(rad/m)]``. Column 1 is the spatial frequency in
    ``rad/m`` or ``cycle/m`` (``cycles/m`` or ``1/m``, i.e. 1/wavelength); column 2 the
    PSD in ``m^2/(rad/m)``, ``m^2/(cycle/m)``, ``mm^2/(rad/m)`` or ``mm^2/(cycle/m)``.
    Cells are separated by commas (semicolons or tabs also accepted). At least two rows
    with positive, finite, strictly increasing frequencies and positive PSD values.

    Convention assumed for the user's PSD: ONE-SIDED over its own frequency variable,
    variance = int_0^inf PSD d(frequency). It is converted with
    :func:`psd_to_railride` (``S = pi * PSD`` per rad/m, ``S = PSD / 2`` per cycle/m,
    after mm^2 -> m^2) and the frequency with :func:`to_wavenumber_rad_m`.

    Parameters
    ----------
    path : str or os.PathLike
        CSV file [-].
    extrapolate : bool, optional
        Continue the end segments log-log linearly beyond the table instead of raising
        ParameterError there [-].

    Returns
    -------
    TabulatedSpectrum
        Log-log interpolated spectrum named ``"file:<path>"`` [m^2/(rad/m)].

    Raises
    ------
    DataFileError
        Missing file, missing or unknown header units, non-numeric or non-positive
        cells, unsorted or duplicate frequencies, fewer than 2 rows. The message names
        the file, the line and column, the value and what was expected.
    """
    check.boolean("extrapolate", extrapolate)
    file = Path(path)
    if not file.is_file():
        raise check.error(str(file), check.MISSING, "an existing CSV file of a track spectrum",
                          hint="the file does not exist", kind=DataFileError)
    try:
        text = file.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise check.error(str(file), "(unreadable)", "a CSV file of UTF-8 text",
                          hint=str(exc), kind=DataFileError) from exc

    header: tuple[FrequencyUnit, FrequencyUnit, float] | None = None
    freq: list[float] = []
    psd: list[float] = []
    previous_line = 0
    for line_no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if header is None:
            header = _read_header(file, line_no, line)
            continue
        cells = _SPLIT_RE.split(line)
        if len(cells) != 2:
            raise check.error(f"{file}: line {line_no}", line,
                              "2 cells (spatial frequency, PSD)",
                              hint=f"it has {len(cells)} cell(s)", kind=DataFileError)
        values = []
        for column, cell in enumerate(cells, start=1):
            place = (f"{file}: line {line_no}, column {column} "
                     f"({'spatial frequency' if column == 1 else 'PSD'})")
            try:
                value = float(cell)
            except ValueError:
                raise check.error(place, cell, "a finite number > 0",
                                  hint="it is not a number", kind=DataFileError) from None
            if not (math.isfinite(value) and value > 0.0):
                raise check.error(place, cell, "a finite number > 0", kind=DataFileError)
            values.append(value)
        if freq and values[0] <= freq[-1]:
            relation = "duplicates" if values[0] == freq[-1] else "is below"
            raise check.error(
                f"{file}: line {line_no}, column 1 (spatial frequency)", cells[0],
                "strictly increasing frequencies",
                hint=f"it {relation} the previous value {freq[-1]!r} (line {previous_line})",
                kind=DataFileError)
        freq.append(values[0])
        psd.append(values[1])
        previous_line = line_no
    if header is None:
        raise check.error(
            f"{file}: header line", check.MISSING, "a header naming the units in square "
            "brackets, e.g. 'wavenumber [rad/m], psd [m^2/(rad/m)]'", kind=DataFileError)
    if len(freq) < 2:
        raise check.error(f"{file}: data rows", len(freq), "at least 2", kind=DataFileError)
    freq_unit, psd_per, length2 = header
    wavenumber = to_wavenumber_rad_m(np.array(freq), freq_unit)
    spatial = psd_to_railride(
        np.array(psd) * length2, frequency_unit=psd_per, sidedness="one-sided"
    )
    return TabulatedSpectrum(
        name=f"file:{file}",
        wavenumber_range_rad_m=None,
        wavenumber_table_rad_m=wavenumber,
        psd_table_m2_rad_m=spatial,
        extrapolate=extrapolate,
    )


