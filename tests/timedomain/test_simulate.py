"""Tests of railride.timedomain.simulate: time domain against independent references.

References used here:
- the frequency-domain response functions of railride.frequency.response (eqs 40-47, 51), a
  different method (complex solve per frequency) on the same matrices;
- closed forms: a harmonic or linear profile evaluated analytically at the axles, the
  static and rigid-ramp steady states;
- scipy.integrate.solve_ivp (DOP853, tight tolerances) on the second-order equations
  M p'' + C p' + K p = P eta_dot + R eta written out here, with the input evaluated
  continuously (no sampling, no interpolation, no change of state variables).

Error model stated in railride.timedomain.simulate and checked here: an input component at f has a
relative response error (2 pi f / fs)^4 / 720 (cubic-Hermite input, exact integration).
"""

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from railride.errors import ParameterError
from railride.frequency.geometric_filter import axle_positions
from railride.frequency.response import partial_response
from railride.model import beam
from railride.model.assembly import assemble_model
from railride.model.modal import modal_analysis
from railride.model.vehicle import preset
from railride.timedomain import simulate as sim
from railride.timedomain.simulate import default_run_in, simulate, simulate_axle_inputs

START_M = 7.0


class HarmonicProfile:
    """eta(s) = a cos(Omega s + phi), analytic at any position."""

    def __init__(self, amplitude_m, wavenumber_rad_m, phase_rad=0.3):
        self.a, self.k, self.phi = amplitude_m, wavenumber_rad_m, phase_rad

    def elevation(self, s):
        return self.a * np.cos(self.k * np.asarray(s) + self.phi)

    def slope(self, s):
        return -self.a * self.k * np.sin(self.k * np.asarray(s) + self.phi)


class RampProfile:
    """eta(s) = c0 + c1 s."""

    def __init__(self, c0, c1):
        self.c0, self.c1 = c0, c1

    def elevation(self, s):
        return self.c0 + self.c1 * np.asarray(s, dtype=float)

    def slope(self, s):
        return np.full(np.shape(s), self.c1)


class RandomProfile(HarmonicProfile):
    """Sum of seeded random cosines, wavelengths such that V/lambda <= f_max."""

    def __init__(self, seed, speed_m_s, f_max_hz, n=12):
        rng = np.random.default_rng(seed)
        self.a = rng.uniform(0.2e-3, 1e-3, n)
        self.k = 2 * np.pi * rng.uniform(0.3, f_max_hz, n) / speed_m_s
        self.phi = rng.uniform(0, 2 * np.pi, n)

    def elevation(self, s):
        return np.cos(np.multiply.outer(s, self.k) + self.phi) @ self.a

    def slope(self, s):
        return -np.sin(np.multiply.outer(s, self.k) + self.phi) @ (self.a * self.k)


def hermite_error(frequency_hz, fs_hz):
    """Predicted relative error of a harmonic input's response (docs/accuracy.md, section 3)."""
    return (2 * np.pi * frequency_hz / fs_hz) ** 4 / 720


@pytest.fixture(scope="module")
def model():
    return assemble_model(preset())


def complex_amplitude(time_s, signal, frequency_hz):
    """Least-squares c with signal ~ Re(c exp(i w t)), rows of signal fitted separately."""
    w = 2 * np.pi * frequency_hz
    basis = np.stack([np.cos(w * time_s), np.sin(w * time_s)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, np.atleast_2d(signal).T, rcond=None)
    return coef[0] - 1j * coef[1]


def harmonic_error(model, frequency_hz, speed_m_s, fs_hz, x_extra=(3.0, 20.0)):
    """Simulated vs frequency-domain complex amplitudes (displacement, acceleration)."""
    wavenumber = 2 * np.pi * frequency_hz / speed_m_s
    amplitude, phase = 1e-3, 0.3
    profile = HarmonicProfile(amplitude, wavenumber, phase)
    periods = math.ceil(5.0 * frequency_hz)  # whole periods, at least 5 s
    res = simulate(model, profile, speed_m_s, duration_s=periods / frequency_hz, fs_hz=fs_hz,
                   x_m=x_extra, start_position_m=START_M)
    # irregularity under the centre at t = 0 is a cos(Omega s0 + phi): the phase reference
    h = partial_response(model, [frequency_hz]).carbody(speed_m_s).at(res.x_m)[:, 0]
    expected = amplitude * np.exp(1j * (wavenumber * START_M + phase)) * h
    omega2 = (2 * np.pi * frequency_hz) ** 2
    return (res, complex_amplitude(res.time_s, res.displacement_m, frequency_hz), expected,
            complex_amplitude(res.time_s, res.acceleration_m_s2, frequency_hz),
            -omega2 * expected)


@pytest.mark.parametrize("speed_m_s", [30.0, 200 / 3.6])
@pytest.mark.parametrize("frequency_hz", [0.8, 1.2, 6.0, 10.0])
def test_harmonic_matches_frequency_domain(model, frequency_hz, speed_m_s):
    res, disp, disp_ref, acc, acc_ref = harmonic_error(model, frequency_hz, speed_m_s, 200.0)
    assert_allclose(res.x_m[:3], [13.2, 13.2 + 9.5, 13.2 - 9.5])
    # Tolerance: twice the predicted interpolation error (1.35e-5 at 10 Hz, 1.8e-6 at 6 Hz)
    # plus 2e-8 for the start-up transient left after the default run-in (decay 1e-8) and
    # the least-squares fit. Complex comparison: amplitude and phase at once.
    rtol = 2 * hermite_error(frequency_hz, 200.0) + 2e-8
    assert_allclose(disp, disp_ref, rtol=rtol)
    assert_allclose(acc, acc_ref, rtol=rtol)


def test_discretisation_is_fourth_order(model):
    """Halving the step divides the error by 16, and it follows (2 pi f/fs)^4/720."""
    errors = []
    for fs in (100.0, 200.0):
        _, disp, disp_ref, _, _ = harmonic_error(model, 10.0, 40.0, fs, x_extra=())
        errors.append(np.max(np.abs(disp - disp_ref) / np.abs(disp_ref)))
    order = math.log2(errors[0] / errors[1])
    assert_allclose(order, 4.0, atol=0.1)  # leading-order term dominates at fh <= 0.1
    # the error model, to 10 % (higher-order terms are ~(2 pi f h)^2/12 of it)
    assert_allclose(errors[1], hermite_error(10.0, 200.0), rtol=0.1)


def test_axle_inputs_are_exact_delays(model):
    speed, fs, wavenumber = 33.3, 200.0, 2 * np.pi / 7.3  # delays: non-integer samples
    profile = HarmonicProfile(2e-3, wavenumber, 0.1)
    res = simulate(model, profile, speed, duration_s=2.0, fs_hz=fs, start_position_m=START_M,
                   run_in_s=1.0)
    d = axle_positions(9.5, 1.28)
    positions = START_M + speed * res.time_s[None, :] + d[:, None]
    expected = 2e-3 * np.cos(wavenumber * positions + 0.1)
    # round-off only: cos of arguments ~ 100 rad, error ~ 1e-14 relative to the amplitude
    assert_allclose(res.axle_irregularity_m, expected, rtol=0, atol=2e-3 * 1e-12)
    # the same with the delays rounded to whole samples would be visibly different
    rounded = START_M + speed * (res.time_s[None, :] + np.round(d * fs / speed)[:, None] / fs)
    assert np.max(np.abs(2e-3 * np.cos(wavenumber * rounded + 0.1) - expected)) > 1e-5
    # the axle delays reach the carbody: simulate_axle_inputs on the analytic inputs agrees
    rate = -2e-3 * wavenumber * speed * np.sin(wavenumber * positions + 0.1)
    direct = simulate_axle_inputs(model, speed, res.time_s, expected, rate)
    assert_allclose(direct.axle_irregularity_m, expected, rtol=1e-15)


def test_static_irregularity(model):
    res = simulate(model, RampProfile(0.012, 0.0), 40.0, duration_s=3.0, x_m=[0.0, 26.4])
    assert_allclose(res.displacement_m, 0.012, rtol=1e-12)  # round-off of K^-1 R
    # zero to round-off: forces ~1e4 N from 0.012 m x 1e6 N/m, eps*1e4/3200 kg ~ 1e-15
    assert_allclose(res.acceleration_m_s2, 0.0, atol=1e-10)
    direct = simulate_axle_inputs(model, 40.0, np.arange(100) / 200.0, np.full((4, 100), -0.5),
                                  np.zeros((4, 100)))
    assert_allclose(direct.displacement_m, -0.5, rtol=1e-12)
    assert_allclose(direct.acceleration_m_s2, 0.0, atol=1e-9)


def test_ramp_reaches_its_closed_form_steady_state(model):
    """eta = c0 + c1 s: after run-in p(t) = p0 + p1 t with K p1 = R b, K p0 + C p1 = P b + R a.

    (eta+- = a + b t per system.) Tests the exact delays and the (x - L/2) sign of the pitch
    term (DESIGN.md slip 2). The car does not pitch by the full slope c1: without a
    longitudinal degree of freedom the links (kxc hc^2 in K-) resist a rigid pitch. The
    centre, where pitch does not enter, does follow the track: w(L/2) = eta(s0 + V t).
    """
    c0, c1, speed = 0.002, 1e-3, 25.0
    res = simulate(model, RampProfile(c0, c1), speed, duration_s=2.0, x_m=[0.0, 5.0, 26.4],
                   start_position_m=START_M)
    d = axle_positions(9.5, 1.28)
    signs = {"symmetric": np.array([[1, 1, 1, 1], [1, -1, -1, 1]]) / 4,
             "antisymmetric": np.array([[1, 1, -1, -1], [1, -1, 1, -1]]) / 4}
    coords = {}
    for system in (model.symmetric, model.antisymmetric):
        alpha = signs[system.symmetry] @ (c0 + c1 * (START_M + d))
        beta = signs[system.symmetry] @ np.full(4, c1 * speed)
        p1 = np.linalg.solve(system.stiffness, system.input_stiffness @ beta)
        p0 = np.linalg.solve(system.stiffness, system.input_damping @ beta
                             + system.input_stiffness @ alpha - system.damping @ p1)
        coords[system.symmetry] = p0[:2, None] + p1[:2, None] * res.time_s
    (zc, t2), (th, t3) = coords["symmetric"], coords["antisymmetric"]
    x2, x3 = model.mode_shapes(res.x_m)
    expected = zc + np.outer(res.x_m - 13.2, th) + np.outer(x2, t2) + np.outer(x3, t3)
    # transient from the static start: offset ~ c1 V tau ~ 0.04 m times the decay 1e-8
    # -> ~ 4e-10 m; round-off of positions ~ 1e-16 * 60 m
    assert_allclose(res.displacement_m, expected, rtol=0, atol=2e-9)
    assert_allclose(res.centre_displacement, c0 + c1 * (START_M + speed * res.time_s),
                    rtol=0, atol=2e-9)
    assert_allclose(res.acceleration_m_s2, 0.0, atol=1e-8)
    # and the pitch is visibly not the full slope (the check above can tell the two apart)
    assert np.all(np.abs(th - c1) > 1e-4)


def reference_solution(model, profile, speed, time_s, x_m):
    """solve_ivp on [p, p'] of both systems; input evaluated exactly inside the RHS."""
    d = axle_positions(9.5, 1.28)
    signs = {"symmetric": np.array([[1, 1, 1, 1], [1, -1, -1, 1]]) / 4,
             "antisymmetric": np.array([[1, 1, -1, -1], [1, -1, 1, -1]]) / 4}
    out = {}
    for system in (model.symmetric, model.antisymmetric):
        m_inv = np.linalg.inv(system.mass)
        sg = signs[system.symmetry]

        def inputs(t, sg=sg):
            s = speed * np.atleast_1d(t)[None, :] + d[:, None]
            return sg @ profile.elevation(s), sg @ (speed * profile.slope(s))

        def rhs(t, y, system=system, m_inv=m_inv, inputs=inputs):
            eta, eta_dot = inputs(t)
            p, v = y[:4], y[4:]
            force = (system.input_damping @ eta_dot[:, 0] + system.input_stiffness @ eta[:, 0]
                     - system.stiffness @ p - system.damping @ v)
            return np.concatenate([v, m_inv @ force])

        eta0, _ = inputs(0.0)
        y0 = np.concatenate([np.linalg.solve(system.stiffness,
                                             system.input_stiffness @ eta0[:, 0]), np.zeros(4)])
        sol = solve_ivp(rhs, (time_s[0], time_s[-1]), y0, method="DOP853", t_eval=time_s,
                        rtol=1e-12, atol=1e-15)
        assert sol.success
        eta, eta_dot = inputs(time_s)
        p, v = sol.y[:4], sol.y[4:]
        acc = m_inv @ (system.input_damping @ eta_dot + system.input_stiffness @ eta
                       - system.stiffness @ p - system.damping @ v)
        out[system.symmetry] = (p[:2], acc[:2])
    x2, x3 = model.mode_shapes(np.asarray(x_m))
    x_m = np.asarray(x_m)
    (zc, t2), (zc_a, t2_a) = out["symmetric"]
    (th, t3), (th_a, t3_a) = out["antisymmetric"]
    disp = zc + np.outer(x_m - 13.2, th) + np.outer(x2, t2) + np.outer(x3, t3)
    acc = zc_a + np.outer(x_m - 13.2, th_a) + np.outer(x2, t2_a) + np.outer(x3, t3_a)
    return disp, acc


@pytest.mark.parametrize("fs_hz", [200.0, 800.0])
def test_against_solve_ivp_random_input(model, fs_hz):
    speed, f_max, duration = 40.0, 10.0, 4.0
    profile = RandomProfile(seed=20240611, speed_m_s=speed, f_max_hz=f_max)
    time_s = np.arange(int(duration * fs_hz) + 1) / fs_hz
    d = axle_positions(9.5, 1.28)
    s = speed * time_s[None, :] + d[:, None]
    res = simulate_axle_inputs(model, speed, time_s, profile.elevation(s),
                               speed * profile.slope(s), x_m=[2.0])
    disp_ref, acc_ref = reference_solution(model, profile, speed, time_s, res.x_m)
    # Each component (f <= 10 Hz) carries a response error of at most hermite_error(10 Hz)
    # of its own amplitude, so the total is below hermite_error * (sum of the component
    # amplitudes), within a factor ~2 of the record's peak for 12 random-phase components
    # over 4 s. Measured: 0.1 (displacement) and 0.6 (acceleration) of the tolerance below
    # at both rates, i.e. the 16-fold drop from 200 to 800 Hz is seen against this
    # independent reference. Floor 1e-9 for solve_ivp itself (rtol 1e-12).
    tol = hermite_error(f_max, fs_hz) + 1e-9
    assert_allclose(res.displacement_m, disp_ref, rtol=0, atol=tol * np.max(np.abs(disp_ref)))
    assert_allclose(res.acceleration_m_s2, acc_ref, rtol=0, atol=tol * np.max(np.abs(acc_ref)))


def test_chunking_and_progress_do_not_change_results(model, monkeypatch):
    profile = RandomProfile(seed=7, speed_m_s=50.0, f_max_hz=20.0)
    ref = simulate(model, profile, 50.0, duration_s=3.0, run_in_s=0.5, x_m=[1.0])
    monkeypatch.setattr(sim, "CHUNK_SAMPLES", 97)
    chunked = simulate(model, profile, 50.0, duration_s=3.0, run_in_s=0.5, x_m=[1.0],
                       progress=True)
    # the same recursion restarted every 97 samples: round-off only
    assert_allclose(chunked.displacement_m, ref.displacement_m, rtol=1e-10, atol=1e-16)
    assert_allclose(chunked.acceleration_m_s2, ref.acceleration_m_s2, rtol=1e-10, atol=1e-14)
    assert_allclose(chunked.axle_irregularity_m, ref.axle_irregularity_m, rtol=0, atol=0)


def test_default_run_in_from_slowest_mode(model):
    # sigma = zeta * omega_n from the independent modal analysis (railride.model.modal)
    sigma = min(m.damping_ratio * 2 * np.pi * m.frequency_hz for m in modal_analysis(model))
    assert_allclose(default_run_in(model), math.log(1e8) / sigma, rtol=1e-9)
    res = simulate(model, RampProfile(0.0, 0.0), 30.0, duration_s=0.1)
    assert_allclose(res.run_in_s, math.ceil(default_run_in(model) * 200) / 200, rtol=1e-12)
    assert res.time_s[0] == 0.0 and res.time_s.size == 20


def test_result_properties(model):
    res = simulate(model, HarmonicProfile(1e-3, 0.5), 30.0, duration_s=1.0, run_in_s=0.2)
    assert res.displacement_m.shape == res.acceleration_m_s2.shape == (3, 200)
    assert res.axle_irregularity_m.shape == (4, 200)
    assert res.centre_acceleration is not None
    np.testing.assert_array_equal(res.bogie1_acceleration, res.acceleration_m_s2[1])
    np.testing.assert_array_equal(res.bogie2_acceleration, res.acceleration_m_s2[2])
    np.testing.assert_array_equal(res.centre_displacement, res.displacement_m[0])


def test_accepts_vehicle_and_model(model):
    prof = HarmonicProfile(1e-3, 0.5)
    a = simulate(preset(), prof, 30.0, duration_s=0.5, run_in_s=0.2)
    b = simulate(model, prof, 30.0, duration_s=0.5, run_in_s=0.2)
    np.testing.assert_array_equal(a.acceleration_m_s2, b.acceleration_m_s2)


class Banded(HarmonicProfile):
    wavelength_band_m = (1.0, 200.0)


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(speed_m_s=-1.0), r"speed_m_s = -1.0 m/s: expected a positive, finite speed"),
    (dict(speed_m_s=float("nan")), r"speed_m_s = nan m/s"),
    (dict(speed_m_s=[10.0, 20.0]), r"speed_m_s = \[10.0, 20.0\]: expected one speed"),
    (dict(duration_s=0.0), r"duration_s = 0.0 s: expected a positive, finite value in s"),
    (dict(duration_s="long"), r"duration_s = 'long': expected a positive, finite value in s"),
    (dict(fs_hz=float("inf")), r"fs_hz = inf Hz: expected a positive, finite value in Hz"),
    (dict(duration_s=0.004), r"expected at least 2 samples"),
    (dict(x_m=[30.0]), r"x_m = 30.0 m: expected abscissae between 0 .* 26.4 m"),
    (dict(x_m=[-0.1]), r"x_m = -0.1 m"),
    (dict(run_in_s=-1.0), r"run_in_s = -1.0 s: expected a non-negative, finite value in s"),
    (dict(start_position_m=float("inf")), r"start_position_m = inf"),
    (dict(profile=object()), r"profile = .*: expected an object with elevation"),
    (dict(vehicle="coach"), r"vehicle = 'coach': expected a railride Vehicle or VehicleModel"),
    (dict(profile=Banded(1e-3, 1.0), speed_m_s=60.0, fs_hz=100.0),
     r"fs_hz = 100.0 Hz: expected a rate above 120 Hz; .*shortest wavelength 1.0 m at 60.0 "
     r"m/s is 60 Hz, not resolved"),
])
def test_simulate_rejects_bad_input(model, kwargs, match):
    args = dict(vehicle=model, profile=HarmonicProfile(1e-3, 0.5), speed_m_s=30.0,
                duration_s=1.0, run_in_s=0.1)
    args.update(kwargs)
    with pytest.raises(ParameterError, match=match):
        simulate(args.pop("vehicle"), args.pop("profile"), args.pop("speed_m_s"), **args)


def test_banded_profile_within_nyquist_is_accepted(model):
    res = simulate(model, Banded(1e-3, 1.0), 55.0, duration_s=0.5, fs_hz=200.0, run_in_s=0.1)
    assert np.all(np.isfinite(res.acceleration_m_s2))


def test_bad_profile_output(model):
    class Broken(HarmonicProfile):
        def elevation(self, s):
            return np.full(np.shape(s), np.nan)

    with pytest.raises(ParameterError, match=r"profile.elevation returned non-finite"):
        simulate(model, Broken(1e-3, 0.5), 30.0, duration_s=1.0, run_in_s=0.0)

    class Short(HarmonicProfile):
        def slope(self, s):  # noqa: ARG002 (the profile interface)
            return np.zeros(3)

    with pytest.raises(ParameterError, match=r"profile.slope returned shape \(3,\)"):
        simulate(model, Short(1e-3, 0.5), 30.0, duration_s=1.0, run_in_s=0.0)


@pytest.mark.parametrize(("time_s", "eta", "match"), [
    (np.array([0.0, 0.01, 0.03]), np.zeros((4, 3)),
     r"(?s)time_s = .*: expected increasing, uniformly"),
    (np.array([0.0]), np.zeros((4, 1)),
     r"(?s)time_s = .*: expected a 1-D array of at least 2 times"),
    (np.arange(5) / 100, np.zeros((3, 5)),
     r"(?s)eta = .*: expected an array of shape \(4, 5\) .* got shape \(3, 5\)"),
    (np.arange(5) / 100, np.full((4, 5), np.inf),
     r"eta = inf m at index \(0, 0\): expected finite values in m"),
])
def test_simulate_axle_inputs_rejects_bad_input(model, time_s, eta, match):
    with pytest.raises(ParameterError, match=match):
        simulate_axle_inputs(model, 30.0, time_s, eta, np.zeros((4, time_s.size)))


def test_undamped_vehicle_caps_default_run_in():
    from railride.errors import AccuracyWarning
    from railride.timedomain.simulate import MAX_DEFAULT_RUN_IN_S, slowest_decay_time

    undamped = preset().replace(secondary__vertical_damping=0.0,
                                secondary__longitudinal_damping=0.0,
                                primary__vertical_damping=0.0,
                                carbody__first_bending_damping_ratio=0.0)
    # no damping at all: every eigenvalue on the imaginary axis (to round-off)
    assert slowest_decay_time(undamped) > 1e6
    with pytest.warns(AccuracyWarning, match=r"capped at 600 s"):
        assert default_run_in(undamped) == MAX_DEFAULT_RUN_IN_S


def _permuted(system, order):
    """The same system with its coordinates listed in ``order``."""
    return dataclasses.replace(
        system, mass=system.mass[np.ix_(order, order)],
        damping=system.damping[np.ix_(order, order)],
        stiffness=system.stiffness[np.ix_(order, order)],
        input_damping=system.input_damping[order], input_stiffness=system.input_stiffness[order],
        coordinates=tuple(system.coordinates[i] for i in order),
        energy_weights=system.energy_weights[order])


def _with_decoupled_mode(system, name, mass, stiffness, damping, at):
    """The system with one more coordinate, uncoupled and unexcited, inserted at ``at``."""
    def grow(matrix, value):
        out = np.insert(np.insert(matrix, at, 0.0, axis=0), at, 0.0, axis=1)
        out[at, at] = value
        return out
    return dataclasses.replace(
        system, mass=grow(system.mass, mass), damping=grow(system.damping, damping),
        stiffness=grow(system.stiffness, stiffness),
        input_damping=np.insert(system.input_damping, at, 0.0, axis=0),
        input_stiffness=np.insert(system.input_stiffness, at, 0.0, axis=0),
        coordinates=(*system.coordinates[:at], name, *system.coordinates[at:]),
        energy_weights=np.insert(system.energy_weights, at, 1.0))


def test_carbody_participation_reads_the_coordinate_names(model):
    x = np.array([0.0, 5.0, 13.2, 26.4])
    length = model.vehicle.carbody.length
    x2, x3 = model.mode_shapes(x)
    idx, shape = sim.carbody_participation(model, model.symmetric, x)
    assert idx == (0, 1)
    assert_allclose(shape, np.stack([np.ones_like(x), x2], axis=1), rtol=0, atol=0)
    idx, shape = sim.carbody_participation(model, model.antisymmetric, x)
    assert idx == (0, 1)
    assert_allclose(shape, np.stack([x - length / 2, x3], axis=1), rtol=0, atol=0)
    names = ("carbody roll φc [rad]", *model.symmetric.coordinates[1:])
    odd = dataclasses.replace(model.symmetric, coordinates=names)
    with pytest.raises(ValueError, match=r"'carbody roll φc \[rad\]' of the symmetric system"):
        sim.carbody_participation(model, odd, x)


def test_driver_takes_sizes_and_layout_from_the_model(model):
    """Reordered coordinates and a fifth (unexcited) one change nothing but round-off."""
    profile = RandomProfile(seed=4, speed_m_s=40.0, f_max_hz=15.0)
    args = dict(duration_s=2.0, run_in_s=0.5, x_m=[2.0, 20.0])
    ref = simulate(model, profile, 40.0, **args)
    # bogie coordinates first: the carbody coordinates are found by name, not position
    shuffled = dataclasses.replace(model, symmetric=_permuted(model.symmetric, [2, 0, 3, 1]),
                                   antisymmetric=_permuted(model.antisymmetric, [3, 1, 2, 0]))
    res = simulate(shuffled, profile, 40.0, **args)
    assert_allclose(res.displacement_m, ref.displacement_m, rtol=1e-9, atol=1e-15)
    assert_allclose(res.acceleration_m_s2, ref.acceleration_m_s2, rtol=1e-9, atol=1e-12)
    # a 5-DOF symmetric system with a second symmetric bending mode T4 that nothing excites
    body = model.vehicle.carbody
    mm4 = beam.modal_mass(4, body.mass, body.length)
    km4 = beam.modal_stiffness(4, body.bending_stiffness, body.length)
    grown = dataclasses.replace(model, symmetric=_with_decoupled_mode(
        model.symmetric, "symmetric bending T4 [-]", mm4, km4, 1e-3 * km4, at=2))
    idx, _ = sim.carbody_participation(grown, grown.symmetric, ref.x_m)
    assert idx == (0, 1, 2) and grown.symmetric.mass.shape == (5, 5)
    res = simulate(grown, profile, 40.0, **args)
    assert_allclose(res.displacement_m, ref.displacement_m, rtol=1e-9, atol=1e-15)
    assert_allclose(res.acceleration_m_s2, ref.acceleration_m_s2, rtol=1e-9, atol=1e-12)
