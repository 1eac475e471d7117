"""Units in the column headers of an acceleration record (CSV or Parquet).

A header names its unit in brackets at the end (``az [g]``, ``az (m/s^2)``, ``t [ms]``) or
by a suffix (``acc_z_m_s2``, ``time_ms``); :func:`column_unit` splits it off and
normalises it, and the factor to SI (m s⁻² for an acceleration, s for a time) comes from
:data:`ACCELERATION_UNITS` and :data:`TIME_UNITS` (g = 9.80665 m s⁻², standard gravity [1]).
Any other unit in a selected column is refused, never ignored. Used by
:mod:`railride.io.records`, which re-exports these names.

References
----------
.. [1] The International System of Units (SI), 9th ed., BIPM, 2019, section 2.3.4
   (standard acceleration of gravity g_n = 9.80665 m s⁻²).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

from railride import validation
from railride.errors import DataFileError

__all__ = ["ACCELERATION_UNITS", "STANDARD_GRAVITY_M_S2", "TIME_UNITS",
           "UNLABELLED_MAX_RMS_M_S2", "check_unlabelled_rms", "column_unit", "factor_to_si",
           "is_time_column"]


STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard gravity g_n, the value of the unit ``g`` in a column header [m s⁻²]."""

UNLABELLED_MAX_RMS_M_S2 = STANDARD_GRAVITY_M_S2
"""Largest RMS (about its mean) of a column read in m s⁻² because its header names no unit
[m s⁻²]: 1 g RMS on a carbody floor is some fifty times EN 12299's "very uncomfortable"
(N_MV 5 at about 0.8 m s⁻²); a record in mm s⁻² read as m s⁻² lands far beyond it. A
column whose header states its unit (``az [m/s^2]``) is taken as stated."""

ACCELERATION_UNITS: dict[str, float] = {
    "m/s2": 1.0, "ms-2": 1.0, "mm/s2": 1e-3, "mms-2": 1e-3, "cm/s2": 1e-2, "cms-2": 1e-2,
    "gal": 1e-2, "g": STANDARD_GRAVITY_M_S2, "gn": STANDARD_GRAVITY_M_S2,
    "g0": STANDARD_GRAVITY_M_S2, "g_n": STANDARD_GRAVITY_M_S2,
}
"""Acceleration units of a column header, normalised (:func:`column_unit`), in m s⁻² [-]."""

TIME_UNITS: dict[str, float] = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6,
                                "μs": 1e-6, "min": 60.0, "h": 3600.0}
"""Time units of a column header, normalised, in seconds [-]."""

_SUFFIX_UNITS = (("_mm_s2", "mm/s2"), ("_cm_s2", "cm/s2"), ("_m_s2", "m/s2"), ("_mm_s", "mm/s"),
                 ("_m_s", "m/s"), ("_ms", "ms"), ("_mm", "mm"), ("_rad", "rad"), ("_hz", "hz"),
                 ("_deg", "deg"), ("_g", "g"), ("_m", "m"), ("_s", "s"))
"""Unit suffixes of a header without brackets, longest first (``acc_z_m_s2``)."""

_ACCELERATION_HELP = "m/s^2, mm/s^2, cm/s^2 or g (9.80665 m/s^2)"


def _normalise_unit(text: str) -> str:
    out = text.strip().lower().replace(" ", "").replace("**", "^").replace("*", "")
    for old, new in (("²", "2"), ("⁻", "-"), ("·", ""), ("^", "")):
        out = out.replace(old, new)
    return out


def column_unit(name: str) -> tuple[str, str | None]:
    """Split a column header into its base name and its unit (normalised), if it has one.

    A unit is read from brackets at the end (``az [g]``, ``az (m/s^2)``) or from a unit
    suffix (``acc_z_m_s2``, ``time_ms``, ``eta1_m``). Normalised: lower case, no spaces,
    ``^`` and ``**`` dropped, ``²`` → ``2`` (``m/s^2`` → ``m/s2``, ``m s^-2`` → ``ms-2``).

    Parameters
    ----------
    name : str
        The header cell.

    Returns
    -------
    tuple of (str, str or None)
        Base name (the whole name for a suffix form) and unit; None when none is written.
    """
    text = name.strip()
    for left, right in (("[", "]"), ("(", ")")):
        if text.endswith(right) and left in text:
            i = text.rindex(left)
            return text[:i].strip(), _normalise_unit(text[i + 1: -1])
    lowered = text.lower()
    for suffix, unit in _SUFFIX_UNITS:
        if lowered.endswith(suffix) and len(lowered) > len(suffix):
            return text, unit
    return text, None


def factor_to_si(path: Path, name: str, kind: Literal["acceleration", "time"]) -> float:
    """Factor to m s⁻² (acceleration) or s (time) of a column from its header unit.

    Parameters
    ----------
    path : pathlib.Path
        The record (for the message).
    name : str
        The column header.
    kind : {"acceleration", "time"}
        What the column holds.

    Returns
    -------
    float
        The factor; 1.0 for a header without a unit [m s⁻² or s per header unit].

    Raises
    ------
    DataFileError
        A unit that is not one of ``kind``.
    """
    _, unit = column_unit(name)
    table = ACCELERATION_UNITS if kind == "acceleration" else TIME_UNITS
    if unit is None:
        return 1.0
    if unit in table:
        return table[unit]
    expected = (f"an acceleration unit: {_ACCELERATION_HELP}" if kind == "acceleration"
                else "a time unit: s, ms, us, min or h")
    hint = "a unit in the header is converted, never ignored"
    if (kind == "acceleration" and unit in TIME_UNITS) or unit in ("m/s", "mm/s", "m", "mm"):
        hint = f"{unit!r} is not an acceleration; choose an acceleration column"
    raise validation.error(f"{path}: column {name!r}: unit", unit, expected, hint=hint,
                           kind=DataFileError)


def is_time_column(name: str) -> bool:
    """True for a time column: ``time_s``, a name starting with ``time``, or ``t [unit]``.

    Parameters
    ----------
    name : str
        The column header.

    Returns
    -------
    bool
        Whether it names the time.
    """
    base, unit = column_unit(name)
    lowered = base.lower()
    return lowered == "time_s" or lowered.startswith("time") or (
        lowered == "t" and unit is not None)


def check_unlabelled_rms(path: Path, mean_squares: Mapping[str, float]) -> None:
    """Refuse a column without a unit whose RMS no carbody ride has (a unit mistake).

    Parameters
    ----------
    path : pathlib.Path
        The record (for the message).
    mean_squares : mapping of str to float
        Column header -> its mean square about its mean, read in m s⁻² [(m s⁻²)²].

    Raises
    ------
    DataFileError
        If a header names no unit and its RMS exceeds :data:`UNLABELLED_MAX_RMS_M_S2`.
    """
    for name, mean_square in mean_squares.items():
        rms = math.sqrt(mean_square)
        if column_unit(name)[1] is not None or rms <= UNLABELLED_MAX_RMS_M_S2:
            continue
        raise validation.error(
            f"{path}: column {name!r}: RMS", rms, f"at most {UNLABELLED_MAX_RMS_M_S2:g} "
            "m/s^2 (1 g) for a column read in m/s^2 because its header names no unit",
            unit="m/s^2", hint=f"{rms / STANDARD_GRAVITY_M_S2:.3g} g RMS is beyond any "
            f"carbody's ride: a record in mm/s^2 or cm/s^2? Name the unit in the header, "
            f"e.g. '{name} [mm/s^2]', '{name} [g]' or '{name} [m/s^2]'", kind=DataFileError)
