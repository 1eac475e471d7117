"""Geometric filtering: how the four delayed axle inputs excite the two systems.

Implements eqs 17, 18, 28 and 30–35 of Dumitriu [1]. Axles are numbered 1..4 from the
front; their positions relative to the carbody centre are
d = (ac + ab, ac − ab, −ac + ab, −ac − ab) [m], and the irregularity at axle j is
ηj(t) = η0·exp(iω(t + dj/V)) (eq 28): the leading axle sees the track first, and the
phase reference is the irregularity under the carbody centre.

The characteristics Hf± are those of eqs 32–33 (|Hf1⁺(0)| = 4). Eqs 34–35 drop the factor
1/4 that eqs 30–31 carry; the excitation vectors are therefore η± = (η0/4)·Hf±
(DESIGN.md, slip 1), applied in :func:`excitation_sym` / :func:`excitation_anti`.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railride.errors import ParameterError, describe

__all__ = [
    "SYMMETRIC_MODE_SIGNS", "ANTISYMMETRIC_MODE_SIGNS", "axle_positions", "check_speed",
    "check_frequency", "GeometricFilter", "geometric_filter", "filter_factors",
    "filter_zero_frequencies",
]

SYMMETRIC_MODE_SIGNS = np.array([[1.0, 1.0, 1.0, 1.0], [1.0, -1.0, -1.0, 1.0]])
"""Rows: axle signs of η1⁺ (symmetric bounce) and η2⁺ (symmetric pitch), eq 17 [-].

η± = (1/4)·SIGNS·[η1, η2, η3, η4] (eqs 17–18); used by the time-domain simulation."""

ANTISYMMETRIC_MODE_SIGNS = np.array([[1.0, 1.0, -1.0, -1.0], [1.0, -1.0, 1.0, -1.0]])
"""Rows: axle signs of η1⁻ (antisymmetric bounce) and η2⁻ (antisymmetric pitch), eq 18 [-]."""


def axle_positions(bogie_semi_spacing: float, semi_wheelbase: float) -> np.ndarray:
    """Axle positions relative to the carbody centre, axle 1 leading (eq 23) [m].

    Parameters
    ----------
    bogie_semi_spacing : float
        ac [m].
    semi_wheelbase : float
        ab [m].

    Returns
    -------
    numpy.ndarray
        (ac + ab, ac − ab, −ac + ab, −ac − ab) [m].
    """
    ac, ab = bogie_semi_spacing, semi_wheelbase
    return np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])


def check_speed(speed_m_s: ArrayLike, field: str = "speed") -> np.ndarray:
    """Return the speed(s) as a float array after checking they are positive and finite.

    Parameters
    ----------
    speed_m_s : array_like
        Vehicle speed(s) V [m/s].
    field : str
        Name used in error messages.
    """
    speed = np.asarray(speed_m_s, dtype=float)
    bad = ~np.isfinite(speed) | (speed <= 0)
    if np.any(bad):
        raise ParameterError(
            f"{field} = {describe(speed[bad].ravel()[0].item())} m/s: "
            "expected a positive, finite speed"
        )
    return speed


def check_frequency(frequency_hz: ArrayLike, field: str = "frequency_hz") -> np.ndarray:
    """Return the frequency grid as a 1-D float array after checking it [Hz].

    The grid must be one-dimensional, finite, non-negative and strictly increasing.
    """
    f = np.asarray(frequency_hz, dtype=float)
    if f.ndim != 1 or f.size == 0:
        raise ParameterError(
            f"{field}: expected a non-empty 1-D array of frequencies [Hz], got shape {f.shape}"
        )
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        bad = f[~np.isfinite(f) | (f < 0)][0]
        raise ParameterError(f"{field} contains {bad!r}: expected finite values >= 0 Hz")
    if f.size > 1 and np.any(np.diff(f) <= 0):
        raise ParameterError(f"{field}: expected strictly increasing frequencies")
    return f


@dataclass(frozen=True)
class GeometricFilter:
    """Geometric-filtering characteristics Hf± (eqs 32–33), shape ``speed.shape + (nf,)``.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequency grid [Hz].
    speed_m_s : numpy.ndarray
        Speed(s) [m/s].
    sym : numpy.ndarray
        Stacked (Hf1⁺, Hf2⁺): symmetric bounce and pitch of the axles' planes, shape
        ``(2,) + speed.shape + (nf,)`` [-] (complex).
    anti : numpy.ndarray
        Stacked (Hf1⁻, Hf2⁻) likewise [-] (complex).
    """

    frequency_hz: np.ndarray
    speed_m_s: np.ndarray
    sym: np.ndarray
    anti: np.ndarray


def geometric_filter(frequency_hz: ArrayLike, speed_m_s: ArrayLike,
                     bogie_semi_spacing: float, semi_wheelbase: float) -> GeometricFilter:
    """Compute Hf1,2⁺ and Hf1,2⁻ of eqs 32–33 of [1].

    Eqs 32–33 sum the delayed axle phasors, Hf_k± = Σⱼ s_kj·exp(iω dⱼ/V) with the signs s
    of eqs 17–18 and d from :func:`axle_positions`. Pairing the conjugate phasors
    (Euler's formula) gives the products evaluated here, which need four real
    trigonometric functions instead of four complex exponentials per point:

        Hf1⁺ = 4·cos(ωac/V)·cos(ωab/V),     Hf2⁺ = −4·sin(ωac/V)·sin(ωab/V),
        Hf1⁻ = 4i·sin(ωac/V)·cos(ωab/V),    Hf2⁻ = 4i·cos(ωac/V)·sin(ωab/V).

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies f, ω = 2πf [Hz].
    speed_m_s : float or array_like
        Speed(s) V [m/s]; arrays broadcast ahead of the frequency axis.
    bogie_semi_spacing : float
        ac [m].
    semi_wheelbase : float
        ab [m].

    Returns
    -------
    GeometricFilter
    """
    f = check_frequency(frequency_hz)
    v = check_speed(speed_m_s)
    cc, ss, sc, cs = filter_factors(f, v, bogie_semi_spacing, semi_wheelbase)
    sym = np.stack([4 * cc, -4 * ss]).astype(complex)
    anti = 4j * np.stack([sc, cs])
    return GeometricFilter(frequency_hz=f, speed_m_s=v, sym=sym, anti=anti)


def filter_factors(frequency_hz: np.ndarray, speed_m_s: np.ndarray, bogie_semi_spacing: float,
                   semi_wheelbase: float) -> tuple[np.ndarray, ...]:
    """The real factors of eqs 32–33: Hf1⁺ = 4·cc, Hf2⁺ = −4·ss, Hf1⁻ = 4i·sc, Hf2⁻ = 4i·cs.

    cc = cos(ωac/V)cos(ωab/V), ss = sin(ωac/V)sin(ωab/V), sc = sin(ωac/V)cos(ωab/V),
    cs = cos(ωac/V)sin(ωab/V); inputs already checked, shape ``speed.shape + (nf,)`` [-].
    """
    per_metre = 2 * np.pi * frequency_hz / np.asarray(speed_m_s)[..., None]  # ω/V [rad/m]
    a = per_metre * bogie_semi_spacing
    b = per_metre * semi_wheelbase
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    return ca * cb, sa * sb, sa * cb, ca * sb


def filter_zero_frequencies(distance_m: float, speed_m_s: float, fmax_hz: float,
                            kind: str) -> np.ndarray:
    """Frequencies at which cos(ωd/V) (kind="cos") or sin(ωd/V) (kind="sin") vanish [Hz].

    From the closed forms Hf1⁺ = 4cos(ωac/V)cos(ωab/V), Hf2⁺ = −4sin(ωac/V)sin(ωab/V),
    Hf1⁻ = 4i·sin(ωac/V)cos(ωab/V), Hf2⁻ = 4i·cos(ωac/V)sin(ωab/V) of eqs 32–33: cos
    zeros at f = (2k+1)V/(4d), sin zeros at f = kV/(2d), k ≥ 1 (f = 0 excluded).

    Parameters
    ----------
    distance_m : float
        ac or ab [m].
    speed_m_s : float
        V [m/s].
    fmax_hz : float
        Upper end of the range [Hz].
    kind : {"cos", "sin"}
        Which factor.
    """
    if kind == "cos":
        k = np.arange(0, int(4 * distance_m * fmax_hz / speed_m_s) + 2)
        f = (2 * k + 1) * speed_m_s / (4 * distance_m)
    elif kind == "sin":
        k = np.arange(1, int(2 * distance_m * fmax_hz / speed_m_s) + 2)
        f = k * speed_m_s / (2 * distance_m)
    else:
        raise ParameterError(f"kind = {kind!r}: expected 'cos' or 'sin'")
    return f[f <= fmax_hz]
