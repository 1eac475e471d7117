"""Time-domain simulation of the vehicle running at constant speed over a track profile.

The independent symmetric and antisymmetric systems of eqs 21–22 of Dumitriu [1] (4-DOF
each in [1]; the sizes are read from the matrices),

    M± p̈± + C± ṗ± + K± p± = P η̇± + R η±,

with the matrices of :func:`railride.model.assembly.assemble_model` (the same as the
frequency-domain path), driven by the irregularity and its rate at the four axles at their
exact positions (eq 23), combined by eqs 17-18 with the factor 1/4 of eqs 30-31
(docs/slips.md, slip 1). Each modal coordinate of the state space is integrated exactly
for a piecewise-cubic Hermite input (an exponential integrator [2]); the acceleration comes
from the equations of motion, not from differences. :func:`simulate` runs in from static
equilibrium over :func:`default_run_in` and refuses a profile whose declared band reaches
fs/2; :func:`simulate_axle_inputs` takes the axle inputs directly.

Over a profile with ``elevation_and_slope_on_grid`` (a
:class:`railride.track.profile.TrackProfile`) the inputs of the whole run, every axle at
b_j + n·V/fs, come from one call (a chirp z-transform, exact phases); any other profile is
evaluated chunk by chunk at the float64 positions.

Each system is integrated by :mod:`railride.timedomain.integrator`; the sizes
(coordinates per system, inputs) are read from the model's matrices, and which coordinates
move the carbody, and how, from their names (:func:`carbody_participation`).

Any other vehicle (imported or more modes, equipment, dampers in series with a stiffness:
``model.route`` is not "decoupled") is integrated as one first-order system with an
internal state per series damper, driven by the four axle inputs directly
(:mod:`railride.timedomain.general`); on the paper's vehicle the two paths agree to
round-off (tests/timedomain/test_general_simulate.py).

The state space, the discretisation, the band limit and the start-up are derived in
docs/theory.md ("Time-domain simulation"); the error model (2πf/fs)⁴/720 and its
measurement against the frequency domain in docs/accuracy.md, section 3.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] M. Hochbruck and A. Ostermann, "Exponential integrators," Acta Numerica, vol. 19,
   pp. 209-286, 2010.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from railride import validation as check
from railride.errors import AccuracyWarning, ParameterError
from railride.frequency.geometric_filter import (
    ANTISYMMETRIC_MODE_SIGNS,
    SYMMETRIC_MODE_SIGNS,
    axle_positions,
)
from railride.model import beam
from railride.model.assembly import Subsystem, VehicleModel, assemble_model
from railride.model.vehicle import Vehicle
from railride.progress import progress_bar
from railride.timedomain import integrator
from railride.timedomain.general import general_channel, general_system
from railride.timedomain.integrator import ModalRecursion, discretise
from railride.timedomain.result import SimulationResult
from railride.track.profile import TrackProfileLike

__all__ = [
    "CHUNK_SAMPLES",
    "MAX_DEFAULT_RUN_IN_S",
    "MAX_SAMPLES",
    "RUN_IN_DECAY",
    "SimulationResult",
    "check_samples",
    "TrackProfileLike",
    "carbody_participation",
    "default_run_in",
    "simulate",
    "simulate_axle_inputs",
    "slowest_decay_time",
]

RUN_IN_DECAY = 1e-8
"""Factor by which the slowest mode's start-up transient decays over the default run-in [-]."""

MAX_SAMPLES = 4_000_000
"""Most time steps (run-in included) one run may take [-]: about 2 GB of memory at
~500 bytes a step (5.5 h at 200 Hz). Longer records: several runs with different seeds."""

MAX_DEFAULT_RUN_IN_S = 600.0
"""Cap of the default run-in, reached only by (nearly) undamped modes [s]."""

CHUNK_SAMPLES = 32768
"""Samples per chunk: bounds the memory of the track evaluation and the state history."""


def slowest_decay_time(vehicle: Vehicle | VehicleModel) -> float:
    """Decay time 1/σ_min of the least-damped mode of either system (or the general one) [s].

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
    if model.route != "decoupled":
        return integrator.slowest_decay_time(general_system(model))
    return max(integrator.slowest_decay_time(system) for system in _subsystems(model))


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
    raise check.error("vehicle", vehicle, "a railride Vehicle or VehicleModel")


def _run_in(model: VehicleModel, run_in_s: float | None) -> float:
    """The run-in [s]: ``run_in_s`` checked, or :func:`default_run_in` if None."""
    if run_in_s is None:
        return default_run_in(model)
    return check.non_negative_finite("run_in_s", run_in_s, "s")


def _record_samples(duration: float, fs: float) -> int:
    """The number of output samples, round(duration fs), checked to be at least 2."""
    n_out = int(round(duration * fs))
    if n_out < 2:
        raise check.error("duration_s", duration, f"at least 2 samples at fs_hz = {fs:g} Hz",
                          unit="s")
    return n_out


def _output_abscissae(model: VehicleModel, x_m: Sequence[float]) -> np.ndarray:
    length = model.vehicle.carbody.length
    try:
        extra = np.asarray(x_m, dtype=float).ravel()
    except (TypeError, ValueError):
        raise check.error("x_m", x_m, "a sequence of abscissae in m") from None
    bad = ~np.isfinite(extra) | (extra < 0) | (extra > length)
    if np.any(bad):
        raise check.error("x_m", extra[bad][0].item(), "abscissae between 0 (rear end) and "
                          f"the carbody length {length} m", unit="m")
    l1, l2 = model.bogie_abscissae
    return np.concatenate([[length / 2, l1, l2], extra])


_AXLE_TO_INPUT = {"symmetric": SYMMETRIC_MODE_SIGNS / 4.0,
                  "antisymmetric": ANTISYMMETRIC_MODE_SIGNS / 4.0}
"""η± = (this matrix) · [η1, η2, η3, η4] per system: eqs 17–18 with the factor 1/4 of
eqs 30–31 (DESIGN.md, slip 1)."""

_BOUNCE = re.compile(r"\bzc\b")
_PITCH = re.compile(r"\bθc\b")
_BENDING = re.compile(r"\bT(\d+)\b")


def _subsystems(model: VehicleModel) -> tuple[Subsystem, ...]:
    """The independent systems of the model (eqs 21–22)."""
    return model.decoupled()


def carbody_participation(model: VehicleModel, system: Subsystem,
                          x_m: np.ndarray) -> tuple[tuple[int, ...], np.ndarray]:
    """Which coordinates of ``system`` move the carbody, and by how much at ``x_m``.

    w(x) = zc + (x − L/2)·θc + Σₙ Xₙ(x)·Tₙ (eq 46 of [1]); a coordinate is recognised by
    the symbol in its name (:data:`railride.model.assembly.SYMMETRIC_COORDINATES`): ``zc``
    (factor 1), ``θc`` (factor x − L/2), ``T<n>`` (factor Xₙ(x), eq 2); the bogie
    coordinates (names starting with "bogie") do not move the carbody.

    Parameters
    ----------
    model : VehicleModel
        The assembled model (carbody length L).
    system : Subsystem
        One of its systems.
    x_m : numpy.ndarray
        Abscissae from the rear end, shape (npts,) [m].

    Returns
    -------
    tuple
        The indices of the carbody coordinates, and the matrix of their factors, shape
        (npts, k), such that w(x) = factors @ p[indices] [m per unit coordinate].

    Raises
    ------
    ValueError
        If a coordinate name is neither a carbody nor a bogie coordinate.
    """
    length = model.vehicle.carbody.length
    indices, factors = [], []
    for i, name in enumerate(system.coordinates):
        bending = _BENDING.search(name)
        if _BOUNCE.search(name):
            factor = np.ones_like(x_m)
        elif _PITCH.search(name):
            factor = x_m - length / 2
        elif bending:
            factor = beam.mode_shape(int(bending.group(1)), x_m, length)
        elif name.startswith("bogie"):
            continue
        else:
            raise ValueError(f"coordinate {name!r} of the {system.symmetry} system: "
                             "expected a carbody (zc, θc, T<n>) or a bogie coordinate")
        indices.append(i)
        factors.append(factor)
    return tuple(indices), np.stack(factors, axis=1)


InputFunction = Callable[[int, int], tuple[np.ndarray, np.ndarray]]

Channel = tuple[ModalRecursion, np.ndarray, np.ndarray, int]
"""One integrated system: its recursion, axle-to-input matrix, carbody shapes, outputs.

The recursion built by :func:`_channels` returns the carbody displacement and acceleration
at the output points directly (the shapes applied to its output matrices)."""


def _at_points(recursion: ModalRecursion, shape: np.ndarray) -> ModalRecursion:
    """The recursion whose outputs are w and ẅ at the points (eq 46), shape (2·npts, m)."""
    k = shape.shape[1]
    both = np.zeros((2 * shape.shape[0], 2 * k))
    both[:shape.shape[0], :k] = shape
    both[shape.shape[0]:, k:] = shape
    return ModalRecursion(recursion.disc, output_matrix=both)


def _channels(model: VehicleModel, fs_hz: float, x_out: np.ndarray) -> list[Channel]:
    """The systems to integrate: the ± systems (paper's route) or the general system."""
    if model.route != "decoupled":
        return [general_channel(model, fs_hz, x_out)]
    channels = []
    for system in _subsystems(model):
        carbody, shape = carbody_participation(model, system, x_out)
        signs = _AXLE_TO_INPUT[system.symmetry]
        if signs.shape[0] != system.input_stiffness.shape[1]:
            raise ValueError(f"the {system.symmetry} system has "
                             f"{system.input_stiffness.shape[1]} inputs; expected "
                             f"{signs.shape[0]} (eqs 17-18)")
        disc = discretise(system, fs_hz, outputs=carbody, name=system.symmetry)
        channels.append((ModalRecursion(disc), signs, shape, len(carbody)))
    return channels


def _integrate(model: VehicleModel, fs_hz: float, n_total: int, n_skip: int,
               inputs: InputFunction, x_out: np.ndarray,
               progress: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run every system over samples 0..n_total−1; keep samples n_skip.. of the outputs.

    ``inputs(k0, k1)`` gives the axle irregularities and their rates at samples k0..k1−1,
    shape (n_axles, k1 − k0). Returns the axle irregularity (n_axles, n), displacement and
    acceleration (npts, n).
    """
    n_keep = n_total - n_skip
    channels = [(_at_points(recursion, shape), signs, shape, k)
                for recursion, signs, shape, k in _channels(model, fs_hz, x_out)]
    n_axles = SYMMETRIC_MODE_SIGNS.shape[1]
    axle = np.empty((n_axles, n_keep))
    disp = np.zeros((x_out.size, n_keep))
    acc = np.zeros((x_out.size, n_keep))
    chunk = CHUNK_SAMPLES
    with progress_bar(n_total, progress, unit="sample", desc="simulate") as bar:
        for k0 in range(0, n_total, chunk):
            k1 = min(k0 + chunk, n_total)
            eta, eta_dot = inputs(k0, k1)
            lo, hi = max(k0, n_skip) - n_skip, k1 - n_skip
            sel = slice(max(n_skip - k0, 0), k1 - k0)
            if hi > lo:
                axle[:, lo:hi] = eta[:, sel]
            for y in _advance_channels(channels, eta, eta_dot, sel):  # w, then ẅ, at the points
                if hi > lo:
                    disp[:, lo:hi] += y[:x_out.size]
                    acc[:, lo:hi] += y[x_out.size:]
            bar.update(k1 - k0)
    return axle, disp, acc


def _advance_channels(channels: list[Channel], eta: np.ndarray, eta_dot: np.ndarray,
                      sel: slice) -> list[np.ndarray]:
    """Advance every system over one chunk; the outputs in the systems' order.

    One thread: a helper thread for the second ± system was measured slower (the
    recursion's steps are small, and the GIL changes hands at each).
    """
    outputs = []
    for recursion, signs, _, _ in channels:
        u, ud = signs @ eta, signs @ eta_dot  # η± of eqs 17-18 with 1/4 (slip 1)
        outputs.append(recursion.advance(u, ud, sel))
    return outputs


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


def check_samples(duration_s: float, run_in_s: float, fs_hz: float) -> None:
    """Refuse a run of more than :data:`MAX_SAMPLES` steps before any memory is taken.

    Parameters
    ----------
    duration_s : float
        Record length [s].
    run_in_s : float
        Run-in before the record [s].
    fs_hz : float
        Sampling rate [Hz].
    """
    steps = (run_in_s + duration_s) * fs_hz
    if steps > MAX_SAMPLES:
        longest_s = MAX_SAMPLES / fs_hz - run_in_s
        advice = (f"split the record into runs of at most {longest_s:.6g} s with different "
                  "seeds, or lower fs_hz" if longest_s > 0 else  # the run-in alone is too long
                  f"the run-in alone is too long: lower fs_hz below "
                  f"{MAX_SAMPLES / run_in_s:.6g} Hz")
        raise ParameterError(
            f"duration_s = {duration_s!r} s: expected (run-in {run_in_s:.4g} s + duration) x "
            f"{fs_hz:g} Hz <= {MAX_SAMPLES} samples; it gives {steps:.4g} (memory about "
            f"{steps * 500 / 1e9:.3g} GB); {advice}")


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
        Vehicle speed V [m s⁻¹].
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
    speed = check.speed_m_s("speed_m_s", speed_m_s)
    duration = check.positive_finite("duration_s", duration_s, "s")
    fs = check.positive_finite("fs_hz", fs_hz, "Hz")
    n_out = _record_samples(duration, fs)
    s0 = check.finite("start_position_m", start_position_m, "m")
    run_in = _run_in(model, run_in_s)
    check_samples(duration, run_in, fs)
    if not (callable(getattr(profile, "elevation", None))
            and callable(getattr(profile, "slope", None))):
        raise check.error("profile", profile, "an object with elevation(position_m) and "
                          "slope(position_m) methods")
    _check_band(profile, speed, fs)
    x_out = _output_abscissae(model, x_m)
    return _run(model, profile, speed, n_out, fs, x_out, s0, run_in, progress)


def _run(model: VehicleModel, profile: TrackProfileLike, speed: float, n_out: int, fs: float,
         x_out: np.ndarray, s0: float, run_in: float, progress: bool) -> SimulationResult:
    """Run :func:`simulate` on arguments its callers have checked.

    Speed [m s⁻¹], sampling rate [Hz], start position s0 [m] and run-in [s] are trusted.
    """
    n_run = int(math.ceil(run_in * fs - 1e-9))
    d = axle_positions(model.vehicle.carbody.bogie_semi_spacing,
                       model.vehicle.bogie.semi_wheelbase)

    # A TrackProfile evaluates both at once, at about the cost of one; on the run's grid
    # of positions (every axle at b_j + n V/fs) all samples at once, by a chirp z-transform
    on_grid = getattr(profile, "elevation_and_slope_on_grid", None)
    if callable(on_grid):
        n_total = n_run + n_out
        starts = s0 - speed * (n_run / fs) + d
        eta_raw, slope_raw = on_grid(starts, speed / fs, n_total)
        eta_all = _check_profile_values("elevation", eta_raw, (d.size, n_total))
        rate_all = _check_profile_values("slope", slope_raw, (d.size, n_total))
        rate_all *= speed

        def grid_inputs(k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
            return eta_all[:, k0:k1], rate_all[:, k0:k1]

        axle, disp, acc = _integrate(model, fs, n_total, n_run, grid_inputs, x_out, progress)
        return SimulationResult(time_s=np.arange(n_out) / fs, speed_m_s=speed,
                                axle_irregularity_m=axle, x_m=x_out, displacement_m=disp,
                                acceleration_m_s2=acc, run_in_s=n_run / fs, profile=profile)
    both = getattr(profile, "elevation_and_slope", None)

    def inputs(k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        t = (np.arange(k0, k1) - n_run) / fs
        s = s0 + speed * t[None, :] + d[:, None]  # exact delays, eq 23
        shape = s.shape
        if callable(both):
            eta_raw, slope_raw = both(s.ravel())
        else:
            eta_raw, slope_raw = profile.elevation(s.ravel()), profile.slope(s.ravel())
        eta = _check_profile_values("elevation", eta_raw, (s.size,))
        slope = _check_profile_values("slope", slope_raw, (s.size,))
        return eta.reshape(shape), speed * slope.reshape(shape)

    axle, disp, acc = _integrate(model, fs, n_run + n_out, n_run, inputs, x_out, progress)
    return SimulationResult(time_s=np.arange(n_out) / fs, speed_m_s=speed,
                            axle_irregularity_m=axle, x_m=x_out, displacement_m=disp,
                            acceleration_m_s2=acc, run_in_s=n_run / fs, profile=profile)


def _check_band(profile: object, speed: float, fs: float) -> None:
    band = getattr(profile, "wavelength_band_m", None)
    if band is not None:
        _check_band_values(band, speed, fs)


def _check_band_values(band: ArrayLike, speed: float, fs: float) -> None:
    lmin = float(np.min(band))
    f_top = speed / lmin
    if f_top >= fs / 2:
        raise check.error("fs_hz", fs, f"a rate above {2 * f_top:.4g} Hz", unit="Hz",
                          hint=f"the profile's shortest wavelength {lmin!r} m at {speed!r} m/s "
                          f"is {f_top:.4g} Hz, not resolved below the Nyquist frequency "
                          f"{fs / 2:.4g} Hz")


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
        Vehicle speed V, recorded in the result [m s⁻¹].
    time_s : array_like
        Uniformly spaced, increasing sample times, shape (nt,), nt ≥ 2 [s].
    eta : array_like
        Irregularity under axles 1..4 (axle 1 leading), shape (4, nt) [m].
    eta_dot : array_like
        Its time derivative, shape (4, nt) [m s⁻¹].
    x_m : sequence of float, optional
        Extra output abscissae from the rear end, 0 ≤ x ≤ L [m].

    Returns
    -------
    SimulationResult
        Outputs at the centre, above bogies 1 and 2, then at ``x_m``.
    """
    model = _as_model(vehicle)
    speed = check.speed_m_s("speed_m_s", speed_m_s)
    t = check.finite_array("time_s", time_s, "s", ndim=1, min_size=2, what="times")
    step = (t[-1] - t[0]) / (t.size - 1)
    if step <= 0 or np.max(np.abs(np.diff(t) - step)) > 1e-6 * step:
        raise check.error("time_s", time_s, "increasing, uniformly spaced sample times in s")
    arrays = []
    for name, value, unit in (("eta", eta, "m"), ("eta_dot", eta_dot, "m/s")):
        arr = check.number_array(name, value, unit, allow_infinite=True)
        if arr.shape != (4, t.size):
            raise check.error(name, value, f"an array of shape (4, {t.size}) (axles 1..4 by "
                              f"time) in {check.unit_label(unit)}", hint=f"got shape {arr.shape}")
        arrays.append(check.finite_array(name, arr, unit))
    x_out = _output_abscissae(model, x_m)

    def inputs(k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return arrays[0][:, k0:k1], arrays[1][:, k0:k1]

    axle, disp, acc = _integrate(model, 1.0 / step, t.size, 0, inputs, x_out, False)
    return SimulationResult(time_s=t, speed_m_s=speed, axle_irregularity_m=axle, x_m=x_out,
                            displacement_m=disp, acceleration_m_s2=acc, run_in_s=0.0)
