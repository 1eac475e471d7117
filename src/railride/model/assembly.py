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
from typing import Literal

import numpy as np

from railride.errors import ParameterError
from railride.model import beam
from railride.model.carbody import CarbodyMode, carbody_modes, shape_matrix
from railride.model.coupled import CoupledModel, build_coupled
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
"""The coordinates p⁺ of eq 15 (the paper's vehicle), in order, with units."""

ANTISYMMETRIC_COORDINATES = (
    "carbody pitch θc [rad]",
    "antisymmetric bending T3 [-]",
    "bogie bounce, opposed (zb1−zb2)/2 [m]",
    "bogie pitch, in phase (θb1+θb2)/2 [rad]",
)
"""The coordinates p⁻ of eq 16 (the paper's vehicle), in order, with units."""


@dataclass(frozen=True)
class Subsystem:
    """One of the two independent systems of eqs 21–22 (4-DOF for the paper's vehicle).

    Coordinates: the carbody's rigid coordinate (zc or θc), its flexible modes of that
    symmetry (T2, T4, … or T3, T5, …), then the two bogie half-sums/differences.

    Attributes
    ----------
    symmetry : {"symmetric", "antisymmetric"}
        Which system.
    mass : numpy.ndarray
        M± (n×n) [kg, kg m² or modal kg on the diagonal].
    damping : numpy.ndarray
        C± (n×n) [N s/m and the matching rotational/modal units].
    stiffness : numpy.ndarray
        K± (n×n) [N/m and the matching rotational/modal units].
    input_damping : numpy.ndarray
        P (n×2), multiplying η̇± [N s/m, N s].
    input_stiffness : numpy.ndarray
        R (n×2), multiplying η± [N/m, N].
    coordinates : tuple of str
        Names and units of the n coordinates.
    energy_weights : numpy.ndarray
        Factors (1, …, 1, 2, 2) turning the row-halved bogie equations back into the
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
        """A = [[0, I], [−M⁻¹K, −M⁻¹C]] (2n×2n) of the free system, state [p, ṗ] [s⁻¹, s⁻²]."""
        n = self.mass.shape[0]
        m_inv = np.linalg.inv(self.mass)
        return np.block([[np.zeros((n, n)), np.eye(n)],
                         [-m_inv @ self.stiffness, -m_inv @ self.damping]])


Route = Literal["decoupled", "split", "coupled"]


@dataclass(frozen=True)
class VehicleModel:
    """The assembled model of a vehicle: carbody modes, the general model, the ± systems.

    Attributes
    ----------
    vehicle : Vehicle
        The parameters it was built from.
    bogie_abscissae : tuple of float
        (l1, l2) = (L/2 + ac, L/2 − ac), leading bogie first [m].
    modes : tuple of CarbodyMode
        The carbody's flexible modes T₂, T₃, … (beam modes of eq 2 or imported).
    coupled : CoupledModel
        The whole vehicle assembled element by element in physical coordinates.
    symmetric, antisymmetric : Subsystem or None
        The systems of eqs 21 and 22 for the paper's kind of vehicle (beam modes, no
        equipment, ideal dampers); None otherwise (see :meth:`decoupled`).
    """

    vehicle: Vehicle
    bogie_abscissae: tuple[float, float]
    modes: tuple[CarbodyMode, ...]
    coupled: CoupledModel
    symmetric: Subsystem | None = None
    antisymmetric: Subsystem | None = None

    @property
    def route(self) -> Route:
        """How the response is solved: "decoupled", "split" or "coupled".

        "decoupled": the paper's ± systems of eqs 21–22; "split": the general model's
        symmetric and antisymmetric halves (a symmetric vehicle); "coupled": the whole
        general model.
        """
        if self.symmetric is not None and self.antisymmetric is not None:
            return "decoupled"
        return "split" if self.coupled.mirror is not None else "coupled"

    def decoupled(self) -> tuple[Subsystem, Subsystem]:
        """The symmetric and antisymmetric systems of eqs 21–22 (decoupled route only)."""
        if self.symmetric is None or self.antisymmetric is None:
            raise ParameterError(
                f"vehicle {self.vehicle.name!r}: the ± systems of eqs 21–22 exist only for "
                "beam modes without equipment or series dampers; use model.coupled")
        return self.symmetric, self.antisymmetric

    @property
    def modal_mass(self) -> tuple[float, ...]:
        """(mm2, mm3, …) of the flexible modes (eq 11) [kg]."""
        return tuple(m.modal_mass for m in self.modes)

    @property
    def modal_stiffness(self) -> tuple[float, ...]:
        """(km2, km3, …) (eq 11) [N/m]."""
        return tuple(m.modal_stiffness for m in self.modes)

    @property
    def modal_damping(self) -> tuple[float, ...]:
        """(cm2, cm3, …), Kelvin–Voigt [N s/m]."""
        return tuple(m.modal_damping for m in self.modes)

    def _first(self, symmetry: int) -> CarbodyMode:
        for m in self.modes:
            if m.symmetry == symmetry:
                return m
        raise ParameterError(f"vehicle {self.vehicle.name!r}: no "
                             f"{'symmetric' if symmetry > 0 else 'antisymmetric'} mode")

    @property
    def epsilon_sym(self) -> float:
        """ε⁺ = X2(l1) = X2(l2) of the first symmetric mode (eq 19) [-]."""
        return float(self._first(1).shape(self.bogie_abscissae[0]))

    @property
    def epsilon_anti(self) -> float:
        """ε⁻ = X3(l1) = −X3(l2) of the first antisymmetric mode (eq 19) [-]."""
        return float(self._first(-1).shape(self.bogie_abscissae[0]))

    @property
    def lambda_sym(self) -> float:
        """λ⁺ = X2′(l1) = −X2′(l2) (eq 20) [m⁻¹]."""
        return float(self._first(1).shape(self.bogie_abscissae[0], derivative=1))

    @property
    def lambda_anti(self) -> float:
        """λ⁻ = X3′(l1) = X3′(l2) (eq 20) [m⁻¹]."""
        return float(self._first(-1).shape(self.bogie_abscissae[0], derivative=1))

    @property
    def carbody_size(self) -> int:
        """Number of carbody coordinates (zc, θc, T₂, …), 2 + N [-]."""
        return 2 + len(self.modes)

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Names (with units) of the physical coordinates q of the general model."""
        return self.coupled.coordinates

    @property
    def row_symmetry(self) -> tuple[int, ...]:
        """Per carbody coordinate: +1 excited only by η⁺, −1 only by η⁻, 0 by both [-]."""
        if self.coupled.mirror is None:
            return (0,) * self.carbody_size
        return (1, -1, *(m.symmetry for m in self.modes))

    def mode_shapes(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """Return (X2(x), X3(x), …) of the flexible modes at abscissae ``x`` [m] [-]."""
        return tuple(m.shape(x) for m in self.modes)

    def carbody_shapes(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Coefficients [1, x − L/2, X2(x), …] of (zc, θc, T2, …) in w(x) (eq 46)."""
        return shape_matrix(self.modes, x, self.vehicle.carbody.length, derivative)


def _suspension_matrix(k_zc: float, k_xc: float, k_zb: float, modal: list[float],
                       eps: list[float], lam: list[float], ac: float, ab: float, hc: float,
                       hb: float, symmetry: Symmetry) -> np.ndarray:
    """K± or C± of eqs 21–22 with any number of modes (stiffness or damping values).

    ``eps``, ``lam`` and ``modal`` hold Xₙ(l1), Xₙ′(l1) and the modal value of each
    flexible mode of this symmetry; with one mode this is the paper's 4×4 pattern.
    """
    nm = len(modal)
    n = nm + 3
    zb, tb = nm + 1, nm + 2
    k2 = 4 * k_zb + 2 * k_zc
    k3 = 4 * k_zb * ab**2 + 2 * k_xc * hb**2
    out = np.zeros((n, n))
    if symmetry == "symmetric":
        out[0, 0], out[0, zb] = 4 * k_zc, -4 * k_zc
        out[zb, 0] = -2 * k_zc
    else:
        out[0, 0] = 4 * k_zc * ac**2 + 4 * k_xc * hc**2
        out[0, zb], out[0, tb] = -4 * k_zc * ac, 4 * k_xc * hc * hb
        out[zb, 0], out[tb, 0] = -2 * k_zc * ac, 2 * k_xc * hc * hb
    for i in range(nm):
        r = 1 + i
        coupling = k_xc * hc * hb * lam[i]
        if symmetry == "symmetric":
            out[0, r] = out[r, 0] = 4 * k_zc * eps[i]
        else:
            out[0, r] = out[r, 0] = 4 * k_zc * ac * eps[i] + 4 * k_xc * hc**2 * lam[i]
        out[r, r] = modal[i] + 4 * k_zc * eps[i]**2 + 4 * k_xc * hc**2 * lam[i]**2
        for j in range(nm):
            if j != i:
                out[r, 1 + j] = (4 * k_zc * eps[i] * eps[j]
                                 + 4 * k_xc * hc**2 * lam[i] * lam[j])
        out[r, zb], out[r, tb] = -4 * k_zc * eps[i], 4 * coupling
        out[zb, r], out[tb, r] = -2 * k_zc * eps[i], 2 * coupling
    out[zb, zb], out[tb, tb] = k2, k3
    return out


def _input_matrix(k_zb: float, ab: float, size: int) -> np.ndarray:
    """P (with czb) or R (with kzb) of eqs 21–22 (n×2)."""
    out = np.zeros((size, 2))
    out[size - 2, 0], out[size - 1, 1] = 4 * k_zb, 4 * k_zb * ab
    return out


def _subsystems(vehicle: Vehicle, modes: tuple[CarbodyMode, ...],
                l1: float) -> tuple[Subsystem, Subsystem]:
    """M±, C±, K±, P and R of eqs 21–22 for beam modes, no equipment, ideal dampers."""
    body, bog, sec, pri = vehicle.carbody, vehicle.bogie, vehicle.secondary, vehicle.primary
    ac, ab = body.bogie_semi_spacing, bog.semi_wheelbase
    hc, hb = sec.link_height_carbody, sec.link_height_bogie

    def build(symmetry: Symmetry, sign: int, rigid: float, names: tuple[str, str, str]
              ) -> Subsystem:
        own = [m for m in modes if m.symmetry == sign]
        eps = [float(m.shape(l1)) for m in own]
        lam = [float(m.shape(l1, derivative=1)) for m in own]
        def pattern(k_zc: float, k_xc: float, k_zb: float, modal: list[float]) -> np.ndarray:
            return _suspension_matrix(k_zc, k_xc, k_zb, modal, eps=eps, lam=lam, ac=ac,
                                      ab=ab, hc=hc, hb=hb, symmetry=symmetry)

        size = len(own) + 3
        return Subsystem(
            symmetry=symmetry,
            mass=np.diag([rigid, *(m.modal_mass for m in own), bog.mass, bog.pitch_inertia]),
            damping=pattern(sec.vertical_damping, sec.longitudinal_damping,
                            pri.vertical_damping, [m.modal_damping for m in own]),
            stiffness=pattern(sec.vertical_stiffness, sec.longitudinal_stiffness,
                              pri.vertical_stiffness, [m.modal_stiffness for m in own]),
            input_damping=_input_matrix(pri.vertical_damping, ab, size),
            input_stiffness=_input_matrix(pri.vertical_stiffness, ab, size),
            coordinates=(names[0], *(m.name for m in own), names[1], names[2]),
            energy_weights=np.array([1.0] * (size - 2) + [2.0, 2.0]),
        )

    sym, anti = SYMMETRIC_COORDINATES, ANTISYMMETRIC_COORDINATES
    return (build("symmetric", 1, body.mass, (sym[0], sym[2], sym[3])),
            build("antisymmetric", -1, body.pitch_inertia, (anti[0], anti[2], anti[3])))


def assemble_model(vehicle: Vehicle) -> VehicleModel:
    """Assemble the carbody modes, the general model and, if they apply, eqs 21–22.

    M±, C±, K±, P and R of eqs 21–22 are built for the paper's kind of vehicle (beam
    modes, no equipment, ideal dampers).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle parameters.

    Returns
    -------
    VehicleModel
    """
    body = vehicle.carbody
    l1, l2 = body.length / 2 + body.bogie_semi_spacing, body.length / 2 - body.bogie_semi_spacing
    modes = carbody_modes(vehicle)
    sym, anti = _subsystems(vehicle, modes, l1) if vehicle.is_paper_vehicle else (None, None)
    return VehicleModel(vehicle=vehicle, bogie_abscissae=(l1, l2), modes=modes,
                        coupled=build_coupled(vehicle, modes), symmetric=sym,
                        antisymmetric=anti)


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
    """Beam and model quantities derived from the parameters (eqs 2, 11, 19, 20 of [1]).

    For beam modes: the paper's rows (f2, f3, ζ2, modal mass, stiffness and damping of
    every mode kept, ε±, λ±) and the frequency of each further mode; for imported modes,
    each mode's frequency, damping ratio, modal mass, stiffness and damping.
    """
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    body = model.vehicle.carbody
    rows: list[tuple[str, str, float, str, str]] = []
    if model.vehicle.carbody_modes:
        for m, table in zip(model.modes, model.vehicle.carbody_modes, strict=True):
            n = m.index
            rows += [
                (f"mode_frequency_{n}", f"f{n}", table.frequency, "Hz",
                 f"natural frequency of imported mode T{n}"),
                (f"mode_damping_ratio_{n}", f"ζ{n}", table.damping_ratio, "-",
                 f"damping ratio of imported mode T{n}"),
                (f"modal_mass_{n}", f"mm{n}", m.modal_mass, "kg", "modal mass, as tabulated"),
                (f"modal_stiffness_{n}", f"km{n}", m.modal_stiffness, "N/m", "ω²·mm"),
                (f"modal_damping_{n}", f"cm{n}", m.modal_damping, "N*s/m", "2ζω·mm"),
            ]
        return tuple(DerivedParameter(k, s, float(v), u, t) for k, s, v, u, t in rows)
    indices = [m.index for m in model.modes]
    rows.append(("first_bending_frequency", "f2", body.first_bending_frequency, "Hz",
                 "first (symmetric) bending frequency (eq 2)"))
    if 3 in indices:
        rows.append(("antisym_bending_frequency", "f3",
                     beam.natural_frequency(3, body.bending_stiffness, body.mass, body.length),
                     "Hz", "first antisymmetric bending frequency (eq 2)"))
    rows.append(("first_bending_damping_ratio", "ζ2", body.first_bending_damping_ratio, "-",
                 "damping ratio of the first bending mode"))
    kind = {1: "symmetric", -1: "antisymmetric"}
    for key, symbol, values, unit, text in (
            ("modal_mass", "mm", model.modal_mass, "kg", "modal mass, {} bending (eq 11)"),
            ("modal_stiffness", "km", model.modal_stiffness, "N/m",
             "modal stiffness, {} bending (eq 11)"),
            ("modal_damping", "cm", model.modal_damping, "N*s/m", "modal damping (µI/EI)·km{}")):
        for m, value in zip(model.modes, values, strict=True):
            note = str(m.index) if key == "modal_damping" else kind[m.symmetry]
            rows.append((f"{key}_{m.index}", f"{symbol}{m.index}", value, unit,
                         text.format(note)))
    if 3 in indices:
        rows += [
            ("epsilon_sym", "ε+", model.epsilon_sym, "-", "X2 at the bogies (eq 19)"),
            ("epsilon_anti", "ε-", model.epsilon_anti, "-", "X3 at bogie 1 (eq 19)"),
            ("lambda_sym", "λ+", model.lambda_sym, "1/m", "X2′ at bogie 1 (eq 20)"),
            ("lambda_anti", "λ-", model.lambda_anti, "1/m", "X3′ at the bogies (eq 20)"),
        ]
    for n in indices[2:]:
        rows.append((f"bending_frequency_{n}", f"f{n}",
                     beam.natural_frequency(n, body.bending_stiffness, body.mass, body.length),
                     "Hz", f"bending frequency of mode n = {n} (eq 2)"))
    return tuple(DerivedParameter(k, s, float(v), u, t) for k, s, v, u, t in rows)
