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
exponential integrator [1]. The per-step weights are the φ-functions φ₁…φ₄ of λh
(:func:`phi_functions`: their Taylor series for |λh| < 1, the recurrence
φₖ₊₁ = (φₖ − 1/k!)/(λh) of [1], eq 2.10, above, so no cancellation at small λh).
Each modal coordinate obeys the first-order complex recursion ζ[k+1] = e^{λh} ζ[k] + f[k],
run without a Python loop per time step by :func:`first_order_recursion` (blocks summed
by a cumulative sum, the blocks joined by the same recursion on their last samples); of
each complex-conjugate pair only one coordinate is integrated (the other is its conjugate
for real input). Only numpy is needed: ``railride simulate`` imports no scipy.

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

from railride.errors import AccuracyWarning

__all__ = [
    "EIGENVECTOR_CONDITION_LIMIT",
    "DiscreteSystem",
    "FirstOrderSystem",
    "ModalRecursion",
    "SecondOrderSystem",
    "discretise",
    "discretise_first_order",
    "first_order_recursion",
    "phi_functions",
    "slowest_decay_time",
    "state_space",
]

EIGENVECTOR_CONDITION_LIMIT = 1e8
"""Above this condition number of the eigenvector matrix, diagonalisation is distrusted [-]."""

_PHI_TAYLOR_TERMS = 30  # |μ| < 1: the series' remainder is below 1/30! of its first term
_BLOCK_GROWTH = 16.0  # most growth of |a|^−j within one block of first_order_recursion
_MAX_BLOCK = 4096  # samples per block of first_order_recursion for |a| near 1
_SHORT_MEMORY = 0.5  # |a| at or below this: a truncated convolution instead of blocks
_NEGLIGIBLE = 1e-18  # relative size of the impulse response where a convolution stops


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
    """φ₁…φ₄(μ) = ∫₀¹ e^{μ(1−s)} s^{j−1}/(j−1)! ds (ref [1], section 2.3).

    For |μ| < 1 the Taylor series φⱼ(μ) = Σₖ μᵏ/(k + j)! (30 terms: the remainder is
    below 1/30! ≈ 4e-33 of the first); otherwise the recurrence φ₀ = e^μ,
    φⱼ = (φⱼ₋₁ − 1/(j − 1)!)/μ (ref [1], eq 2.10), which loses at most a few bits for
    |μ| ≥ 1. Either agrees with the exponential of the augmented 5×5 matrix
    [[μ, 1, 0, 0, 0], [0, 0, 1, 0, 0], …] to round-off (tests/timedomain/test_integrator.py).

    Parameters
    ----------
    mu : numpy.ndarray
        Arguments λh, shape (m,) (complex) [-].

    Returns
    -------
    numpy.ndarray
        φ₁…φ₄, shape (m, 4) (complex) [-].
    """
    mu = np.asarray(mu, dtype=complex).ravel()
    out = np.empty((mu.size, 4), dtype=complex)
    small = np.abs(mu) < 1.0
    z = mu[small]
    for j in range(1, 5):
        term = np.full(z.shape, 1.0 / math.factorial(j), dtype=complex)
        total = term.copy()
        for k in range(1, _PHI_TAYLOR_TERMS):
            term = term * z / (k + j)
            total += term
        out[small, j - 1] = total
    z = mu[~small]
    phi = np.exp(z)
    for j in range(1, 5):
        phi = (phi - 1.0 / math.factorial(j - 1)) / z
        out[~small, j - 1] = phi
    return out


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
    output_matrix : numpy.ndarray, optional
        S, shape (q, 2k): :meth:`advance` returns S·(p_i…, p̈_i…) instead of the rows
        themselves (e.g. the carbody displacement and acceleration at some points), with S
        applied once to the output matrices rather than to every sample.
    """

    def __init__(self, disc: DiscreteSystem, output_matrix: np.ndarray | None = None) -> None:
        self.disc = disc
        s = np.eye(disc.output_modal.shape[0]) if output_matrix is None else output_matrix
        self._output = (s @ disc.output_modal, s @ disc.output_feedthrough,
                        s @ disc.output_rate_feedthrough)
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
            Rows (p_i…, p̈_i…) for i in ``disc.outputs``, shape (2k, len(keep)), real (or
            ``output_matrix`` times them, shape (q, len(keep))).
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
        return _outputs(self._output, modal[:, keep], u[:, keep], u_dot[:, keep])


def _advance(disc: DiscreteSystem, state: np.ndarray, u: np.ndarray,
             u_dot: np.ndarray) -> np.ndarray:
    """Modal states at samples 1..m given the state at sample 0 and inputs at 0..m.

    ``u`` and ``u_dot`` have shape (r, m+1); returns shape (nm, m), complex.
    """
    # f[k] = G(h c00 u[k] + h c01 u[k+1]) + G(h² c10 u̇[k] + h² c11 u̇[k+1]) per mode, as one
    # product of the per-mode weighted G (complex, nm × 4r) with the stacked real inputs.
    g = disc.input_modal
    weights = np.hstack([disc.value_weights[0][:, None] * g, disc.value_weights[1][:, None] * g,
                         disc.rate_weights[0][:, None] * g, disc.rate_weights[1][:, None] * g])
    stacked = np.vstack([u[:, :-1], u[:, 1:], u_dot[:, :-1], u_dot[:, 1:]])
    forcing = np.empty((g.shape[0], stacked.shape[1]), dtype=complex)
    # BLAS products (einsum took 3.9 ms per chunk for the coach, 6.7 ms for a general
    # vehicle; the command line runs OpenBLAS on one thread, so none spins between chunks)
    forcing.real = weights.real @ stacked
    forcing.imag = weights.imag @ stacked
    out = np.empty(forcing.shape, dtype=complex)
    for i, a in enumerate(disc.transition):  # one recursion per modal coordinate
        out[i] = first_order_recursion(complex(a), forcing[i], complex(state[i]))
    return out


def first_order_recursion(a: complex, forcing: np.ndarray, start: complex) -> np.ndarray:
    """y[k] = a·y[k−1] + f[k] for k = 0 … m−1, with y[−1] = ``start``.

    The recursion of one modal coordinate (a = e^{λh}), the same numbers as
    ``scipy.signal.lfilter([1], [1, -a], f, zi=[a * start])[0]`` to round-off, in numpy
    without a Python loop per sample. The samples are cut into blocks of B, short enough
    that |a|^−B ≤ 16; in a block y[i] = aⁱ (Σ_{j≤i} a^−j f[j]) + a^{i+1} y_before, the sum a
    cumulative sum, the powers exp(j log a); the value before each block comes from the
    same recursion over the blocks' last samples with the factor a^B (|a^B| ≈ 1/16). For
    |a| ≤ 1/2 the response is a convolution with aᵏ truncated where |a|ᵏ < 1e-18. The
    round-off, like lfilter's, is carried over the recursion's memory 1/(1 − |a|) steps:
    against lfilter the difference is ≈ 1e-15 of max|y| for the vehicles' modes and
    1e-14 for a nearly undamped one (|a| = 1 − 5e-5, tests/timedomain/test_simulate_fast.py).

    Parameters
    ----------
    a : complex
        Factor per step, e.g. e^{λh} [-].
    forcing : numpy.ndarray
        f, shape (m,) (complex).
    start : complex
        y[−1], the value before the first sample.

    Returns
    -------
    numpy.ndarray
        y, shape (m,), complex.
    """
    f = np.asarray(forcing, dtype=complex)
    m = f.size
    r = abs(a)
    if m == 0:
        return f.copy()
    if r <= _SHORT_MEMORY:
        terms = 1 if r == 0.0 else min(m, math.ceil(math.log(_NEGLIGIBLE) / math.log(r)))
        y = f.copy()
        power = complex(1.0)
        for k in range(1, terms):
            power *= a
            y[k:] += power * f[:-k]
        y[:terms] += start * np.cumprod(np.full(terms, a))
        return y
    decay = abs(math.log(r))  # r > 1 (an unstable mode) grows: bound |a|^B the same way
    block = _MAX_BLOCK if decay == 0.0 else int(min(_MAX_BLOCK, max(
        1.0, math.log(_BLOCK_GROWTH) / decay)))
    block = min(block, m)
    if block == 1:  # |a| ≥ 16, an unstable mode that overflows within a few samples
        y = np.empty(m, dtype=complex)
        value = start
        for k in range(m):
            value = a * value + f[k]
            y[k] = value
        return y
    n_blocks = -(-m // block)
    padded = np.zeros(n_blocks * block, dtype=complex)
    padded[:m] = f
    blocks = padded.reshape(n_blocks, block)
    log_a = np.log(a)
    j = np.arange(block + 1)
    power = np.exp(j * log_a)  # a^0 … a^B
    local = np.cumsum(blocks * np.exp(-j[:block] * log_a), axis=1)
    local *= power[:block]
    before = np.empty(n_blocks, dtype=complex)
    before[0] = start
    if n_blocks > 1:
        before[1:] = first_order_recursion(complex(power[block]), local[:-1, -1], start)
    local += before[:, None] * power[1:]
    return local.ravel()[:m]


def _outputs(matrices: tuple[np.ndarray, np.ndarray, np.ndarray], modal: np.ndarray,
             u: np.ndarray, u_dot: np.ndarray) -> np.ndarray:
    """Output rows Re(W ζ) + D u + E u̇ at each sample, shape (rows, m), real."""
    w, d, e = matrices
    # BLAS products (3x faster than einsum here, measured; the command line runs OpenBLAS
    # on one thread, so no idle threads spin between the chunks)
    out = (w @ modal).real
    out += d @ u
    out += e @ u_dot
    return out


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
