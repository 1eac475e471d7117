"""Carbody response to random track irregularities: PSDs and RMS (eqs 63-68 of [1]).

The track's temporal PSD G(ω) = S(ω/V)/V (eq 64; eq 63 drops the 1/V, docs/slips.md,
slip 3) is evaluated by :meth:`railride.track.spectra.TrackSpectrum.spatial_psd` at
Ω = ω/V and multiplied by |Hc|² and ω⁴ (eqs 65-67). Response spectra are reported as
one-sided PSDs per hertz, Gᶠ(f) = 2·G(ω = 2πf), so that variance = ∫₀^∞ Gᶠ df (the paper's
eq 68 writes (1/π)∫G dω); :func:`one_sided_per_hz` is the one place that converts
(docs/theory.md, "Response PSDs and RMS").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from railride import validation
from railride.errors import AccuracyWarning, ParameterError
from railride.frequency import response as _response
from railride.frequency.geometric_filter import check_speed
from railride.frequency.response import CarbodyResponse, PointResponse
from railride.io.files import write_csv
from railride.model.assembly import VehicleModel
from railride.track.spectra import TrackSpectrum, spatial_to_temporal_psd

__all__ = ["INFINITE_AT_0_HZ", "ResponseSpectra", "acceleration_psd", "one_sided_per_hz",
           "point_acceleration_psd", "reference_abscissae", "reference_points",
           "track_temporal_psd", "track_wavenumber_warning"]


INFINITE_AT_0_HZ: tuple[str, ...] = ("track_psd_m2_per_hz",)
"""Columns of :meth:`ResponseSpectra.to_table` that may be +inf, at 0 Hz only: the temporal
PSD of a track spectrum that diverges at Ω = 0 (FRA: S ∝ Ω⁻²). :func:`acceleration_psd`
refuses any other non-finite value."""


def one_sided_per_hz(psd_rad_s: ArrayLike) -> np.ndarray:
    """Convert a PSD from the paper's convention to one-sided per hertz.

    Gᶠ(f) = 2·G(ω), because (1/π)∫₀^∞ G dω = ∫₀^∞ 2G df (eq 68 of [1]).

    Parameters
    ----------
    psd_rad_s : array_like
        G(ω) with variance (1/π)∫₀^∞ G dω [unit² /(rad/s)].

    Returns
    -------
    numpy.ndarray
        Gᶠ(f) with variance ∫₀^∞ Gᶠ df [unit²/Hz].
    """
    return 2.0 * np.asarray(psd_rad_s, dtype=float)


def track_temporal_psd(track: TrackSpectrum, frequency_hz: ArrayLike,
                       speed_m_s: ArrayLike) -> np.ndarray:
    """Temporal PSD of the irregularity seen by the vehicle, G(ω) = S(ω/V)/V (eq 64 of [1]).

    Vectorised over speed: returns shape ``speed.shape + (nf,)``. At ω = 0 a spectrum
    that diverges there (FRA: S ∝ Ω⁻²) gives ``inf``; the acceleration PSD handles it.

    Parameters
    ----------
    track : TrackSpectrum
        Spatial PSD S(Ω) [m²/(rad/m)], paper convention.
    frequency_hz : array_like
        Frequencies [Hz].
    speed_m_s : float or array_like
        Speed(s) V [m/s].

    Returns
    -------
    numpy.ndarray
        G(ω) [m²/(rad/s)], variance (1/π)∫₀^∞ G dω.
    """
    v = check_speed(speed_m_s)[..., None]
    omega = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    wavenumber = omega / v
    with warnings.catch_warnings():
        # The fitted spectra are evaluated wherever the band needs them; the pipeline
        # reports the covered wavenumber range itself (see track_wavenumber_warning).
        warnings.simplefilter("ignore", AccuracyWarning)
        with np.errstate(divide="ignore"):
            return spatial_to_temporal_psd(track.spatial_psd(wavenumber), v)


def track_wavenumber_warning(track: TrackSpectrum, band_hz: tuple[float, float],
                             speed_m_s: np.ndarray) -> None:
    """Warn once if the band maps to wavenumbers outside the spectrum's source range.

    The spectrum decides what is due (a fitted formula extrapolates, a table is zero
    outside): :meth:`railride.track.spectra.TrackSpectrum.band_coverage_warning`.
    """
    message = track.band_coverage_warning(band_hz, speed_m_s)
    if message is not None:
        warnings.warn(message, AccuracyWarning, stacklevel=3)


@dataclass(frozen=True)
class ResponseSpectra:
    """Carbody displacement and acceleration PSDs (eqs 65–67 of [1]), one-sided per Hz.

    Arrays have shape ``(npts,) + speed.shape + (nf,)``.

    Attributes
    ----------
    frequency_hz : numpy.ndarray
        Frequency grid [Hz].
    speed_m_s : numpy.ndarray
        Speed(s) [m/s].
    x_m : numpy.ndarray
        Abscissae of the points from the rear end [m].
    point_names : tuple of str
        Names of the points ("centre", "bogie1", "bogie2", "x<m>").
    track_psd_m2_hz : numpy.ndarray
        One-sided temporal PSD of the irregularity, shape ``speed.shape + (nf,)`` [m²/Hz].
    displacement_psd_m2_hz : numpy.ndarray
        |Hc|²·Gᶠ (eqs 65–66) [m²/Hz].
    acceleration_psd_m2_s4_hz : numpy.ndarray
        ω⁴|Hc|²·Gᶠ (eq 67) [(m s⁻²)²/Hz].
    """

    frequency_hz: np.ndarray
    speed_m_s: np.ndarray
    x_m: np.ndarray
    point_names: tuple[str, ...]
    track_psd_m2_hz: np.ndarray
    displacement_psd_m2_hz: np.ndarray
    acceleration_psd_m2_s4_hz: np.ndarray

    def to_table(self) -> dict[str, np.ndarray]:
        """Table of the spectra at one speed, in the layout ``railride psd`` writes.

        Columns ``frequency_hz``, ``track_psd_m2_per_hz``, then
        ``<point>_acc_psd_m2_s4_per_hz`` per point; one-sided PSDs per hertz (variance =
        ∫ PSD df).

        Returns
        -------
        dict of str to numpy.ndarray
            Equal-length columns in order [unit in the column name].

        Raises
        ------
        ParameterError
            If the spectra hold more than one speed.
        """
        if np.size(self.speed_m_s) != 1:
            raise validation.error("speed_m_s", self.speed_m_s, "a single speed in m/s",
                                   hint="to_table needs the spectra of one speed")
        nf = self.frequency_hz.size
        table = {"frequency_hz": self.frequency_hz,
                 "track_psd_m2_per_hz": np.reshape(self.track_psd_m2_hz, nf)}
        acc = np.reshape(self.acceleration_psd_m2_s4_hz, (len(self.point_names), nf))
        for i, name in enumerate(self.point_names):
            table[f"{name}_acc_psd_m2_s4_per_hz"] = acc[i]
        return table

    def to_csv(self, path: str | Path, *, overwrite: bool = False) -> None:
        """Write :meth:`to_table` as CSV (:func:`railride.io.files.write_csv`, %.12g).

        Parameters
        ----------
        path : str or Path
            Output file; must not exist unless ``overwrite``.
        overwrite : bool, optional
            Replace an existing file.
        """
        table = self.to_table()
        write_csv(path, table, overwrite=overwrite,
                  allow_infinite=INFINITE_AT_0_HZ)


def reference_points(response: CarbodyResponse, x_m: ArrayLike = ()
                     ) -> tuple[np.ndarray, tuple[str, ...]]:
    """Abscissae and names of the centre, the two bogie points and any extra ``x_m`` [m]."""
    return reference_abscissae(response.model, x_m)


def reference_abscissae(model: VehicleModel, x_m: ArrayLike = ()
                        ) -> tuple[np.ndarray, tuple[str, ...]]:
    """Abscissae [m] and names of the centre, the two bogie points and any extra ``x_m``."""
    length = model.vehicle.carbody.length
    l1, l2 = model.bogie_abscissae
    extra = np.atleast_1d(np.asarray(x_m, dtype=float))
    x = np.concatenate([[length / 2, l1, l2], extra])
    names = ("centre", "bogie1", "bogie2", *(f"x{v:g}" for v in extra))
    return x, names


def acceleration_psd(response: CarbodyResponse, track: TrackSpectrum,
                     x_m: ArrayLike = ()) -> ResponseSpectra:
    """Displacement and acceleration PSDs at the reference points (eqs 65–67 of [1]).

    Parameters
    ----------
    response : CarbodyResponse
        Response functions at one or more speeds.
    track : TrackSpectrum
        The track irregularity spectrum.
    x_m : array_like, optional
        Extra abscissae from the rear end [m].

    Returns
    -------
    ResponseSpectra

    Raises
    ------
    ParameterError
        If a PSD is NaN or infinite (the track PSD at f > 0, any acceleration PSD): the
        response or the spectrum overflowed, e.g. for a speed so low that ω/V overflows or a
        singular vehicle; only the track PSD at 0 Hz may be +inf (:data:`INFINITE_AT_0_HZ`).
    """
    x, names = reference_points(response, x_m)
    f = response.frequency_hz
    g = one_sided_per_hz(track_temporal_psd(track, f, response.speed_m_s))
    h = response.at(x)
    h2 = np.square(h.real)
    h2 += np.square(h.imag)  # |Hc|² in real arithmetic (no square root of abs)
    with np.errstate(invalid="ignore"):
        disp = h2 * g
    omega4 = (2 * np.pi * f) ** 4
    with np.errstate(invalid="ignore"):
        acc = np.where(omega4 > 0, omega4 * disp, 0.0)  # ω⁴G → 0 at ω = 0 for S = O(Ω⁻²)
    _check_finite(f, response.speed_m_s, g, acc, names)
    return ResponseSpectra(frequency_hz=f, speed_m_s=response.speed_m_s, x_m=x,
                           point_names=names, track_psd_m2_hz=g,
                           displacement_psd_m2_hz=disp, acceleration_psd_m2_s4_hz=acc)


def point_acceleration_psd(points: PointResponse, track: TrackSpectrum,
                           speed_m_s: ArrayLike) -> np.ndarray:
    """Acceleration PSD ω⁴·|Hc(x)|²·Gᶠ(f) at fixed points, frequency-major (eq 67 of [1]).

    The numbers of :func:`acceleration_psd` (to rounding: |Hc|² is formed as
    (Re Hc)² + (Im Hc)² and ω⁴·Gᶠ before the product) without its complex temporaries,
    for the pipeline's quadrature, which integrates over the leading axis.

    Parameters
    ----------
    points : PointResponse
        The response at the points (:meth:`railride.frequency.response.PartialResponse.points`).
    track : TrackSpectrum
        The track irregularity spectrum.
    speed_m_s : float or array_like
        Speed(s) [m s⁻¹].

    Returns
    -------
    numpy.ndarray
        One-sided acceleration PSD, shape (nf, npts, n_speeds) [(m s⁻²)² Hz⁻¹]. A speed's
        values do not depend on the other speeds asked for.

    Raises
    ------
    ParameterError
        As :func:`acceleration_psd`: a non-finite track PSD at f > 0 or acceleration PSD.
    """
    v = np.atleast_1d(check_speed(speed_m_s)).astype(float).ravel()
    f = points.frequency_hz
    acc = points.squared_magnitude_checked(v)
    acc *= _acceleration_scale(track, f, v)[:, None, :]
    if f[0] == 0:
        acc[0] = 0.0  # eq 67 at ω = 0, whatever |Hc|² is there
    # one sum finds any NaN or infinity (all terms are >= 0); only then look for where
    if not np.isfinite(np.sum(acc)):
        x_ref, names = reference_abscissae(points.model, points.x_m[3:])
        if not np.array_equal(x_ref, points.x_m):
            names = tuple(f"x{x:g}" for x in points.x_m)
        _check_finite(f, v, _temporal_psd_by_frequency(track, f, v).T, acc.transpose(1, 2, 0),
                      names)
    return acc


def _temporal_psd_by_frequency(track: TrackSpectrum, f: np.ndarray, v: np.ndarray
                               ) -> np.ndarray:
    """Gᶠ = 2·S(ω/V)/V (eq 64), frequency-major (nf, n_speeds) [m² Hz⁻¹]."""
    omega = 2 * np.pi * f
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)  # as in track_temporal_psd
        with np.errstate(divide="ignore"):
            return one_sided_per_hz(spatial_to_temporal_psd(
                track.spatial_psd(omega[:, None] / v), v))


def _acceleration_scale(track: TrackSpectrum, f: np.ndarray, v: np.ndarray) -> np.ndarray:
    """ω⁴·Gᶠ (eqs 64, 67; 0 at ω = 0), frequency-major (nf, n_speeds) [m² s⁻⁴ Hz⁻¹].

    The factor of |Hc|² in the acceleration PSD; it does not depend on the vehicle, so it is
    kept for reuse (a sweep's vehicles share it) like the filter factors, for spectra that
    can be a key (all the named ones). Refuses a non-finite track PSD at f > 0.
    """
    def compute() -> tuple[np.ndarray, ...]:
        g = _temporal_psd_by_frequency(track, f, v)
        omega4 = (2 * np.pi * f)**4
        with np.errstate(invalid="ignore"):
            scale = np.where(omega4[:, None] > 0, omega4[:, None] * g, 0.0)
        if not np.isfinite(np.sum(scale)):
            _check_finite(f, v, g.T, np.zeros((1, v.size, f.size)), ("",))
        return (scale,)

    try:
        hash(track)
    except TypeError:
        return compute()[0]
    key = ("acceleration-scale", track, f.tobytes(), v.tobytes())
    return _response._cached(key, 8 * f.size * v.size, compute)[0]


def _check_finite(f: np.ndarray, speed_m_s: np.ndarray, g: np.ndarray, acc: np.ndarray,
                  names: tuple[str, ...]) -> None:
    """Refuse a non-finite PSD, naming where it arose (see :func:`acceleration_psd`)."""
    bad_track = ~np.isfinite(g) & (f > 0)
    bad_acc = ~np.isfinite(acc)
    if not (np.any(bad_track) or np.any(bad_acc)):
        return
    speeds = np.atleast_1d(speed_m_s)
    if np.any(bad_track):
        *lead, k = (int(i[0]) for i in np.nonzero(bad_track))
        what, value = "track PSD", g[(*lead, k)]
    else:
        point, *lead, k = (int(i[0]) for i in np.nonzero(bad_acc))
        what, value = f"acceleration PSD at {names[point]}", acc[(point, *lead, k)]
    v = float(speeds[lead[0]] if lead else speeds[0])
    raise ParameterError(
        f"{what} = {float(value)!r} at {f[k]:.6g} Hz and speed {v:.6g} m/s: expected a finite "
        "value; the computation overflowed or the response is undefined there (an extreme "
        "speed or a singular vehicle)")
