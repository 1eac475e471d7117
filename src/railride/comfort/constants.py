"""Constants of the ride-comfort measures (EN 12299, ISO 2631-1, Sperling).

Each constant is tagged with the clause, table or equation it comes from. The standards
themselves are not freely available; where a value could not be checked against the
primary text it says so.

References
----------
.. [1] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009.
.. [2] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 1: General Requirements, ISO 2631-1:1997, ISO, 1997.
.. [3] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen," Glasers Annalen, vol. 80, pp. 314-320, 1956.
.. [4] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

__all__ = [
    "EN12299_WINDOW_S", "EN12299_PERCENTILE", "EN12299_NMV_FACTOR",
    "COMFORT_SCALE_UPPER_BOUNDS", "COMFORT_SCALE_LABELS", "GAUSSIAN_QUANTILE_PROBABILITY",
    "SPERLING_COEFFICIENT", "SPERLING_EXPONENT", "SPERLING_CM_PER_M", "SPERLING_F_VERTICAL",
    "SPERLING_F_LATERAL",
]

# --- EN 12299 mean comfort, standard method (clause 5.2 of [1]; eq 69 of [4]) ----------
EN12299_WINDOW_S = 5.0
"""Length of the consecutive, non-overlapping RMS windows of the standard method [s]."""

EN12299_PERCENTILE = 95.0
"""Percentile of the 5 s RMS values taken per axis (a_XP95, a_YP95, a_ZP95) [%]."""

EN12299_NMV_FACTOR = 6.0
"""Factor of N_MV = 6·sqrt(a_XP95² + a_YP95² + a_ZP95²), and of eqs 69 and 72 of [4] [-]."""

# --- EN 12299 comfort scale for N_MV (table of comfort levels in [1]) -----------------
# N < 1 very comfortable; 1 <= N < 2 comfortable; 2 <= N < 4 medium;
# 4 <= N < 5 uncomfortable; N >= 5 very uncomfortable. Not checked against the text of
# [1] (paywalled; the search tool found no primary copy): taken from the project brief,
# which matches the scale commonly reproduced in the railway literature.
COMFORT_SCALE_UPPER_BOUNDS = (1.0, 2.0, 4.0, 5.0)
"""Upper (exclusive) bounds of the first four comfort classes of N_MV [-]."""

COMFORT_SCALE_LABELS = (
    "very comfortable",
    "comfortable",
    "medium",
    "uncomfortable",
    "very uncomfortable",
)
"""Verdicts of the EN 12299 comfort scale, from best to worst."""

# --- Paper's Gaussian-quantile form (eq 72 of [4]) -----------------------------------
GAUSSIAN_QUANTILE_PROBABILITY = 0.95
"""Probability whose standard-normal quantile Φ⁻¹(p) appears in eq 72 of [4] [-]."""

# --- Sperling ride index (refs [3]; spectral form see railride.comfort.measures) -----------------
SPERLING_COEFFICIENT = 0.896
"""Coefficient of Wz = 0.896·(a³·F(f)/f)^(1/10) for a sinusoid of amplitude a [cm s⁻²] [-]."""

SPERLING_EXPONENT = 0.1
"""Exponent 1/10 applied to a³·F(f)/f (equivalently 0.3 on the amplitude) [-]."""

SPERLING_CM_PER_M = 100.0
"""Sperling's amplitude is in cm s⁻²: factor from m s⁻² to cm s⁻² [-]."""

SPERLING_F_VERTICAL = ((5.9, 0.325, 2.0), (20.0, 400.0, -2.0), (float("inf"), 1.0, 0.0))
"""Sperling's frequency factor F(f) for vertical vibration: rows (upper bound [Hz],
coefficient, power of f) for 0.5-5.9 Hz: 0.325·f², 5.9-20 Hz: 400/f², above 20 Hz: 1."""

SPERLING_F_LATERAL = ((5.4, 0.8, 2.0), (26.0, 650.0, -2.0), (float("inf"), 1.0, 0.0))
"""Sperling's frequency factor F(f) for lateral vibration: 0.5-5.4 Hz: 0.8·f²,
5.4-26 Hz: 650/f², above 26 Hz: 1 (same layout as :data:`SPERLING_F_VERTICAL`)."""

# --- Sperling's comfort scale for Wz (passenger perception; [3]) ----------------------
# Values as tabulated from [3] in the railway literature, e.g. Table 4 of the article
# doi:10.1007/s40864-015-0007-8 (Urban Rail Transit, 2015); not checked against [3].
SPERLING_SCALE_LOWER_BOUNDS = (1.0, 2.0, 2.5, 3.0, 3.25, 3.5, 4.0)
"""Wz at which each perception level of Sperling's comfort scale begins [-]."""

SPERLING_SCALE_LABELS = (
    "just noticeable",
    "clearly noticeable",
    "more pronounced, not unpleasant",
    "strong, irregular, still tolerable",
    "very irregular",
    "extremely irregular, unpleasant",
    "extremely unpleasant",
)
"""Perception levels of Sperling's comfort scale, from :data:`SPERLING_SCALE_LOWER_BOUNDS`."""
