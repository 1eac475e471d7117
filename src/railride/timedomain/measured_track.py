"""A run over a measured longitudinal-level profile (``railride simulate --profile``).

The four axles run over the measured profile with their exact delays (eq 23 of [1]; the
same profile under both rails, as in the model), integrated by
:func:`railride.timedomain.simulate.simulate`. Choices (docs/measured-track.md):

- **Continuous profile**: the detrended samples of the one segment
  (:mod:`railride.track.measured`) are joined by the not-a-knot cubic spline
  (:class:`railride.spline.NotAKnotSpline`, scipy's CubicSpline without its import); η(s)
  and dη/ds are the spline and its derivative, evaluated at each axle's exact position at
  every time sample, which is what the integrator's cubic-Hermite input needs (value and
  time derivative η̇ = V dη/ds at each sample). For a wavelength λ the spline's error is about
  (5/384)(2πΔ/λ)⁴ of the amplitude at most (Δ the spacing): 1e-3 at λ = 3 m, 6e-5 at
  λ = 6 m for Δ = 0.25 m.
  The profile's band for the sampling check is (2Δ, length): the shortest wavelength the
  samples hold, at V must stay below fs/2 as for a synthetic profile.
- **Run-in**: as over a synthetic track, the run starts from the static equilibrium and
  the record starts after the run-in (default
  :func:`railride.timedomain.simulate.default_run_in`, over which the start-up
  transient decays by 1e-8); here the run-in starts when the rearmost axle is on the
  first sample, so it is run over the first V·run-in metres of the profile (rounded up to
  whole samples of the time grid).
- **End**: the last sample is the last on the time grid before the leading axle passes
  the profile's last sample.
- **Gaps**: a profile with gaps (more than one segment) is refused: simulate a gap-free
  part, e.g. each segment written to its own file.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railride import validation as check
from railride.errors import ParameterError
from railride.model.assembly import VehicleModel
from railride.model.vehicle import Vehicle
from railride.spline import NotAKnotSpline
from railride.timedomain.result import SimulationResult
from railride.timedomain.simulate import _as_model, _run_in, simulate
from railride.track.measured import MeasuredProfile

__all__ = ["SplineProfile", "simulate_on_profile", "spline_profile"]


@dataclass(frozen=True, eq=False)
class SplineProfile:
    """A measured profile joined by its cubic spline (module notes); a TrackProfileLike.

    Attributes
    ----------
    start_m : float
        Distance of the first sample [m].
    end_m : float
        Distance of the last sample [m].
    spacing_m : float
        Sample spacing Δ [m].
    wavelength_band_m : tuple of float
        (2Δ, length): the wavelengths the samples can hold [m].
    source : str
        Where the profile came from [-].
    spectrum_name : str
        ``"profile:<source>"``, for the simulation's summary line [-].
    """

    start_m: float
    end_m: float
    spacing_m: float
    wavelength_band_m: tuple[float, float]
    source: str
    spectrum_name: str
    _spline: NotAKnotSpline = field(repr=False)

    def _positions(self, position_m: ArrayLike) -> NDArray[np.float64]:
        s = check.finite_array("position_m", position_m, "m", what="positions")
        tolerance = 1e-9 * max(1.0, abs(self.end_m))
        outside = (s < self.start_m - tolerance) | (s > self.end_m + tolerance)
        if outside.any():
            value = float(s[outside].flat[0])
            raise check.error("position_m", value, f"positions on the profile, "
                              f"{self.start_m:g}..{self.end_m:g} m", unit="m")
        return s

    def elevation(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Level η(s) of the spline at positions on the profile [m].

        Parameters
        ----------
        position_m : array_like
            Positions within the profile [m].

        Returns
        -------
        numpy.ndarray
            η(s) [m].
        """
        out: NDArray[np.float64] = self._spline(self._positions(position_m))
        return out

    def slope(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Slope dη/ds of the spline at positions on the profile [-].

        Parameters
        ----------
        position_m : array_like
            Positions within the profile [m].

        Returns
        -------
        numpy.ndarray
            dη/ds [-].
        """
        out: NDArray[np.float64] = self._spline(self._positions(position_m), 1)
        return out


def spline_profile(profile: MeasuredProfile) -> SplineProfile:
    """Join the samples of a gap-free measured profile by its not-a-knot cubic spline.

    Parameters
    ----------
    profile : MeasuredProfile
        One segment (no gap) of at least 4 samples [m].

    Returns
    -------
    SplineProfile
        η(s) and dη/ds at any position on the profile [m], [-].

    Raises
    ------
    ParameterError
        A profile with gaps or of fewer than 4 samples.
    """
    check.instance_of("profile", profile, MeasuredProfile,
                      "a MeasuredProfile (railride.track.measured.read_profile_csv)")
    if profile.n_segments != 1:
        starts = ", ".join(f"{s:g} m" for s in profile.segment_start_m[:5])
        raise ParameterError(
            f"{profile.source}: segments = {profile.n_segments}: expected a profile without "
            f"gaps for a simulation ({profile.n_missing} samples missing; segments start at "
            f"{starts}{', ...' if profile.n_segments > 5 else ''}); simulate each gap-free "
            "part on its own (nothing is interpolated across a gap)")
    level = profile.segment_level_m[0]
    if level.size < 4:
        raise check.error(f"{profile.source}: samples", level.size,
                          "at least 4 for a cubic spline")
    s = profile.segment_distance_m(0)
    length = float(s[-1] - s[0])
    return SplineProfile(start_m=float(s[0]), end_m=float(s[-1]), spacing_m=profile.spacing_m,
                         wavelength_band_m=(2.0 * profile.spacing_m, length),
                         source=profile.source, spectrum_name=f"profile:{profile.source}",
                         _spline=NotAKnotSpline(s, level))


def simulate_on_profile(vehicle: Vehicle | VehicleModel, profile: MeasuredProfile,
                        speed_m_s: float, *, fs_hz: float = 200.0,
                        run_in_s: float | None = None, x_m: Sequence[float] = (),
                        progress: bool = False) -> SimulationResult:
    """Simulate a run at constant speed over a measured profile, to its end (module notes).

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle or its assembled model.
    profile : MeasuredProfile
        A gap-free profile (:func:`railride.track.measured.read_profile_csv`) [m].
    speed_m_s : float
        Vehicle speed V [m s⁻¹].
    fs_hz : float, optional
        Sampling rate; V/(2Δ) must stay below fs/2 [Hz].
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
        The record from the end of the run-in to the profile's end; ``result.profile``
        is the :class:`SplineProfile` run over.

    Raises
    ------
    ParameterError
        A profile with gaps, or too short for the vehicle, the run-in and 2 samples; and
        the errors of :func:`railride.timedomain.simulate.simulate`.
    """
    model = _as_model(vehicle)
    speed = check.speed_m_s("speed_m_s", speed_m_s)
    fs = check.positive_finite("fs_hz", fs_hz, "Hz")
    track = spline_profile(profile)
    run_in = math.ceil(_run_in(model, run_in_s) * fs - 1e-9) / fs  # whole samples
    body = model.vehicle
    spread = body.carbody.bogie_semi_spacing + body.bogie.semi_wheelbase
    start = track.start_m + spread + speed * run_in  # carbody centre at t = 0
    record_m = track.end_m - spread - start  # until the leading axle reaches the end
    n_out = math.floor(record_m / speed * fs * (1 + 1e-12)) + 1 if record_m >= 0 else 0
    if n_out < 2:
        needed = 2 * spread + speed * (run_in + 1.0 / fs)
        raise check.error(
            f"{profile.source}: profile length", track.end_m - track.start_m,
            f"at least {needed:.6g} m at {speed * 3.6:g} km/h: the axles' spread "
            f"{2 * spread:g} m, the run-in ({run_in:.4g} s, {speed * run_in:.6g} m) and 2 samples",
            unit="m")
    return simulate(model, track, speed, duration_s=n_out / fs, fs_hz=fs, x_m=x_m,
                    start_position_m=start, run_in_s=run_in, progress=progress)
