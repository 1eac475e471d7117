"""The carbody's modal basis: rigid bounce and pitch plus any number of flexible modes.

The vertical displacement of the carbody at abscissa x (from the rear end) is

    w(x, t) = zc(t) + (x − L/2)·θc(t) + Σₙ Xₙ(x)·Tₙ(t),   n = 2, 3, …

(eq 8 of Dumitriu [1], extended to any number of modes). The flexible modes are either the
free–free beam modes of eq 2 (:mod:`railride.model.beam`), or shapes imported from a
finite-element model, interpolated by a cubic spline through the tabulated stations (values
and slopes; the slope enters through the longitudinal links as w′ does in eqs 19–20). An
imported mode keeps the modal mass given with its table; its stiffness and damping follow
from the frequency and damping ratio: kₙ = ωₙ²mₙ, cₙ = 2ζₙωₙmₙ.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railride.errors import ParameterError, describe
from railride.model import beam
from railride.model.components import TabulatedMode
from railride.model.vehicle import Vehicle
from railride.spline import NotAKnotSpline

__all__ = ["SYMMETRY_TOLERANCE", "CarbodyMode", "beam_mode_indices", "carbody_modes",
           "shape_matrix"]

SYMMETRY_TOLERANCE = 1e-9
"""Relative tolerance for calling an imported shape symmetric or antisymmetric [-]."""


def beam_mode_indices(count: int) -> tuple[int, ...]:
    """Paper indices n = 2 … count + 1 of the first ``count`` free–free bending modes [-].

    Even n are symmetric about the carbody centre, odd n antisymmetric;
    ``beam_mode_indices(2) == beam.BENDING_MODES`` (the paper's model).
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ParameterError(f"bending_modes = {count!r}: expected an integer >= 1")
    return tuple(range(2, int(count) + 2))


@dataclass(frozen=True)
class CarbodyMode:
    """One flexible mode of the carbody.

    Attributes
    ----------
    index : int
        Paper index n (2, 3, …): the coordinate is Tₙ [-].
    name : str
        Coordinate name with unit, e.g. ``"symmetric bending T2 [-]"``.
    modal_mass, modal_stiffness, modal_damping : float
        mₙ [kg], kₙ [N m⁻¹] and cₙ [N s m⁻¹] (eq 11 of [1] for the beam).
    symmetry : int
        +1 symmetric about the carbody centre, −1 antisymmetric, 0 neither [-].
    length : float
        Carbody length L [m].
    spline : railride.spline.NotAKnotSpline or None
        The interpolated shape of an imported mode (the not-a-knot cubic spline through
        its stations, as scipy's CubicSpline); None for a beam mode (eq 2).
    """

    index: int
    name: str
    modal_mass: float
    modal_stiffness: float
    modal_damping: float
    symmetry: int
    length: float
    spline: NotAKnotSpline | None = None

    def shape(self, x: ArrayLike, derivative: int = 0) -> np.ndarray:
        """Xₙ(x) or its slope Xₙ′(x) at abscissae ``x`` from the rear end [m].

        Parameters
        ----------
        x : array_like
            Abscissae [m]; for an imported mode within its stations.
        derivative : {0, 1}
            0 for the shape [-], 1 for the slope [m⁻¹].
        """
        if self.spline is None:
            return beam.mode_shape(self.index, x, self.length, derivative)
        xs = np.asarray(x, dtype=float)
        lo, hi = float(self.spline.x[0]), float(self.spline.x[-1])
        outside = (xs < lo) | (xs > hi)
        if np.any(outside):
            raise ParameterError(
                f"x = {describe(xs[outside].ravel()[0].item())} m: expected an abscissa "
                f"within the stations of the imported mode T{self.index}, [{lo!r}, {hi!r}] m")
        return np.asarray(self.spline(xs, nu=derivative))


def _symmetry_of(spline: NotAKnotSpline, length: float) -> int:
    x = np.asarray(spline.x)
    if abs(x[0] - (length - x[-1])) > SYMMETRY_TOLERANCE * length:
        return 0
    value, mirrored = spline(x), spline(length - x[::-1])[::-1]
    scale = SYMMETRY_TOLERANCE * np.max(np.abs(value))
    if np.max(np.abs(value - mirrored)) <= scale:
        return 1
    if np.max(np.abs(value + mirrored)) <= scale:
        return -1
    return 0


def _imported(i: int, mode: TabulatedMode, length: float) -> CarbodyMode:
    omega = 2 * math.pi * mode.frequency
    spline = NotAKnotSpline(mode.x, mode.shape)
    symmetry = _symmetry_of(spline, length)
    kind = {1: "symmetric ", -1: "antisymmetric ", 0: ""}[symmetry]
    return CarbodyMode(
        index=i + 2,
        name=f"{kind}imported mode {i + 1} ({mode.frequency:g} Hz) T{i + 2} [-]",
        modal_mass=mode.modal_mass, modal_stiffness=omega**2 * mode.modal_mass,
        modal_damping=2 * mode.damping_ratio * omega * mode.modal_mass,
        symmetry=symmetry, length=length, spline=spline)


def carbody_modes(vehicle: Vehicle) -> tuple[CarbodyMode, ...]:
    """The flexible modes of ``vehicle``'s carbody, in order of their coordinates Tₙ.

    Parameters
    ----------
    vehicle : Vehicle
        Beam modes n = 2 … ``bending_modes`` + 1 (eqs 2, 11 of [1]), or the imported modes
        when ``carbody_modes`` is given.

    Returns
    -------
    tuple of CarbodyMode
    """
    body = vehicle.carbody
    if vehicle.carbody_modes:
        return tuple(_imported(i, m, body.length) for i, m in enumerate(vehicle.carbody_modes))
    modes = []
    for n in beam_mode_indices(vehicle.bending_modes):
        symmetric = n % 2 == 0
        modes.append(CarbodyMode(
            index=n,
            name=f"{'symmetric' if symmetric else 'antisymmetric'} bending T{n} [-]",
            modal_mass=beam.modal_mass(n, body.mass, body.length),
            modal_stiffness=beam.modal_stiffness(n, body.bending_stiffness, body.length),
            modal_damping=beam.modal_damping(n, body.bending_stiffness, body.bending_damping,
                                             body.length),
            symmetry=1 if symmetric else -1, length=body.length))
    return tuple(modes)


def shape_matrix(modes: tuple[CarbodyMode, ...], x: ArrayLike, length: float,
                 derivative: int = 0) -> np.ndarray:
    """Coefficients of (zc, θc, T₂, T₃, …) in w(x) (or w′(x)), shape ``x.shape + (2 + N,)``.

    Parameters
    ----------
    modes : tuple of CarbodyMode
        The flexible modes.
    x : array_like
        Abscissae from the rear end [m].
    length : float
        Carbody length L [m].
    derivative : {0, 1}
        0: [1, x − L/2, Xₙ(x)] for w [-, m, -]; 1: [0, 1, Xₙ′(x)] for w′ [m⁻¹].
    """
    xs = np.asarray(x, dtype=float)
    if derivative == 0:
        rigid = [np.ones_like(xs), xs - length / 2]
    else:
        rigid = [np.zeros_like(xs), np.ones_like(xs)]
    return np.stack(rigid + [m.shape(xs, derivative) for m in modes], axis=-1)
