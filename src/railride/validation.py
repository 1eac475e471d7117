"""The one place where input values are checked, with one message grammar.

Every stage validates its inputs once, at its public boundary, with the functions of this
module; the stages it calls trust what it passes on. Each function returns the value in
the form the computation uses (a float, a float array, a str) or raises
:class:`~railride.errors.ParameterError`.

Message grammar
---------------
Every message has the form::

    <field> = <value>[ <unit>][ at index <i>]: expected <requirement>[; <hint>]

- ``<field>`` names the input as the user wrote it: a vehicle key (``carbody.mass``), an
  argument (``speed_m_s``); a file reader prefixes its file name (``car.toml: ...``)
  and names a cell by its place (``t.csv: line 4, column 2 (PSD)``).
- ``<value>`` is what was given, as Python's ``repr`` shortened to 60 characters (a
  string keeps its quotes, so ``'1,5 t'`` shows exactly what was read). A plain number
  is followed by the unit it was read in (a bare number is read in SI units). For an
  array, the value is the first offending element, followed by ``at index <i>``.
- ``<requirement>`` states what was expected, with bounds and unit:
  ``a positive, finite value in kg``, ``finite values >= 0 Hz``, ``one of 'a', 'b'``.
  An absent key shows ``(missing)``.
- ``<hint>`` is optional: a likely correction (``did you mean '1.5 t'?``) or a fact
  about the value (``it has units of kg``).

Units in messages are written as the unit parser of :mod:`railride.units` reads them
(``N/m``, ``N s/m``, ``kg m^2``, ``m/s``, ``Hz``), so the expected form can be typed back.

Example: ``carbody.mass = -3.0 kg: expected a positive, finite value in kg``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable
from numbers import Integral, Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railride.errors import ParameterError, PlausibilityWarning, describe

__all__ = [
    "MAX_SPEED_KMH",
    "MIN_SPEED_KMH",
    "MISSING",
    "PLAUSIBLE_SPEED_KMH",
    "boolean",
    "error",
    "finite",
    "finite_array",
    "frequencies_hz",
    "in_range",
    "instance_of",
    "integer",
    "non_negative_finite",
    "number",
    "number_array",
    "one_of",
    "positive_finite",
    "speed_m_s",
    "speeds_m_s",
    "unit_label",
]


MIN_SPEED_KMH = 1.0
"""Slowest speed accepted [km h⁻¹]: below it the comfort band needs track wavelengths of
millimetres, outside every track spectrum, and 1/V overflows for tiny speeds."""

PLAUSIBLE_SPEED_KMH = 600.0
"""Fastest plausible speed [km h⁻¹]: the wheel-rail record is 574.8 km/h (TGV V150, 2007);
above it a :class:`~railride.errors.PlausibilityWarning`."""

MAX_SPEED_KMH = 1200.0
"""Fastest speed accepted [km h⁻¹]: about the speed of sound in air (1235 km/h), twice
the wheel-rail record; no wheel-rail vehicle and no track spectrum reaches it."""


class _Missing:
    """The value of a required key that is absent (shown as ``(missing)``)."""

    def __repr__(self) -> str:
        return "(missing)"


MISSING = _Missing()
"""Pass as the value of an absent key: ``carbody.mass = (missing): expected ...``."""


def unit_label(unit: str | None) -> str:
    """Return ``unit`` as written in messages (``"N*s/m"`` → ``"N s/m"``); ``""`` if none.

    Parameters
    ----------
    unit : str or None
        A unit in pint notation (``"kg*m**2"``), ``"-"``, ``"dimensionless"`` or None.
    """
    if unit is None or unit in ("", "-", "dimensionless"):
        return ""
    return unit.replace("**", "^").replace("*", " ")


def _shown(value: object, unit: str | None, index: tuple[int, ...] | None = None) -> str:
    """The ``<value>[ <unit>][ at index <i>]`` part of a message."""
    text = describe(value)
    label = unit_label(unit)
    if label and isinstance(value, Real) and not isinstance(value, bool):
        text += f" {label}"
    if index is not None:
        text += f" at index {index[0] if len(index) == 1 else index}"
    return text


def error(field: str, value: object, expected: str, *, unit: str | None = None,
          index: tuple[int, ...] | None = None, hint: str | None = None,
          kind: type[ParameterError] = ParameterError) -> ParameterError:
    """Build the ParameterError of the module grammar (the caller raises it).

    Parameters
    ----------
    field : str
        The input's name, e.g. ``"carbody.mass"``.
    value : object
        What was given (for an array: the offending element).
    expected : str
        The requirement, e.g. ``"a positive, finite value in kg"``.
    unit : str, optional
        Unit a plain number was read in; written after the value.
    index : tuple of int, optional
        Position of the offending element in an array.
    hint : str, optional
        Appended after ``"; "``.
    kind : type
        ParameterError or a subclass (e.g. DataFileError for a file's content).

    Returns
    -------
    ParameterError
        ``<field> = <value>[ <unit>][ at index <i>]: expected <expected>[; <hint>]``.
    """
    message = f"{field} = {_shown(value, unit, index)}: expected {expected}"
    if hint:
        message += f"; {hint}"
    return kind(message)


def _in(unit: str | None) -> str:
    label = unit_label(unit)
    return f" in {label}" if label else ""


def _with(unit: str | None) -> str:
    label = unit_label(unit)
    return f" {label}" if label else ""


def _real(field: str, value: object, expected: str) -> float:
    """``value`` as a float if it is a real number (not a bool); ``expected`` in full."""
    if isinstance(value, bool) or not isinstance(value, Real):
        hint = "true/false is not a number" if isinstance(value, (bool, np.bool_)) else None
        raise error(field, value, expected, hint=hint)
    try:
        return float(value)
    except OverflowError:
        raise error(field, value, f"{expected} of magnitude below 1.8e308",
                    hint="this integer is too large for a floating-point number") from None


def number(field: str, value: object, unit: str | None = None) -> float:
    """Return ``value`` as a float if it is a real number (not a bool); finite or not.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : object
        The input.
    unit : str, optional
        Its unit, for messages.
    """
    return _real(field, value, f"a number{_in(unit)}")


def finite(field: str, value: object, unit: str | None = None) -> float:
    """Return ``value`` as a float after checking it is a finite real number."""
    expected = f"a finite value{_in(unit)}"
    x = _real(field, value, expected)
    if not math.isfinite(x):
        raise error(field, value, expected, unit=unit)
    return x


def positive_finite(field: str, value: object, unit: str | None = None, *,
                    what: str = "value") -> float:
    """Return ``value`` as a float after checking it is finite and > 0.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : object
        The input.
    unit : str, optional
        Its unit, for messages.
    what : str
        The quantity's noun in the requirement (``"value"``, ``"speed"``).
    """
    expected = f"a positive, finite {what}{_in(unit)}"
    x = _real(field, value, expected)
    if not (math.isfinite(x) and x > 0.0):
        raise error(field, value, expected, unit=unit)
    return x


def non_negative_finite(field: str, value: object, unit: str | None = None) -> float:
    """Return ``value`` as a float after checking it is finite and >= 0."""
    expected = f"a non-negative, finite value{_in(unit)}"
    x = _real(field, value, expected)
    if not (math.isfinite(x) and x >= 0.0):
        raise error(field, value, expected, unit=unit)
    return x


def in_range(field: str, value: object, unit: str | None, low: float, high: float, *,
             low_closed: bool = True, high_closed: bool = True) -> float:
    """Return ``value`` as a float after checking it lies in an interval.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : object
        The input.
    unit : str or None
        Unit of the value and bounds, for messages.
    low, high : float
        The bounds (may be infinite).
    low_closed, high_closed : bool
        Whether each bound belongs to the interval.
    """
    interval = (f"{'[' if low_closed else '('}{low:g}, {high:g}{']' if high_closed else ')'}"
                f"{_with(unit)}")
    expected = f"a finite value in {interval}"
    x = _real(field, value, expected)
    above = x >= low if low_closed else x > low
    below = x <= high if high_closed else x < high
    if not (math.isfinite(x) and above and below):
        raise error(field, value, expected, unit=unit)
    return x


def integer(field: str, value: object, *, minimum: int | None = None) -> int:
    """Return ``value`` as an int after checking it is an integer (not a bool) >= minimum."""
    bound = "" if minimum is None else f" >= {minimum}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Integral):
        raise error(field, value, f"an integer{bound}")
    n = int(value)
    if minimum is not None and n < minimum:
        raise error(field, value, f"an integer{bound}")
    return n


def boolean(field: str, value: object) -> bool:
    """Return ``value`` after checking it is True or False."""
    if not isinstance(value, (bool, np.bool_)):
        raise error(field, value, "True or False")
    return bool(value)


def one_of(field: str, value: object, options: Iterable[str]) -> str:
    """Return ``value`` after checking it is one of ``options`` (listed in the message)."""
    choices = tuple(options)
    if not isinstance(value, str) or value not in choices:
        raise error(field, value, "one of " + ", ".join(repr(o) for o in choices))
    return value


def instance_of(field: str, value: object, cls: type | tuple[type, ...], expected: str) -> Any:
    """Return ``value`` after checking ``isinstance(value, cls)``; ``expected`` names it."""
    if not isinstance(value, cls):
        raise error(field, value, expected)
    return value


def number_array(field: str, value: ArrayLike, unit: str | None = None, *,
                 allow_infinite: bool = False, minimum: float | None = None,
                 strict: bool = False, ndim: int | None = None, min_size: int = 0,
                 increasing: bool = False, what: str = "values",
                 hint: str | None = None) -> NDArray[np.float64]:
    """Return ``value`` as a float array after checking its shape and elements.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : array_like
        The input (not a string).
    unit : str, optional
        Unit of the elements, for messages.
    allow_infinite : bool
        Accept ±inf (NaN is always refused).
    minimum : float, optional
        Lower bound of the elements.
    strict : bool
        The bound is excluded (elements > minimum).
    ndim : int, optional
        Required number of dimensions.
    min_size : int
        Required minimum number of elements.
    increasing : bool
        Elements strictly increasing (1-D arrays).
    what : str
        Noun of the elements in the requirement.
    hint : str, optional
        Appended to the message of an element out of bounds.
    """
    if isinstance(value, (str, bytes)):
        raise error(field, value, f"numbers{_in(unit)}")
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise error(field, value, f"numbers{_in(unit)}") from None
    if (ndim is not None and array.ndim != ndim) or array.size < min_size:
        shape = " ".join(w for w in ("non-empty" if min_size == 1 else "",
                                     f"{ndim}-D" if ndim is not None else "", "array") if w)
        count = f"at least {min_size} " if min_size > 1 else ""
        article = "an" if shape.startswith("a") else "a"
        raise error(field, value, f"{article} {shape} of {count}{what}{_in(unit)}",
                    hint=f"got shape {array.shape}")
    finite_word = "" if allow_infinite else "finite "
    bound = "" if minimum is None else f" {'>' if strict else '>='} {minimum:g}"
    requirement = f"{finite_word}{what}{bound}{_with(unit) if bound else _in(unit)}"
    bad = np.isnan(array) if allow_infinite else ~np.isfinite(array)
    if minimum is not None:
        with np.errstate(invalid="ignore"):
            bad |= (array <= minimum) if strict else (array < minimum)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise error(field, array[index].item(), requirement, unit=unit,
                    index=index if array.ndim else None, hint=hint)
    if increasing and array.ndim == 1 and array.size > 1:
        steps = np.flatnonzero(np.diff(array) <= 0)
        if steps.size:
            i = int(steps[0]) + 1
            raise error(field, array[i].item(), f"strictly increasing {what}", unit=unit,
                        index=(i,), hint=f"the previous one is {array[i - 1].item()!r}"
                        f"{_with(unit)}")
    return array


def finite_array(field: str, value: ArrayLike, unit: str | None = None, **checks: Any
                 ) -> NDArray[np.float64]:
    """Return ``value`` as a finite float array; ``checks`` as for :func:`number_array`."""
    return number_array(field, value, unit, allow_infinite=False, **checks)


def speeds_m_s(field: str, value: ArrayLike) -> NDArray[np.float64]:
    """Return vehicle speed(s) as a float array (any shape) after checking each is > 0.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : float or array_like
        Speed(s) V [m s⁻¹].
    """
    expected = "a positive, finite speed in m/s"
    if isinstance(value, (str, bytes)):
        raise error(field, value, expected)
    try:
        speed = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise error(field, value, expected) from None
    bad = ~(np.isfinite(speed) & (speed > 0.0))
    if bad.any():
        if speed.ndim == 0:
            raise error(field, speed.item(), expected, unit="m/s")
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise error(field, speed[index].item(), expected, unit="m/s", index=index)
    _speed_ranges(field, speed)
    return speed


def _speed_ranges(field: str, speed: NDArray[np.float64]) -> None:
    """Refuse speeds outside [MIN_SPEED_KMH, MAX_SPEED_KMH]; warn above PLAUSIBLE_SPEED_KMH."""
    kmh = speed * 3.6
    refused = (kmh < MIN_SPEED_KMH) | (kmh > MAX_SPEED_KMH)
    if refused.any():
        index = tuple(int(i) for i in np.argwhere(refused)[0]) if speed.ndim else None
        value = speed[index].item() if index is not None else speed.item()
        raise error(field, value, f"a speed in [{MIN_SPEED_KMH / 3.6:.4g}, "
                    f"{MAX_SPEED_KMH / 3.6:.4g}] m/s ({MIN_SPEED_KMH:g} to {MAX_SPEED_KMH:g} "
                    "km/h)", unit="m/s", index=index,
                    hint=f"{value * 3.6:.6g} km/h is outside what any wheel-rail vehicle runs")
    if (kmh > PLAUSIBLE_SPEED_KMH).any():
        value = float(speed.max())
        message = error(field, value, f"a speed of at most {PLAUSIBLE_SPEED_KMH / 3.6:.4g} m/s "
                        f"({PLAUSIBLE_SPEED_KMH:g} km/h)", unit="m/s",
                        hint=f"{value * 3.6:.6g} km/h is above the wheel-rail record, "
                             "574.8 km/h; computed anyway")
        warnings.warn(str(message), PlausibilityWarning, stacklevel=4)


def speed_m_s(field: str, value: object) -> float:
    """Return one vehicle speed V [m s⁻¹] as a float after checking it is finite and > 0."""
    if np.ndim(value) != 0:  # type: ignore[arg-type]
        raise error(field, value, "one speed in m/s")
    return float(speeds_m_s(field, value))  # type: ignore[arg-type]


def frequencies_hz(field: str, value: ArrayLike) -> NDArray[np.float64]:
    """Return a frequency grid [Hz]: non-empty, 1-D, finite, >= 0, strictly increasing.

    Parameters
    ----------
    field : str
        Name used in messages.
    value : array_like
        Frequencies f [Hz].
    """
    return number_array(field, value, "Hz", minimum=0.0, ndim=1, min_size=1,
                        increasing=True, what="values")
