"""Time-domain simulation of the vehicle running at constant speed over a track profile.

The two independent 4-DOF systems of eqs 21–22 of Dumitriu [1],

    M± p̈± + C± ṗ± + K± p± = P η̇± + R η±,

are taken from :func:`railride.model.assembly.assemble_model` (the same matrices as the
frequency-domain path) and integrated in state space. The inputs are the irregularity
η_j(t) and its rate η̇_j(t) at the four axles (axle 1 leading), at the exact positions
s0 + V·t + d_j with d = (ac+ab, ac−ab, −ac+ab, −ac−ab) (eq 23; no delay is rounded to a
sample), combined into η± by eqs 17–18 *with the factor 1/4* of eqs 30–31 (DESIGN.md,
slip 1).

State space
-----------
The rate input η̇ is removed from the state equation by the state x = [p, ṗ − M⁻¹P η]:

    ẋ = A x + B η,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[M⁻¹P], [M⁻¹(R − C M⁻¹P)]],

so that the only input is η(t), a smooth function whose time derivative η̇ is known at
every sample. The carbody acceleration comes from the equations of motion at each sample,
p̈ = M⁻¹(−K p − C ṗ + P η̇ + R η), never from differentiating the displacement.

Discretisation
--------------
A is diagonalised (A = V Λ V⁻¹; the condition number of V is checked) and each modal
coordinate is integrated *exactly* for an input that is the piecewise-cubic Hermite
interpolant of the samples of η and η̇ (value and slope matched at every sample): an
exponential integrator [2]. The per-step weights are the φ-functions φ₁…φ₄ of λh,
computed by the exponential of an augmented 5×5 matrix (no cancellation at small λh).
The first-order complex recursions run in :func:`scipy.signal.lfilter`, one call per
modal coordinate per chunk, no Python loop per time step; of each complex-conjugate pair
only one coordinate is integrated (the other is its conjugate for real input).

The only approximation is the input interpolation, of order h⁴. For an input component
at frequency f the relative error of the response is (2πf/fs)⁴/720 to leading order (the
h⁵η⁗/720 term of the corrected trapezoidal rule). Measured on the preset coach against
the frequency-domain response (tests/test_simulate.py) at fs = 200 Hz: 1.35e-5 at 10 Hz,
1.75e-6 at 6 Hz, below 1e-8 at 1 Hz, and 16 times less per halving of the step. A
first-order hold of η and η̇ (``scipy.signal.cont2discrete(..., method="foh")``) would be
second order, with an error ≈ (πf/fs)²/3 = 8e-3 at 10 Hz and fs = 200 Hz.

Sampling and band
-----------------
Components of the irregularity above fs/2 are not resolved: the Hermite interpolant of
their samples is not the component. :func:`simulate` therefore raises ParameterError when
the profile declares a wavelength band (``profile.wavelength_band_m``, as
:class:`railride.track.profile.TrackProfile` does) whose shortest wavelength gives
V/λ_min ≥ fs/2. Below that, input components at f carry the error (2πf/fs)⁴/720: 0.85 %
at fs/4 and 1.3 % at 55.6 Hz (λ = 1 m at 200 km/h) for fs = 200 Hz. No warning is given
for that, because the carbody response there is attenuated by orders of magnitude by the
suspension and the geometric filtering; raise fs_hz if the short waves matter. Profiles
without a declared band are not checked.

Start-up transient
------------------
:func:`simulate` starts from the static equilibrium under the first input sample and runs
in over the track behind the start position for ``run_in_s`` before t = 0 (default:
:func:`default_run_in`, the time for the slowest mode's transient to decay by a factor
1e8, i.e. ln(1e8)/σ_min ≈ 18.4 slowest decay times). :func:`simulate_axle_inputs` starts
from the static equilibrium under its first sample, without run-in.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
.. [2] M. Hochbruck and A. Ostermann, "Exponential integrators", Acta Numerica 19
   (2010) 209-286.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm
from scipy.signal import lfilter
from tqdm import tqdm

from railride.errors import AccuracyWarning, ParameterError, describe
from railride.frequency.geometric_filter import (
    ANTISYMMETRIC_MODE_SIGNS,
    SYMMETRIC_MODE_SIGNS,
    axle_positions,
    check_speed,
)
from railride.model.assembly import Subsystem, VehicleModel, assemble_model
from railride.model.vehicle import Vehicle

__all__ = [
    "RUN_IN_DECAY", "MAX_DEFAULT_RUN_IN_S", "CHUNK_SAMPLES", "EIGENVECTOR_CONDITION_LIMIT",
    "TrackProfileLike", "SimulationResult", "DiscreteSubsystem", "state_space", "discretise",
    "slowest_decay_time", "default_run_in", "InputFunction", "simulate", "simulate_axle_inputs",
]

RUN_IN_DECAY = 1e-8
"""Factor by which the slowest mode's start-up transient decays over the default run-in [-]."""

MAX_DEFAULT_RUN_IN_S = 600.0
"""Cap of the default run-in, reached only by (nearly) undamped modes [s]."""

CHUNK_SAMPLES = 32768
"""Samples per chunk: bounds the memory of the track evaluation and the state history."""

EIGENVECTOR_CONDITION_LIMIT = 1e8
"""Above this condition number of the eigenvector matrix, diagonalisation is distrusted [-]."""


@runtime_checkable
class TrackProfileLike(Protocol):
    """Any vertical track profile: elevation η(s) [m] and slope dη/ds [-] at positions s [m]."""

    def elevation(self, position_m: ArrayLike) -> np.ndarray:
        """Vertical irregularity η at positions ``position_m`` [m]."""
        ...

    def slope(self, position_m: ArrayLike) -> np.ndarray:
        """Slope dη/ds at positions ``position_m`` [-]."""
        ...


@dataclass(frozen=True)
class SimulationResult:
    """Carbody response sampled in time.

    Attributes
    ----------
    time_s : numpy.ndarray
        Sample times, shape (nt,); t = 0 when the carbody centre is at the start
        position [s].
    speed_m_s : float
        Vehicle speed V [m/s].
    axle_irregularity_m : numpy.ndarray
        Irregularity η_j(t) under axles 1..4 (axle 1 leading), shape (4, nt) [m].
    x_m : numpy.ndarray
        Abscissae of the outputs from the rear end, shape (npts,); the first three are the
        centre L/2, above bogie 1 (leading) L/2 + ac and above bogie 2 L/2 − ac, then the
        requested ones [m].
    displacement_m : numpy.ndarray
        Carbody vertical displacement w(x, t) (eq 46 with the (x − L/2) pitch term),
        shape (npts, nt) [m].
    acceleration_m_s2 : numpy.ndarray
        Carbody vertical acceleration ∂²w/∂t², shape (npts, nt) [m s⁻²].
    run_in_s : float
        Run-in simulated before t = 0 and discarded [s].
    """

    time_s: np.ndarray
    speed_m_s: float
    axle_irregularity_m: np.ndarray
    x_m: np.ndarray
    displacement_m: np.ndarray
    acceleration_m_s2: np.ndarray
    run_in_s: float = 0.0

    @property
    def centre_displacement(self) -> np.ndarray:
        """Displacement at the carbody centre, shape (nt,) [m]."""
        return self.displacement_m[0]

    @property
    def centre_acceleration(self) -> np.ndarray:
        """Acceleration at the carbody centre, shape (nt,) [m s⁻²]."""
        return self.acceleration_m_s2[0]

    @property
    def bogie1_acceleration(self) -> np.ndarray:
        """Acceleration above the leading bogie 1, x = L/2 + ac, shape (nt,) [m s⁻²]."""
        return self.acceleration_m_s2[1]

    @property
    def bogie2_acceleration(self) -> np.ndarray:
        """Acceleration above the trailing bogie 2, x = L/2 − ac, shape (nt,) [m s⁻²]."""
        return self.acceleration_m_s2[2]


@dataclass(frozen=True)
class DiscreteSubsystem:
    """Exact modal discretisation of one 4-DOF system for Hermite-interpolated input.

    With modal coordinates ζ = V⁻¹x and g = G η (G = V⁻¹B), one step of length h reads
    ζ[k+1] = e^{λh} ζ[k] + h(c₀₀ g[k] + c₀₁ g[k+1]) + h²(c₁₀ ġ[k] + c₁₁ ġ[k+1]), the exact
    solution of ζ̇ = λζ + g(t) for g the cubic Hermite interpolant of the samples.

    Attributes
    ----------
    symmetry : {"symmetric", "antisymmetric"}
        Which system of eqs 21–22.
    step_s : float
        Time step h [s].
    eigenvalues : numpy.ndarray
        λ, eigenvalues of A with Im λ ≥ 0 (one of each conjugate pair), shape (nm,)
        [s⁻¹] (complex); nm = 4 unless some modes are overdamped.
    transition : numpy.ndarray
        e^{λh}, shape (nm,) [-].
    value_weights : numpy.ndarray
        (h c₀₀, h c₀₁), shape (2, nm) [s].
    rate_weights : numpy.ndarray
        (h² c₁₀, h² c₁₁), shape (2, nm) [s²].
    input_modal : numpy.ndarray
        Rows of G = V⁻¹B for the kept modes, shape (nm, 2) [s⁻¹ per unit η±].
    static_modal : numpy.ndarray
        Rows of V⁻¹ x_static: modal state of the static equilibrium per unit η±,
        shape (nm, 2).
    output_modal : numpy.ndarray
        Rows (p₀, p₁, p̈₀, p̈₁) = Re(W ζ) + D η + E η̇ with W = C_out V, the columns of
        complex pairs doubled (their conjugates are not integrated), shape (4, nm).
    output_feedthrough : numpy.ndarray
        D, shape (4, 2).
    output_rate_feedthrough : numpy.ndarray
        E, shape (4, 2).
    eigenvector_condition : float
        Condition number of V [-].
    """

    symmetry: str
    step_s: float
    eigenvalues: np.ndarray
    transition: np.ndarray
    value_weights: np.ndarray
    rate_weights: np.ndarray
    input_modal: np.ndarray
    static_modal: np.ndarray
    output_modal: np.ndarray
    output_feedthrough: np.ndarray
    output_rate_feedthrough: np.ndarray
    eigenvector_condition: float


def state_space(system: Subsystem) -> tuple[np.ndarray, np.ndarray]:
    """State matrices A (8×8) and B (8×2) of eqs 21–22 with x = [p, ṗ − M⁻¹P η±].

    Parameters
    ----------
    system : Subsystem
        One of the two 4-DOF systems (mass, damping, stiffness, P, R).

    Returns
    -------
    tuple of numpy.ndarray
        A (8×8) and B (8×2) such that ẋ = A x + B η± [blocks in s⁻¹ and s⁻², per unit of
        the coordinates of eqs 15–16].
    """
    m_inv = np.linalg.inv(system.mass)
    mc, mp = m_inv @ system.damping, m_inv @ system.input_damping
    # the change of state x2 = ṗ − M⁻¹Pη leaves A as for the free system
    b = np.vstack([mp, m_inv @ system.input_stiffness - mc @ mp])
    return system.state_matrix(), b


def _phi_functions(mu: np.ndarray) -> np.ndarray:
    """φ₁…φ₄(μ) = ∫₀¹ e^{μ(1−s)} s^{j−1}/(j−1)! ds, shape (len(mu), 4), via expm (ref [2])."""
    n = mu.size
    aug = np.zeros((n, 5, 5), dtype=complex)
    aug[:, 0, 0] = mu
    aug[:, 0, 1] = 1.0
    aug[:, 1, 2] = aug[:, 2, 3] = aug[:, 3, 4] = 1.0
    return expm(aug)[:, 0, 1:]


def discretise(system: Subsystem, fs_hz: float) -> DiscreteSubsystem:
    """Discretise one system exactly for piecewise-cubic Hermite input at rate ``fs_hz``.

    Parameters
    ----------
    system : Subsystem
        One of the two 4-DOF systems of eqs 21–22 of [1].
    fs_hz : float
        Sampling rate [Hz].

    Returns
    -------
    DiscreteSubsystem
        Modal recursion weights and output matrices.

    Warns
    -----
    AccuracyWarning
        If the eigenvector matrix is nearly singular (near-defective system).
    """
    h = 1.0 / fs_hz
    a, b = state_space(system)
    lam, vec = np.linalg.eig(a)
    cond = float(np.linalg.cond(vec))
    if not math.isfinite(cond) or cond > EIGENVECTOR_CONDITION_LIMIT:
        warnings.warn(
            f"{system.symmetry} system: eigenvector matrix condition number {cond:.3g} > "
            f"{EIGENVECTOR_CONDITION_LIMIT:.0e}; the modal integration may be inaccurate",
            AccuracyWarning, stacklevel=3)
    # A is real: its eigenpairs come in conjugate pairs (LAPACK returns them exactly
    # conjugate), whose modal coordinates are conjugate for real input. Integrate one of
    # each pair and double its contribution to the (real) outputs.
    keep = lam.imag >= 0
    weight = np.where(lam.imag > 0, 2.0, 1.0)[keep]
    mp = np.linalg.solve(system.mass, system.input_damping)
    # Static equilibrium: K p = R η, ṗ = 0, i.e. x = [K⁻¹R, −M⁻¹P] η.
    x_static = np.vstack([np.linalg.solve(system.stiffness, system.input_stiffness), -mp])
    input_modal = np.linalg.solve(vec, b)[keep]
    static_modal = np.linalg.solve(vec, x_static)[keep]
    lam, vec = lam[keep], vec[:, keep]
    phi = _phi_functions(lam * h)
    psi = phi * np.array([1.0, 1.0, 2.0, 6.0])  # ψ_k = ∫ e^{μ(1−s)} s^k ds = k! φ_{k+1}
    c00 = 2 * psi[:, 3] - 3 * psi[:, 2] + psi[:, 0]
    c01 = -2 * psi[:, 3] + 3 * psi[:, 2]
    c10 = psi[:, 3] - 2 * psi[:, 2] + psi[:, 1]
    c11 = psi[:, 3] - psi[:, 2]
    # Outputs (p0, p1, p̈0, p̈1): p̈ = −M⁻¹K p − M⁻¹C (x_v + M⁻¹P η) + M⁻¹P η̇ + M⁻¹R η,
    # i.e. the rows of A and B belonging to p̈0, p̈1, plus M⁻¹P η̇.
    c_out = np.zeros((4, 8))
    c_out[0, 0] = c_out[1, 1] = 1.0
    c_out[2:] = a[4:6]
    d_out = np.zeros((4, 2))
    d_out[2:] = b[4:6]
    e_out = np.zeros((4, 2))
    e_out[2:] = mp[:2]
    return DiscreteSubsystem(
        symmetry=system.symmetry, step_s=h, eigenvalues=lam, transition=np.exp(lam * h),
        value_weights=h * np.stack([c00, c01]), rate_weights=h**2 * np.stack([c10, c11]),
        input_modal=input_modal, static_modal=static_modal,
        output_modal=(c_out @ vec) * weight, output_feedthrough=d_out,
        output_rate_feedthrough=e_out, eigenvector_condition=cond)


def _advance(disc: DiscreteSubsystem, state: np.ndarray, eta: np.ndarray,
             eta_dot: np.ndarray) -> np.ndarray:
    """Modal states at samples 1..m given the state at sample 0 and inputs at 0..m.

    ``eta`` and ``eta_dot`` have shape (2, m+1); returns shape (nm, m), complex.
    """
    g = disc.input_modal @ eta
    gd = disc.input_modal @ eta_dot
    vw, rw = disc.value_weights[..., None], disc.rate_weights[..., None]
    forcing = vw[0] * g[:, :-1] + vw[1] * g[:, 1:] + rw[0] * gd[:, :-1] + rw[1] * gd[:, 1:]
    out = np.empty(forcing.shape, dtype=complex)
    for i, a in enumerate(disc.transition):  # one recursion per modal coordinate
        out[i] = lfilter([1.0], [1.0, -a], forcing[i], zi=[a * state[i]])[0]
    return out


def _outputs(disc: DiscreteSubsystem, modal: np.ndarray, eta: np.ndarray,
             eta_dot: np.ndarray) -> np.ndarray:
    """Rows (p₀, p₁, p̈₀, p̈₁) at each sample, shape (4, m), real."""
    return ((disc.output_modal @ modal).real + disc.output_feedthrough @ eta
            + disc.output_rate_feedthrough @ eta_dot)


def slowest_decay_time(vehicle: Vehicle | VehicleModel) -> float:
    """Decay time 1/σ_min of the least-damped mode of either system [s].

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.

    Returns
    -------
    float
        1/min(−Re λ) over the eigenvalues λ of both state matrices; ``inf`` if a mode is
        undamped [s].
    """
    model = _as_model(vehicle)
    sigma = min(float(np.min(-np.linalg.eigvals(state_space(s)[0]).real))
                for s in (model.symmetric, model.antisymmetric))
    return math.inf if sigma <= 0 else 1.0 / sigma


def default_run_in(vehicle: Vehicle | VehicleModel) -> float:
    """Default run-in: the slowest transient decays by RUN_IN_DECAY = 1e-8 [s].

    ln(1/RUN_IN_DECAY)·τ_slowest ≈ 18.4·τ_slowest, capped at MAX_DEFAULT_RUN_IN_S with an
    AccuracyWarning (nearly undamped modes). For the preset coach τ ≈ 1.47 s (carbody
    bounce), giving about 27 s.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.

    Returns
    -------
    float
        Run-in duration [s].
    """
    run_in = math.log(1.0 / RUN_IN_DECAY) * slowest_decay_time(vehicle)
    if run_in > MAX_DEFAULT_RUN_IN_S:
        warnings.warn(
            f"the slowest mode needs a run-in of {run_in:.3g} s to decay by "
            f"{RUN_IN_DECAY:g}; capped at {MAX_DEFAULT_RUN_IN_S:g} s: the start-up "
            "transient may remain in the result (give run_in_s explicitly)",
            AccuracyWarning, stacklevel=2)
        run_in = MAX_DEFAULT_RUN_IN_S
    return run_in


def _as_model(vehicle: Vehicle | VehicleModel) -> VehicleModel:
    if isinstance(vehicle, VehicleModel):
        return vehicle
    if isinstance(vehicle, Vehicle):
        return assemble_model(vehicle)
    raise ParameterError(
        f"vehicle = {describe(vehicle)}: expected a railride Vehicle or VehicleModel"
    )


def _positive_finite(field: str, value: object, unit: str) -> float:
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ParameterError(f"{field} = {describe(value)}: expected a number [{unit}]") from None
    if not math.isfinite(number) or number <= 0:
        raise ParameterError(
            f"{field} = {describe(value)}: expected a positive, finite value [{unit}]"
        )
    return number


def _scalar_speed(speed_m_s: float) -> float:
    if np.ndim(speed_m_s) != 0:
        raise ParameterError(f"speed_m_s = {describe(speed_m_s)}: expected one speed [m/s]")
    try:
        return float(check_speed(speed_m_s, field="speed_m_s"))
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ParameterError):
            raise
        raise ParameterError(
            f"speed_m_s = {describe(speed_m_s)}: expected a positive, finite speed [m/s]"
        ) from None


def _output_abscissae(model: VehicleModel, x_m: Sequence[float]) -> np.ndarray:
    length = model.vehicle.carbody.length
    try:
        extra = np.asarray(x_m, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ParameterError(
            f"x_m = {describe(x_m)}: expected a sequence of abscissae [m]"
        ) from None
    bad = ~np.isfinite(extra) | (extra < 0) | (extra > length)
    if np.any(bad):
        raise ParameterError(
            f"x_m = {describe(extra[bad][0].item())} m: expected abscissae between 0 (rear "
            f"end) and the carbody length {length} m"
        )
    l1, l2 = model.bogie_abscissae
    return np.concatenate([[length / 2, l1, l2], extra])


InputFunction = Callable[[int, int], tuple[np.ndarray, np.ndarray]]


def _integrate(model: VehicleModel, fs_hz: float, n_total: int, n_skip: int,
               inputs: InputFunction, x_out: np.ndarray,
               progress: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run both systems over samples 0..n_total−1; keep samples n_skip.. of the outputs.

    Returns the axle irregularity (4, n), displacement and acceleration (npts, n).
    """
    n_keep = n_total - n_skip
    length = model.vehicle.carbody.length
    x2, x3 = model.mode_shapes(x_out)
    shape_sym = np.stack([np.ones_like(x_out), x2], axis=1)        # (zc, T2) → w
    shape_anti = np.stack([x_out - length / 2, x3], axis=1)        # (θc, T3) → w
    systems = [(discretise(model.symmetric, fs_hz), SYMMETRIC_MODE_SIGNS / 4.0, shape_sym),
               (discretise(model.antisymmetric, fs_hz), ANTISYMMETRIC_MODE_SIGNS / 4.0,
                shape_anti)]
    axle = np.empty((4, n_keep))
    disp = np.zeros((x_out.size, n_keep))
    acc = np.zeros((x_out.size, n_keep))
    states: list[np.ndarray] = []
    last: list[tuple[np.ndarray, np.ndarray]] = []
    with tqdm(total=n_total, unit="sample", disable=None if progress else True,
              desc="simulate") as bar:
        for k0 in range(0, n_total, CHUNK_SAMPLES):
            k1 = min(k0 + CHUNK_SAMPLES, n_total)
            eta, eta_dot = inputs(k0, k1)
            lo, hi = max(k0, n_skip) - n_skip, k1 - n_skip
            sel = slice(max(n_skip - k0, 0), k1 - k0)
            if hi > lo:
                axle[:, lo:hi] = eta[:, sel]
            for i, (disc, signs, shape) in enumerate(systems):
                u, ud = signs @ eta, signs @ eta_dot  # η± of eqs 17-18 with 1/4 (slip 1)
                if k0 == 0:
                    first = disc.static_modal @ u[:, 0]
                    modal = np.concatenate(
                        [first[:, None], _advance(disc, first, u, ud)], axis=1)
                    states.append(modal[:, -1])
                    last.append((u[:, -1:], ud[:, -1:]))
                else:
                    u_prev, ud_prev = last[i]
                    modal = _advance(disc, states[i], np.hstack([u_prev, u]),
                                     np.hstack([ud_prev, ud]))
                    states[i] = modal[:, -1]
                    last[i] = (u[:, -1:], ud[:, -1:])
                if hi > lo:
                    y = _outputs(disc, modal[:, sel], u[:, sel], ud[:, sel])
                    disp[:, lo:hi] += shape @ y[:2]
                    acc[:, lo:hi] += shape @ y[2:]
            bar.update(k1 - k0)
    return axle, disp, acc


def _check_profile_values(name: str, values: np.ndarray, expected: tuple[int, ...]) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    if values.shape != expected:
        try:
            values = values.reshape(expected)
        except ValueError:
            raise ParameterError(
                f"profile.{name} returned shape {values.shape}: expected one value per "
                f"position, shape {expected}"
            ) from None
    if not np.all(np.isfinite(values)):
        raise ParameterError(f"profile.{name} returned non-finite values: expected finite")
    return values


def simulate(vehicle: Vehicle | VehicleModel, profile: TrackProfileLike, speed_m_s: float, *,
             duration_s: float, fs_hz: float = 200.0, x_m: Sequence[float] = (),
             start_position_m: float = 0.0, run_in_s: float | None = None,
             progress: bool = False) -> SimulationResult:
    """Simulate the carbody response over ``profile`` at constant speed (eqs 17–22 of [1]).

    The carbody centre is at track position s0 + V·t; axle j sees η(s0 + V·t + d_j) and
    η̇_j = V·dη/ds there (d_j from :func:`railride.frequency.geometric_filter.axle_positions`,
    exact).
    Samples t_k = k/fs, k = 0..round(duration·fs) − 1, preceded by a run-in on the same
    grid that starts from the static equilibrium (see the module notes).

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.
    profile : TrackProfileLike
        Any object with ``elevation(s)`` [m] and ``slope(s)`` [-] at float positions s [m];
        an attribute ``wavelength_band_m`` (λ_min, λ_max) [m], if present, is checked
        against the sampling rate.
    speed_m_s : float
        Vehicle speed V [m/s].
    duration_s : float
        Duration of the output record [s].
    fs_hz : float, optional
        Sampling rate of the output and of the input samples [Hz].
    x_m : sequence of float, optional
        Extra output abscissae from the rear end, 0 ≤ x ≤ L [m].
    start_position_m : float, optional
        Track position s0 of the carbody centre at t = 0 [m].
    run_in_s : float, optional
        Run-in before t = 0 [s]; default :func:`default_run_in`. 0 starts at t = 0 from
        the static equilibrium.
    progress : bool, optional
        Show a tqdm progress bar over the chunks (quiet when not on a terminal).

    Returns
    -------
    SimulationResult
        Outputs at the centre, above bogies 1 and 2, then at ``x_m``.

    Raises
    ------
    ParameterError
        Invalid speed, duration, sampling rate, abscissae, run-in or profile, or a profile
        band whose highest frequency V/λ_min reaches fs/2.
    """
    model = _as_model(vehicle)
    speed = _scalar_speed(speed_m_s)
    duration = _positive_finite("duration_s", duration_s, "s")
    fs = _positive_finite("fs_hz", fs_hz, "Hz")
    n_out = int(round(duration * fs))
    if n_out < 2:
        raise ParameterError(
            f"duration_s = {duration_s!r} at fs_hz = {fs_hz!r}: expected at least 2 samples"
        )
    s0 = float(start_position_m)
    if not math.isfinite(s0):
        raise ParameterError(
            f"start_position_m = {describe(start_position_m)}: expected a finite position [m]"
        )
    if run_in_s is None:
        run_in = default_run_in(model)
    else:
        run_in = float(run_in_s)
        if not math.isfinite(run_in) or run_in < 0:
            raise ParameterError(
                f"run_in_s = {describe(run_in_s)}: expected a finite duration >= 0 [s]"
            )
    if not (callable(getattr(profile, "elevation", None))
            and callable(getattr(profile, "slope", None))):
        raise ParameterError(
            f"profile = {describe(profile)}: expected an object with elevation(position_m) "
            "and slope(position_m) methods"
        )
    _check_band(profile, speed, fs)
    x_out = _output_abscissae(model, x_m)
    n_run = int(math.ceil(run_in * fs - 1e-9))
    d = axle_positions(model.vehicle.carbody.bogie_semi_spacing,
                       model.vehicle.bogie.semi_wheelbase)

    def inputs(k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        t = (np.arange(k0, k1) - n_run) / fs
        s = s0 + speed * t[None, :] + d[:, None]  # exact delays, eq 23
        shape = s.shape
        eta = _check_profile_values("elevation", profile.elevation(s.ravel()), (s.size,))
        slope = _check_profile_values("slope", profile.slope(s.ravel()), (s.size,))
        return eta.reshape(shape), speed * slope.reshape(shape)

    axle, disp, acc = _integrate(model, fs, n_run + n_out, n_run, inputs, x_out, progress)
    return SimulationResult(time_s=np.arange(n_out) / fs, speed_m_s=speed,
                            axle_irregularity_m=axle, x_m=x_out, displacement_m=disp,
                            acceleration_m_s2=acc, run_in_s=n_run / fs)


def _check_band(profile: object, speed: float, fs: float) -> None:
    band = getattr(profile, "wavelength_band_m", None)
    if band is None:
        return
    lmin = float(np.min(band))
    f_top = speed / lmin
    if f_top >= fs / 2:
        raise ParameterError(
            f"fs_hz = {fs!r}: the profile's shortest wavelength {lmin!r} m at {speed!r} m/s "
            f"is {f_top:.4g} Hz, not resolved below the Nyquist frequency {fs / 2:.4g} Hz; "
            f"expected fs_hz > {2 * f_top:.4g} Hz"
        )


def simulate_axle_inputs(vehicle: Vehicle | VehicleModel, speed_m_s: float, time_s: ArrayLike,
                         eta: ArrayLike, eta_dot: ArrayLike,
                         x_m: Sequence[float] = ()) -> SimulationResult:
    """Simulate the carbody response to given axle irregularities (eqs 17–22 of [1]).

    Starts from the static equilibrium under the first sample (no run-in). Between
    samples the input is the cubic Hermite interpolant of ``eta`` and ``eta_dot``, so
    ``eta_dot`` must be the time derivative of ``eta``.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.
    speed_m_s : float
        Vehicle speed V, recorded in the result [m/s].
    time_s : array_like
        Uniformly spaced, increasing sample times, shape (nt,), nt ≥ 2 [s].
    eta : array_like
        Irregularity under axles 1..4 (axle 1 leading), shape (4, nt) [m].
    eta_dot : array_like
        Its time derivative, shape (4, nt) [m/s].
    x_m : sequence of float, optional
        Extra output abscissae from the rear end, 0 ≤ x ≤ L [m].

    Returns
    -------
    SimulationResult
        Outputs at the centre, above bogies 1 and 2, then at ``x_m``.
    """
    model = _as_model(vehicle)
    speed = _scalar_speed(speed_m_s)
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise ParameterError(
            f"time_s: expected a finite 1-D array of at least 2 times [s], got shape {t.shape}"
        )
    step = (t[-1] - t[0]) / (t.size - 1)
    if step <= 0 or np.max(np.abs(np.diff(t) - step)) > 1e-6 * step:
        raise ParameterError("time_s: expected increasing, uniformly spaced sample times [s]")
    arrays = []
    for name, value, unit in (("eta", eta, "m"), ("eta_dot", eta_dot, "m/s")):
        arr = np.asarray(value, dtype=float)
        if arr.shape != (4, t.size):
            raise ParameterError(
                f"{name}: expected shape (4, {t.size}) (axles 1..4 by time) [{unit}], "
                f"got {arr.shape}"
            )
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name}: expected finite values [{unit}]")
        arrays.append(arr)
    x_out = _output_abscissae(model, x_m)

    def inputs(k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return arrays[0][:, k0:k1], arrays[1][:, k0:k1]

    axle, disp, acc = _integrate(model, 1.0 / step, t.size, 0, inputs, x_out, False)
    return SimulationResult(time_s=t, speed_m_s=speed, axle_irregularity_m=axle, x_m=x_out,
                            displacement_m=disp, acceleration_m_s2=acc, run_in_s=0.0)
