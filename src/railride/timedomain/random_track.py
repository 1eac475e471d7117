"""A run over a random track: a seeded synthetic profile, then the time-domain simulation.

What ``railride simulate`` does, as one library call (:func:`simulate_on_track`): draw a
realisation of the track spectrum (:func:`railride.track.profile.synthesize_profile`)
long enough not to repeat over the whole run, run-in included, and integrate the vehicle
over it (:func:`railride.timedomain.simulate.simulate`).

Track layout: the rearmost axle is at s = ``PROFILE_MARGIN_M`` when the run-in starts,
so the carbody centre is at s0 = margin + (ac + ab) + V·run_in at t = 0; the profile
covers V·(run_in + duration) + 2·(ac + ab + margin), every axle's positions with a margin
at both ends.
"""

from __future__ import annotations

import os
import secrets
from collections.abc import Sequence

from railride import validation as check
from railride.model.assembly import VehicleModel
from railride.model.vehicle import Vehicle
from railride.timedomain.result import SimulationResult
from railride.timedomain.simulate import (
    _as_model,
    _check_band_values,
    _output_abscissae,
    _record_samples,
    _run,
    _run_in,
    check_samples,
)
from railride.track.profile import synthesis_band, synthesize_profile
from railride.track.registry import track_spectrum
from railride.track.spectra import DEFAULT_WAVELENGTH_BAND_M, TrackSpectrum

__all__ = ["PROFILE_MARGIN_M", "SEED_LIMIT", "simulate_on_track"]

PROFILE_MARGIN_M = 1.0
"""Extra profile length beyond the axles' first and last positions [m]."""

SEED_LIMIT = 2**31
"""A seed drawn for the caller is uniform in 0 … SEED_LIMIT − 1 [-]."""


def simulate_on_track(vehicle: Vehicle | VehicleModel,
                      track: TrackSpectrum | str | os.PathLike[str], speed_m_s: float, *,
                      duration_s: float, fs_hz: float = 200.0, seed: int | None = None,
                      wavelength_band_m: tuple[float, float] = DEFAULT_WAVELENGTH_BAND_M,
                      run_in_s: float | None = None, x_m: Sequence[float] = (),
                      progress: bool = False) -> SimulationResult:
    """Simulate a run at constant speed over a seeded random profile of ``track``.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.
    track : TrackSpectrum, str or path-like
        The track spectrum, or its name or CSV file
        (:func:`railride.track.registry.track_spectrum`).
    speed_m_s : float
        Vehicle speed V [m s⁻¹].
    duration_s : float
        Duration of the output record [s].
    fs_hz : float, optional
        Sampling rate [Hz]; V/λ_min must stay below fs/2.
    seed : int or None, optional
        Seed of the profile's random phases (``numpy.random.default_rng``); None draws
        one (uniform below :data:`SEED_LIMIT`), recorded in ``result.profile.seed`` [-].
    wavelength_band_m : tuple of float, optional
        (λ_min, λ_max) of the profile [m].
    run_in_s : float or None, optional
        Run-in before t = 0 [s]; default
        :func:`railride.timedomain.simulate.default_run_in`.
    x_m : sequence of float, optional
        Extra output abscissae from the rear end, 0 ≤ x ≤ L [m].
    progress : bool, optional
        Show a progress bar (quiet when not on a terminal).

    Returns
    -------
    SimulationResult
        The record; ``result.profile`` is the :class:`railride.track.profile.TrackProfile`
        run over (its spectrum name, band and seed).

    Raises
    ------
    ParameterError
        Invalid vehicle, track, speed, duration, rate, seed, band or run-in, or a band
        whose shortest wavelength is not resolved at ``fs_hz``.
    """
    model = _as_model(vehicle)
    speed = check.speed_m_s("speed_m_s", speed_m_s)
    duration = check.positive_finite("duration_s", duration_s, "s")
    fs = check.positive_finite("fs_hz", fs_hz, "Hz")
    n_out = _record_samples(duration, fs)
    spectrum = track if isinstance(track, TrackSpectrum) else _spectrum(track)
    synthesis_band(wavelength_band_m)
    band = (float(wavelength_band_m[0]), float(wavelength_band_m[1]))
    _check_band_values(band, speed, fs)
    run_in = _run_in(model, run_in_s)
    check_samples(duration, run_in, fs)
    x_out = _output_abscissae(model, x_m)
    if seed is None:
        seed = secrets.randbelow(SEED_LIMIT)
    body = model.vehicle
    spread = body.carbody.bogie_semi_spacing + body.bogie.semi_wheelbase
    # The rearmost axle starts the run-in at s = margin; the profile covers every axle.
    start = PROFILE_MARGIN_M + spread + speed * run_in
    profile_length = speed * (run_in + duration) + 2 * (spread + PROFILE_MARGIN_M)
    profile = synthesize_profile(spectrum, profile_length, wavelength_band_m=band, seed=seed)
    # Every argument is checked above: run the simulation without checking them again.
    return _run(model, profile, speed, n_out, fs, x_out, start, run_in, progress)


def _spectrum(track: object) -> TrackSpectrum:
    if not isinstance(track, (str, os.PathLike)):
        raise check.error("track", track, "a TrackSpectrum, a track name or a CSV file")
    return track_spectrum(track)
