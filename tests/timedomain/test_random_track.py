"""Tests of railride.timedomain.random_track: the run over a random track in one call.

Reference: the steps it stands for, written out here (the seeded profile of
railride.track.profile and railride.timedomain.simulate.simulate at the documented start
position), which must give the same numbers bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from railride.errors import ParameterError
from railride.model.assembly import assemble_model
from railride.model.vehicle import preset
from railride.timedomain.random_track import PROFILE_MARGIN_M, simulate_on_track
from railride.timedomain.simulate import default_run_in, simulate
from railride.track.profile import TrackProfile, synthesize_profile
from railride.track.registry import track_spectrum


def test_same_numbers_as_the_steps_it_stands_for():
    vehicle, v, duration = preset(), 120 / 3.6, 4.0
    res = simulate_on_track(vehicle, "ore-b176-low", v, duration_s=duration, seed=5,
                            wavelength_band_m=(2.0, 150.0), x_m=[4.0])
    run_in = default_run_in(vehicle)
    spread = vehicle.carbody.bogie_semi_spacing + vehicle.bogie.semi_wheelbase
    profile = synthesize_profile(track_spectrum("ore-b176-low"),
                                 v * (run_in + duration) + 2 * (spread + PROFILE_MARGIN_M),
                                 wavelength_band_m=(2.0, 150.0), seed=5)
    ref = simulate(vehicle, profile, v, duration_s=duration, x_m=[4.0],
                   start_position_m=PROFILE_MARGIN_M + spread + v * run_in, run_in_s=run_in)
    assert_array_equal(res.acceleration_m_s2, ref.acceleration_m_s2)
    assert_array_equal(res.axle_irregularity_m, ref.axle_irregularity_m)
    assert isinstance(res.profile, TrackProfile)
    assert res.profile.seed == 5 and res.profile.spectrum_name == "ore-b176-low"
    assert res.profile.wavelength_band_m == (2.0, 150.0)
    # the profile does not repeat over the run, run-in included
    assert res.profile.period_m >= v * (run_in + duration)
    # the model and the spectrum object are accepted as well
    again = simulate_on_track(assemble_model(vehicle), track_spectrum("ore-b176-low"), v,
                              duration_s=duration, seed=5, wavelength_band_m=(2.0, 150.0),
                              x_m=[4.0])
    assert_array_equal(again.acceleration_m_s2, res.acceleration_m_s2)


def test_seed_drawn_when_not_given_is_recorded_and_reproduces():
    a = simulate_on_track(preset(), "fra-5", 30.0, duration_s=0.5, run_in_s=0.1,
                          wavelength_band_m=(2.0, 200.0))
    assert isinstance(a.profile, TrackProfile) and isinstance(a.profile.seed, int)
    b = simulate_on_track(preset(), "fra-5", 30.0, duration_s=0.5, run_in_s=0.1,
                          wavelength_band_m=(2.0, 200.0), seed=a.profile.seed)
    assert_array_equal(a.acceleration_m_s2, b.acceleration_m_s2)
    assert a.run_in_s == 0.1


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(track=3), r"track = 3: expected a TrackSpectrum, a track name or a CSV file"),
    (dict(track="no-such-track"), r"no-such-track"),
    (dict(wavelength_band_m=5.0),
     r"wavelength_band_m = 5.0: expected a pair \(shortest, longest\)"),
    (dict(wavelength_band_m=(0.5, 100.0), fs_hz=100.0),
     r"fs_hz = 100.0 Hz: expected a rate above 120 Hz; .*shortest wavelength 0.5 m at 30.0 "
     r"m/s is 60 Hz, not resolved"),
    (dict(duration_s=-1.0), r"duration_s = -1.0 s: expected a positive, finite value in s"),
    (dict(run_in_s=float("nan")), r"run_in_s = nan s: expected a non-negative, finite value in s"),
    (dict(seed=-2), r"seed = -2: expected an integer >= 0"),
])
def test_rejects_bad_input(kwargs, match):
    args = dict(track="ore-b176-high", duration_s=1.0, run_in_s=0.1)
    args.update(kwargs)
    with pytest.raises(ParameterError, match=match):
        simulate_on_track(preset(), args.pop("track"), 30.0, **args)


def test_reversed_band_is_rejected_and_no_run_in_runs():
    with pytest.raises(ParameterError, match=r"wavelength_band_m"):
        simulate_on_track(preset(), "ore-b176-high", 30.0, duration_s=1.0, run_in_s=0.1,
                          wavelength_band_m=(50.0, 5.0))
    assert np.isfinite(simulate_on_track(preset(), "ore-b176-high", 30.0, duration_s=0.2,
                                         run_in_s=0.0, seed=1).centre_acceleration).all()
