"""The registry of track spectra: every name railride knows, and the one look-up.

:func:`track_spectrum` turns a name from :data:`TRACK_NAMES` (ORE B176 of eq 62 of [1],
the FRA classes of [2]) or the path of a CSV table into a
:class:`~railride.track.spectra.TrackSpectrum`; the command line's help text and the report
read their list of names from here. Conventions: docs/theory.md ("Track irregularities").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle Systems. Toronto,
   ON, Canada: Academic Press, 1984, ch. 5.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Literal, get_args

from railride import validation as check
from railride.track import constants as const
from railride.track.spectra import FraSpectrum, OreB176Spectrum, TrackSpectrum, psd_to_railride
from railride.track.table import read_track_spectrum_csv

__all__ = ["TRACK_ALIASES", "TRACK_HELP", "TRACK_NAMES", "TrackName", "track_spectrum"]

_TWO_PI = 2.0 * math.pi

TrackName = Literal[
    "ore-b176-high",
    "ore-b176-low",
    "german-low-interference",
    "german-high-interference",
    "fra-1",
    "fra-2",
    "fra-3",
    "fra-4",
    "fra-5",
    "fra-6",
]
"""Names accepted by :func:`track_spectrum` (canonical names and aliases)."""

TRACK_NAMES: tuple[str, ...] = get_args(TrackName)
"""Every name accepted by :func:`track_spectrum`."""

TRACK_ALIASES: dict[str, str] = {
    "german-low-interference": "ore-b176-high",
    "german-high-interference": "ore-b176-low",
}
"""Alias -> canonical name. The German low/high interference spectra use the ORE B176
constants of a high/low quality track."""

TRACK_HELP: str = (
    "Track spectrum: " + ", ".join(TRACK_NAMES) + ", or a CSV table of wavenumber and PSD "
    "with units in its header and a '# convention: one-sided|two-sided|railride' line; "
    "zero outside the table's band (see docs/track-tables.md)."
)
"""Help text of the command line's ``--track`` option."""


# Factory


def _named_spectrum(name: str) -> TrackSpectrum:
    canonical = TRACK_ALIASES.get(name, name)
    if canonical in ("ore-b176-high", "ore-b176-low"):
        a = (
            const.ORE_B176_A_HIGH_QUALITY_RAD_M
            if canonical == "ore-b176-high"
            else const.ORE_B176_A_LOW_QUALITY_RAD_M
        )
        return OreB176Spectrum(
            name=canonical,
            wavenumber_range_rad_m=None,
            a_rad_m=a,
            omega_c_rad_m=const.ORE_B176_OMEGA_C_RAD_M,
            omega_r_rad_m=const.ORE_B176_OMEGA_R_RAD_M,
        )
    track_class = int(canonical.removeprefix("fra-"))
    # The one FRA conversion: cm^2 -> m^2, then the source's one-sided-per-rad/m
    # convention -> railride's (1/pi) convention, i.e. a factor pi * 1e-4 in total.
    numerator_source_cm2 = const.FRA_K * const.FRA_A_V_CM2_RAD_M[track_class]
    numerator = float(
        psd_to_railride(
            numerator_source_cm2 * const.CM2_TO_M2, frequency_unit="rad/m", sidedness="one-sided"
        )
    )
    lam_min, lam_max = const.FRA_WAVELENGTH_RANGE_M
    return FraSpectrum(
        name=canonical,
        wavenumber_range_rad_m=(_TWO_PI / lam_max, _TWO_PI / lam_min),
        track_class=track_class,
        coefficient_m2_rad_m=numerator,
        omega_c_rad_m=const.FRA_OMEGA_C_RAD_M,
    )


def track_spectrum(spec: str | os.PathLike[str], *, extrapolate: bool = False) -> TrackSpectrum:
    """Return a track spectrum by name (eq. 62 of [1]_, FRA classes of [2]_) or CSV path.

    Parameters
    ----------
    spec : str or os.PathLike
        A name from :data:`TRACK_NAMES` (aliases resolve to their canonical name), or
        the path of a CSV table read by
        :func:`railride.track.table.read_track_spectrum_csv` [-].
    extrapolate : bool, optional
        For a CSV table only: continue the end segments log-log linearly beyond the
        table instead of taking the spectrum as zero there. Named spectra are
        closed-form and ignore it [-].

    Returns
    -------
    TrackSpectrum
        The spectrum, railride convention [m^2/(rad/m)].

    Raises
    ------
    ParameterError
        Unknown name; DataFileError (a subclass) for a bad or missing CSV file.

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    .. [2] V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle Systems.
       Academic Press, 1984, ch. 5.
    """
    check.boolean("extrapolate", extrapolate)
    if isinstance(spec, str) and spec.strip().lower() in TRACK_NAMES:
        return _named_spectrum(spec.strip().lower())
    if isinstance(spec, os.PathLike) or (
        isinstance(spec, str)
        and (
            spec.lower().endswith((".csv", ".txt"))
            or "/" in spec
            or os.sep in spec
            or Path(spec).exists()
        )
    ):
        return read_track_spectrum_csv(spec, extrapolate=extrapolate)
    raise check.error(
        "track", spec, "a track spectrum name, one of " + ", ".join(repr(n) for n in TRACK_NAMES)
        + ", or the path of a .csv file",
        hint=f"track spectrum {spec!r} is neither a known name nor a CSV path")
