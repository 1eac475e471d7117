"""Modal analysis of the two 4-DOF systems (eqs 21-22 of [1]) from their state space.

For each system the eigenvalues of A = [[0, I], [−M⁻¹K, −M⁻¹C]] give the natural
frequencies fₙ = |λ|/(2π) [Hz] and damping ratios ζ = −Re λ/|λ| [-]; a real eigenvalue is
an overdamped mode (ζ ≥ 1, reported as ``overdamped``). The dominant coordinate of a mode
is the one holding the largest share of its kinetic energy, with weights 1, 1, 2, 2 that
restore the two bogies halved in rows 3-4 of eqs 21-22 (docs/theory.md, "Equations of
motion").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from railride.model.assembly import Subsystem, VehicleModel, assemble_model
from railride.model.coupled import CoupledModel
from railride.model.vehicle import Vehicle

__all__ = [
    "Mode", "modal_analysis",
]


@dataclass(frozen=True)
class Mode:
    """One mode of vibration.

    Attributes
    ----------
    symmetry : str
        ``"symmetric"`` or ``"antisymmetric"``; ``"none"`` for a mode of an asymmetric
        vehicle.
    frequency_hz : float
        Undamped natural frequency |λ|/(2π) [Hz].
    damped_frequency_hz : float
        Damped frequency Im λ/(2π); 0 for an overdamped mode [Hz].
    damping_ratio : float
        ζ = −Re λ/|λ| [-]; for an overdamped pair the equivalent ζ of the pair.
    dominant_coordinate : str
        Name (and unit) of the coordinate with the largest kinetic-energy share.
    energy_share : tuple of float
        Kinetic-energy share of each coordinate of its system [-], summing to 1.
    overdamped : bool
        True for a non-oscillating mode (real eigenvalues).
    """

    symmetry: str
    frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    dominant_coordinate: str
    energy_share: tuple[float, ...]
    overdamped: bool

    def as_dict(self) -> dict[str, object]:
        """JSON-ready dictionary of the fields."""
        return asdict(self)


def _best_pairing(items: list[int], shapes: dict[int, np.ndarray]) -> list[tuple[int, int]]:
    """Pair the items (an even number, at most 8) maximising Π |cos(shape_a, shape_b)|."""
    if not items:
        return []
    first, rest = items[0], items[1:]
    best: tuple[float, list[tuple[int, int]]] = (-1.0, [])
    for k, other in enumerate(rest):
        tail = _best_pairing(rest[:k] + rest[k + 1:], shapes)
        score = abs(float(shapes[first] @ shapes[other])) * float(np.prod(
            [abs(float(shapes[a] @ shapes[b])) for a, b in tail]))
        if score > best[0]:
            best = (score, [(first, other), *tail])
    return best[1]


def _modes_of(system: Subsystem) -> list[Mode]:
    n = system.mass.shape[0]
    eigval, eigvec = np.linalg.eig(system.state_matrix())
    weights = system.energy_weights * np.diag(system.mass)
    modes: list[Mode] = []
    real = [i for i in range(2 * n) if abs(eigval[i].imag) <= 1e-9 * abs(eigval[i])]
    for i in range(2 * n):
        lam = eigval[i]
        if i in real or lam.imag < 0:
            continue
        shape = eigvec[:n, i]
        energy = weights * np.abs(shape) ** 2
        share = energy / energy.sum()
        modes.append(Mode(
            symmetry=system.symmetry,
            frequency_hz=float(abs(lam) / (2 * np.pi)),
            damped_frequency_hz=float(lam.imag / (2 * np.pi)),
            damping_ratio=float(-lam.real / abs(lam)),
            dominant_coordinate=system.coordinates[int(np.argmax(share))],
            energy_share=tuple(float(s) for s in share),
            overdamped=False,
        ))
    # Real eigenvalues come in pairs (λa, λb) of one overdamped mode: ωn = √(λaλb),
    # ζ = −(λa + λb)/(2ωn). The two members of a pair have nearly the same shape, so the
    # pairing that maximises the product of the shapes' |cosines| is taken.
    shapes = {i: np.sqrt(weights) * eigvec[:n, i].real for i in real}
    shapes = {i: v / np.linalg.norm(v) for i, v in shapes.items()}
    for a_idx, b_idx in _best_pairing(sorted(real), shapes):
        la, lb = eigval[a_idx].real, eigval[b_idx].real
        wn = np.sqrt(la * lb)
        energy = weights * (np.abs(eigvec[:n, a_idx]) ** 2 + np.abs(eigvec[:n, b_idx]) ** 2)
        share = energy / energy.sum()
        modes.append(Mode(
            symmetry=system.symmetry, frequency_hz=float(wn / (2 * np.pi)),
            damped_frequency_hz=0.0, damping_ratio=float(-(la + lb) / (2 * wn)),
            dominant_coordinate=system.coordinates[int(np.argmax(share))],
            energy_share=tuple(float(x) for x in share),
            overdamped=True,
        ))
    return sorted(modes, key=lambda m: m.frequency_hz)


MAX_PAIRED_REAL_ROOTS = 8
"""Real roots paired into overdamped modes up to this number; beyond, each is reported."""


def _coupled_symmetry(coupled: CoupledModel, shape: np.ndarray) -> str:
    if coupled.mirror is None:
        return "none"
    plus = np.linalg.norm(coupled.mirror @ shape - shape)
    minus = np.linalg.norm(coupled.mirror @ shape + shape)
    return "symmetric" if plus <= minus else "antisymmetric"


def _split_energy(coupled: CoupledModel, symmetry: str, shapes: list[np.ndarray]
                  ) -> tuple[np.ndarray, tuple[str, ...]]:
    """Kinetic energy per coordinate of a symmetric vehicle's half system (eqs 15–16).

    With q = T p, the kinetic energy ½q̇ᵀMq̇ = ½ṗᵀ(TᵀMT)ṗ is diagonal in p (mirrored
    masses are equal), so each half-sum/difference gets its share; p = W Tᵀ q.
    """
    basis = coupled.split_bases()[0 if symmetry == "symmetric" else 1]
    t = basis.expansion
    weights = np.diag(t.T @ coupled.mass @ t)
    energy = sum(weights * np.abs(basis.row_weights * (t.T @ v)) ** 2 for v in shapes)
    return np.asarray(energy), basis.coordinates


def _modes_of_coupled(coupled: CoupledModel) -> list[Mode]:
    a, n = coupled.free_state_matrix()
    eigval, eigvec = np.linalg.eig(a)
    weights = np.diag(coupled.mass)
    modes: list[Mode] = []

    def mode(shape: np.ndarray, energy: np.ndarray, freq: float, damped: float, zeta: float,
             overdamped: bool, vectors: list[np.ndarray]) -> Mode:
        symmetry = _coupled_symmetry(coupled, shape)
        names = coupled.coordinates
        if symmetry != "none":  # shares and names of the half system, as the paper's
            energy, names = _split_energy(coupled, symmetry, vectors)
        share = energy / energy.sum()
        return Mode(symmetry=symmetry, frequency_hz=freq,
                    damped_frequency_hz=damped, damping_ratio=zeta,
                    dominant_coordinate=names[int(np.argmax(share))],
                    energy_share=tuple(float(x) for x in share), overdamped=overdamped)

    real = [i for i in range(a.shape[0]) if abs(eigval[i].imag) <= 1e-9 * abs(eigval[i])]
    for i in range(a.shape[0]):
        lam = eigval[i]
        if i in real or lam.imag < 0:
            continue
        shape = eigvec[:n, i] / eigvec[np.argmax(np.abs(eigvec[:n, i])), i]
        modes.append(mode(shape.real, weights * np.abs(eigvec[:n, i]) ** 2,
                          float(abs(lam) / (2 * np.pi)), float(lam.imag / (2 * np.pi)),
                          float(-lam.real / abs(lam)), False, [eigvec[:n, i]]))
    # Real roots: overdamped pairs as for the ± systems. A series damper adds one real root
    # (its relaxation), so with series dampers, or too many roots to pair, each real root
    # is reported on its own, |λ|/(2π) with ζ = 1.
    moving = [i for i in real if np.linalg.norm(eigvec[:n, i]) > 1e-12 and eigval[i] != 0]
    if a.shape[0] == 2 * n and len(moving) % 2 == 0 and len(moving) <= MAX_PAIRED_REAL_ROOTS:
        shapes = {i: np.sqrt(weights) * eigvec[:n, i].real for i in moving}
        shapes = {i: v / np.linalg.norm(v) for i, v in shapes.items()}
        for a_idx, b_idx in _best_pairing(sorted(moving), shapes):
            la, lb = eigval[a_idx].real, eigval[b_idx].real
            wn = np.sqrt(la * lb)
            energy = weights * (np.abs(eigvec[:n, a_idx]) ** 2 + np.abs(eigvec[:n, b_idx]) ** 2)
            modes.append(mode(eigvec[:n, a_idx].real, energy, float(wn / (2 * np.pi)), 0.0,
                              float(-(la + lb) / (2 * wn)), True,
                              [eigvec[:n, a_idx], eigvec[:n, b_idx]]))
    else:
        for i in moving:
            modes.append(mode(eigvec[:n, i].real, weights * np.abs(eigvec[:n, i]) ** 2,
                              float(abs(eigval[i]) / (2 * np.pi)), 0.0, 1.0, True,
                              [eigvec[:n, i]]))
    return sorted(modes, key=lambda m: m.frequency_hz)


def modal_analysis(vehicle: Vehicle | VehicleModel) -> list[Mode]:
    """Natural frequency, damping ratio and dominant coordinate of every mode.

    A vehicle outside the paper's model (imported modes, equipment, series dampers) is analysed
    from the state space of the general model in physical coordinates
    (:meth:`railride.model.coupled.CoupledModel.free_state_matrix`), with one internal state
    per series damper; each mode is labelled by its dominant coordinate (rigid bounce or pitch,
    bending/imported mode n, bogie bounce or pitch, equipment name) and, for a symmetric
    vehicle, by its symmetry (the sign of the mirror image of its shape).

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.

    Returns
    -------
    list of Mode
        For the paper's kind of vehicle, the symmetric modes then the antisymmetric ones,
        each by increasing frequency; otherwise every mode of the general model by
        increasing frequency.
    """
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    if model.route == "decoupled":
        symmetric, antisymmetric = model.decoupled()
        return _modes_of(symmetric) + _modes_of(antisymmetric)
    return _modes_of_coupled(model.coupled)
