"""Exponential (modal) integration of a linear second-order system under cubic-hold input.

The system is any

    M p̈ + C ṗ + K p = P u̇ + R u,

with n coordinates p and r inputs u (the sizes come from the matrices); nothing here knows
what the coordinates or inputs are. :mod:`railride.timedomain.simulate` drives it with
the two systems of a vehicle.

State space
-----------
The rate input u̇ is removed from the state equation by the state x = [p, ṗ − M⁻¹P u]:

    ẋ = A x + B u,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[M⁻¹P], [M⁻¹(R − C M⁻¹P)]],

so that the only input is u(t), a smooth function whose time derivative u̇ is known at
every sample. The accelerations come from the equations of motion at each sample,
p̈ = M⁻¹(−K p − C ṗ + P u̇ + R u), never from differentiating the displacement.

A first-order system ẋ = A x + B u + B₁ u̇ (:class:`FirstOrderSystem`, e.g. a vehicle whose
dampers in series with a stiffness add internal states) is treated the same way with the
state x̃ = x − B₁u, x̃̇ = A x̃ + (AB₁ + B) u (:func:`discretise_first_order`); the
second-order case above is B₁ = [0, M⁻¹P].

Discretisation
--------------
A is diagonalised (A = V Λ V⁻¹; the condition number of V is checked) and each modal
coordinate is integrated *exactly* for an input that is the piecewise-cubic Hermite
interpolant of the samples of u and u̇ (value and slope matched at every sample): an
exponential integrator [1]. The per-step weights are the φ-functions φ₁…φ₄ of λh,
computed by the exponential of an augmented 5×5 matrix (no cancellation at small λh).
The first-order complex recursions run in :func:`scipy.signal.lfilter`, one call per
modal coordinate per chunk, no Python loop per time step; of each complex-conjugate pair
only one coordinate is integrated (the other is its conjugate for real input).

The only approximation is the input interpolation, of order h⁴: for an input component
at frequency f the relative error of the response is (2πf/fs)⁴/720 to leading order (the
h⁵u⁗/720 term of the corrected trapezoidal rule). A first-order hold of u and u̇
(``scipy.signal.cont2discrete(..., method="foh")``) would be second order, with an error
≈ (πf/fs)²/3.

References
----------
.. [1] M. Hochbruck and A. Ostermann, "Exponential integrators", Acta Numerica 19
   (2010) 209-286.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter

from railride.errors import AccuracyWarning

__all__ = [
    "EIGENVECTOR_CONDITION_LIMIT",
    "DiscreteSystem",
    "FirstOrderSystem",
    "ModalRecursion",
    "SecondOrderSystem",
    "discretise",
    "discretise_first_order",
    "phi_functions",
    "slowest_decay_time",
    "state_space",
]

EIGENVECTOR_CONDITION_LIMIT = 1e8
"""Above this condition number of the eigenvector matrix, diagonalisation is distrusted [-]."""


class SecondOrderSystem(Protocol):
    """M p̈ + C ṗ + K p = P u̇ + R u with n coordinates and r inputs.

    :class:`railride.model.assembly.Subsystem` is one.
    """

    @property
    def mass(self) -> np.ndarray:
        """M, shape (n, n)."""
        ...

    @property
    def damping(self) -> np.ndarray:
        """C, shape (n, n)."""
        ...

    @property
    def stiffness(self) -> np.ndarray:
        """K, shape (n, n)."""
        ...

    @property
    def input_damping(self) -> np.ndarray:
        """P, shape (n, r), multiplying u̇."""
        ...

    @property
    def input_stiffness(self) -> np.ndarray:
        """R, shape (n, r), multiplying u."""
        ...


@dataclass(frozen=True)
class DiscreteSystem:
    """Exact modal discretisation of one system for Hermite-interpolated input.

    With modal coordinates ζ = V⁻¹x and g = G u (G = V⁻¹B), one step of length h reads
    ζ[k+1] = e^{λh} ζ[k] + h(c₀₀ g[k] + c₀₁ g[k+1]) + h²(c₁₀ ġ[k] + c₁₁ ġ[k+1]), the exact
    solution of ζ̇ = λζ + g(t) for g the cubic Hermite interpolant of the samples.

    Attributes
    ----------
    name : str
        Label of the system in messages.
    step_s : float
        Time step h [s].
    eigenvalues : numpy.ndarray
        λ, eigenvalues of A with Im λ ≥ 0 (one of each conjugate pair), shape (nm,)
        [s⁻¹] (complex); nm = n unless some modes are overdamped.
    transition : numpy.ndarray
        e^{λh}, shape (nm,) [-].
    value_weights : numpy.ndarray
        (h c₀₀, h c₀₁), shape (2, nm) [s].
    rate_weights : numpy.ndarray
        (h² c₁₀, h² c₁₁), shape (2, nm) [s²].
    input_modal : numpy.ndarray
        Rows of G = V⁻¹B for the kept modes, shape (nm, r) [s⁻¹ per unit input].
    static_modal : numpy.ndarray
        Rows of V⁻¹ x_static: modal state of the static equilibrium per unit input,
        shape (nm, r).
    outputs : tuple of int
        The k coordinates output, indices into p.
    output_modal : numpy.ndarray
        Rows (p_i…, p̈_i…) for i in ``outputs`` = Re(W ζ) + D u + E u̇ with W = C_out V,
        the columns of complex pairs doubled (their conjugates are not integrated),
        shape (2k, nm).
    output_feedthrough : numpy.ndarray
        D, shape (2k, r).
    output_rate_feedthrough : numpy.ndarray
        E, shape (2k, r).
    eigenvector_condition : float
        Condition number of V [-].
    """

    name: str
    step_s: float
    eigenvalues: np.ndarray
    transition: np.ndarray
    value_weights: np.ndarray
    rate_weights: np.ndarray
    input_modal: np.ndarray
    static_modal: np.ndarray
    outputs: tuple[int, ...]
    output_modal: np.ndarray
    output_feedthrough: np.ndarray
    output_rate_feedthrough: np.ndarray
    eigenvector_condition: float


def state_space(system: SecondOrderSystem) -> tuple[np.ndarray, np.ndarray]:
    """State matrices A (2n×2n) and B (2n×r) with the state x = [p, ṗ − M⁻¹P u].

    Parameters
    ----------
    system : SecondOrderSystem
        Mass, damping, stiffness and the input matrices P and R.

    Returns
    -------
    tuple of numpy.ndarray
        A (2n×2n) and B (2n×r) such that ẋ = A x + B u [blocks in s⁻¹ and s⁻², per unit
        of the coordinates].
    """
    n = system.mass.shape[0]
    m_inv = np.linalg.inv(system.mass)
    mc, mp = m_inv @ system.damping, m_inv @ system.input_damping
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-m_inv @ system.stiffness, -mc]])
    # the change of state x2 = ṗ − M⁻¹Pu leaves A as for the free system
    b = np.vstack([mp, m_inv @ system.input_stiffness - mc @ mp])
    return a, b


def phi_functions(mu: np.ndarray) -> np.ndarray:
    """φ₁…φ₄(μ) = ∫₀¹ e^{μ(1−s)} s^{j−1}/(j−1)! ds, via the exponential of a 5×5 matrix.

    Parameters
    ----------
    mu : numpy.ndarray
        Arguments λh, shape (m,) (complex) [-].

    Returns
    -------
    numpy.ndarray
        φ₁…φ₄, shape (m, 4) (complex) [-] (ref [1], section 2.3).
    """
    n = mu.size
    aug = np.zeros((n, 5, 5), dtype=complex)
    aug[:, 0, 0] = mu
    aug[:, 0, 1] = 1.0
    aug[:, 1, 2] = aug[:, 2, 3] = aug[:, 3, 4] = 1.0
    return expm(aug)[:, 0, 1:]


def discretise(system: SecondOrderSystem, fs_hz: float, *,
               outputs: Sequence[int] | None = None, name: str = "the") -> DiscreteSystem:
    """Discretise a system exactly for piecewise-cubic Hermite input at rate ``fs_hz``.

    Parameters
    ----------
    system : SecondOrderSystem
        The system M p̈ + C ṗ + K p = P u̇ + R u.
    fs_hz : float
        Sampling rate [Hz].
    outputs : sequence of int, optional
        Coordinates whose displacement and acceleration are output; default all.
    name : str, optional
        Label of the system in warnings ("{name} system: ...").

    Returns
    -------
    DiscreteSystem
        Modal recursion weights and output matrices.

    Warns
    -----
    AccuracyWarning
        If the eigenvector matrix is nearly singular (near-defective system).
    """
    h = 1.0 / fs_hz
    a, b = state_space(system)
    n = system.mass.shape[0]
    rows = tuple(range(n)) if outputs is None else tuple(int(i) for i in outputs)
    mp = np.linalg.solve(system.mass, system.input_damping)
    # Static equilibrium: K p = R u, ṗ = 0, i.e. x = [K⁻¹R, −M⁻¹P] u.
    x_static = np.vstack([np.linalg.solve(system.stiffness, system.input_stiffness), -mp])
    # Outputs (p_i, p̈_i): p̈ = −M⁻¹K p − M⁻¹C (x_v + M⁻¹P u) + M⁻¹P u̇ + M⁻¹R u,
    # i.e. the rows of A and B belonging to p̈_i, plus M⁻¹P u̇.
    k, r = len(rows), b.shape[1]
    c_out = np.zeros((2 * k, 2 * n))
    c_out[np.arange(k), rows] = 1.0
    c_out[k:] = a[[n + i for i in rows]]
    d_out = np.zeros((2 * k, r))
    d_out[k:] = b[[n + i for i in rows]]
    e_out = np.zeros((2 * k, r))
    e_out[k:] = mp[list(rows)]
    return _modal_discretisation(name, h, a, b, x_static, rows, c_out, d_out, e_out)


@dataclass(frozen=True, eq=False)
class FirstOrderSystem:
    """ẋ = A x + B u + B₁ u̇ with the state x = [q, q̇, z] (z: internal states).

    The first 2n entries of x are n coordinates q and their velocities; any further
    entries are internal states (e.g. one per damper in series with a stiffness).

    Attributes
    ----------
    state : numpy.ndarray
        A, shape (N, N), N ≥ 2n [s⁻¹ per unit of the states].
    input_value : numpy.ndarray
        B, shape (N, r), multiplying u.
    input_rate : numpy.ndarray
        B₁, shape (N, r), multiplying u̇.
    coordinates : int
        n, the number of coordinates q [-].
    """

    state: np.ndarray
    input_value: np.ndarray
    input_rate: np.ndarray
    coordinates: int


def discretise_first_order(system: FirstOrderSystem, fs_hz: float, *,
                           outputs: Sequence[int] | None = None,
                           name: str = "the") -> DiscreteSystem:
    """Discretise ẋ = A x + B u + B₁ u̇ exactly for piecewise-cubic Hermite input.

    The rate input is removed by the state x̃ = x − B₁u: x̃̇ = A x̃ + (A B₁ + B) u, which
    for a second-order system is the state of :func:`state_space`. The accelerations are
    the q̇ rows of ẋ = A(x̃ + B₁u) + B u + B₁ u̇ (the equations of motion, no differencing).

    Parameters
    ----------
    system : FirstOrderSystem
        The system; its static equilibrium A x = −B u must exist (A invertible).
    fs_hz : float
        Sampling rate [Hz].
    outputs : sequence of int, optional
        Coordinates q_i whose displacement and acceleration are output; default all.
    name : str, optional
        Label of the system in warnings.

    Returns
    -------
    DiscreteSystem
        Modal recursion weights and output matrices (rows (q_i…, q̈_i…)).

    Warns
    -----
    AccuracyWarning
        If the eigenvector matrix is nearly singular (near-defective system).
    """
    h = 1.0 / fs_hz
    a, b1 = system.state, system.input_rate
    b = a @ b1 + system.input_value
    n = system.coordinates
    rows = tuple(range(n)) if outputs is None else tuple(int(i) for i in outputs)
    x_static = -np.linalg.solve(a, system.input_value) - b1
    k, size = len(rows), a.shape[0]
    vel = [n + i for i in rows]
    c_out = np.zeros((2 * k, size))
    c_out[np.arange(k), rows] = 1.0
    c_out[k:] = a[vel]
    d_out = np.vstack([b1[list(rows)], b[vel]])
    e_out = np.vstack([np.zeros((k, b.shape[1])), b1[vel]])
    return _modal_discretisation(name, h, a, b, x_static, rows, c_out, d_out, e_out)


def _modal_discretisation(name: str, h: float, a: np.ndarray, b: np.ndarray,
                          x_static: np.ndarray, rows: tuple[int, ...], c_out: np.ndarray,
                          d_out: np.ndarray, e_out: np.ndarray) -> DiscreteSystem:
    """Diagonalise ẋ = A x + B u and weigh each modal coordinate for Hermite input."""
    lam, vec = np.linalg.eig(a)
    cond = float(np.linalg.cond(vec))
    if not math.isfinite(cond) or cond > EIGENVECTOR_CONDITION_LIMIT:
        warnings.warn(
            f"{name} system: eigenvector matrix condition number {cond:.3g} > "
            f"{EIGENVECTOR_CONDITION_LIMIT:.0e}; the modal integration may be inaccurate",
            AccuracyWarning, stacklevel=3)
    # A is real: its eigenpairs come in conjugate pairs (LAPACK returns them exactly
    # conjugate), whose modal coordinates are conjugate for real input. Integrate one of
    # each pair and double its contribution to the (real) outputs.
    keep = lam.imag >= 0
    weight = np.where(lam.imag > 0, 2.0, 1.0)[keep]
    input_modal = np.linalg.solve(vec, b)[keep]
    static_modal = np.linalg.solve(vec, x_static)[keep]
    lam, vec = lam[keep], vec[:, keep]
    phi = phi_functions(lam * h)
    psi = phi * np.array([1.0, 1.0, 2.0, 6.0])  # ψ_k = ∫ e^{μ(1−s)} s^k ds = k! φ_{k+1}
    c00 = 2 * psi[:, 3] - 3 * psi[:, 2] + psi[:, 0]
    c01 = -2 * psi[:, 3] + 3 * psi[:, 2]
    c10 = psi[:, 3] - 2 * psi[:, 2] + psi[:, 1]
    c11 = psi[:, 3] - psi[:, 2]
    return DiscreteSystem(
        name=name, step_s=h, eigenvalues=lam, transition=np.exp(lam * h),
        value_weights=h * np.stack([c00, c01]), rate_weights=h**2 * np.stack([c10, c11]),
        input_modal=input_modal, static_modal=static_modal, outputs=rows,
        output_modal=(c_out @ vec) * weight, output_feedthrough=d_out,
        output_rate_feedthrough=e_out, eigenvector_condition=cond)


class ModalRecursion:
    """Advance a :class:`DiscreteSystem` over consecutive chunks of input samples.

    The first chunk starts from the static equilibrium under its first sample; each later
    chunk continues from the last state of the previous one, so that cutting a record
    into chunks changes the result by round-off only.

    Parameters
    ----------
    disc : DiscreteSystem
        The discretised system.
    """

    def __init__(self, disc: DiscreteSystem) -> None:
        self.disc = disc
        self._state: np.ndarray | None = None
        self._last: tuple[np.ndarray, np.ndarray] | None = None

    def advance(self, u: np.ndarray, u_dot: np.ndarray,
                keep: slice = slice(None)) -> np.ndarray:
        """Integrate over the next chunk; return the outputs at its samples ``keep``.

        Parameters
        ----------
        u : numpy.ndarray
            Input samples of the chunk, shape (r, m).
        u_dot : numpy.ndarray
            Their time derivatives, shape (r, m) [per s].
        keep : slice, optional
            Samples of the chunk whose outputs are wanted; default all.

        Returns
        -------
        numpy.ndarray
            Rows (p_i…, p̈_i…) for i in ``disc.outputs``, shape (2k, len(keep)), real.
        """
        disc = self.disc
        if self._state is None or self._last is None:
            first = disc.static_modal @ u[:, 0]
            modal = np.concatenate([first[:, None], _advance(disc, first, u, u_dot)], axis=1)
        else:
            u_prev, ud_prev = self._last
            modal = _advance(disc, self._state, np.hstack([u_prev, u]),
                             np.hstack([ud_prev, u_dot]))
        self._state = modal[:, -1]
        self._last = (u[:, -1:], u_dot[:, -1:])
        return _outputs(disc, modal[:, keep], u[:, keep], u_dot[:, keep])


def _advance(disc: DiscreteSystem, state: np.ndarray, u: np.ndarray,
             u_dot: np.ndarray) -> np.ndarray:
    """Modal states at samples 1..m given the state at sample 0 and inputs at 0..m.

    ``u`` and ``u_dot`` have shape (r, m+1); returns shape (nm, m), complex.
    """
    g = disc.input_modal @ u
    gd = disc.input_modal @ u_dot
    vw, rw = disc.value_weights[..., None], disc.rate_weights[..., None]
    forcing = vw[0] * g[:, :-1] + vw[1] * g[:, 1:] + rw[0] * gd[:, :-1] + rw[1] * gd[:, 1:]
    out = np.empty(forcing.shape, dtype=complex)
    for i, a in enumerate(disc.transition):  # one recursion per modal coordinate
        out[i] = lfilter([1.0], [1.0, -a], forcing[i], zi=[a * state[i]])[0]
    return out


def _outputs(disc: DiscreteSystem, modal: np.ndarray, u: np.ndarray,
             u_dot: np.ndarray) -> np.ndarray:
    """Rows (p_i…, p̈_i…) at each sample, shape (2k, m), real."""
    return ((disc.output_modal @ modal).real + disc.output_feedthrough @ u
            + disc.output_rate_feedthrough @ u_dot)


def slowest_decay_time(system: SecondOrderSystem | FirstOrderSystem) -> float:
    """Decay time 1/σ_min of the least-damped mode of a system [s].

    Parameters
    ----------
    system : SecondOrderSystem or FirstOrderSystem
        The system.

    Returns
    -------
    float
        1/min(−Re λ) over the eigenvalues λ of A; ``inf`` if a mode is undamped [s].
    """
    a = system.state if isinstance(system, FirstOrderSystem) else state_space(system)[0]
    sigma = float(np.min(-np.linalg.eigvals(a).real))
    return math.inf if sigma <= 0 else 1.0 / sigma
