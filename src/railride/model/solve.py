"""The one batched solve of the equations of motion over frequency, with its checks.

Every frequency-domain route (the paper's ± systems of eqs 40–41, the coupled and split
general model) solves Z(ω) H = G(ω) for all ω at once. Here that solve says so when it
fails or loses accuracy, instead of returning a traceback or silent NaN (issue 10):

- a singular Z (a body the suspension does not hold, e.g. a stiffness ratio of 1e37)
  raises :class:`~railride.errors.ParameterError`;
- a 2-norm condition number of Z above :data:`CONDITION_WARNING` at the first, middle or
  last frequency gives an :class:`~railride.errors.AccuracyWarning` saying how many of
  the 16 significant digits may be lost (log10 of the condition number, the usual bound
  for a backward-stable solve [1]);
- a non-finite result raises.

References
----------
.. [1] G. H. Golub and C. F. Van Loan, Matrix Computations, 4th ed. Baltimore, MD, USA:
   Johns Hopkins Univ. Press, 2013, sec. 3.5.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from railride.errors import AccuracyWarning, ParameterError

__all__ = ["CONDITION_WARNING", "solve_over_frequency"]

CONDITION_WARNING = 1e12
"""Condition number of Z(ω) above which the solve warns: at most 4 of 16 digits left [-]."""


def solve_over_frequency(impedance: np.ndarray, forcing: np.ndarray, omega: np.ndarray,
                         what: str) -> np.ndarray:
    """Solve ``impedance @ H = forcing`` for every frequency, or say why not.

    Parameters
    ----------
    impedance : numpy.ndarray
        Dynamic stiffness Z(ω), shape (nf, n, n) [N m⁻¹ and consistent units].
    forcing : numpy.ndarray
        Right-hand sides G(ω), shape (nf, n, r).
    omega : numpy.ndarray
        Angular frequencies of the rows, shape (nf,) [rad s⁻¹].
    what : str
        The system, for messages (e.g. "vehicle 'coach', symmetric system") [-].

    Returns
    -------
    numpy.ndarray
        H, shape (nf, n, r).

    Raises
    ------
    ParameterError
        Singular Z, or a non-finite result.
    """
    try:
        result = np.linalg.solve(impedance, forcing)
    except np.linalg.LinAlgError:
        result = None
    if result is None or not np.all(np.isfinite(result)):
        bad = _first_bad(impedance, forcing)
        raise ParameterError(
            f"{what}: the equations of motion are singular or overflow at "
            f"{omega[bad] / (2 * math.pi):.6g} Hz; expected a vehicle whose suspension holds "
            "every body with stiffnesses of comparable order (see docs/plausibility.md)")
    nf = impedance.shape[0]
    for i in sorted({0, nf // 2, nf - 1}):
        condition = float(np.linalg.cond(impedance[i]))
        if not condition < CONDITION_WARNING:
            warnings.warn(
                f"{what}: the dynamic-stiffness matrix at {omega[i] / (2 * math.pi):.6g} Hz "
                f"has condition number {condition:.3g}: up to "
                f"{min(16, math.log10(condition)):.0f} of 16 significant digits of the "
                "response may be lost (stiffnesses or masses of very different orders)",
                AccuracyWarning, stacklevel=3)
            break
    return result


def _first_bad(impedance: np.ndarray, forcing: np.ndarray) -> int:
    """Index of the first frequency whose solve fails or is not finite."""
    for i in range(impedance.shape[0]):
        try:
            row = np.linalg.solve(impedance[i], forcing[i])
        except np.linalg.LinAlgError:
            return i
        if not np.all(np.isfinite(row)):
            return i
    return 0
