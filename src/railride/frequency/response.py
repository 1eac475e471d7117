"""Response functions of the carbody to the track irregularity (eqs 36-61 of [1]).

Two stages, so that a speed sweep costs no new solve:

1. :func:`partial_response` solves the two 4×4 systems once per frequency grid,
   Hp± = [−ω²M± + iωC± + K±]⁻¹ [iωP + R] (eqs 40-41). It does not depend on speed.
2. :meth:`PartialResponse.carbody` multiplies by the geometric filtering of eqs 32-33
   (with the factor 1/4 of eqs 30-31, :mod:`railride.frequency.geometric_filter`) for any
   number of speeds, giving H1±, H2± (eqs 42-45) and the response at any abscissa
   (eq 46), at the carbody centre (eq 47) and above the bogies (eq 51).

All response functions are complex carbody displacements per unit irregularity amplitude
η0 (e^{iωt} convention), phase relative to the irregularity under the carbody centre. The
pitch term of eq 46 is (x − L/2)·H1⁻ (docs/slips.md, slip 2). Equations: docs/theory.md
("Response functions").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from railride.errors import ParameterError, describe
from railride.frequency.geometric_filter import check_frequency, check_speed, filter_factors
from railride.model import beam
from railride.model.assembly import Subsystem, VehicleModel, assemble_model
from railride.model.vehicle import Vehicle

__all__ = [
    "ReferencePartials", "PartialResponse", "CarbodyResponse", "partial_response",
    "carbody_response",
]


def _solve_subsystem(system: Subsystem, omega: np.ndarray) -> np.ndarray:
    """Hp = [−ω²M + iωC + K]⁻¹ [iωP + R] for every ω at once (eq 40), shape (nf, 4, 2)."""
    w = omega[:, None, None]
    impedance = -(w**2) * system.mass + 1j * w * system.damping + system.stiffness
    forcing = 1j * w * system.input_damping + system.input_stiffness
    return np.linalg.solve(impedance, forcing)


@dataclass(frozen=True)
class ReferencePartials:
    """Partial response functions at the reference points (eqs 49–50, 57–60).

    Each is complex, dimensionless (displacement per unit excitation-mode amplitude),
    shape (nf,).

    Attributes
    ----------
    centre_sym_bounce : numpy.ndarray
        Hcmη1⁺ = Hp11⁺ + X2(L/2)·Hp21⁺ (eq 49).
    centre_sym_pitch : numpy.ndarray
        Hcmη2⁺ = Hp12⁺ + X2(L/2)·Hp22⁺ (eq 50).
    bogie_sym_bounce : numpy.ndarray
        Hcbη1⁺ = Hp11⁺ + ε⁺·Hp21⁺ (eq 57), the same above both bogies.
    bogie_sym_pitch : numpy.ndarray
        Hcbη2⁺ = Hp12⁺ + ε⁺·Hp22⁺ (eq 58).
    bogie_anti_bounce : numpy.ndarray
        Hcbη1⁻ = ac·Hp11⁻ + ε⁻·Hp21⁻ (eq 59); enters with + above bogie 1, − above bogie 2.
    bogie_anti_pitch : numpy.ndarray
        Hcbη2⁻ = ac·Hp12⁻ + ε⁻·Hp22⁻ (eq 60); likewise.
    """

    centre_sym_bounce: np.ndarray
    centre_sym_pitch: np.ndarray
    bogie_sym_bounce: np.ndarray
    bogie_sym_pitch: np.ndarray
    bogie_anti_bounce: np.ndarray
    bogie_anti_pitch: np.ndarray


@dataclass(frozen=True)
class PartialResponse:
    """Speed-independent partial response functions Hp± on one frequency grid (eq 41).

    Attributes
    ----------
    model : VehicleModel
        The assembled model.
    frequency_hz : numpy.ndarray
        Frequency grid [Hz], shape (nf,).
    sym : numpy.ndarray
        Hp⁺, shape (nf, 4, 2): response of p⁺ (rows, eq 15) to unit η1⁺, η2⁺ (columns)
        [m/m, 1/m, m/m, rad/m].
    anti : numpy.ndarray
        Hp⁻, shape (nf, 4, 2): response of p⁻ (eq 16) to unit η1⁻, η2⁻
        [rad/m, 1/m, m/m, rad/m].
    """

    model: VehicleModel
    frequency_hz: np.ndarray
    sym: np.ndarray
    anti: np.ndarray

    def reference_partials(self) -> ReferencePartials:
        """Partial response functions at the centre and above the bogies (eqs 49–60)."""
        m = self.model
        x2_centre = float(beam.mode_shape(2, m.vehicle.carbody.length / 2,
                                          m.vehicle.carbody.length))
        ac = m.vehicle.carbody.bogie_semi_spacing
        hp, hm = self.sym, self.anti
        return ReferencePartials(
            centre_sym_bounce=hp[:, 0, 0] + x2_centre * hp[:, 1, 0],
            centre_sym_pitch=hp[:, 0, 1] + x2_centre * hp[:, 1, 1],
            bogie_sym_bounce=hp[:, 0, 0] + m.epsilon_sym * hp[:, 1, 0],
            bogie_sym_pitch=hp[:, 0, 1] + m.epsilon_sym * hp[:, 1, 1],
            bogie_anti_bounce=ac * hm[:, 0, 0] + m.epsilon_anti * hm[:, 1, 0],
            bogie_anti_pitch=ac * hm[:, 0, 1] + m.epsilon_anti * hm[:, 1, 1],
        )

    def carbody(self, speed_m_s: ArrayLike) -> CarbodyResponse:
        """Carbody response functions at speed(s) ``speed_m_s`` [m/s] (eqs 42–45).

        Only the geometric filter depends on speed; no system is solved here.
        """
        vehicle = self.model.vehicle
        speed = check_speed(speed_m_s)
        # η± = (η0/4)·Hf± (eqs 30-31; DESIGN.md slip 1) with Hf± = 4·(real factors) of
        # eqs 32-33 (see railride.frequency.geometric_filter.geometric_filter): the 4s cancel.
        cc, ss, sc, cs = filter_factors(self.frequency_hz, speed,
                                        vehicle.carbody.bogie_semi_spacing,
                                        vehicle.bogie.semi_wheelbase)
        hp, hm = self.sym, self.anti
        coordinates = np.empty((4, *cc.shape), dtype=complex)
        coordinates[0] = hp[:, 0, 0] * cc - hp[:, 0, 1] * ss  # H1⁺, eq 42
        coordinates[1] = 1j * (hm[:, 0, 0] * sc + hm[:, 0, 1] * cs)  # H1⁻, eq 44
        coordinates[2] = hp[:, 1, 0] * cc - hp[:, 1, 1] * ss  # H2⁺, eq 43
        coordinates[3] = 1j * (hm[:, 1, 0] * sc + hm[:, 1, 1] * cs)  # H2⁻, eq 45
        return CarbodyResponse(model=self.model, frequency_hz=self.frequency_hz,
                               speed_m_s=speed, coordinates=coordinates)


@dataclass(frozen=True)
class CarbodyResponse:
    """Carbody response functions at one or more speeds (eqs 42–47, 51).

    Arrays have shape ``speed_m_s.shape + (nf,)``, complex, per unit irregularity
    amplitude η0; phase relative to the irregularity under the carbody centre.

    Attributes
    ----------
    model : VehicleModel
        The assembled model.
    frequency_hz : numpy.ndarray
        Frequency grid [Hz].
    speed_m_s : numpy.ndarray
        Speed(s) [m/s].
    coordinates : numpy.ndarray
        Stacked (H1⁺, H1⁻, H2⁺, H2⁻), shape ``(4,) + speed.shape + (nf,)``: carbody bounce
        [m/m], pitch [rad/m], symmetric and antisymmetric bending coordinates [1/m]
        (eqs 42–45); also as the properties ``bounce``, ``pitch``, ``sym_bending``,
        ``anti_bending``.
    """

    model: VehicleModel
    frequency_hz: np.ndarray
    speed_m_s: np.ndarray
    coordinates: np.ndarray

    @property
    def bounce(self) -> np.ndarray:
        """H1⁺, carbody bounce zc/η0 (eq 42) [m/m]."""
        return self.coordinates[0]

    @property
    def pitch(self) -> np.ndarray:
        """H1⁻, carbody pitch θc/η0 (eq 44) [rad/m]."""
        return self.coordinates[1]

    @property
    def sym_bending(self) -> np.ndarray:
        """H2⁺, symmetric bending coordinate T2/η0 (eq 43) [1/m]."""
        return self.coordinates[2]

    @property
    def anti_bending(self) -> np.ndarray:
        """H2⁻, antisymmetric bending coordinate T3/η0 (eq 45) [1/m]."""
        return self.coordinates[3]

    def at(self, x_m: ArrayLike) -> np.ndarray:
        """Displacement response Hc(x) at abscissa(e) ``x_m`` from the rear end (eq 46).

        Hc = H1⁺ + (x − L/2)·H1⁻ + X2(x)·H2⁺ + X3(x)·H2⁻.

        Parameters
        ----------
        x_m : float or array_like
            Abscissa(e), 0 ≤ x ≤ L [m]. An array adds a leading axis.

        Returns
        -------
        numpy.ndarray
            Complex, dimensionless; shape ``x.shape + speed.shape + (nf,)``.
        """
        length = self.model.vehicle.carbody.length
        x = np.asarray(x_m, dtype=float)
        bad = ~np.isfinite(x) | (x < 0) | (x > length)
        if np.any(bad):
            raise ParameterError(
                f"x = {describe(x[bad].ravel()[0].item())} m: expected an abscissa between 0 "
                f"(rear end) and the carbody length {length} m"
            )
        x2, x3 = self.model.mode_shapes(x)
        coefficients = np.stack([np.ones_like(x), x - length / 2, x2, x3], axis=-1)
        if x.ndim == 0:
            return (self.bounce + coefficients[1] * self.pitch
                    + coefficients[2] * self.sym_bending + coefficients[3] * self.anti_bending)
        flat = coefficients.reshape(-1, 4).astype(complex) @ self.coordinates.reshape(4, -1)
        return flat.reshape(x.shape + self.bounce.shape)

    @property
    def centre(self) -> np.ndarray:
        """Hcm, response at the carbody centre x = L/2 (eq 47) [-]."""
        return self.at(self.model.vehicle.carbody.length / 2)

    @property
    def bogie1(self) -> np.ndarray:
        """Hcb1, response above the leading bogie, x = L/2 + ac (eq 51) [-]."""
        return self.at(self.model.bogie_abscissae[0])

    @property
    def bogie2(self) -> np.ndarray:
        """Hcb2, response above the trailing bogie, x = L/2 − ac (eq 51) [-]."""
        return self.at(self.model.bogie_abscissae[1])

    def to_table(self, x_m: ArrayLike = ()) -> dict[str, np.ndarray]:
        """The response functions as named columns, the layout of ``railride frf``.

        Columns ``frequency_hz`` [Hz], then the real and imaginary parts of Hc [m/m]
        (eq 46) at the centre (eq 47), above the leading and trailing bogies (eq 51)
        and at each extra abscissa: ``centre_re``, ``centre_im``, ``bogie1_re``, …,
        ``x{x:g}_re``, ``x{x:g}_im``. One speed (a scalar ``speed_m_s``) gives one row
        per frequency; an array of speeds gives one row per (speed, frequency), speed
        first, with a leading column ``speed_kmh`` [km/h].

        Parameters
        ----------
        x_m : array_like, optional
            Extra abscissae from the rear end, 0 ≤ x ≤ L [m].

        Returns
        -------
        dict of str to numpy.ndarray
            Column name -> equal-length float column, in order.
        """
        extra = np.atleast_1d(np.asarray(x_m, dtype=float))
        points = [("centre", self.centre), ("bogie1", self.bogie1), ("bogie2", self.bogie2)]
        if extra.size:
            values = self.at(extra)
            points += [(f"x{x:g}", values[i]) for i, x in enumerate(extra)]
        table: dict[str, np.ndarray] = {}
        if self.speed_m_s.ndim:
            n_speeds = self.speed_m_s.size
            table["speed_kmh"] = np.repeat(self.speed_m_s.ravel() * 3.6, self.frequency_hz.size)
            table["frequency_hz"] = np.tile(self.frequency_hz, n_speeds)
        else:
            table["frequency_hz"] = self.frequency_hz
        for name, h in points:
            table[f"{name}_re"] = h.real.ravel()
            table[f"{name}_im"] = h.imag.ravel()
        return table


def partial_response(vehicle: Vehicle | VehicleModel, frequency_hz: ArrayLike) -> PartialResponse:
    """Solve both 4-DOF systems once on a frequency grid (eqs 37–41).

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle (assembled on the fly) or an already assembled model.
    frequency_hz : array_like
        Strictly increasing, non-negative frequency grid [Hz].

    Returns
    -------
    PartialResponse
        Hp± for every frequency; call :meth:`PartialResponse.carbody` for any speeds.
    """
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    f = check_frequency(frequency_hz)
    omega = 2 * np.pi * f
    return PartialResponse(model=model, frequency_hz=f,
                           sym=_solve_subsystem(model.symmetric, omega),
                           anti=_solve_subsystem(model.antisymmetric, omega))


def carbody_response(vehicle: Vehicle | VehicleModel, frequency_hz: ArrayLike,
                     speed_m_s: ArrayLike) -> CarbodyResponse:
    """Carbody response functions at speed(s) ``speed_m_s`` [m/s] on ``frequency_hz`` [Hz].

    Convenience for ``partial_response(vehicle, frequency_hz).carbody(speed_m_s)``.
    """
    return partial_response(vehicle, frequency_hz).carbody(speed_m_s)
