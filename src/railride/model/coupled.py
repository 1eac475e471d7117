"""The general vehicle model, assembled element by element and solved as one coupled system.

Coordinates (physical, one row each):

    q = [zc, θc, T₂ … T_{N+1}, zb1, θb1, zb2, θb2, z_e1 … z_eM]

— carbody bounce and pitch about its centre, the N flexible modes of
:mod:`railride.model.carbody`, the two bogies (bogie 1 leading, at l1 = L/2 + ac) and one
vertical coordinate per equipment item. Every spring/damper is an
:class:`~railride.model.elements.Element` (connection vector b, dynamic stiffness s(ω)), as
in eqs 5–10 of Dumitriu [1] written by virtual work:

    Z(ω) q = G(ω) η,   Z = −ω²M + Σₑ sₑ(ω) bₑbₑᵀ,   G = Σₑ sₑ(ω) bₑaₑᵀ,

with η the irregularities under the four axles. The per-axle partial responses
H = Z⁻¹G do not depend on speed; speed enters only through the axle delays (eq 28).

When the vehicle is symmetric about the carbody centre (every flexible mode symmetric or
antisymmetric, equipment placed symmetrically with equal properties), the mirror x → L − x
is a signed permutation R of q with RᵀZR = Z, and the system splits into a symmetric and an
antisymmetric one (eqs 15–22 of [1]: coordinates half-sums and half-differences of mirrored
pairs, rows halved likewise), excited by η⁺ and η⁻ (eqs 17–18).

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from railride.errors import ParameterError
from railride.frequency.geometric_filter import ANTISYMMETRIC_MODE_SIGNS, SYMMETRIC_MODE_SIGNS
from railride.model.carbody import CarbodyMode, shape_matrix
from railride.model.elements import DynamicStiffness, Element
from railride.model.solve import solve_over_frequency
from railride.model.vehicle import Vehicle

__all__ = ["MIRROR_TOLERANCE", "CoupledModel", "Route", "SplitBasis", "build_coupled"]

Route = Literal["coupled", "split"]

MIRROR_TOLERANCE = 1e-9
"""Relative tolerance on positions and properties for mirrored equipment [-]."""

AXLE_MIRROR = (3, 2, 1, 0)
"""Axle j ↔ axle AXLE_MIRROR[j] under x → L − x (axle 1 leading) [-]."""


@dataclass(frozen=True, eq=False)
class SplitBasis:
    """Coordinates of one half of the split system as half-sums/differences of q.

    Attributes
    ----------
    expansion : numpy.ndarray
        T (nq × n): q = T p [-], entries 0 and ±1.
    row_weights : numpy.ndarray
        W (n): ½ for a coordinate made of a mirrored pair, 1 for a self-mirrored one [-].
    signs : numpy.ndarray
        The excitation modes' axle signs (2 × 4), eq 17 or eq 18 [-].
    coordinates : tuple of str
        Names (with units) of p, e.g. "bogie bounce, in phase (zb1+zb2)/2 [m]" (eqs 15–16).
    """

    expansion: np.ndarray
    row_weights: np.ndarray
    signs: np.ndarray
    coordinates: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class CoupledModel:
    """Mass matrix and elements of the whole vehicle in the physical coordinates q.

    Attributes
    ----------
    coordinates : tuple of str
        Names (with units) of q.
    mass : numpy.ndarray
        M (nq × nq), diagonal [kg, kg m², modal kg].
    elements : tuple of Element
        Every suspension element, the modal stiffness/damping of each flexible mode and
        each equipment mount.
    carbody_size : int
        Number of carbody coordinates 2 + N (the first rows of q) [-].
    mirror : numpy.ndarray or None
        R (nq × nq), the signed permutation of q under x → L − x; None if the vehicle is
        not symmetric.
    """

    coordinates: tuple[str, ...]
    mass: np.ndarray
    elements: tuple[Element, ...]
    carbody_size: int
    mirror: np.ndarray | None

    def _groups(self) -> tuple[list[DynamicStiffness], np.ndarray, np.ndarray]:
        """Laws and, per law, Σ b bᵀ (g, nq, nq) and Σ b aᵀ (g, nq, 4).

        Every Kelvin–Voigt element is gathered into the first two laws, unit stiffness and
        unit damping (so that Z = −ω²M + K + iωC + Σ series terms costs two products);
        each series law keeps its own group.
        """
        n = len(self.coordinates)
        laws: list[DynamicStiffness] = [DynamicStiffness(1.0), DynamicStiffness(0.0, 1.0)]
        stiff = [np.zeros((n, n)), np.zeros((n, n))]
        force = [np.zeros((n, 4)), np.zeros((n, 4))]
        for e in self.elements:
            bb = np.outer(e.connection, e.connection)
            ba = np.zeros((n, 4))
            if e.axle is not None:
                ba[:, e.axle] = e.connection
            if e.law.is_ideal:
                for g, value in ((0, e.law.stiffness), (1, e.law.damping)):
                    stiff[g] += value * bb
                    force[g] += value * ba
                continue
            if e.law not in laws:
                laws.append(e.law)
                stiff.append(np.zeros((n, n)))
                force.append(np.zeros((n, 4)))
            g = laws.index(e.law)
            stiff[g] += bb
            force[g] += ba
        return laws, np.array(stiff), np.array(force)

    def _impedance(self, omega: np.ndarray, laws: list[DynamicStiffness], stiff: np.ndarray,
                   force: np.ndarray, mass: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Z(ω) = −ω²M + Σ_g s_g(ω)·B_g and G(ω) = Σ_g s_g(ω)·A_g for every ω."""
        w = np.asarray(omega, dtype=float)
        z = np.empty((w.size, *stiff.shape[1:]), dtype=complex)
        z.real, z.imag = stiff[0], 0.0
        np.multiply(w[:, None, None], stiff[1], out=z.imag)
        rows, cols = np.nonzero(mass)
        z.real[:, rows, cols] -= w[:, None] ** 2 * mass[rows, cols]
        g = np.empty((w.size, *force.shape[1:]), dtype=complex)
        g.real = force[0]
        np.multiply(w[:, None, None], force[1], out=g.imag)
        # the series laws (a few): s(ω)·B added to Re and Im, vectorised over frequency
        # (a complex-by-real matmul on strided views is many times slower than this)
        for law, b, a in zip(laws[2:], stiff[2:], force[2:], strict=True):
            s = law.at(w)[:, None, None]
            z.real += s.real * b
            z.imag += s.imag * b
            g.real += s.real * a
            g.imag += s.imag * a
        return z, g

    def axle_partials(self, omega: np.ndarray) -> np.ndarray:
        """H = Z⁻¹G, response of q to a unit irregularity under each axle, (nf, nq, 4).

        Parameters
        ----------
        omega : numpy.ndarray
            Angular frequencies [rad s⁻¹], shape (nf,).
        """
        laws, stiff, force = self._groups()
        return solve_over_frequency(*self._impedance(omega, laws, stiff, force, self.mass),
                                    omega, "coupled vehicle model")

    def split_bases(self) -> tuple[SplitBasis, SplitBasis]:
        """The symmetric and antisymmetric coordinates (needs a symmetric vehicle)."""
        if self.mirror is None:
            raise ParameterError("the vehicle is not symmetric about the carbody centre; "
                                 "expected the coupled route")
        n = len(self.coordinates)
        cols: dict[int, list[tuple[np.ndarray, float, str]]] = {1: [], -1: []}
        seen: set[int] = set()
        for a in range(n):
            if a in seen:
                continue
            b = int(np.flatnonzero(self.mirror[:, a])[0])
            sign = float(self.mirror[b, a])
            seen.update((a, b))
            if b == a:
                col = np.zeros(n)
                col[a] = 1.0
                cols[int(sign)].append((col, 1.0, self.coordinates[a]))
                continue
            for parity in (1, -1):
                col = np.zeros(n)
                col[a], col[b] = 1.0, parity * sign
                cols[parity].append((col, 0.5, _pair_name(self.coordinates[a],
                                                          self.coordinates[b],
                                                          parity * sign)))
        out = []
        for parity, signs in ((1, SYMMETRIC_MODE_SIGNS), (-1, ANTISYMMETRIC_MODE_SIGNS)):
            expansion = np.array([c for c, _, _ in cols[parity]]).T.reshape(n, -1)
            weights = np.array([w for _, w, _ in cols[parity]])
            names = tuple(name for _, _, name in cols[parity])
            out.append(SplitBasis(expansion=expansion, row_weights=weights, signs=signs,
                                  coordinates=names))
        return out[0], out[1]

    def excitation_partials(self, omega: np.ndarray, route: Route = "coupled"
                            ) -> tuple[np.ndarray, np.ndarray]:
        """Response of q to unit η1⁺, η2⁺ and to unit η1⁻, η2⁻ (eqs 17–18), (nf, nq, 2) each.

        The axle irregularities are η = S⁺ᵀη⁺ + S⁻ᵀη⁻ (S: the axle signs of eqs 17–18),
        so the columns are H S⁺ᵀ and H S⁻ᵀ.

        Parameters
        ----------
        omega : numpy.ndarray
            Angular frequencies [rad s⁻¹].
        route : {"coupled", "split"}
            Solve the whole system, or its symmetric and antisymmetric halves.
        """
        if route == "coupled":
            h = self.axle_partials(omega)  # H S±ᵀ in real arithmetic on Re and Im (fast)
            return (_times_signs(h, SYMMETRIC_MODE_SIGNS),
                    _times_signs(h, ANTISYMMETRIC_MODE_SIGNS))
        laws, stiff, force = self._groups()
        halves = []
        for basis in self.split_bases():
            t, wt = basis.expansion, basis.row_weights[:, None]
            m = wt * (t.T @ self.mass @ t)
            k = wt * np.einsum("ia,gij,jb->gab", t, stiff, t)
            g = wt * np.einsum("ia,gij,bj->gab", t, force, basis.signs)
            p = solve_over_frequency(*self._impedance(omega, laws, k, g, m), omega,
                                     "split vehicle model")
            halves.append(np.einsum("ia,fab->fib", t, p))
        return halves[0], halves[1]

    def free_state_matrix(self) -> tuple[np.ndarray, int]:
        """State matrix of the free vehicle, state [q, q̇, u] with one u per series damper.

        A series damper (c with kₛ) has the internal coordinate u, its own elongation:
        c u̇ = kₛ(bᵀq − u), and acts on q with −kₛ b(bᵀq − u) beside its spring k.

        Returns
        -------
        numpy.ndarray
            A [s⁻¹, s⁻², …], square, 2nq + n_series.
        int
            nq [-].
        """
        n = len(self.coordinates)
        k = np.zeros((n, n))
        c = np.zeros((n, n))
        series = []
        for e in self.elements:
            bb = np.outer(e.connection, e.connection)
            k += e.law.stiffness * bb
            if e.law.is_ideal:
                c += e.law.damping * bb
            else:
                series.append(e)
        ns = len(series)
        m_inv = np.diag(1.0 / np.diag(self.mass))
        a = np.zeros((2 * n + ns, 2 * n + ns))
        a[:n, n:2 * n] = np.eye(n)
        a[n:2 * n, :n] = -m_inv @ k
        a[n:2 * n, n:2 * n] = -m_inv @ c
        for j, e in enumerate(series):
            b, ks, cd = e.connection, e.law.series_stiffness, e.law.damping
            a[n:2 * n, :n] -= ks * m_inv @ np.outer(b, b)
            a[n:2 * n, 2 * n + j] = ks * m_inv @ b
            a[2 * n + j, :n] = ks / cd * b
            a[2 * n + j, 2 * n + j] = -ks / cd
        return a, n

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """First-order form ẋ = A x + B η + B₁ η̇ with x = [q, q̇, u] (time domain).

        A is :meth:`free_state_matrix` (one internal coordinate u per series damper, its
        elongation). A primary element's elongation is δ = bᵀq − aᵀη: its spring k and
        ideal damper c add M⁻¹b(k aᵀ) to B and M⁻¹b(c aᵀ) to B₁ in the q̇ rows; a damper
        in series with kₛ adds kₛM⁻¹b aᵀ to B there and −(kₛ/c)aᵀ to B in its u row
        (c u̇ = kₛ(δ − u)), and nothing to B₁. The frequency response
        (iωI − A)⁻¹(B + iωB₁) of the q rows is :meth:`axle_partials`.

        Returns
        -------
        numpy.ndarray
            A, square, 2nq + n_series [s⁻¹, s⁻², …].
        numpy.ndarray
            B, (2nq + n_series) × 4, per unit irregularity under axles 1..4.
        numpy.ndarray
            B₁, (2nq + n_series) × 4, per unit irregularity rate.
        int
            nq [-].
        """
        a, n = self.free_state_matrix()
        b = np.zeros((a.shape[0], 4))
        b_rate = np.zeros((a.shape[0], 4))
        inv_mass = 1.0 / np.diag(self.mass)
        j = 0
        for e in self.elements:
            law, scaled = e.law, inv_mass * e.connection
            if e.axle is not None:
                b[n:2 * n, e.axle] += law.stiffness * scaled
            if law.is_ideal:
                if e.axle is not None:
                    b_rate[n:2 * n, e.axle] += law.damping * scaled
                continue
            if e.axle is not None:
                b[n:2 * n, e.axle] += law.series_stiffness * scaled
                b[2 * n + j, e.axle] = -law.series_stiffness / law.damping
            j += 1
        return a, b, b_rate, n


_PAIR_NAMES = {
    ("bogie 1 bounce zb1 [m]", 1.0): "bogie bounce, in phase (zb1+zb2)/2 [m]",
    ("bogie 1 bounce zb1 [m]", -1.0): "bogie bounce, opposed (zb1−zb2)/2 [m]",
    ("bogie 1 pitch θb1 [rad]", -1.0): "bogie pitch, opposed (θb1−θb2)/2 [rad]",
    ("bogie 1 pitch θb1 [rad]", 1.0): "bogie pitch, in phase (θb1+θb2)/2 [rad]",
}
"""The paper's names of the bogie half-sums and half-differences (eqs 15–16)."""


def _pair_name(first: str, second: str, sign: float) -> str:
    """Name of (q_a + sign·q_b)/2 for a mirrored pair of coordinates."""
    if (first, sign) in _PAIR_NAMES:
        return _PAIR_NAMES[(first, sign)]
    a, b = first.rsplit(" [", 1)[0], second.rsplit(" [", 1)[0]
    unit = first.rsplit(" [", 1)[1]
    return f"{a} and {b}, {'in phase' if sign > 0 else 'opposed'} [{unit}"


def _mirror(vehicle: Vehicle, modes: tuple[CarbodyMode, ...]) -> np.ndarray | None:
    """R of q under x → L − x, or None if some part of the vehicle is not symmetric."""
    if any(m.symmetry == 0 for m in modes):
        return None
    nm, length = len(modes), vehicle.carbody.length
    items = vehicle.equipment
    n = 6 + nm + len(items)
    r = np.zeros((n, n))
    r[0, 0], r[1, 1] = 1.0, -1.0
    for i, m in enumerate(modes):
        r[2 + i, 2 + i] = float(m.symmetry)
    zb1, tb1, zb2, tb2 = 2 + nm, 3 + nm, 4 + nm, 5 + nm
    r[zb2, zb1] = r[zb1, zb2] = 1.0
    r[tb2, tb1] = r[tb1, tb2] = -1.0

    def close(a: float, b: float, scale: float) -> bool:
        return abs(a - b) <= MIRROR_TOLERANCE * scale

    for i, a in enumerate(items):
        partner = [j for j, b in enumerate(items)
                   if close(a.position, length - b.position, length)
                   and close(a.mass, b.mass, a.mass) and close(a.stiffness, b.stiffness,
                                                               max(a.stiffness, 1.0))
                   and close(a.damping, b.damping, max(a.damping, 1.0))]
        if not partner:
            return None
        r[6 + nm + partner[0], 6 + nm + i] = 1.0
    if not np.allclose(np.abs(r).sum(axis=0), 1.0) or not np.allclose(r @ r, np.eye(n)):
        return None
    return r


def build_coupled(vehicle: Vehicle, modes: tuple[CarbodyMode, ...]) -> CoupledModel:
    """Assemble the general model of ``vehicle`` element by element.

    Per bogie, two vertical secondary springs (each with its damper, optionally in series
    with ``secondary_damper_series_stiffness``) and two longitudinal links; per axle, two
    primary springs with dampers (likewise); each flexible mode its modal stiffness and
    damping; each equipment item its mount. The longitudinal link's elongation is
    hc·w′(lᵢ) + hb·θbᵢ, as in eqs 9–10 of [1].

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    modes : tuple of CarbodyMode
        Its carbody's flexible modes.

    Returns
    -------
    CoupledModel
    """
    body, bog, sec, pri = vehicle.carbody, vehicle.bogie, vehicle.secondary, vehicle.primary
    length, ac, ab = body.length, body.bogie_semi_spacing, bog.semi_wheelbase
    hc, hb = sec.link_height_carbody, sec.link_height_bogie
    nm, items = len(modes), vehicle.equipment
    nc = 2 + nm
    n = nc + 4 + len(items)
    names = ["carbody bounce zc [m]", "carbody pitch θc [rad]", *(m.name for m in modes),
             "bogie 1 bounce zb1 [m]", "bogie 1 pitch θb1 [rad]",
             "bogie 2 bounce zb2 [m]", "bogie 2 pitch θb2 [rad]",
             *(f"equipment {e.name} bounce [m]" for e in items)]
    mass = [body.mass, body.pitch_inertia, *(m.modal_mass for m in modes),
            bog.mass, bog.pitch_inertia, bog.mass, bog.pitch_inertia,
            *(e.mass for e in items)]
    elements: list[Element] = []

    def unit(i: int) -> np.ndarray:
        v = np.zeros(n)
        v[i] = 1.0
        return v

    for i, m in enumerate(modes):
        elements.append(Element(f"modal stiffness and damping T{m.index}", unit(2 + i),
                                DynamicStiffness(m.modal_stiffness, m.modal_damping)))
    # two dampers in parallel, each in series with ks: the pair is 2c in series with 2ks
    vertical = DynamicStiffness(2 * sec.vertical_stiffness, 2 * sec.vertical_damping,
                                2 * vehicle.secondary_damper_series_stiffness)
    link = DynamicStiffness(2 * sec.longitudinal_stiffness, 2 * sec.longitudinal_damping)
    primary = DynamicStiffness(2 * pri.vertical_stiffness, 2 * pri.vertical_damping,
                               2 * vehicle.primary_damper_series_stiffness)
    pivots = np.array([length / 2 + ac, length / 2 - ac])
    w_rows = shape_matrix(modes, pivots, length)
    slope_rows = shape_matrix(modes, pivots, length, derivative=1)
    for i in range(2):
        zb, tb = nc + 2 * i, nc + 2 * i + 1
        b = np.zeros(n)
        b[:nc] = w_rows[i]
        b[zb] = -1.0
        elements.append(Element(f"secondary vertical, bogie {i + 1}", b, vertical))
        b = np.zeros(n)
        b[:nc] = hc * slope_rows[i]
        b[tb] = hb
        elements.append(Element(f"longitudinal links, bogie {i + 1}", b, link))
        for sign, axle in ((1.0, 2 * i), (-1.0, 2 * i + 1)):
            b = unit(zb) + sign * ab * unit(tb)
            elements.append(Element(f"primary, axle {axle + 1}", b, primary, axle=axle))
    if items:
        rows = shape_matrix(modes, np.array([e.position for e in items]), length)
        for j, e in enumerate(items):
            b = np.zeros(n)
            b[:nc] = rows[j]
            b[nc + 4 + j] = -1.0
            elements.append(Element(f"equipment mount {e.name}", b,
                                    DynamicStiffness(e.stiffness, e.damping)))
    return CoupledModel(coordinates=tuple(names), mass=np.diag(mass),
                        elements=tuple(elements), carbody_size=nc,
                        mirror=_mirror(vehicle, modes))


def _times_signs(h: np.ndarray, signs: np.ndarray) -> np.ndarray:
    """H Sᵀ for complex H (nf, nq, 4) and real axle signs S (2, 4), shape (nf, nq, 2)."""
    out = np.empty((*h.shape[:2], signs.shape[0]), dtype=complex)
    out.real = h.real @ signs.T
    out.imag = h.imag @ signs.T
    return out
