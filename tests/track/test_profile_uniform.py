"""Tests of a profile evaluated on a uniform grid of positions (railride.track.uniform_sum).

References: the profile's definition, the sum of cosines, evaluated term by term in 80-bit
long double at positions b + n ds formed in long double (so the reference carries neither
the float64 rounding of the positions nor of the phases); exact rational arithmetic
(fractions.Fraction) for the phase turns; a brute-force search for the FFT lengths; and the
pointwise evaluation TrackProfile.elevation_and_slope, a second formulation (Taylor series
about FFT grid points) that the time-domain simulation used before.
"""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from railride import threads
from railride.errors import ParameterError
from railride.model.vehicle import preset
from railride.timedomain.simulate import simulate
from railride.track import uniform_sum
from railride.track.profile import TrackProfile, synthesize_profile
from railride.track.registry import track_spectrum
from railride.track.uniform_sum import fft_length, turns

STARTS_M = np.array([23.1, 20.54, 3.56, 1.0])
"""First positions of four axles (spread 2 × (9.5 + 1.28) m plus a margin) [m]."""


def long_double_sum(profile: TrackProfile, starts: np.ndarray, step: float, count: int,
                    ideal_grid: bool = False, first: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Elevation and slope at starts[j] + n step, n = first …, by the direct sum in long double."""
    ld = np.longdouble
    if ideal_grid:  # the uniform grid the fast paths use: Omega_0 + k dOmega, exactly,
        # with the float64 step (omega[-1] - omega[0]) / (K - 1) (TrackProfile.period_m)
        omega = profile.wavenumber_rad_m
        step_k = ld((omega[-1] - omega[0]) / (omega.size - 1))
        wavenumber = ld(omega[0]) + step_k * np.arange(omega.size).astype(ld)
    else:
        wavenumber = profile.wavenumber_rad_m.astype(ld)
    amplitude, phase = profile.amplitude_m.astype(ld), profile.phase_rad.astype(ld)
    eta = np.empty((starts.size, count))
    slope = np.empty((starts.size, count))
    n = np.arange(first, first + count).astype(ld)
    for j, b in enumerate(starts):
        s = ld(b) + ld(step) * n
        for lo in range(0, count, 500):
            arg = np.multiply.outer(s[lo:lo + 500], wavenumber) + phase
            eta[j, lo:lo + 500] = (np.cos(arg) @ amplitude).astype(float)
            slope[j, lo:lo + 500] = (-(np.sin(arg) @ (amplitude * wavenumber))).astype(float)
    return eta, slope


def rms(profile: TrackProfile) -> tuple[float, float]:
    """RMS of the elevation [m] and of the slope [-] (from the amplitudes)."""
    a, omega = profile.amplitude_m, profile.wavenumber_rad_m
    return math.sqrt(0.5 * np.sum(a**2)), math.sqrt(0.5 * np.sum((a * omega) ** 2))


@pytest.mark.parametrize("max_fft", [None, 2**10])
def test_grid_evaluation_equals_the_sum_of_cosines(monkeypatch, max_fft):
    # 400 m of track at 40 m/s and 200 Hz, 4 axles: K = 398 components, N = 2000 samples;
    # with max_fft = 1024 the outputs are computed in two blocks (L = 1600 >= 4K, 1203
    # outputs per block), else in one FFT of L = 2400 >= N + K - 1.
    if max_fft is not None:
        monkeypatch.setattr(uniform_sum, "MAX_FFT_LENGTH", max_fft)
    profile = synthesize_profile(track_spectrum("ore-b176-high"), 400.0, seed=8)
    step, count = 40.0 / 200.0, 2000
    eta, slope = profile.elevation_and_slope_on_grid(STARTS_M, step, count)
    eta_ref, slope_ref = long_double_sum(profile, STARTS_M, step, count)
    sigma, sigma_slope = rms(profile)
    # The brief's bound, 1e-12 of the RMS. The reference uses the stored float64
    # wavenumbers, which differ from the uniform grid by ~1 ulp (4e-16 rad/m): ~2e-13 rad
    # of phase at 400 m; the FFTs' round-off ~1e-15 of the RMS. Measured: 2e-14 and 1.3e-13.
    assert_allclose(eta, eta_ref, rtol=0, atol=1e-12 * sigma)
    assert_allclose(slope, slope_ref, rtol=0, atol=1e-12 * sigma_slope)


def test_grid_evaluation_keeps_its_accuracy_far_along_a_long_track():
    # 20 km at 160 km/h (ds = 0.222 m): 90,000 samples, K = 20,000. At the far end the
    # float64 positions b + n ds carry ~2e-12 m, which the pointwise evaluation inherits;
    # the grid evaluation's phases are exact for the positions b + n ds, so it stays at
    # round-off against the long-double sum over the same uniform wavenumber grid.
    profile = synthesize_profile(track_spectrum("ore-b176-high"), 20100.0, seed=4)
    step, count = (160 / 3.6) / 200.0, 90000
    eta, slope = profile.elevation_and_slope_on_grid(STARTS_M[:2], step, count)
    picks = np.array([0, 1, 4567, 45000, 77777, count - 1])
    ref = [long_double_sum(profile, STARTS_M[:2], step, 1, ideal_grid=True, first=int(i))
           for i in picks]
    eta_ref = np.hstack([r[0] for r in ref])
    slope_ref = np.hstack([r[1] for r in ref])
    sigma, sigma_slope = rms(profile)
    # measured: 1.7e-15 and 2.1e-15 of the RMS; the pointwise evaluation at the float64
    # positions 6e-13 and 4e-12
    assert_allclose(eta[:, picks], eta_ref, rtol=0, atol=1e-13 * sigma)
    assert_allclose(slope[:, picks], slope_ref, rtol=0, atol=1e-13 * sigma_slope)
    # and it agrees with the pointwise evaluation at the float64 positions to the
    # latter's position round-off: |ds| eps n ~ 2e-12 m times Omega_max = 6.3 rad/m
    # (measured: 3.5e-12 and 2.6e-11 of the RMS)
    positions = STARTS_M[:2, None] + step * np.arange(count)
    eta_p, slope_p = profile.elevation_and_slope(positions)
    assert_allclose(eta, eta_p, rtol=0, atol=2e-11 * sigma)
    assert_allclose(slope, slope_p, rtol=0, atol=2e-10 * sigma_slope)


def test_non_uniform_grid_falls_back_to_the_pointwise_evaluation():
    profile = synthesize_profile(track_spectrum("ore-b176-low"), 300.0, seed=1)
    rng = np.random.default_rng(2)
    jittered = dataclasses.replace(profile, wavenumber_rad_m=profile.wavenumber_rad_m
                                   * (1 + 1e-6 * rng.random(profile.wavenumber_rad_m.size)))
    assert jittered.period_m is None
    eta, slope = jittered.elevation_and_slope_on_grid([1.0, 2.5], 0.1, 700)
    positions = np.array([1.0, 2.5])[:, None] + 0.1 * np.arange(700)
    eta_p, slope_p = jittered.elevation_and_slope(positions)
    assert_array_equal(eta, eta_p)
    assert_array_equal(slope, slope_p)


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(start_m=[np.nan], step_m=0.1, count=5), r"start_m"),
    (dict(start_m=[0.0], step_m=-0.1, count=5), r"step_m = -0.1"),
    (dict(start_m=[0.0], step_m=0.1, count=0), r"count = 0"),
    (dict(start_m=[], step_m=0.1, count=5), r"start_m"),
])
def test_grid_evaluation_rejects_bad_arguments(kwargs, match):
    profile = synthesize_profile(track_spectrum("ore-b176-low"), 100.0, seed=1)
    with pytest.raises(ParameterError, match=match):
        profile.elevation_and_slope_on_grid(**kwargs)


def test_turns_equal_exact_rational_arithmetic():
    rng = np.random.default_rng(5)
    integers = np.concatenate([rng.integers(0, 2**54, 2000, dtype=np.int64),
                               rng.integers(0, 2**20, 2000, dtype=np.int64),
                               [0, 1, 2**54 - 1]])
    for ratio in (Fraction(2.56e-5) / 7, Fraction(-3.75), Fraction(1, 3),
                  Fraction(0.0314159) * Fraction(0.2222) / 11):
        got = turns(integers, ratio)
        exact = np.array([float((int(m) * ratio) % 1) for m in integers])
        wrapped = np.abs(got - exact)
        wrapped = np.minimum(wrapped, 1.0 - wrapped)  # 0 and 1 are the same turn
        assert np.all((got >= 0.0) & (got < 1.0))
        assert np.max(wrapped) <= 4 * np.finfo(float).eps


def test_fft_length_is_the_smallest_five_smooth_number():
    def smooth(n: int) -> bool:
        for p in (2, 3, 5):
            while n % p == 0:
                n //= p
        return n == 1

    for n in range(1, 3000):
        expected = next(m for m in range(n, 2 * n + 1) if smooth(m))
        assert fft_length(n) == expected


class _Pointwise:
    """The same profile without the grid method: simulate evaluates it position by position."""

    def __init__(self, profile: TrackProfile) -> None:
        self.profile = profile
        self.wavelength_band_m = profile.wavelength_band_m

    def elevation(self, s: np.ndarray) -> np.ndarray:
        return self.profile.elevation(s)

    def slope(self, s: np.ndarray) -> np.ndarray:
        return self.profile.slope(s)


def test_simulate_over_the_grid_equals_the_pointwise_path():
    # the run's positions (start, run-in, axle offsets) are wired as the pointwise path's
    vehicle, speed = preset(), 50.0
    profile = synthesize_profile(track_spectrum("ore-b176-high"), 900.0, seed=3)
    kwargs = dict(duration_s=10.0, run_in_s=1.5, start_position_m=100.0, x_m=[3.0])
    grid = simulate(vehicle, profile, speed, **kwargs)
    pointwise = simulate(vehicle, _Pointwise(profile), speed, **kwargs)
    for name in ("axle_irregularity_m", "displacement_m", "acceleration_m_s2"):
        a, b = getattr(grid, name), getattr(pointwise, name)
        scale = np.sqrt(np.mean(b**2, axis=1, keepdims=True))
        # both exact to round-off over 650 m (positions' round-off ~1e-13 m)
        assert np.max(np.abs(a - b) / scale) <= 1e-12, name


def test_helper_thread_does_not_change_the_numbers(monkeypatch):
    profile = synthesize_profile(track_spectrum("ore-b176-high"), 900.0, seed=6)
    results = []
    for cores in (1, 2):
        monkeypatch.setattr(threads, "available_cores", lambda cores=cores: cores)
        results.append(profile.elevation_and_slope_on_grid(STARTS_M, 0.2, 4000))
    for one, two in zip(*results, strict=True):
        assert_array_equal(one, two)
