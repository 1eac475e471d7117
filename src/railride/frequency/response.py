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

import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from railride.errors import ParameterError, describe
from railride.frequency.geometric_filter import check_frequency, check_speed, filter_factors
from railride.model.assembly import Subsystem, VehicleModel, assemble_model
from railride.model.solve import solve_over_frequency
from railride.model.vehicle import Vehicle

__all__ = [
    "ReferencePartials", "PartialResponse", "CarbodyResponse", "PointResponse",
    "partial_response", "carbody_response",
]


_FILTER_CACHE_BYTES = 8 * 2**20
"""Memory kept by :func:`_cached` for reuse: the filter factors here and the track's
ω⁴·Gᶠ of :mod:`railride.frequency.psd` (about 4 MB for a 100-speed map) [bytes]."""
_filter_cache: OrderedDict[tuple[object, ...], tuple[np.ndarray, ...]] = OrderedDict()
_filter_cache_lock = threading.Lock()


def _cached(key: tuple[object, ...], size: int,
            compute: Callable[[], tuple[np.ndarray, ...]]) -> tuple[np.ndarray, ...]:
    """``compute()``, or its earlier result under ``key`` (least recently used out first).

    Up to :data:`_FILTER_CACHE_BYTES` are kept; a result of more than a quarter of it
    (``size`` bytes) is not. The arrays returned are read-only.
    """
    if size > _FILTER_CACHE_BYTES // 4:
        return compute()
    with _filter_cache_lock:
        hit = _filter_cache.get(key)
        if hit is not None:
            _filter_cache.move_to_end(key)
            return hit
    factors = compute()
    for a in factors:
        a.flags.writeable = False
    with _filter_cache_lock:
        _filter_cache[key] = factors
        while sum(sum(a.nbytes for a in v) for v in _filter_cache.values()) > (
                _FILTER_CACHE_BYTES):
            _filter_cache.popitem(last=False)
    return factors


def _filter_factors(frequency_hz: np.ndarray, speed_m_s: np.ndarray, bogie_semi_spacing: float,
                    semi_wheelbase: float) -> tuple[np.ndarray, ...]:
    """:func:`~railride.frequency.geometric_filter.filter_factors`, reused when repeated.

    A parameter sweep solves many vehicles on the same frequency grids and speeds, and the
    filter factors (four trigonometric products per speed and frequency, a third of the
    cost of :meth:`PartialResponse.carbody`) do not depend on the vehicle but through ac and
    ab. The most recent results are kept, least recently used first out, up to
    :data:`_FILTER_CACHE_BYTES` (an entry larger than a quarter of it is not kept). The
    arrays returned from the cache are read-only; the numbers are those of a new call.
    """
    speed = np.asarray(speed_m_s, dtype=float)
    f = np.asarray(frequency_hz, dtype=float)
    key = (f.tobytes(), speed.tobytes() + repr(speed.shape).encode(),
           float(bogie_semi_spacing), float(semi_wheelbase), "speed-major")
    return _cached(key, 4 * 8 * speed.size * f.size,
                   lambda: filter_factors(f, speed, bogie_semi_spacing, semi_wheelbase))


def _filter_factors_by_frequency(frequency_hz: np.ndarray, speed_m_s: np.ndarray,
                                 bogie_semi_spacing: float, semi_wheelbase: float
                                 ) -> np.ndarray:
    """The factors (cc, ss, sc, cs) of eqs 32–33, frequency-major: shape (nf, 4, n_speeds) [-].

    The numbers of :func:`~railride.frequency.geometric_filter.filter_factors` (the same
    operations on the same ω/V), laid out for :meth:`PointResponse.squared_magnitude`;
    reused when repeated like :func:`_filter_factors`.
    """
    f, speed = frequency_hz, speed_m_s

    def compute() -> tuple[np.ndarray, ...]:
        per_metre = 2 * np.pi * f[:, None] / speed  # ω/V [rad/m], (nf, n_speeds)
        a = per_metre * bogie_semi_spacing
        b = per_metre * semi_wheelbase
        ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        out = np.empty((f.size, 4, speed.size))
        np.multiply(ca, cb, out=out[:, 0])
        np.multiply(sa, sb, out=out[:, 1])
        np.multiply(sa, cb, out=out[:, 2])
        np.multiply(ca, sb, out=out[:, 3])
        return (out,)

    key = (f.tobytes(), speed.tobytes(), float(bogie_semi_spacing), float(semi_wheelbase),
           "frequency-major")
    return _cached(key, 4 * 8 * speed.size * f.size, compute)[0]


def _check_abscissae(model: VehicleModel, x_m: ArrayLike) -> np.ndarray:
    """The abscissae ``x_m`` as floats, if each is between 0 and the carbody length [m]."""
    length = model.vehicle.carbody.length
    x = np.asarray(x_m, dtype=float)
    bad = ~np.isfinite(x) | (x < 0) | (x > length)
    if np.any(bad):
        raise ParameterError(
            f"x = {describe(x[bad].ravel()[0].item())} m: expected an abscissa between 0 "
            f"(rear end) and the carbody length {length} m"
        )
    return x


def _solve_subsystem(system: Subsystem, omega: np.ndarray) -> np.ndarray:
    """Hp = [−ω²M + iωC + K]⁻¹ [iωP + R] for every ω at once (eq 40), shape (nf, n, 2)."""
    w = omega[:, None, None]
    # the real and imaginary parts written directly: the numbers of
    # −ω²M + iωC + K and iωP + R without complex temporaries
    impedance = np.empty((omega.size, *system.mass.shape), dtype=complex)
    impedance.real = system.stiffness - (w**2) * system.mass
    impedance.imag = w * system.damping
    forcing = np.empty((omega.size, *system.input_stiffness.shape), dtype=complex)
    forcing.real = system.input_stiffness
    forcing.imag = w * system.input_damping
    return solve_over_frequency(impedance, forcing, omega, f"{system.symmetry} system")


@dataclass(frozen=True)
class ReferencePartials:
    """Partial response functions at the reference points (eqs 49–50, 57–60).

    Each is complex, dimensionless (displacement per unit excitation-mode amplitude),
    shape (nf,). For any vehicle, the response of w(x) at the point to unit η1±, η2±; for
    the paper's vehicle these are the printed forms below.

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
    """Speed-independent partial response functions on one frequency grid (eq 41).

    The rows are the physical coordinates q of the model (``model.coordinates``: zc, θc,
    T2, T3, …, the bogies, the equipment); the columns the excitation modes of eqs 17–18.
    For the paper's vehicle the rows of p± are Hp± of eq 41 (the other rows are zero).

    Attributes
    ----------
    model : VehicleModel
        The assembled model.
    frequency_hz : numpy.ndarray
        Frequency grid [Hz], shape (nf,).
    sym : numpy.ndarray
        Response of q to unit η1⁺, η2⁺ (columns), shape (nf, nq, 2)
        [m/m, rad/m, 1/m, …].
    anti : numpy.ndarray
        Response of q to unit η1⁻, η2⁻, shape (nf, nq, 2).
    """

    model: VehicleModel
    frequency_hz: np.ndarray
    sym: np.ndarray
    anti: np.ndarray

    def _point(self, x: float, arm: float, parity: int, column: int) -> np.ndarray:
        """w(x) per unit excitation mode η1 (column 0) or η2 (column 1) of ``parity``.

        ``arm`` is x − L/2 written exactly (0 at the centre, ±ac at the bogies) [m].
        """
        coefficients = self.model.carbody_shapes(np.asarray(x, dtype=float))
        coefficients[1] = arm
        rows = self.model.row_symmetry
        h = self.sym if parity > 0 else self.anti
        out: np.ndarray | None = None
        for r, c in enumerate(coefficients):
            if rows[r] == -parity:
                continue  # a coordinate of the other symmetry: zero response
            term = h[:, r, column] if r == 0 else c * h[:, r, column]
            out = term if out is None else out + term
        assert out is not None  # row 0 or row 1 is always kept
        return out

    def reference_partials(self) -> ReferencePartials:
        """Partial response functions at the centre and above the bogies (eqs 49–60)."""
        m = self.model
        centre, l1 = m.vehicle.carbody.length / 2, m.bogie_abscissae[0]
        ac = m.vehicle.carbody.bogie_semi_spacing
        return ReferencePartials(
            centre_sym_bounce=self._point(centre, 0.0, 1, 0),
            centre_sym_pitch=self._point(centre, 0.0, 1, 1),
            bogie_sym_bounce=self._point(l1, ac, 1, 0),
            bogie_sym_pitch=self._point(l1, ac, 1, 1),
            bogie_anti_bounce=self._point(l1, ac, -1, 0),
            bogie_anti_pitch=self._point(l1, ac, -1, 1),
        )

    def carbody(self, speed_m_s: ArrayLike) -> CarbodyResponse:
        """Carbody response functions at speed(s) ``speed_m_s`` [m/s] (eqs 42–45).

        Only the geometric filter depends on speed; no system is solved here. Each
        carbody coordinate is Σ (its response to η±)·η± with η⁺ = η0·(cc, −ss) and
        η⁻ = iη0·(sc, cs) (eqs 30–33).
        """
        vehicle = self.model.vehicle
        speed = check_speed(speed_m_s)
        # η± = (η0/4)·Hf± (eqs 30-31; DESIGN.md slip 1) with Hf± = 4·(real factors) of
        # eqs 32-33 (see railride.frequency.geometric_filter.geometric_filter): the 4s cancel.
        cc, ss, sc, cs = _filter_factors(self.frequency_hz, speed,
                                         vehicle.carbody.bogie_semi_spacing,
                                         vehicle.bogie.semi_wheelbase)
        hp, hm = self.sym, self.anti
        rows = self.model.row_symmetry
        coordinates = np.empty((len(rows), *cc.shape), dtype=complex)
        for r, parity in enumerate(rows):
            if parity > 0:
                coordinates[r] = hp[:, r, 0] * cc - hp[:, r, 1] * ss  # eqs 42-43
            elif parity < 0:
                coordinates[r] = 1j * (hm[:, r, 0] * sc + hm[:, r, 1] * cs)  # eqs 44-45
            else:
                coordinates[r] = (hp[:, r, 0] * cc - hp[:, r, 1] * ss
                                  + 1j * (hm[:, r, 0] * sc + hm[:, r, 1] * cs))
        return CarbodyResponse(model=self.model, frequency_hz=self.frequency_hz,
                               speed_m_s=speed, coordinates=coordinates)

    def points(self, x_m: ArrayLike) -> PointResponse:
        """Hc at abscissae ``x_m`` [m] as speed-independent factors of the filter (eq 46).

        The work of :meth:`carbody` and :meth:`CarbodyResponse.at` that does not depend
        on speed, done once: see :class:`PointResponse`. ``x_m``: 0 ≤ x ≤ L.
        """
        x = np.atleast_1d(_check_abscissae(self.model, x_m)).ravel()
        coefficients = self.model.carbody_shapes(x)  # (npts, 2 + N)
        size = coefficients.shape[-1]
        parity = np.array(self.model.row_symmetry)
        # Σᵣ cᵣ·Hpᵣ over the rows excited by η⁺ (resp. η⁻), as real products on the (re, im)
        # pairs, one small product per frequency: a frequency's factors do not depend on
        # the grid they are computed on (the nested grids reuse coarse values)
        plus = np.matmul(coefficients * (parity >= 0),
                         np.ascontiguousarray(self.sym[:, :size]).view(float))
        minus = np.matmul(coefficients * (parity <= 0),
                          np.ascontiguousarray(self.anti[:, :size]).view(float))
        npts = x.size
        # columns (Re, Im) of Σ c·Hp₁, Σ c·Hp₂; F_cc = Σ c·Hp₁⁺, F_ss = −Σ c·Hp₂⁺,
        # F_sc = i·Σ c·Hp₁⁻, F_cs = i·Σ c·Hp₂⁻ (eqs 30-33, 42-46)
        factors = np.empty((self.frequency_hz.size, 2, npts, 4))
        factors[:, 0, :, 0], factors[:, 1, :, 0] = plus[..., 0], plus[..., 1]
        factors[:, 0, :, 1], factors[:, 1, :, 1] = -plus[..., 2], -plus[..., 3]
        factors[:, 0, :, 2], factors[:, 1, :, 2] = -minus[..., 1], minus[..., 0]
        factors[:, 0, :, 3], factors[:, 1, :, 3] = -minus[..., 3], minus[..., 2]
        return PointResponse(model=self.model, frequency_hz=self.frequency_hz, x_m=x,
                             factors=factors.reshape(self.frequency_hz.size, 2 * npts, 4))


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
        Stacked carbody coordinates (zc, θc, T2, T3, …)/η0, shape
        ``(2 + N,) + speed.shape + (nf,)``: bounce [m/m], pitch [rad/m] and the flexible
        modes [1/m]. For the paper's vehicle (H1⁺, H1⁻, H2⁺, H2⁻) of eqs 42–45, also as
        the properties ``bounce``, ``pitch``, ``sym_bending``, ``anti_bending``.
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

    def bending(self, n: int) -> np.ndarray:
        """Tₙ/η0, the flexible-mode coordinate of paper index ``n`` (2, 3, …) [1/m]."""
        if not 2 <= n < self.coordinates.shape[0]:
            raise ParameterError(f"n = {describe(n)}: expected a mode index from 2 to "
                                 f"{self.coordinates.shape[0] - 1}")
        return self.coordinates[n]

    @property
    def sym_bending(self) -> np.ndarray:
        """H2⁺, the first bending coordinate T2/η0 (eq 43) [1/m]."""
        return self.bending(2)

    @property
    def anti_bending(self) -> np.ndarray:
        """H2⁻, the second bending coordinate T3/η0 (eq 45) [1/m]."""
        return self.bending(3)

    def at(self, x_m: ArrayLike) -> np.ndarray:
        """Displacement response Hc(x) at abscissa(e) ``x_m`` from the rear end (eq 46).

        Hc = H1⁺ + (x − L/2)·H1⁻ + Σₙ Xₙ(x)·Tₙ/η0 (for the paper X2·H2⁺ + X3·H2⁻).

        Parameters
        ----------
        x_m : float or array_like
            Abscissa(e), 0 ≤ x ≤ L [m]. An array adds a leading axis.

        Returns
        -------
        numpy.ndarray
            Complex, dimensionless; shape ``x.shape + speed.shape + (nf,)``.
        """
        x = _check_abscissae(self.model, x_m)
        coefficients = self.model.carbody_shapes(x)
        size = coefficients.shape[-1]
        if x.ndim == 0:
            out = self.coordinates[0]
            for k in range(1, size):
                out = out + coefficients[k] * self.coordinates[k]
            return out
        # real coefficients times complex coordinates as one real product on the (re, im)
        # pairs: the numbers of the complex product, without its zero imaginary parts
        pairs = np.ascontiguousarray(self.coordinates).reshape(size, -1).view(float)
        flat = (coefficients.reshape(-1, size) @ pairs).view(complex)
        return flat.reshape(x.shape + self.bounce.shape)

    def contributions(self, x_m: ArrayLike) -> np.ndarray:
        """Each carbody coordinate's term of Hc(x) (eq 46): Hc(x) is their sum.

        Parameters
        ----------
        x_m : float or array_like
            Abscissa(e), 0 ≤ x ≤ L [m].

        Returns
        -------
        numpy.ndarray
            Shape ``(2 + N,) + x.shape + speed.shape + (nf,)``: bounce, (x − L/2)·pitch and
            Xₙ(x)·Tₙ per unit irregularity [-]; order as ``model.coordinates``. The
            acceleration PSD of one term is ω⁴|term|²·G (eq 67).
        """
        x = np.asarray(x_m, dtype=float)
        self.at(x)  # checks the abscissae
        coefficients = np.moveaxis(self.model.carbody_shapes(x), -1, 0)
        extra = (None,) * self.bounce.ndim
        return coefficients[(..., *extra)] * self.coordinates[(slice(None),) + (None,) * x.ndim]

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


@dataclass(frozen=True)
class PointResponse:
    """Hc(x) at a few points as real, speed-independent factors of the filter (eqs 42–46).

    By eq 46, Hc(x) = Σᵣ cᵣ(x)·qᵣ with cᵣ = (1, x − L/2, X₂(x), …), and by eqs 30–33 and
    42–45 each carbody coordinate qᵣ is linear in the four real filter factors
    φ = (cc, ss, sc, cs) (:func:`~railride.frequency.geometric_filter.filter_factors`).
    Hence Hc(x) = F_cc·cc + F_ss·ss + F_sc·sc + F_cs·cs with, over the rows r excited by
    η⁺ and by η⁻ respectively, F_cc = Σ cᵣ·Hpᵣ₁⁺, F_ss = −Σ cᵣ·Hpᵣ₂⁺, F_sc = i·Σ cᵣ·Hpᵣ₁⁻,
    F_cs = i·Σ cᵣ·Hpᵣ₂⁻: the same sums as :meth:`PartialResponse.carbody` followed by
    :meth:`CarbodyResponse.at`, in another order, so that a speed costs one small real
    product per frequency and no complex temporary.

    Attributes
    ----------
    model : VehicleModel
        The assembled model.
    frequency_hz : numpy.ndarray
        Frequency grid [Hz], shape (nf,).
    x_m : numpy.ndarray
        Abscissae of the points from the rear end [m], shape (npts,).
    factors : numpy.ndarray
        Real, shape (nf, 2·npts, 4): rows Re F(x₀), …, Re F(x_last), then Im F(x₀), …;
        columns the factors of cc, ss, sc, cs [-] (per unit irregularity amplitude).
    """

    model: VehicleModel
    frequency_hz: np.ndarray
    x_m: np.ndarray
    factors: np.ndarray

    def subgrid(self, index: slice) -> PointResponse:
        """The same points on ``frequency_hz[index]`` (a view, no computation)."""
        return PointResponse(model=self.model, frequency_hz=self.frequency_hz[index],
                             x_m=self.x_m, factors=self.factors[index])

    def squared_magnitude(self, speed_m_s: ArrayLike) -> np.ndarray:
        """|Hc(x)|² at speed(s) ``speed_m_s`` [m/s] as (Re Hc)² + (Im Hc)² (eqs 42–46).

        Returns
        -------
        numpy.ndarray
            Real, frequency-major, shape (nf, npts, n_speeds) [-] (m² per m² of
            irregularity). A speed's values do not depend on the other speeds asked for.
        """
        return self.squared_magnitude_checked(
            np.atleast_1d(check_speed(speed_m_s)).astype(float).ravel())

    def squared_magnitude_checked(self, speed_m_s: np.ndarray) -> np.ndarray:
        """:meth:`squared_magnitude` of speeds already checked, a 1-D float array [m/s]."""
        vehicle = self.model.vehicle
        speed = speed_m_s
        # one column more when a single speed is asked for: numpy multiplies a matrix by a
        # single column with another BLAS routine (gemv), whose last digit may differ
        wide = speed if speed.size > 1 else np.concatenate([speed, speed])
        phi = _filter_factors_by_frequency(self.frequency_hz, wide,
                                           vehicle.carbody.bogie_semi_spacing,
                                           vehicle.bogie.semi_wheelbase)
        parts = np.matmul(self.factors, phi)  # (nf, 2·npts, n): Re Hc, then Im Hc
        np.square(parts, out=parts)
        npts = self.x_m.size
        return np.add(parts[:, :npts, :speed.size], parts[:, npts:, :speed.size])


Route = Literal["auto", "decoupled", "split", "coupled"]


def _expand(model: VehicleModel, hp: np.ndarray, hm: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray]:
    """Hp± of the ± systems written in the rows of q (exact: entries 0 and ±1)."""
    sym_basis, anti_basis = model.coupled.split_bases()

    def expand(expansion: np.ndarray, h: np.ndarray) -> np.ndarray:
        # a real product on the (re, im) pairs: one entry ±1 per row, the numbers exactly
        pairs = np.ascontiguousarray(h).view(float)          # (nf, n, 2·columns)
        return np.ascontiguousarray(np.matmul(expansion, pairs)).view(complex)

    return expand(sym_basis.expansion, hp), expand(anti_basis.expansion, hm)


def partial_response(vehicle: Vehicle | VehicleModel, frequency_hz: ArrayLike,
                     route: Route = "auto") -> PartialResponse:
    """Solve the vehicle once on a frequency grid (eqs 37–41), for any number of speeds.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle (assembled on the fly) or an already assembled model.
    frequency_hz : array_like
        Strictly increasing, non-negative frequency grid [Hz].
    route : {"auto", "decoupled", "split", "coupled"}, optional
        "decoupled": the paper's ± systems of eqs 21–22 (beam modes, no equipment, ideal
        dampers); "split": the general model's symmetric and antisymmetric halves (a
        symmetric vehicle); "coupled": the whole general model. "auto" takes the first
        that applies, in that order.

    Returns
    -------
    PartialResponse
        For every frequency; call :meth:`PartialResponse.carbody` for any speeds.
    """
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    f = check_frequency(frequency_hz)
    omega = 2 * np.pi * f
    chosen = model.route if route == "auto" else route
    if chosen == "decoupled":
        symmetric, antisymmetric = model.decoupled()
        sym, anti = _expand(model, _solve_subsystem(symmetric, omega),
                            _solve_subsystem(antisymmetric, omega))
    elif chosen in ("split", "coupled"):
        if chosen == "split" and model.coupled.mirror is None:
            raise ParameterError(f"route = 'split': vehicle {model.vehicle.name!r} is not "
                                 "symmetric about the carbody centre; expected 'coupled'")
        sym, anti = model.coupled.excitation_partials(omega, chosen)
    else:
        raise ParameterError(f"route = {describe(route)}: expected one of "
                             "'auto', 'decoupled', 'split', 'coupled'")
    return PartialResponse(model=model, frequency_hz=f, sym=sym, anti=anti)


def carbody_response(vehicle: Vehicle | VehicleModel, frequency_hz: ArrayLike,
                     speed_m_s: ArrayLike) -> CarbodyResponse:
    """Carbody response functions at speed(s) ``speed_m_s`` [m/s] on ``frequency_hz`` [Hz].

    Convenience for ``partial_response(vehicle, frequency_hz).carbody(speed_m_s)``.
    """
    return partial_response(vehicle, frequency_hz).carbody(speed_m_s)
