"""Time-domain form of the general vehicle: one first-order system with internal states.

The general model of :mod:`railride.model.coupled` (carbody bounce, pitch and any number of
flexible modes, the two bogies, one coordinate per equipment item) has, in the time
domain, the state x = [q, q̇, u]: the coordinates, their velocities and one internal state
per damper in series with a stiffness (its elongation u, with c u̇ = kₛ(δ − u), δ the
element's elongation), built from the same elements as the frequency-domain matrices
(:meth:`railride.model.coupled.CoupledModel.state_space`):

    ẋ = A x + B η + B₁ η̇,

η the irregularities under the four axles (axle 1 leading) at their exact delays (eq 23
of Dumitriu [1]). The whole system is integrated as one (no split into the ± systems):
:func:`railride.timedomain.integrator.discretise_first_order`, exact for cubic-Hermite
input. The carbody w(x) = zc + (x − L/2)θc + Σₙ Xₙ(x)Tₙ (eq 46) and its acceleration come
from the carbody coordinates and their accelerations from the equations of motion.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import numpy as np

from railride.model.assembly import VehicleModel
from railride.timedomain.integrator import (
    FirstOrderSystem,
    ModalRecursion,
    discretise_first_order,
)

__all__ = ["general_channel", "general_system"]

AXLES = 4
"""Inputs of the general system: the irregularity under each axle [-]."""


def general_system(model: VehicleModel) -> FirstOrderSystem:
    """The general model as ẋ = A x + B η + B₁ η̇ (state [q, q̇, u], one u per series damper).

    Parameters
    ----------
    model : VehicleModel
        The assembled model (any route).

    Returns
    -------
    FirstOrderSystem
        A, B, B₁ and nq, inputs η₁…η₄ [m] and their rates [m s⁻¹].
    """
    a, b, b_rate, n = model.coupled.state_space()
    return FirstOrderSystem(state=a, input_value=b, input_rate=b_rate, coordinates=n)


def general_channel(model: VehicleModel, fs_hz: float, x_out: np.ndarray
                    ) -> tuple[ModalRecursion, np.ndarray, np.ndarray, int]:
    """The general system discretised at ``fs_hz``, ready for the chunked integration.

    Parameters
    ----------
    model : VehicleModel
        The assembled model.
    fs_hz : float
        Sampling rate [Hz].
    x_out : numpy.ndarray
        Output abscissae from the rear end, shape (npts,) [m].

    Returns
    -------
    tuple
        The recursion (outputs: the carbody coordinates and their accelerations), the
        axle-to-input matrix (the identity, 4 × 4), the carbody shape matrix (npts × nc)
        of eq 46 and nc.
    """
    nc = model.carbody_size
    disc = discretise_first_order(general_system(model), fs_hz, outputs=range(nc),
                                  name="general")
    return ModalRecursion(disc), np.eye(AXLES), model.carbody_shapes(x_out), nc
