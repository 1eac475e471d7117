"""Tests of railride.track.profile: random-phase track profiles.

References: the profile's definition (direct sum of cosines, evaluated by brute force),
the spectrum it is drawn from (railride.track.spectra), the exact variance of the sample
variance under random phases (derived below), and Welch's PSD estimate (scipy.signal).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import signal

from railride.errors import AccuracyWarning, ParameterError
from railride.track.profile import TrackProfile, synthesize_profile
from railride.track.registry import track_spectrum
from railride.track.spectra import track_variance


def direct_sum(profile: TrackProfile, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    arg = np.outer(s, profile.wavenumber_rad_m) + profile.phase_rad
    eta = np.cos(arg) @ profile.amplitude_m
    slope = -(np.sin(arg) @ (profile.amplitude_m * profile.wavenumber_rad_m))
    return eta, slope


def dirichlet(alpha: np.ndarray, n: int, ds: float) -> np.ndarray:
    """|(1/N) sum_{j<N} exp(i alpha j ds)| (alpha = 0 gives 1)."""
    x = 0.5 * alpha * ds
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.abs(np.sin(n * x) / (n * np.sin(x)))
    return np.where(np.abs(np.sin(x)) < 1e-300, 1.0, d)


@pytest.mark.parametrize("name", ["ore-b176-high", "fra-4"])
def test_profile_variance_equals_track_variance(name: str) -> None:
    spectrum = track_spectrum(name)
    profile = synthesize_profile(spectrum, 3000.0, wavelength_band_m=(2.0, 150.0), seed=1)
    # Bin variances are the band's closed form split in bins: round-off only.
    assert_allclose(profile.variance_m2, track_variance(spectrum, (2.0, 150.0)), rtol=1e-12)
    # Grid chosen so that the profile does not repeat over the length.
    assert profile.period_m is not None and profile.period_m >= 3000.0


def test_sample_variance_within_derived_statistical_error() -> None:
    spectrum = track_spectrum("ore-b176-low")
    # Window of 1777 m of a profile drawn for 2000 m: not a whole number of periods of
    # the component differences, so the sample variance genuinely fluctuates.
    length, ds = 1777.0, 0.25
    profile = synthesize_profile(spectrum, 2000.0, seed=20240611)
    n = int(length / ds)
    s = ds * np.arange(n)
    eta = profile.elevation(s)
    expected = track_variance(spectrum, (1.0, 200.0))
    # Statistical error, exact for random phases and deterministic amplitudes a_k:
    # m = mean(eta^2) = sum a_k^2/2 + sum_k (a_k^2/2) Re(e^{2i phi_k} A_k)
    #     + sum_{k<l} a_k a_l [Re(e^{i(phi_k - phi_l)} B_kl) + Re(e^{i(phi_k + phi_l)} C_kl)],
    # A_k = D(2 O_k), B_kl = D(O_k - O_l), C_kl = D(O_k + O_l), D(x) = mean_j e^{i x s_j}.
    # The phase combinations are distinct, so the terms are uncorrelated with variance
    # |.|^2/2 each: Var m = sum a^4 |A|^2 / 8 + sum_{k<l} a_k^2 a_l^2 (|B|^2 + |C|^2) / 2.
    # np.var also removes the sample mean, E[mean^2] = sum a_k^2 |D(O_k)|^2 / 2.
    o, a = profile.wavenumber_rad_m, profile.amplitude_m
    var_m = np.sum(a**4 * dirichlet(2 * o, n, ds) ** 2) / 8
    b = dirichlet(o[:, None] - o[None, :], n, ds)
    c = dirichlet(o[:, None] + o[None, :], n, ds)
    upper = np.triu_indices(o.size, 1)  # k < l only
    var_m += np.sum((np.outer(a**2, a**2) * (b**2 + c**2))[upper]) / 2
    mean_sq = np.sum(a**2 * dirichlet(o, n, ds) ** 2) / 2
    sd = math.sqrt(var_m)
    # sd is 5 % of the variance here (long waves dominate): 4 sd = 21 % still rejects a
    # wrong factor 2 or pi in the amplitudes.
    assert sd < 0.06 * expected
    # 4 standard deviations (Chebyshev bound 1/16 at worst, ~6e-5 if near-Gaussian) plus
    # three times the expected bias of the mean removal.
    assert abs(np.var(eta) - expected) <= 4 * sd + 3 * mean_sq


def test_welch_psd_matches_spectrum_in_band() -> None:
    spectrum = track_spectrum("ore-b176-high")
    length, ds = 20000.0, 0.25
    profile = synthesize_profile(spectrum, length, seed=7)
    eta = profile.elevation(ds * np.arange(int(length / ds)))
    nperseg = 2048
    n, p = signal.welch(eta, fs=1 / ds, window="hann", nperseg=nperseg)  # one-sided per cycle/m
    # One-sided over n [cycle/m] -> railride (1/pi, per rad/m): S(2 pi n) = P(n) / 2,
    # since (1/pi) S dO = (1/pi) S 2 pi dn must equal P dn.
    estimate = p / 2
    omega = 2 * np.pi * n
    segments = (eta.size - nperseg // 2) // (nperseg // 2)
    edges = np.geomspace(1 / 60.0, 1 / 3.0, 9)  # wavelengths 60 m .. 3 m, 8 groups
    for lo, hi in itertools.pairwise(edges):
        sel = (n >= lo) & (n < hi)
        ratio = np.mean(estimate[sel] / spectrum.spatial_psd(omega[sel]))
        # Welch, Hann, 50 % overlap: relative variance of one bin ~ 1.056/segments;
        # adjacent Hann bins correlate (|rho|^2 = 4/9 and 1/36), so the mean of M bins
        # has relative variance ~ 1.056 * 1.944 / (segments * M). Allow 4 sd, plus 2 %
        # for the window's smoothing bias (curvature of S at 60 m, see the report).
        sd = math.sqrt(1.056 * 1.944 / (segments * sel.sum()))
        assert_allclose(ratio, 1.0, rtol=4 * sd + 0.02)
    # The level over the whole 3-60 m band at once: same error model, ~160 bins.
    sel = (n >= edges[0]) & (n < edges[-1])
    sd = math.sqrt(1.056 * 1.944 / (segments * sel.sum()))
    ratio = np.mean(estimate[sel] / spectrum.spatial_psd(omega[sel]))
    assert_allclose(ratio, 1.0, rtol=4 * sd + 0.02)  # 7 %


def test_same_seed_same_profile_and_different_seed_differs() -> None:
    spectrum = track_spectrum("fra-5")
    band = (2.0, 200.0)  # inside the FRA source range
    one = synthesize_profile(spectrum, 500.0, wavelength_band_m=band, seed=42)
    two = synthesize_profile(spectrum, 500.0, wavelength_band_m=band, seed=42)
    three = synthesize_profile(spectrum, 500.0, wavelength_band_m=band, seed=43)
    s = np.linspace(0.0, 500.0, 1001)
    np.testing.assert_array_equal(one.phase_rad, two.phase_rad)
    np.testing.assert_array_equal(one.elevation(s), two.elevation(s))
    assert not np.allclose(one.elevation(s), three.elevation(s))
    assert one.seed == 42 and one.spectrum_name == "fra-5" and one.length_m == 500.0


def test_fast_evaluation_equals_direct_sum_at_arbitrary_positions() -> None:
    profile = synthesize_profile(track_spectrum("ore-b176-low"), 3000.0, seed=5)
    rng = np.random.default_rng(11)
    s = np.concatenate([rng.uniform(-20.0, 60.0, 500), [0.0, 1e-9, 2999.123456789]])
    eta, slope = direct_sum(profile, s)
    sigma = math.sqrt(profile.variance_m2)
    sigma_slope = math.sqrt(0.5 * np.sum((profile.amplitude_m * profile.wavenumber_rad_m) ** 2))
    # Taylor truncation < 1e-16; round-off of K = 3000 terms ~ 1e-14 of sigma.
    assert_allclose(profile.elevation(s), eta, rtol=0, atol=1e-12 * sigma)
    assert_allclose(profile.slope(s), slope, rtol=0, atol=1e-12 * sigma_slope)
    # A hand-made non-uniform grid takes the direct (chunked) path.
    jittered = dataclasses.replace(
        profile,
        wavenumber_rad_m=profile.wavenumber_rad_m
        * (1 + 1e-6 * rng.random(profile.wavenumber_rad_m.size)),
    )
    assert jittered.period_m is None
    eta_j, slope_j = direct_sum(jittered, s)
    assert_allclose(jittered.elevation(s), eta_j, rtol=0, atol=1e-12 * sigma)
    assert_allclose(jittered.slope(s), slope_j, rtol=0, atol=1e-12 * sigma_slope)


def test_shifted_positions_equal_shifted_profile() -> None:
    profile = synthesize_profile(track_spectrum("ore-b176-high"), 6000.0, seed=3)
    s = np.linspace(0.0, 5000.0, 20001)
    offset = 9.876543210987  # an axle offset, not a multiple of the sample step
    # eta(s + d) is the profile with phases phi_k + O_k d evaluated at s.
    shifted = dataclasses.replace(
        profile, phase_rad=np.mod(profile.phase_rad + profile.wavenumber_rad_m * offset,
                                  2 * np.pi)
    )
    sigma = math.sqrt(profile.variance_m2)
    # Both exact to round-off; the phase arguments O s carry ~1e-12 rad at s = 5 km.
    assert_allclose(profile.elevation(s + offset), shifted.elevation(s), rtol=0,
                    atol=1e-10 * sigma)
    # Shapes are kept: four axles at once.
    axles = s[:, None] + np.array([offset, 2.5, -2.5, -offset])
    assert profile.elevation(axles).shape == axles.shape
    assert_allclose(profile.elevation(axles)[:, 0], profile.elevation(s + offset), rtol=0,
                    atol=1e-15)


def test_long_run_four_axles_is_memory_bounded() -> None:
    # 300 s at 200 Hz and 60 m/s, four axles: 240,000 positions, ~18,000 components.
    profile = synthesize_profile(track_spectrum("ore-b176-low"), 300 * 60.0, seed=9)
    s = (np.arange(60000) / 200.0 * 60.0)[:, None] + np.array([10.0, 7.5, -7.5, -10.0])
    eta = profile.elevation(s)
    assert eta.shape == (60000, 4) and np.isfinite(eta).all()
    sub = s.ravel()[::4999]
    assert_allclose(eta.ravel()[::4999], direct_sum(profile, sub)[0], rtol=0,
                    atol=1e-10 * math.sqrt(profile.variance_m2))


def test_errors_and_warnings() -> None:
    spectrum = track_spectrum("ore-b176-high")
    with pytest.raises(ParameterError,
                       match=r"length_m = -1.0 m: expected a positive, finite value in m"):
        synthesize_profile(spectrum, -1.0)
    with pytest.raises(ParameterError, match=r"wavelength_band_m = \(0.0, 200.0\): "
                                             r"expected a finite band"):
        synthesize_profile(spectrum, 100.0, wavelength_band_m=(0.0, 200.0))
    with pytest.raises(ParameterError, match=r"seed = -3: expected an integer >= 0"):
        synthesize_profile(spectrum, 100.0, seed=-3)
    with pytest.raises(ParameterError, match=r"n_components = 0: expected an integer >= 1"):
        synthesize_profile(spectrum, 100.0, n_components=0)
    with pytest.raises(ParameterError,
                       match=r"spectrum = 'ore-b176-high': expected a TrackSpectrum"):
        synthesize_profile("ore-b176-high", 100.0)  # type: ignore[arg-type]
    with pytest.warns(AccuracyWarning, match=r"the profile repeats every 100.5 m, shorter than "
                                             r"length_m=1000 m"):
        synthesize_profile(spectrum, 1000.0, n_components=100, seed=1)
    profile = synthesize_profile(spectrum, 100.0, seed=1)
    with pytest.raises(ParameterError,
                       match=r"position_m = nan m at index 1: expected finite positions in m"):
        profile.elevation([0.0, np.nan])


def test_profile_is_a_track_profile_like() -> None:
    from railride.track.profile import TrackProfileLike

    profile = synthesize_profile(track_spectrum("ore-b176-high"), 100.0, seed=1)
    assert isinstance(profile, TrackProfileLike)
    assert not isinstance(object(), TrackProfileLike)
