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
        ``"symmetric"`` or ``"antisymmetric"``.
    frequency_hz : float
        Undamped natural frequency |λ|/(2π) [Hz].
    damped_frequency_hz : float
        Damped frequency Im λ/(2π); 0 for an overdamped mode [Hz].
    damping_ratio : float
        ζ = −Re λ/|λ| [-]; for an overdamped pair the equivalent ζ of the pair.
    dominant_coordinate : str
        Name (and unit) of the coordinate with the largest kinetic-energy share.
    energy_share : tuple of float
        Kinetic-energy share of each of the four coordinates [-], summing to 1.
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


def modal_analysis(vehicle: Vehicle | VehicleModel) -> list[Mode]:
    """Natural frequency, damping ratio and dominant coordinate of every mode.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.

    Returns
    -------
    list of Mode
        The symmetric modes then the antisymmetric ones, each by increasing frequency.
    """
    model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
    return _modes_of(model.symmetric) + _modes_of(model.antisymmetric)
