"""Each carbody coordinate's contribution to the acceleration PSD at the reference points.

The carbody displacement at abscissa x is a sum over its coordinates (eq 46 of [1],
extended to any number of flexible modes),

    Hc(x) = H1⁺ + (x − L/2)·H1⁻ + Σₙ Xₙ(x)·Tₙ/η0 = Σₖ hₖ(x),

and the acceleration PSD is Gₐ(x) = ω⁴|Hc(x)|²·G (eq 67). The *contribution* of
coordinate k is defined here as the PSD that term alone would give,

    Gₐ,ₖ(x) = ω⁴|hₖ(x)|²·G,

so Σₖ Gₐ,ₖ differs from Gₐ by the cross terms 2·ω⁴·Re(hₖ·conj(hₗ))·G, k ≠ l, which may
be of either sign (two coordinates in antiphase cancel). The bogie and equipment
coordinates do not move the carbody directly (they act through the suspension forces, i.e.
through the carbody coordinates), so they have no term.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railride.frequency.psd import acceleration_psd, reference_points
from railride.frequency.response import CarbodyResponse
from railride.track.spectra import TrackSpectrum

__all__ = ["ModeContributions", "coordinate_keys", "mode_contributions"]


@dataclass(frozen=True)
class ModeContributions:
    """Acceleration-PSD contributions of the carbody coordinates at one speed.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequency grid [Hz], shape (nf,).
    speed_m_s : float
        Speed [m/s].
    point_names : tuple of str
        ``centre``, ``bogie1``, ``bogie2`` [-].
    keys : tuple of str
        Column key of each coordinate: ``bounce``, ``pitch``, ``T2``, ``T3``, … [-].
    labels : tuple of str
        Legend label of each coordinate (the model's coordinate name without unit) [-].
    terms_m2_s4_hz : numpy.ndarray
        ω⁴|hₖ(x)|²·G per coordinate and point, shape (ncoord, npoint, nf)
        [(m s⁻²)² Hz⁻¹].
    total_m2_s4_hz : numpy.ndarray
        The acceleration PSD ω⁴|Hc(x)|²·G (eq 67), shape (npoint, nf) [(m s⁻²)² Hz⁻¹].
    """

    frequency_hz: np.ndarray
    speed_m_s: float
    point_names: tuple[str, ...]
    keys: tuple[str, ...]
    labels: tuple[str, ...]
    terms_m2_s4_hz: np.ndarray
    total_m2_s4_hz: np.ndarray

    @property
    def sum_of_terms_m2_s4_hz(self) -> np.ndarray:
        """Σₖ ω⁴|hₖ|²·G: the total without the cross terms, shape (npoint, nf)."""
        return self.terms_m2_s4_hz.sum(axis=0)


def coordinate_keys(response: CarbodyResponse) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Column keys and legend labels of the carbody coordinates of ``response.model``."""
    model = response.model
    keys = ("bounce", "pitch", *(f"T{mode.index}" for mode in model.modes))
    labels = tuple(name.rsplit(" [", 1)[0] for name in model.coordinates[:model.carbody_size])
    return keys, labels


def mode_contributions(response: CarbodyResponse, track: TrackSpectrum) -> ModeContributions:
    """Each carbody coordinate's ω⁴|hₖ(x)|²·G at the centre and above the bogies (eq 67).

    Parameters
    ----------
    response : CarbodyResponse
        Response functions at one speed [-].
    track : TrackSpectrum
        The track spectrum [-].

    Returns
    -------
    ModeContributions
        The terms and the total, whose difference is the cross terms (module docstring).
    """
    spectra = acceleration_psd(response, track)  # the total, exactly as the PSD figure
    x, names = reference_points(response)
    total = spectra.acceleration_psd_m2_s4_hz.reshape(len(names), -1)
    f = response.frequency_hz
    omega4 = (2 * np.pi * f) ** 4
    g = spectra.track_psd_m2_hz.reshape(-1)
    with np.errstate(invalid="ignore"):
        factor = np.where(omega4 > 0, omega4 * g, 0.0)
    terms = np.abs(response.contributions(x).reshape(-1, len(names), f.size)) ** 2 * factor
    keys, labels = coordinate_keys(response)
    return ModeContributions(frequency_hz=f, speed_m_s=float(np.ravel(response.speed_m_s)[0]),
                             point_names=names, keys=keys, labels=labels,
                             terms_m2_s4_hz=terms, total_m2_s4_hz=total)
