"""Exceptions raised by railride.

Every exception subclasses a built-in so that callers may catch either, and every
message names the offending field, the value received and what was expected, in the
grammar of :mod:`railride.validation` (which builds them).
"""

from __future__ import annotations

__all__ = [
    "AccuracyWarning",
    "DataFileError",
    "ParameterError",
    "PlausibilityWarning",
    "RailrideError",
    "VehicleFileError",
    "describe",
]


class RailrideError(Exception):
    """Base class of every error railride raises on purpose."""


class ParameterError(RailrideError, ValueError):
    """An input value (vehicle parameter, option, argument) is invalid."""


class VehicleFileError(ParameterError):
    """A vehicle description file cannot be read or does not follow the schema."""


class DataFileError(ParameterError):
    """A data file (track spectrum, measured accelerations) is malformed."""


class AccuracyWarning(UserWarning):
    """A result may be less accurate than requested (grid too coarse, band too wide)."""


class PlausibilityWarning(UserWarning):
    """A value lies outside what any rail vehicle has, but a study may mean it.

    Raised as a warning by :mod:`railride.model.plausibility`; the computation goes on.
    """


def describe(value: object) -> str:
    """Return a short, readable representation of ``value`` for error messages."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
