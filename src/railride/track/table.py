"""User track spectra read from CSV tables (format: docs/track-tables.md).

The file states the variance convention of its PSD (``# convention: one-sided``,
``two-sided`` or ``railride``, or the same word in the PSD column's name); the table is
converted once, on reading, to railride's convention (eqs 62-64 of the paper; see
:mod:`railride.track.spectra` and docs/theory.md "Track irregularities"): spatial PSD
S(Ω) [m² (rad m⁻¹)⁻¹] with variance (1/π)∫₀^∞ S dΩ. A file that does not state it is read
as one-sided, as railride 0.1 did, with an AccuracyWarning.
"""

from __future__ import annotations

import math
import os
import re
import warnings
from pathlib import Path

import numpy as np

from railride import validation as check
from railride.errors import AccuracyWarning, DataFileError
from railride.io.files import read_text_file
from railride.track import constants as const
from railride.track.spectra import (
    FrequencyUnit,
    Sidedness,
    TabulatedSpectrum,
    psd_to_railride,
    to_wavenumber_rad_m,
)

__all__ = ["CONVENTION_WORDS", "DEFAULT_CONVENTION", "read_track_spectrum_csv"]

CONVENTION_WORDS: dict[str, Sidedness] = {
    "one-sided": "one-sided",
    "two-sided": "two-sided",
    "railride": "railride",
    "paper": "railride",
}
"""Words a file may state its PSD convention with (``paper`` = ``railride``)."""

DEFAULT_CONVENTION: Sidedness = "one-sided"
"""Convention assumed, with an AccuracyWarning, for a file that states none (railride 0.1)."""

_CONVENTIONS_EXPLAINED = (
    "one-sided (variance = integral from 0 to inf of P over the file's frequency), "
    "two-sided (variance = integral from -inf to inf = 2 x that from 0), or railride, "
    "alias paper (variance = (1/pi) x integral from 0 to inf of P dOmega, eq 68 of "
    "Dumitriu 2015)"
)
_CONVENTION_LINE_RE = re.compile(r"^#\s*convention\s*[:=](?P<word>.*)$", re.IGNORECASE)
_CONVENTION_IN_LABEL_RE = re.compile(r"(?<![\w-])(one-sided|two-sided|railride|paper)(?![\w-])",
                                     re.IGNORECASE)

_FREQ_UNITS: dict[str, FrequencyUnit] = {
    "rad/m": "rad/m",
    "cycle/m": "cycle/m",
    "1/m": "cycle/m",
    "m^-1": "cycle/m",
}
_TWO_PI = 2.0 * math.pi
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


def _read_header(
    path: Path, line_no: int, line: str
) -> tuple[FrequencyUnit, FrequencyUnit, float, Sidedness | None]:
    cells = _SPLIT_RE.split(line.strip())
    example = "e.g. 'wavenumber [rad/m], psd [m^2/(rad/m)]'"
    if len(cells) != 2:
        raise check.error(f"{path}: line {line_no} (header)", line.strip(),
                          f"2 columns naming their units, {example}",
                          hint=f"it has {len(cells)} column(s)", kind=DataFileError)
    units = []
    labels = []
    for column, cell in enumerate(cells, start=1):
        match = _HEADER_CELL_RE.match(cell)
        if match is None:
            raise check.error(f"{path}: line {line_no}, column {column} (header)", cell,
                              f"a column name with its unit in square brackets, {example}",
                              kind=DataFileError)
        units.append(_normalise_unit(match["unit"]))
        labels.append(match["label"])
    freq_unit = _FREQ_UNITS.get(units[0])
    if freq_unit is None:
        raise check.error(f"{path}: line {line_no}, column 1 (spatial-frequency unit)",
                          units[0], f"one of {_VALID_FREQ}", kind=DataFileError)
    psd_match = _PSD_UNIT_RE.match(units[1])
    if psd_match is None:
        raise check.error(f"{path}: line {line_no}, column 2 (PSD unit)", units[1],
                          f"one of {_VALID_PSD}", kind=DataFileError)
    words = {CONVENTION_WORDS[w.lower()] for w in _CONVENTION_IN_LABEL_RE.findall(labels[1])}
    if len(words) > 1:
        raise check.error(f"{path}: line {line_no}, column 2 (PSD name)", cells[1].strip(),
                          "at most one convention word in the PSD column's name",
                          hint="it names " + " and ".join(sorted(words)), kind=DataFileError)
    label_convention = words.pop() if words else None
    return (freq_unit, _FREQ_UNITS[psd_match["freq"]], _LENGTH2_UNITS[psd_match["len"]],
            label_convention)


def _convention_line(path: Path, line_no: int, word: str) -> Sidedness:
    """Read the word of a ``# convention: <word>`` line."""
    key = word.strip().lower()
    if key not in CONVENTION_WORDS:
        raise check.error(f"{path}: line {line_no} (convention)", word.strip(),
                          f"one of {_CONVENTIONS_EXPLAINED}", kind=DataFileError)
    return CONVENTION_WORDS[key]


def _resolve_convention(path: Path, stated: tuple[int, Sidedness] | None,
                        header_line: int, label: Sidedness | None) -> Sidedness:
    """The file's convention: the comment line's and the PSD name's must agree."""
    if stated is not None and label is not None and stated[1] != label:
        raise check.error(
            f"{path}: line {header_line}, column 2 (PSD name)", label,
            f"the convention of line {stated[0]} ({stated[1]!r})",
            hint="the header contradicts the '# convention:' line; state it once",
            kind=DataFileError)
    if stated is not None:
        return stated[1]
    if label is not None:
        return label
    warnings.warn(
        f"{path}: the PSD convention is not stated; read as {DEFAULT_CONVENTION} "
        "(variance = integral from 0 to inf of P over the file's frequency), as railride 0.1 "
        "did. State it with a line '# convention: one-sided', 'two-sided' or 'railride' "
        "(docs/track-tables.md): a table in the paper's (railride) convention read as "
        "one-sided gives RMS values sqrt(pi) times too high",
        AccuracyWarning, stacklevel=2)  # one location: shown once per file and run
    return DEFAULT_CONVENTION


def _check_plausible(file: Path, rows: list[int], freq: list[float], psd: list[float],
                     wavenumber: np.ndarray, spatial: np.ndarray) -> None:
    """Refuse values no track has (a unit mistake) or that overflow once converted."""
    lo, hi = const.TABLE_WAVENUMBER_RANGE_RAD_M
    bad = ~((wavenumber >= lo) & (wavenumber <= hi))
    if bad.any():
        i = int(np.argmax(bad))
        raise check.error(
            f"{file}: line {rows[i]}, column 1 (spatial frequency)", freq[i],
            f"a wavenumber of {lo:g}..{hi:g} rad/m (wavelengths {_TWO_PI / hi:.2g} m to "
            f"{_TWO_PI / lo:.2g} m)", hint=f"it is {wavenumber[i]:.4g} rad/m; check the unit",
            kind=DataFileError)
    share = spatial * wavenumber / math.pi
    bad = ~(np.isfinite(share) & (spatial > 0.0) & (share <= const.TABLE_MAX_OCTAVE_VARIANCE_M2))
    if bad.any():
        i = int(np.argmax(bad))
        raise check.error(
            f"{file}: line {rows[i]}, column 2 (PSD)", psd[i],
            f"a PSD whose variance per unit ln(wavenumber), S Omega / pi, is > 0 and <= "
            f"{const.TABLE_MAX_OCTAVE_VARIANCE_M2:g} m^2 (1 m RMS: no track is rougher)",
            hint=f"it gives {share[i]:.4g} m^2; check the unit (mm^2 or m^2) and the convention",
            kind=DataFileError)


def read_track_spectrum_csv(
    path: str | os.PathLike[str], *, extrapolate: bool = False
) -> TabulatedSpectrum:
    """Read a user track spectrum from a CSV table and convert it to railride's convention.

    File format (docs/track-tables.md): lines starting with ``#`` and blank lines are
    ignored, except one optional line ``# convention: <word>`` stating the PSD's variance
    convention, ``<word>`` one of (see :data:`~railride.track.spectra.Sidedness`):

    - ``one-sided``: variance = ∫₀^∞ P dx over the file's frequency variable x;
    - ``two-sided``: variance = ∫₋∞^∞ P dx = 2 ∫₀^∞ P dx;
    - ``railride`` (alias ``paper``): variance = (1/π) ∫₀^∞ P dΩ, eq 68 of [1]_.

    The word may instead (or also, if it agrees) stand in the PSD column's name, e.g.
    ``psd two-sided [m^2/(cycle/m)]``. A file that states none is read as one-sided (as
    railride 0.1 did) with an AccuracyWarning. The first other line is a header of two
    cells, each naming its unit in square brackets, e.g. ``wavenumber [rad/m], psd
    [m^2/(rad/m)]``. Column 1 is the spatial frequency in ``rad/m`` or ``cycle/m``
    (``cycles/m`` or ``1/m``, i.e. 1/wavelength); column 2 the PSD in ``m^2/(rad/m)``,
    ``m^2/(cycle/m)``, ``mm^2/(rad/m)`` or ``mm^2/(cycle/m)``. Cells are separated by
    commas (semicolons or tabs also accepted). At least two rows with positive, finite,
    strictly increasing frequencies and positive PSD values.

    The PSD is converted with :func:`psd_to_railride` (after mm² -> m²; per rad/m:
    ``S = π P`` one-sided, ``2 π P`` two-sided, ``P`` railride; per cycle/m divide by
    2π) and the frequency with :func:`to_wavenumber_rad_m`. Outside the table the
    spectrum is zero, with an AccuracyWarning (see
    :class:`~railride.track.spectra.TabulatedSpectrum`), unless ``extrapolate``.

    Parameters
    ----------
    path : str or os.PathLike
        CSV file [-].
    extrapolate : bool, optional
        Continue the end segments log-log linearly beyond the table instead of taking
        the spectrum as zero there [-].

    Returns
    -------
    TabulatedSpectrum
        Log-log interpolated spectrum named ``"file:<path>"`` [m² (rad m⁻¹)⁻¹].

    Raises
    ------
    DataFileError
        Missing file, missing or unknown header units, an unknown convention word, a
        convention stated twice or contradicted by the PSD column's name, non-numeric
        or non-positive cells, unsorted or duplicate frequencies, fewer than 2 rows, and
        values no track has once converted (a wavenumber outside
        ``constants.TABLE_WAVENUMBER_RANGE_RAD_M``, ``S Omega / pi`` above
        ``constants.TABLE_MAX_OCTAVE_VARIANCE_M2`` or underflowing to 0). The message
        names the file, the line and column, the value and what was expected.

    Warns
    -----
    AccuracyWarning
        The file does not state its convention (read as one-sided).

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """
    check.boolean("extrapolate", extrapolate)
    file, text = read_text_file(path, "CSV file of a track spectrum")

    header: tuple[FrequencyUnit, FrequencyUnit, float, Sidedness | None] | None = None
    header_line = 0
    stated: tuple[int, Sidedness] | None = None
    freq: list[float] = []
    psd: list[float] = []
    rows: list[int] = []
    previous_line = 0
    for line_no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        convention = _CONVENTION_LINE_RE.match(line)
        if convention is not None:
            if stated is not None:
                raise check.error(f"{file}: line {line_no} (convention)", line,
                                  "the convention stated once",
                                  hint=f"line {stated[0]} states it already",
                                  kind=DataFileError)
            stated = (line_no, _convention_line(file, line_no, convention["word"]))
            continue
        if not line or line.startswith("#"):
            continue
        if header is None:
            header = _read_header(file, line_no, line)
            header_line = line_no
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
        if freq and values[0] <= freq[-1] * (1.0 + const.TABLE_MIN_RELATIVE_STEP):
            relation = ("duplicates" if values[0] == freq[-1] else "is below"
                        if values[0] < freq[-1] else "is within a relative "
                        f"{const.TABLE_MIN_RELATIVE_STEP:g} of")
            raise check.error(
                f"{file}: line {line_no}, column 1 (spatial frequency)", cells[0],
                f"strictly increasing frequencies, each more than a relative "
                f"{const.TABLE_MIN_RELATIVE_STEP:g} above the previous",
                hint=f"it {relation} the previous value {freq[-1]!r} (line {previous_line})",
                kind=DataFileError)
        freq.append(values[0])
        psd.append(values[1])
        rows.append(line_no)
        previous_line = line_no
    if header is None:
        raise check.error(
            f"{file}: header line", check.MISSING, "a header naming the units in square "
            "brackets, e.g. 'wavenumber [rad/m], psd [m^2/(rad/m)]'", kind=DataFileError)
    if len(freq) < 2:
        raise check.error(f"{file}: data rows", len(freq), "at least 2", kind=DataFileError)
    freq_unit, psd_per, length2, label_convention = header
    sidedness = _resolve_convention(file, stated, header_line, label_convention)
    wavenumber = to_wavenumber_rad_m(np.array(freq), freq_unit)
    spatial = psd_to_railride(np.array(psd) * length2, frequency_unit=psd_per, sidedness=sidedness)
    _check_plausible(file, rows, freq, psd, wavenumber, spatial)
    return TabulatedSpectrum(
        name=f"file:{file}",
        wavenumber_range_rad_m=None,
        wavenumber_table_rad_m=wavenumber,
        psd_table_m2_rad_m=spatial,
        extrapolate=extrapolate,
    )


