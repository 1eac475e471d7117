"""Frequency-grid helpers shared by the spectral comfort measures and the quantile engine.

Every spectral measure takes a frequency grid ``frequency_hz`` [Hz] (ascending, 1-D) and
a one-sided PSD on it with an optional leading batch axis, shape (..., n_freq); integrals
are trapezoid sums on the given grid (:func:`trapezoid_weights`), so the caller controls
the resolution.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from railride.errors import ParameterError, describe

__all__ = ["check_probability", "check_psd_grid", "check_window_s", "trapezoid_weights"]


def check_psd_grid(frequency_hz: ArrayLike, psd: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Check a frequency grid and a PSD on it.

    Parameters
    ----------
    frequency_hz : array_like
        Frequency grid: 1-D, at least 2 points, finite, >= 0, strictly ascending [Hz].
    psd : array_like
        One-sided PSD, shape (..., n_freq), finite and >= 0 [(m s⁻²)² Hz⁻¹].

    Returns
    -------
    tuple of numpy.ndarray
        The grid [Hz] and the PSD [(m s⁻²)² Hz⁻¹] as float arrays.

    Raises
    ------
    ParameterError
        If either fails the conditions above.
    """
    f = np.asarray(frequency_hz, dtype=float)
    if f.ndim != 1 or f.size < 2:
        raise ParameterError(
            f"frequency_hz must be a 1-D array of at least 2 frequencies [Hz]; "
            f"got shape {f.shape}")
    if not np.all(np.isfinite(f)) or f[0] < 0.0 or np.any(np.diff(f) <= 0.0):
        raise ParameterError(
            f"frequency_hz must be finite, >= 0 and strictly ascending [Hz]; got "
            f"{describe(f)}")
    try:
        p = np.asarray(psd, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"psd must be numeric [(m/s^2)^2/Hz]; got {describe(psd)}") from exc
    if p.ndim < 1 or p.shape[-1] != f.size:
        raise ParameterError(
            f"psd must have shape (..., {f.size}) to match frequency_hz; got {p.shape}")
    if not np.all(np.isfinite(p)) or np.any(p < 0.0):
        raise ParameterError(
            f"psd must be finite and >= 0 [(m/s^2)^2/Hz]; got {describe(p)}")
    return f, p


def trapezoid_weights(f: np.ndarray) -> np.ndarray:
    """Weights w with Σ wⱼ gⱼ = trapezoid integral of g on the grid f.

    Parameters
    ----------
    f : numpy.ndarray
        Ascending grid, shape (n,) [Hz].

    Returns
    -------
    numpy.ndarray
        Weights, shape (n,) [Hz].
    """
    d = np.diff(f)
    w = np.zeros_like(f)
    w[:-1] += d / 2.0
    w[1:] += d / 2.0
    return w


def check_probability(probability: float) -> float:
    """Check a probability in the open interval (0, 1) [-] and return it as a float."""
    p = float(probability)
    if not 0.0 < p < 1.0:
        raise ParameterError(f"probability must lie in (0, 1); got {describe(probability)}")
    return p


def check_window_s(window_s: float) -> float:
    """Check a window length, finite and > 0 [s], and return it as a float."""
    t = float(window_s)
    if not np.isfinite(t) or t <= 0.0:
        raise ParameterError(
            f"window_s must be a finite duration > 0 [s]; got {describe(window_s)}")
    return t
