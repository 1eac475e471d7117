"""Constants of the published track vertical-irregularity spectra.

Every constant is given in the units and convention of its source and tagged with the
equation or table it comes from (eq 62 of [1]; [2], [3]). The conversion to railride's
convention (SI units, ``variance = (1/pi) * integral_0^inf S(Omega) dOmega`` with
``Omega`` in [rad m⁻¹], docs/theory.md "Track irregularities") is done in one place only,
:mod:`railride.track.spectra`; nothing here is pre-converted except where the name says so.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle Systems. Toronto,
   ON, Canada: Academic Press, 1984, ch. 5 (track irregularity spectra for the FRA
   track classes 1-6).
.. [3] A. Hamid, K. Rasmussen, M. Baluja and T.-L. Yang, "Analytical descriptions of
   track geometry variations," U.S. Dept. of Transportation, Federal Railroad
   Administration, Washington, DC, USA, Rep. DOT/FRA/ORD-83/03, 1983.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Final

__all__ = [
    "ORE_B176_OMEGA_C_RAD_M", "ORE_B176_OMEGA_R_RAD_M", "ORE_B176_A_HIGH_QUALITY_RAD_M",
    "ORE_B176_A_LOW_QUALITY_RAD_M", "FRA_K", "FRA_OMEGA_C_RAD_M", "FRA_A_V_CM2_RAD_M",
    "FRA_WAVELENGTH_RANGE_M", "CM2_TO_M2", "MM2_TO_M2",
]

# --- ORE B176 / "German" spectrum, eq. 62 of [1] -------------------------------------
# S(Omega) = A * Oc^2 / ((Omega^2 + Or^2) * (Omega^2 + Oc^2))  [m^2/(rad/m)], with the
# paper's variance convention (1/pi) * integral_0^inf S dOmega (same 1/pi as eq. 68).

ORE_B176_OMEGA_C_RAD_M: Final[float] = 0.8246
"""Cut-off wavenumber Omega_c of eq. 62 in [1] [rad/m]."""

ORE_B176_OMEGA_R_RAD_M: Final[float] = 0.0206
"""Cut-off wavenumber Omega_r of eq. 62 in [1] [rad/m]."""

ORE_B176_A_HIGH_QUALITY_RAD_M: Final[float] = 4.032e-7
"""Coefficient A of eq. 62 in [1] for a high-quality track ("low interference") [rad m]."""

ORE_B176_A_LOW_QUALITY_RAD_M: Final[float] = 1.080e-6
"""Coefficient A of eq. 62 in [1] for a low-quality track ("high interference") [rad m]."""

# --- FRA track classes, vertical profile, [2] (derived from the FRA data of [3]) -------
# S_v(Omega) = k * A_v * Oc^2 / (Omega^2 * (Omega^2 + Oc^2))  [cm^2/(rad/m)],
# Omega in rad/m, A_v in cm^2 rad/m, ONE-SIDED: variance = integral_0^inf S_v dOmega.
# Source units and convention are kept here; railride.track.spectra converts them.

FRA_K: Final[float] = 0.25
"""Constant k of the vertical-profile spectrum of [2] (generally taken as 0.25) [-]."""

FRA_OMEGA_C_RAD_M: Final[float] = 0.8245
"""Critical wavenumber Omega_c of the vertical-profile spectrum of [2] [rad/m]."""

FRA_A_V_CM2_RAD_M: Final[MappingProxyType[int, float]] = MappingProxyType(
    {
        1: 1.2107,
        2: 1.0181,
        3: 0.6816,
        4: 0.5376,
        5: 0.2095,
        6: 0.0339,
    }
)
"""Roughness coefficient A_v per FRA track class 1-6, table of [2] [cm^2 rad/m]."""

FRA_WAVELENGTH_RANGE_M: Final[tuple[float, float]] = (1.524, 304.8)
"""Wavelength range of the FRA measurements the spectra of [2] fit, 5 ft to 1000 ft [m]."""

CM2_TO_M2: Final[float] = 1.0e-4
"""Unit conversion factor from cm^2 to m^2 [m^2/cm^2]."""

MM2_TO_M2: Final[float] = 1.0e-6
"""Unit conversion factor from mm^2 to m^2 [m^2/mm^2]."""

# --- Plausibility of a user's table (railride's own bounds, docs/track-tables.md) ------

TABLE_WAVENUMBER_RANGE_RAD_M: Final[tuple[float, float]] = (1.0e-6, 1.0e6)
"""Wavenumbers a track table may hold: wavelengths 6.3 µm to 6,300 km, far beyond any
track measurement either way, so that only a unit mistake is refused [rad m⁻¹]."""

TABLE_MIN_RELATIVE_STEP: Final[float] = 1.0e-6
"""Smallest relative step between consecutive spatial frequencies of a table [-]: the
log-log slope of a segment is ``Δln S / Δln Omega``, and two rows 1 ulp apart gave a slope
of 10^15 whose rounding made the spectrum infinite and its variance NaN (found by the fuzz
test). 1e-6 allows a million rows per factor e of wavenumber, far denser than any
measured spectrum, and keeps the slope below 10^9 for any plausible PSD ratio."""

TABLE_MAX_OCTAVE_VARIANCE_M2: Final[float] = 1.0
"""Largest ``S(Omega) Omega / pi`` a table may hold: the variance of the irregularity per
unit of ln(Omega), about its share in a band of a factor e in wavelength. 1 m² (1 m RMS)
is 20 times FRA class 1 at 10 km wavelength and 1e5 times ORE B176 low quality at its
peak; ORE B176 read with mm² as m² exceeds it below 0.1 rad/m [m²]."""
