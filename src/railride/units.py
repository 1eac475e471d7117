"""Unit handling at the boundary of the library.

railride computes in SI units only. This module is the one place where user-facing
quantities (strings such as ``"300 kN/m"``, speeds in km/h) are converted to SI, using
the `pint` units library [1] for parsing and dimension checks.

References
----------
.. [1] pint contributors, "Pint: makes units easy", https://pint.readthedocs.io
"""

from __future__ import annotations

import math
from functools import lru_cache
from numbers import Real

import numpy as np
import pint

from railride.errors import ParameterError, describe

__all__ = [
    "KMH_PER_M_S", "unit_registry", "to_si", "kmh_to_m_s", "m_s_to_kmh",
]

KMH_PER_M_S = 3.6
"""Kilometres per hour in one metre per second [km h⁻¹ / (m s⁻¹)] (exact)."""


@lru_cache(maxsize=1)
def unit_registry() -> pint.UnitRegistry:
    """Return the shared pint unit registry (created once)."""
    return pint.UnitRegistry()


def to_si(field: str, value: object, si_unit: str) -> float:
    """Convert a number or a quantity string to a float in the SI unit ``si_unit``.

    Parameters
    ----------
    field : str
        Name of the field, used in error messages (e.g. ``"secondary.vertical_stiffness"``).
    value : float or str
        A plain number, taken to be in ``si_unit`` already, or a string with a unit such
        as ``"300 kN/m"`` or ``"10 Hz"``.
    si_unit : str
        The SI unit the result is expressed in, e.g. ``"N/m"``; also fixes the dimension
        the value must have. Use ``"dimensionless"`` for pure numbers.

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    ParameterError
        If the value is neither a number nor a parsable quantity, has the wrong
        dimension, or is not finite.
    """
    if isinstance(value, bool):
        raise ParameterError(
            f"{field} = {describe(value)}: expected a number or a quantity string "
            f"in units of {si_unit}"
        )
    if isinstance(value, Real):
        number = float(value)
    elif isinstance(value, str):
        ureg = unit_registry()
        try:
            quantity = ureg.Quantity(value)
        except Exception as exc:  # pint raises several unrelated exception types
            raise ParameterError(
                f"{field} = {describe(value)}: cannot read it as a quantity "
                f"({type(exc).__name__}); expected e.g. '1.5 {si_unit}'"
            ) from None
        try:
            number = float(quantity.to(si_unit).magnitude)
        except pint.DimensionalityError:
            raise ParameterError(
                f"{field} = {describe(value)}: has units of {quantity.units:~P} "
                f"({quantity.dimensionality}); expected a quantity convertible to {si_unit}"
            ) from None
    else:
        raise ParameterError(
            f"{field} = {describe(value)}: expected a number or a quantity string "
            f"in units of {si_unit}"
        )
    if not math.isfinite(number):
        raise ParameterError(f"{field} = {describe(value)}: expected a finite value")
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
