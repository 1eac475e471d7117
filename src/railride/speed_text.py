"""Speeds as a user types them: one value, a list ``V1,V2,...`` or a range ``START:STOP:STEP``.

The one parser of speed text [km/h], used by the command line (``--speed``) and by study
files (``speeds = "60:300:20"``). Numbers are ASCII decimals as in a quantity string
(:mod:`railride.units`): ``float`` would also read ``1_60`` as 160 and Arabic-Indic digits.
Each value is checked in km/h, as typed (a check in m/s would report a number the user
never wrote), against the speed range of
:mod:`railride.validation`. Errors are :class:`SpeedTextError`, whose ``message`` is the
reason without a field name, so that each caller names the field its own way (the command
line names the option, a study file its key).
"""

from __future__ import annotations

import math

import numpy as np

from railride.errors import ParameterError
from railride.units import kmh_to_m_s
from railride.validation import MAX_SPEED_KMH, MIN_SPEED_KMH

__all__ = ["MAX_SPEEDS", "SpeedTextError", "checked_kmh", "speeds_kmh", "speeds_m_s"]

MAX_SPEEDS = 10_000
"""Most speeds one list or range may expand to [-] (bounded work, issue 10)."""


class SpeedTextError(ParameterError):
    """Speed text that is not one of the accepted forms, or a speed out of range.

    Attributes
    ----------
    message : str
        The reason, without a field name, e.g. ``"'20:300' : expected START:STOP:STEP …"``.
    """

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def checked_kmh(speed_kmh: float) -> float:
    """A speed [km/h] checked positive, finite and within what a wheel-rail vehicle runs.

    Raises
    ------
    SpeedTextError
        Otherwise.
    """
    if not math.isfinite(speed_kmh) or speed_kmh <= 0:
        raise SpeedTextError(f"{speed_kmh:g} km/h: expected a positive number")
    if not MIN_SPEED_KMH <= speed_kmh <= MAX_SPEED_KMH:
        raise SpeedTextError(f"{speed_kmh:g} km/h: expected {MIN_SPEED_KMH:g} to "
                             f"{MAX_SPEED_KMH:g} km/h, what a wheel-rail vehicle can run "
                             "(the record is 574.8 km/h)")
    return speed_kmh


def _number(text: str) -> float:
    """``float(text)`` for ASCII text without ``_`` (ValueError otherwise) [km/h]."""
    if "_" in text or not text.isascii():
        raise ValueError(text)
    return float(text)


def _listed(text: str) -> list[float]:
    values = []
    for item in text.split(","):
        try:
            values.append(_number(item))
        except ValueError:
            raise SpeedTextError(f"{item.strip()!r} in {text!r}: expected numbers in km/h "
                                 "separated by commas") from None
    return values


def _ranged(text: str, max_count: int) -> list[float]:
    try:
        start, stop, step = (_number(p) for p in text.split(":"))
    except ValueError:
        raise SpeedTextError(f"{text!r}: expected START:STOP:STEP in km/h, e.g. "
                             "20:300:10") from None
    if not all(math.isfinite(v) for v in (start, stop, step)) or step <= 0 or stop < start:
        raise SpeedTextError(f"{text!r}: expected finite START <= STOP and STEP > 0 (km/h)")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > max_count:
        raise SpeedTextError(f"{text!r} gives {count} speeds: expected at most {max_count}")
    return [float(v) for v in start + step * np.arange(count)]


def speeds_kmh(text: str, max_count: int = MAX_SPEEDS) -> list[float]:
    """The speeds of ``text`` [km/h], each positive and finite (not yet range-checked).

    Parameters
    ----------
    text : str
        ``"160"``, ``"80,160,200"`` or ``"20:300:10"`` (STOP included when on the grid).
    max_count : int, optional
        Most speeds a list or range may expand to [-].

    Raises
    ------
    SpeedTextError
        For text of none of the three forms, a range that is empty, inverted or longer
        than ``max_count``, a speed that is not positive and finite.
    """
    values = _ranged(text, max_count) if ":" in text else _listed(text)
    for v in values:
        if not math.isfinite(v) or v <= 0:
            raise SpeedTextError(f"{v:g} km/h: expected a positive number")
    return values


def speeds_m_s(text: str, max_count: int = MAX_SPEEDS) -> np.ndarray:
    """The speeds of ``text`` (:func:`speeds_kmh`), each range-checked, in m/s [m s⁻¹]."""
    return np.array([kmh_to_m_s(checked_kmh(v)) for v in speeds_kmh(text, max_count)],
                    dtype=float)
