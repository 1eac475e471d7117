"""Frequency-grid helpers shared by the spectral comfort measures and the quantile engine.

Every spectral measure takes a frequency grid ``frequency_hz`` [Hz] (ascending, 1-D) and
a one-sided PSD on it with an optional leading batch axis, shape (..., n_freq); integrals
are trapezoid sums on the given grid (:func:`trapezoid_weights`), so the caller controls
the resolution.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from railride import validation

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
    f = validation.number_array("frequency_hz", frequency_hz, "Hz", minimum=0.0, ndim=1,
                                min_size=2, increasing=True, what="frequencies")
    try:
        p = np.asarray(psd, dtype=float)
    except (TypeError, ValueError) as exc:
        raise validation.error("psd", psd, "numbers in (m/s^2)^2/Hz") from exc
    if p.ndim < 1 or p.shape[-1] != f.size:
        raise validation.error("shape of psd", p.shape, f"(..., {f.size}) to match frequency_hz")
    p = validation.number_array("psd", p, "(m/s^2)^2/Hz", minimum=0.0)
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
    return validation.in_range("probability", probability, None, 0.0, 1.0, low_closed=False,
                               high_closed=False)


def check_window_s(window_s: float) -> float:
    """Check a window length, finite and > 0 [s], and return it as a float."""
    return validation.positive_finite("window_s", window_s, "s", what="duration")
