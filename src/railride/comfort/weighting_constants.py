"""Constants of the ride-comfort frequency weightings.

Every constant is tagged with its source: the paper's equation number (eqs 70-71 of [1]),
the clause or table of the standard [2]-[5], or Sperling's published weighting curve [6],
[7]. Frequencies in [Hz]; quality factors Q and gains K are dimensionless [-]. The
weightings are products of second-order factors: band limiting (f1, f2), the
acceleration-velocity transition (f3, f4, Q4) and the upward step (f5, Q5, f6, Q6) with
gain K, in the ISO 8041 normalisation; how it relates to the EN 12299 / paper form
(K_EN = 0.4) is in docs/theory.md ("Frequency weightings").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015, eqs 70-71.
.. [2] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009, Annex A (weighting Wb, Wd).
.. [3] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 1: General Requirements, ISO 2631-1:1997, ISO, 1997, Annex A,
   Table A.2.
.. [4] Human Response to Vibration - Measuring Instrumentation, ISO 8041:2005, ISO, 2005,
   Table 3 (parameters of the frequency weightings), reproduced in Larson Davis,
   "HVM200 Reference Manual," Table 3.1.
.. [5] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 4: Guidelines for the Evaluation of the Effects of Vibration and
   Rotational Motion on Passenger and Crew Comfort in Fixed-Guideway Transport Systems,
   ISO 2631-4:2001, ISO, 2001, Annex A, Table A.1.
.. [6] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen," Glasers Annalen, vol. 80, pp. 314-320, 1956.
.. [7] J. Forstberg, "Ride comfort and motion sickness in tilting trains," Ph.D.
   dissertation, KTH, Stockholm, Sweden, 2000, Sperling's weighting B(f) (vertical;
   lateral = 1.25 x vertical).
"""

from __future__ import annotations

import math
from typing import Final

__all__ = [
    "EN12299_F1_HZ", "EN12299_F2_HZ", "EN12299_Q1", "EN12299_WB_F3_HZ", "EN12299_WB_F4_HZ",
    "EN12299_WB_Q2", "EN12299_WB_F5_HZ", "EN12299_WB_Q3", "EN12299_WB_F6_HZ", "EN12299_WB_Q4",
    "EN12299_WB_K", "ISO_F1_HZ", "ISO_F2_HZ", "ISO_Q1", "ISO_WB_F3_HZ", "ISO_WB_F4_HZ",
    "ISO_WB_Q4", "ISO_WB_F5_HZ", "ISO_WB_Q5", "ISO_WB_F6_HZ", "ISO_WB_Q6", "ISO_WB_K",
    "ISO_WD_F3_HZ", "ISO_WD_F4_HZ", "ISO_WD_Q4", "ISO_WD_K", "ISO_WK_F3_HZ", "ISO_WK_F4_HZ",
    "ISO_WK_Q4", "ISO_WK_F5_HZ", "ISO_WK_Q5", "ISO_WK_F6_HZ", "ISO_WK_Q6", "ISO_WK_K",
    "SPERLING_GAIN", "SPERLING_N1", "SPERLING_N2", "SPERLING_D1", "SPERLING_D2", "SPERLING_D3",
    "SPERLING_LATERAL_FACTOR", "ISO_EVALUATION_BAND_HZ", "SPERLING_EVALUATION_BAND_HZ",
    "DIGITAL_BAND_FRACTION_OF_FS", "ISO_MIN_DIGITAL_BAND_TOP_HZ",
    "SPERLING_MIN_DIGITAL_BAND_TOP_HZ",
]

# --- Paper / EN 12299 Wb (eqs. 70-71 of [1]; EN 12299 Annex A [2]) -------------------
EN12299_F1_HZ: Final = 0.4  # high-pass band limit f1, eq. 70 [1]
EN12299_F2_HZ: Final = 100.0  # low-pass band limit f2, eq. 70 [1]
EN12299_Q1: Final = 0.71  # band-limiting Q1 (both factors; the paper's "Q1`" is Q1), eq. 70
EN12299_WB_F3_HZ: Final = 16.0  # transition zero f3, eq. 71 [1]
EN12299_WB_F4_HZ: Final = 16.0  # transition pole f4, eq. 71 [1]
EN12299_WB_Q2: Final = 0.63  # quality factor of f4, eq. 71 [1]
EN12299_WB_F5_HZ: Final = 2.5  # upward-step zero pair f5, eq. 71 [1]
EN12299_WB_Q3: Final = 0.8  # quality factor of f5: omitted by eq. 71 [1], 0.8 in EN 12299 [2]
EN12299_WB_F6_HZ: Final = 4.0  # upward-step pole pair f6, eq. 71 [1]
EN12299_WB_Q4: Final = 0.8  # quality factor of f6, eq. 71 [1]
EN12299_WB_K: Final = 0.4  # DC gain of the upward step, eq. 71 [1] / EN 12299 [2]

# --- ISO 8041 Table 3 [4] (band limiting of ISO 2631-1 [3], exact Q = 1/sqrt(2)) ------
ISO_F1_HZ: Final = 0.4  # high-pass band limit f1, ISO 8041 Table 3 [4]
ISO_F2_HZ: Final = 100.0  # low-pass band limit f2, ISO 8041 Table 3 [4]
ISO_Q1: Final = 1.0 / math.sqrt(2.0)  # Q1 = Q2 = 1/sqrt(2); ISO 2631-4 rounds to 0.71 [4]

# Wb of ISO 2631-4 / ISO 8041 (Table 3 [4]; Table A.1 [5])
ISO_WB_F3_HZ: Final = 16.0
ISO_WB_F4_HZ: Final = 16.0
ISO_WB_Q4: Final = 0.55
ISO_WB_F5_HZ: Final = 2.5
ISO_WB_Q5: Final = 0.9
ISO_WB_F6_HZ: Final = 4.0
ISO_WB_Q6: Final = 0.95
ISO_WB_K: Final = 1.024  # high-frequency gain K of ISO 8041 Table 3 [4]

# Wd (horizontal), ISO 8041 Table 3 [4]; ISO 2631-1 Table A.2 [3]; EN 12299 [2]
ISO_WD_F3_HZ: Final = 2.0
ISO_WD_F4_HZ: Final = 2.0
ISO_WD_Q4: Final = 0.63
ISO_WD_K: Final = 1.0  # no upward step (f5 = f6 = infinity)

# Wk (vertical), ISO 8041 Table 3 [4]; ISO 2631-1 Table A.2 [3]
ISO_WK_F3_HZ: Final = 12.5
ISO_WK_F4_HZ: Final = 12.5
ISO_WK_Q4: Final = 0.63
ISO_WK_F5_HZ: Final = 2.37
ISO_WK_Q5: Final = 0.91
ISO_WK_F6_HZ: Final = 3.35
ISO_WK_Q6: Final = 0.91
ISO_WK_K: Final = 1.0

# --- Sperling weighting B(f) [6], [7] --------------------------------------------------
# B_vertical(f) = SPERLING_GAIN * sqrt((SPERLING_N1 f^2 + (SPERLING_N2 f^2)^2) /
#                 ((1 - SPERLING_D2 f^2)^2 + (SPERLING_D1 f - SPERLING_D3 f^3)^2)),
# f in [Hz]; B is a magnitude only (no phase is defined by the source).
SPERLING_GAIN: Final = 0.588
SPERLING_N1: Final = 1.911
SPERLING_N2: Final = 0.25
SPERLING_D1: Final = 1.563
SPERLING_D2: Final = 0.277
SPERLING_D3: Final = 0.0368
SPERLING_LATERAL_FACTOR: Final = 1.25  # B_lateral = 1.25 B_vertical [7]

# --- Bands of validity (used for the digital realisation and its error report) -------
ISO_EVALUATION_BAND_HZ: Final = (0.4, 80.0)  # EN 12299 / ISO 2631-1 evaluation band [2], [3]
SPERLING_EVALUATION_BAND_HZ: Final = (0.5, 30.0)  # Sperling's band [6], [7]
DIGITAL_BAND_FRACTION_OF_FS: Final = 0.4  # digital design is fitted/checked up to 0.4 fs
# The digital filter must reproduce at least this band (so fs >= top / 0.4):
ISO_MIN_DIGITAL_BAND_TOP_HZ: Final = 40.0
SPERLING_MIN_DIGITAL_BAND_TOP_HZ: Final = 30.0
