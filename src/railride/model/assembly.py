"""The equations of motion, decoupled into symmetric and antisymmetric 4-DOF systems.

Implements eqs 19-22 of [1], M± p̈± + C± ṗ± + K± p± = P η̇± + R η±, with the symmetric
coordinates p⁺ = [zc, T2, (zb1 + zb2)/2, (θb1 − θb2)/2] (eq 15) and the antisymmetric ones
p⁻ = [θc, T3, (zb1 − zb2)/2, (θb1 + θb2)/2] (eq 16), excited by η⁺ (eq 17) and η⁻
(eq 18). Rows 3 and 4 are half the sum (or difference) of the two bogies' equations, which
is why the matrices are not symmetric. Conventions (x from the rear end, bogie 1 leading at
L/2 + ac, pitch nose-up, w(x) = zc + (x − L/2)θc + X2 T2 + X3 T3) and the equations:
docs/theory.md ("Conventions", "Equations of motion"); the pitch sign: docs/slips.md,
slip 2.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from railride.model import beam
from railride.model.vehicle import Vehicle

__all__ = [
    "Symmetry", "SYMMETRIC_COORDINATES", "ANTISYMMETRIC_COORDINATES", "Subsystem",
    "VehicleModel", "assemble_model", "DerivedParameter", "derived_parameters",
]

Symmetry = Literal["symmetric", "antisymmetric"]

SYMMETRIC_COORDINATES = (
    "carbody bounce zc [m]",
    "symmetric bending T2 [-]",
    "bogie bounce, in phase (zb1+zb2)/2 [m]",
    "bogie pitch, opposed (θb1−θb2)/2 [rad]",
)
"""The coordinates p⁺ of eq 15, in order, with units."""

ANTISYMMETRIC_COORDINATES = (
    "carbody pitch θc [rad]",
    "antisymmetric bending T3 [-]",
    "bogie bounce, opposed (zb1−zb2)/2 [m]",
    "bogie pitch, in phase (θb1+θb2)/2 [rad]",
)
"""The coordinates p⁻ of eq 16, in order, with units."""


@dataclass(frozen=True)
class Subsystem:
    """One of the two independent 4-DOF systems of eqs 21–22.

    Attributes
    ----------
    symmetry : {"symmetric", "antisymmetric"}
        Which system.
    mass : numpy.ndarray
        M± (4×4) [kg, kg m² or modal kg on the diagonal].
    damping : numpy.ndarray
        C± (4×4) [N s/m and the matching rotational/modal units].
    stiffness : numpy.ndarray
        K± (4×4) [N/m and the matching rotational/modal units].
    input_damping : numpy.ndarray
        P (4×2), multiplying η̇± [N s/m, N s].
    input_stiffness : numpy.ndarray
        R (4×2), multiplying η± [N/m, N].
    coordinates : tuple of str
        Names and units of the four coordinates.
    energy_weights : numpy.ndarray
        Factors (1, 1, 2, 2) turning the row-halved bogie equations back into the
        system's kinetic energy, used by the modal analysis [-].
    """

    symmetry: Symmetry
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input_damping: np.ndarray
    input_stiffness: np.ndarray
    coordinates: tuple[str, ...]
    energy_weights: np.ndarray

    def state_matrix(self) -> np.ndarray:
        """A = [[0, I], [−M⁻¹K, −M⁻¹C]] (8×8) of the free system, state [p, ṗ] [s⁻¹, s⁻²]."""
        n = self.mass.shape[0]
        m_inv = np.linalg.inv(self.mass)
        return np.block([[np.zeros((n, n)), np.eye(n)],
                         [-m_inv @ self.stiffness, -m_inv @ self.damping]])


@dataclass(frozen=True)
class VehicleModel:
    """The assembled model of a vehicle: beam modes, notations of eqs 19–20, both systems.

    Attributes
    ----------
    vehicle : Vehicle
        The parameters it was built from.
    bogie_abscissae : tuple of float
        (l1, l2) = (L/2 + ac, L/2 − ac), leading bogie first [m].
    epsilon_sym : float
        ε⁺ = X2(l1) = X2(l2) (eq 19) [-].
    epsilon_anti : float
        ε⁻ = X3(l1) = −X3(l2) (eq 19) [-].
    lambda_sym : float
        λ⁺ = X2′(l1) = −X2′(l2) (eq 20) [m⁻¹].
    lambda_anti : float
        λ⁻ = X3′(l1) = X3′(l2) (eq 20) [m⁻¹].
    modal_mass : tuple of float
        (mm2, mm3) (eq 11) [kg].
    modal_stiffness : tuple of float
        (km2, km3) (eq 11) [N/m].
    modal_damping : tuple of float
        (cm2, cm3), Kelvin–Voigt [N s/m].
    symmetric, antisymmetric : Subsystem
        The systems of eqs 21 and 22.
    """

    vehicle: Vehicle
    bogie_abscissae: tuple[float, float]
    epsilon_sym: float
    epsilon_anti: float
    lambda_sym: float
    lambda_anti: float
    modal_mass: tuple[float, ...]
    modal_stiffness: tuple[float, ...]
    modal_damping: tuple[float, ...]
    symmetric: Subsystem
    antisymmetric: Subsystem

    def mode_shapes(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return (X2(x), X3(x)) of eq 2 at abscissae ``x`` [m] (dimensionless)."""
        length = self.vehicle.carbody.length
        return beam.mode_shape(2, x, length), beam.mode_shape(3, x, length)


def _suspension_matrix(k_zc: float, k_xc: float, k_zb: float, modal: float,
                       eps: float, lam: float, ac: float, ab: float, hc: float, hb: float,
                       symmetry: Symmetry) -> np.ndarray:
    """K± or C± of eqs 21–22 (the two share one pattern: stiffness or damping values)."""
    k2 = 4 * k_zb + 2 * k_zc
    k3 = 4 * k_zb * ab**2 + 2 * k_xc * hb**2
    coupling = k_xc * hc * hb * lam
    if symmetry == "symmetric":
        k1 = modal + 4 * k_zc * eps**2 + 4 * k_xc * hc**2 * lam**2
        return np.array([
            [4 * k_zc, 4 * k_zc * eps, -4 * k_zc, 0.0],
            [4 * k_zc * eps, k1, -4 * k_zc * eps, 4 * coupling],
            [-2 * k_zc, -2 * k_zc * eps, k2, 0.0],
            [0.0, 2 * coupling, 0.0, k3],
        ])
    k4 = 4 * k_zc * ac**2 + 4 * k_xc * hc**2
    k5 = 4 * k_zc * ac * eps + 4 * k_xc * hc**2 * lam
    k6 = modal + 4 * k_zc * eps**2 + 4 * k_xc * hc**2 * lam**2
    return np.array([
        [k4, k5, -4 * k_zc * ac, 4 * k_xc * hc * hb],
        [k5, k6, -4 * k_zc * eps, 4 * coupling],
        [-2 * k_zc * ac, -2 * k_zc * eps, k2, 0.0],
        [2 * k_xc * hc * hb, 2 * coupling, 0.0, k3],
    ])


def _input_matrix(k_zb: float, ab: float) -> np.ndarray:
    """P (with czb) or R (with kzb) of eqs 21–22 (4×2)."""
    return np.array([[0.0, 0.0], [0.0, 0.0], [4 * k_zb, 0.0], [0.0, 4 * k_zb * ab]])


def assemble_model(vehicle: Vehicle) -> VehicleModel:
    """Assemble M±, C±, K±, P and R of eqs 21–22 for ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle parameters.

    Returns
    -------
    VehicleModel
        Beam-mode quantities (eqs 11, 19, 20) and the two 4-DOF systems.
    """
    body, bog, sec, pri = vehicle.carbody, vehicle.bogie, vehicle.secondary, vehicle.primary
    length, ac, ab = body.length, body.bogie_semi_spacing, bog.semi_wheelbase
    hc, hb = sec.link_height_carbody, sec.link_height_bogie
    l1, l2 = length / 2 + ac, length / 2 - ac
    eps_p = float(beam.mode_shape(2, l1, length))
    eps_m = float(beam.mode_shape(3, l1, length))
    lam_p = float(beam.mode_shape(2, l1, length, derivative=1))
    lam_m = float(beam.mode_shape(3, l1, length, derivative=1))
    mm = tuple(beam.modal_mass(n, body.mass, length) for n in beam.BENDING_MODES)
    km = tuple(beam.modal_stiffness(n, body.bending_stiffness, length)
               for n in beam.BENDING_MODES)
    cm = tuple(beam.modal_damping(n, body.bending_stiffness, body.bending_damping, length)
               for n in beam.BENDING_MODES)
    weights = np.array([1.0, 1.0, 2.0, 2.0])

    def build(symmetry: Symmetry, eps: float, lam: float, idx: int, rigid: float,
              names: tuple[str, ...]) -> Subsystem:
        args: dict[str, Any] = dict(eps=eps, lam=lam, ac=ac, ab=ab, hc=hc, hb=hb, symmetry=symmetry)
        return Subsystem(
            symmetry=symmetry,
            mass=np.diag([rigid, mm[idx], bog.mass, bog.pitch_inertia]),
            damping=_suspension_matrix(sec.vertical_damping, sec.longitudinal_damping,
                                       pri.vertical_damping, cm[idx], **args),
            stiffness=_suspension_matrix(sec.vertical_stiffness, sec.longitudinal_stiffness,
                                         pri.vertical_stiffness, km[idx], **args),
            input_damping=_input_matrix(pri.vertical_damping, ab),
            input_stiffness=_input_matrix(pri.vertical_stiffness, ab),
            coordinates=names,
            energy_weights=weights,
        )

    return VehicleModel(
        vehicle=vehicle,
        bogie_abscissae=(l1, l2),
        epsilon_sym=eps_p, epsilon_anti=eps_m, lambda_sym=lam_p, lambda_anti=lam_m,
        modal_mass=mm, modal_stiffness=km, modal_damping=cm,
        symmetric=build("symmetric", eps_p, lam_p, 0, body.mass, SYMMETRIC_COORDINATES),
        antisymmetric=build("antisymmetric", eps_m, lam_m, 1, body.pitch_inertia,
                            ANTISYMMETRIC_COORDINATES),
    )


@dataclass(frozen=True)
class DerivedParameter:
    """A quantity derived from the vehicle parameters, for tables and reports.

    Attributes
    ----------
    key, symbol : str
        Name and paper symbol.
    value : float
        Value in ``unit`` (SI).
    unit : str
        SI unit.
    meaning : str
        What it is, with the equation of [1] it comes from.
    """

    key: str
    symbol: str
    value: float
    unit: str
    meaning: str


def derived_parameters(vehicle: Vehicle | VehicleModel) -> tuple[DerivedParameter, ...]:
    """Beam and model quantities derived from the parameters (eqs 2, 11, 19, 20 of [1])."""
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    body = model.vehicle.carbody
    rows = (
        ("first_bending_frequency", "f2", body.first_bending_frequency, "Hz",
         "first (symmetric) bending frequency (eq 2)"),
        ("antisym_bending_frequency", "f3",
         beam.natural_frequency(3, body.bending_stiffness, body.mass, body.length), "Hz",
         "first antisymmetric bending frequency (eq 2)"),
        ("first_bending_damping_ratio", "ζ2", body.first_bending_damping_ratio, "-",
         "damping ratio of the first bending mode"),
        ("modal_mass_2", "mm2", model.modal_mass[0], "kg",
         "modal mass, symmetric bending (eq 11)"),
        ("modal_mass_3", "mm3", model.modal_mass[1], "kg",
         "modal mass, antisymmetric bending (eq 11)"),
        ("modal_stiffness_2", "km2", model.modal_stiffness[0], "N/m",
         "modal stiffness, symmetric bending (eq 11)"),
        ("modal_stiffness_3", "km3", model.modal_stiffness[1], "N/m",
         "modal stiffness, antisymmetric bending (eq 11)"),
        ("modal_damping_2", "cm2", model.modal_damping[0], "N*s/m", "modal damping (µI/EI)·km2"),
        ("modal_damping_3", "cm3", model.modal_damping[1], "N*s/m", "modal damping (µI/EI)·km3"),
        ("epsilon_sym", "ε+", model.epsilon_sym, "-", "X2 at the bogies (eq 19)"),
        ("epsilon_anti", "ε-", model.epsilon_anti, "-", "X3 at bogie 1 (eq 19)"),
        ("lambda_sym", "λ+", model.lambda_sym, "1/m", "X2′ at bogie 1 (eq 20)"),
        ("lambda_anti", "λ-", model.lambda_anti, "1/m", "X3′ at the bogies (eq 20)"),
    )
    return tuple(DerivedParameter(k, s, float(v), u, m) for k, s, v, u, m in rows)
