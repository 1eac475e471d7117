"""Unit handling at the boundary of the library.

railride computes in SI units only. This module is the one place where user-facing
quantities (strings such as ``"300 kN/m"``, speeds in km/h) are converted to SI. The
`pint` units library [1] supplies the unit names, their factors and dimensions; the
string itself is read by a strict parser here and never evaluated as an expression.

Quantity strings
----------------
A quantity string is, in full and nothing else (at most :data:`MAX_QUANTITY_LENGTH`
characters)::

    quantity := [sign] number [whitespace] [unit]
    number   := digits ["." [digits]] | "." digits, then optionally (e|E) [sign] digits
    unit     := ["/"] term            a leading "/" means "per": "600 /minute"
    term     := factor ((" " | "*" | "·" | "/") factor)*
    factor   := (name | "(" term ")") [power]
    power    := ("^" | "**") [sign] 1-2 digits | superscript digits, e.g. ² or ⁻²

Operators are read left to right, as pint reads them: ``"N/m s"`` is N s/m; write
``"N/(m s)"`` for the other. ``digits`` are ASCII digits. ``name`` is one pint unit name,
with or without an SI prefix (``kg``, ``t``, ``kN``, ``MN``, ``Hz``, ``rpm``,
``minute``, ``%``). Accepted: ``"300 kN/m"``, ``"15 kN*s/m"``,
``"15 N/(m/s)"``, ``"1.97e6 kg m^2"``, ``"9.81 m s⁻²"``, ``"34 t"``. Refused: decimal
commas (``"1,5 t"``), thousands separators (``"34 000 kg"``, ``"34.000,5 kg"``), lists
(``"300 kN/m, 2"``), arithmetic (``"9**9**9 kg"``, ``"2*3 kg"``), ``inf`` and ``nan``.

A plain number (or a string holding only a number) is read in the SI unit of the field.

Angles
------
pint treats the radian as dimensionless, so ``"62.83 rad/s"`` would convert to 62.83 Hz
(a factor 2π wrong). Here the angle content of a unit (its power of radian: 1 for
``rad/s``, ``rpm``, ``deg/s``, ``cycle/s``; 0 for ``Hz``, ``1/s``) is tracked: a value
is converted only if its angle power equals the target's, or if it is an angular
frequency [rad s⁻¹] given for a frequency in cycles [Hz] or the reverse, which is
converted with 2π rad per cycle (``"62.83 rad/s"`` = 10 Hz, ``"600 rpm"`` = 10 Hz).
Anything else with an angle (``"0.02 rad"`` for a damping ratio) is refused.

References
----------
.. [1] pint contributors, "Pint: makes units easy", https://pint.readthedocs.io
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from numbers import Real
from typing import TYPE_CHECKING, Any

import numpy as np

from railride.validation import error, unit_label

if TYPE_CHECKING:
    import pint

__all__ = [
    "KMH_PER_M_S",
    "MAX_QUANTITY_LENGTH",
    "kmh_to_m_s",
    "m_s_to_kmh",
    "parse_quantity",
    "to_si",
    "unit_registry",
]

KMH_PER_M_S = 3.6
"""Kilometres per hour in one metre per second [km h⁻¹ / (m s⁻¹)] (exact)."""

MAX_QUANTITY_LENGTH = 200
"""Longest quantity string read; checked before any parsing [characters]."""

_MAX_DEPTH = 4  # nested parentheses in a unit
_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
_TOKEN = re.compile(
    r"(?P<name>[A-Za-zµμΩÅ°%_][A-Za-z0-9µμΩÅ°_]*)"
    r"|(?P<power>(?:\^|\*\*)[+-]?\d+)"
    r"|(?P<super>⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)"
    r"|(?P<op>[*·/()])"
    r"|(?P<space>\s+)",
    re.ASCII,
)
_SUPERSCRIPTS = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")
_LEADING_DIGITS = re.compile(r"([+-]?\d(?:[\d ,.'’_\u00a0\u202f]*\d)?)(.*)", re.DOTALL)
_GROUPING = re.compile(r"[ '’_\u00a0\u202f]")
_THOUSANDS = re.compile(r"[+-]?\d{1,3}(?:[ '’_\u00a0\u202f]\d{3})+(?:\.\d+)?")
_NON_FINITE = re.compile(r"^\s*[+-]?(inf|infinity|nan)\b", re.IGNORECASE)
_EXAMPLES = "e.g. '1.5', '300 kN/m', '15 kN*s/m', '1.97e6 kg m^2'"


@lru_cache(maxsize=1)
def unit_registry() -> pint.UnitRegistry:
    """Return the shared pint unit registry (created on first use).

    pint is imported here, not at module level: only a quantity string with a unit needs
    it, so a vehicle file of plain SI numbers, and every command that reads one, never
    loads it. Its cost, measured: the import 0.2 s (half of it dask, which pint loads when
    installed, for quantities of dask arrays: in railride's own command-line process pint
    is imported without it) and the registry 0.16 s, 0.03 s from pint's disk cache of
    its parsed definitions (``cache_folder=":auto:"``, the user's cache folder; without
    the cache if it cannot be used).
    """
    pint = _import_pint()
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable or damaged cache: parse the definitions afresh
        return pint.UnitRegistry()


def _import_pint() -> Any:
    """``import pint``; in railride's command-line process without pint's dask support."""
    import sys

    import railride

    if not railride._command_line_process or "dask" in sys.modules or "pint" in sys.modules:
        import pint

        return pint
    sys.modules["dask"] = None  # type: ignore[assignment]  # find_spec("dask") -> None
    try:
        import pint
    finally:
        del sys.modules["dask"]  # a later "import dask" finds the real one
    return pint


class _UnitSyntaxError(Exception):
    """The unit part does not follow the grammar (message: what is wrong)."""


def _tokens(text: str) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            raise _UnitSyntaxError(f"{text[pos]!r} at position {pos + 1} of the unit")
        kind = match.lastgroup or ""
        if kind == "super":
            out.append(("power", match.group().translate(_SUPERSCRIPTS)))
        elif kind == "power":
            out.append(("power", match.group().lstrip("^*")))
        elif kind != "space":
            out.append((kind, match.group()))
        elif out and text[match.end():match.end() + 1] not in ("", "*", "·", "/", ")", "^"):
            out.append(("op", " "))  # juxtaposition multiplies: "kg m^2"
        pos = match.end()
    # A space next to an explicit operator is not a product.
    return [t for i, t in enumerate(out)
            if not (t == ("op", " ") and i > 0 and out[i - 1][1] in ("*", "·", "/", "("))]


class _UnitParser:
    """Recursive-descent reader of the unit grammar into a pint Unit (names only)."""

    def __init__(self, tokens: list[tuple[str, str]]) -> None:
        self.tokens = tokens
        self.pos = 0
        self.ureg = unit_registry()
        self.names: set[str] = set()
        self.ratio: str | None = None

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def parse(self) -> pint.Unit:
        unit = self.ureg.Unit("dimensionless")
        if self.peek() == ("op", "/"):
            self.pos += 1
            unit = unit / self.term(0)
        else:
            unit = self.term(0)
        if self.peek() is not None:
            raise _UnitSyntaxError(f"unexpected {self.peek()[1]!r} in the unit")  # type: ignore[index]
        return unit

    def term(self, depth: int) -> pint.Unit:
        unit = self.factor(depth)
        while (token := self.peek()) is not None and token[0] == "op" and token[1] != ")":
            if token[1] == "(":
                raise _UnitSyntaxError("'(' after a unit; expected an operator")
            self.pos += 1
            right = self.factor(depth)
            unit = unit / right if token[1] == "/" else unit * right
        return unit

    def factor(self, depth: int) -> pint.Unit:
        import pint  # loaded already by unit_registry(); a name lookup here

        token = self.peek()
        if token is None:
            raise _UnitSyntaxError("the unit ends after an operator")
        self.pos += 1
        if token == ("op", "("):
            if depth >= _MAX_DEPTH:
                raise _UnitSyntaxError(f"more than {_MAX_DEPTH} nested parentheses")
            unit = self.term(depth + 1)
            if self.peek() != ("op", ")"):
                raise _UnitSyntaxError("a '(' is not closed")
            self.pos += 1
        elif token[0] == "name":
            if token[1] in self.names:  # "2 % %" would be 2 %² = 0.0002: surely a slip
                raise _UnitSyntaxError(f"unit {token[1]!r} is written twice; write a power "
                                       f"({token[1]}^2) or the unit once")
            self.names.add(token[1])
            import pint

            try:
                unit = self.ureg.Unit(token[1])
            except (pint.UndefinedUnitError, AttributeError, ValueError, TypeError):
                raise _UnitSyntaxError(f"{token[1]!r} is not a unit pint knows") from None
            if unit.dimensionless and _angle_power(unit) == 0:  # %, percent, ppm, …
                if self.ratio is not None:
                    raise _UnitSyntaxError(f"two ratio units ({self.ratio!r}, {token[1]!r}); "
                                           "give one")
                self.ratio = token[1]
        elif token[0] == "power":
            raise _UnitSyntaxError(f"a power (^{token[1]}) must follow a unit name; "
                                   "arithmetic is not read")
        else:
            raise _UnitSyntaxError(f"unexpected {token[1]!r} in the unit")
        if (power := self.peek()) is not None and power[0] == "power":
            self.pos += 1
            if len(power[1].lstrip("+-")) > 2:
                raise _UnitSyntaxError(f"power {power[1]} has more than 2 digits")
            # pint annotates PlainUnit.__pow__ as returning PlainUnit; it returns self's class
            unit = unit ** int(power[1])  # type: ignore[assignment]
        return unit


def _hint(text: str) -> str | None:
    """A likely correction of an unreadable quantity string, or None."""
    match = _LEADING_DIGITS.match(text.strip())
    if match is None:
        return None
    digits, tail = match.group(1), match.group(2).strip()
    unit = f" {tail}" if tail else ""
    if "," in tail or ";" in tail:
        return "give one value, not a list"
    grouping = _GROUPING.search(digits) is not None
    if not grouping and digits.count(",") == 1 and "." not in digits:
        dotted = digits.replace(",", ".")
        if re.fullmatch(r"[+-]?\d{1,3},\d{3}", digits):
            return (f"did you mean '{dotted}{unit}' or '{digits.replace(',', '')}{unit}'? "
                    "(the decimal separator is '.', and thousands are not separated)")
        return f"did you mean '{dotted}{unit}'? (the decimal separator is '.')"
    if _THOUSANDS.fullmatch(digits):
        bare = _GROUPING.sub("", digits)
        return f"did you mean '{bare}{unit}'? (write numbers without thousands separators)"
    separators = digits.count(".") + digits.count(",")
    if digits.count(".") > 1 or ("," in digits and "." in digits) or (grouping and separators):
        return ("write numbers without thousands separators and with '.' as the decimal "
                "separator, e.g. '34000.5 kg'")
    return None


def parse_quantity(field: str, text: str, si_unit: str) -> float:
    """Read a quantity string (grammar in the module docstring) into ``si_unit``.

    Parameters
    ----------
    field : str
        Name of the field, for messages.
    text : str
        The string, e.g. ``"300 kN/m"``.
    si_unit : str
        SI unit of the result (pint notation), fixing the dimension.

    Returns
    -------
    float
        The finite value in ``si_unit``.

    Raises
    ------
    ParameterError
        The string does not follow the grammar, names an unknown unit, has the wrong
        dimension or angle content, or gives a non-finite value.
    """
    label = unit_label(si_unit)
    expected_form = (f"a number with an optional unit{' convertible to ' + label if label else ''}"
                     f", {_EXAMPLES}")
    if len(text) > MAX_QUANTITY_LENGTH:
        raise error(field, text, f"a quantity string of at most {MAX_QUANTITY_LENGTH} "
                    f"characters, {_EXAMPLES}", hint=f"it has {len(text)}")
    if _NON_FINITE.match(text):
        raise error(field, text, f"a finite value{' in ' + label if label else ''}")
    match = _NUMBER.match(text.strip())
    if match is None:
        raise error(field, text, expected_form, hint=_hint(text))
    number = float(match.group())
    rest = text.strip()[match.end():]
    try:
        unit = _UnitParser(_tokens(rest.strip())).parse() if rest.strip() else None
    except _UnitSyntaxError as exc:
        raise error(field, text, expected_form, hint=_hint(text) or str(exc)) from None
    value = number if unit is None else _convert(field, text, number, unit, si_unit)
    if not math.isfinite(value):
        raise error(field, text, f"a finite value{' in ' + label if label else ''}")
    return value


def _angle_power(unit: pint.Unit) -> float:
    base = unit_registry().Quantity(1.0, unit).to_base_units()
    # pint types exponents as any Scalar (complex, Decimal, ...); unit exponents are real
    return float(dict(base.unit_items()).get("radian", 0))  # type: ignore[arg-type]


def _convert(field: str, text: str, number: float, unit: pint.Unit, si_unit: str) -> float:
    import pint  # loaded already by unit_registry(); a name lookup here

    ureg = unit_registry()
    target = ureg.Unit(si_unit)
    given, wanted = _angle_power(unit), _angle_power(target)
    label = unit_label(si_unit)
    quantity = ureg.Quantity(number, unit)
    try:
        if given == wanted:
            return float(quantity.to(target).magnitude)
        per_time = ureg.Quantity(1.0, target).dimensionality == ureg.Unit("Hz").dimensionality
        if per_time and (given, wanted) == (1.0, 0.0):  # rad/s -> Hz: 2π rad per cycle
            return float(quantity.to("rad/s").magnitude) / (2.0 * math.pi)
        if per_time and (given, wanted) == (0.0, 1.0):  # Hz -> rad/s
            return float(quantity.to("Hz").magnitude) * (2.0 * math.pi)
    except pint.DimensionalityError:
        raise error(field, text, f"a quantity convertible to {label or 'a pure number'}",
                    hint=f"it has units of {unit:~P} ({quantity.dimensionality})") from None
    except (pint.PintError, OverflowError, ArithmeticError, TypeError, ValueError) as exc:
        raise error(field, text, f"a quantity convertible to {label or 'a pure number'}",
                    hint=f"pint cannot convert it ({type(exc).__name__})") from None
    if quantity.dimensionality != ureg.Quantity(1.0, target).dimensionality:
        raise error(field, text, f"a quantity convertible to {label or 'a pure number'}",
                    hint=f"it has units of {unit:~P} ({quantity.dimensionality})")
    what = "an angle" if given else "no angle"
    raise error(field, text, f"a quantity convertible to {label or 'a pure number'}",
                hint=f"it has units of {unit:~P}, with {what} (radian^{given:g}), "
                "which this quantity cannot take")


def to_si(field: str, value: object, si_unit: str) -> float:
    """Convert a number or a quantity string to a float in the SI unit ``si_unit``.

    Parameters
    ----------
    field : str
        Name of the field, used in error messages (e.g. ``"secondary.vertical_stiffness"``).
    value : float or str
        A plain number, taken to be in ``si_unit`` already, or a string following the
        grammar of the module docstring, such as ``"300 kN/m"`` or ``"10 Hz"``.
    si_unit : str
        The SI unit the result is expressed in, e.g. ``"N/m"``; also fixes the dimension
        the value must have. Use ``"dimensionless"`` for pure numbers.

    Returns
    -------
    float
        The value in ``si_unit``, finite.

    Raises
    ------
    ParameterError
        If the value is neither a number nor a readable quantity string, has the wrong
        dimension, or is not finite (the message names the field, the value and the
        expected form).
    """
    label = unit_label(si_unit)
    in_unit = f" in {label}" if label else ""
    if isinstance(value, str):
        return parse_quantity(field, value, si_unit)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        hint = "true/false is not a number" if isinstance(value, (bool, np.bool_)) else None
        raise error(field, value, f"a number{in_unit} or a quantity string, {_EXAMPLES}",
                    hint=hint)
    try:
        number = float(value)
    except OverflowError:
        raise error(field, value, f"a finite value{in_unit}",
                    hint="this integer is too large for a floating-point number") from None
    if not math.isfinite(number):
        raise error(field, value, f"a finite value{in_unit}", unit=si_unit)
    return number


def kmh_to_m_s(speed_kmh: float | np.ndarray) -> float | np.ndarray:
    """Convert a speed from km/h to m/s [m s⁻¹]."""
    return np.asarray(speed_kmh, dtype=float) / KMH_PER_M_S if np.ndim(speed_kmh) else (
        float(speed_kmh) / KMH_PER_M_S
    )


def m_s_to_kmh(speed_m_s: float | np.ndarray) -> float | np.ndarray:
    """Convert a speed from m/s to km/h [km h⁻¹]."""
    return np.asarray(speed_m_s, dtype=float) * KMH_PER_M_S if np.ndim(speed_m_s) else (
        float(speed_m_s) * KMH_PER_M_S
    )

