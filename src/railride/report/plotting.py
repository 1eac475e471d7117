"""Figures of the model's results (matplotlib, safe without a display).

Every function draws one figure of the pipeline of Dumitriu [1]: the geometric filtering
(eqs 32–33), the partial response functions (eqs 49–60), the carbody response functions
(eqs 47, 51), the acceleration PSDs (eq 67) and the comfort measures against speed
(eqs 68–72 and EN 12299 [2]). They take ``ax=None`` (or ``axes=None`` for multi-panel
figures): without one they create a :class:`matplotlib.figure.Figure` of their own
(no pyplot, so no global state and no display needed), and return the Axes (or the
Figure for multi-panel plots).

Every line carries a ``gid`` naming what it shows (e.g. ``"bogie1"``, ``"hf1_sym"``,
``"centre@160"`` for 160 km/h), so callers and tests can read the plotted data back with
``line.get_xdata()`` / ``line.get_ydata()``. Data are plotted in SI units except speeds,
shown in km/h: this module is a user-interface boundary and converts with
:func:`railride.units.m_s_to_kmh` only here.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
.. [2] EN 12299:2009, "Railway applications - Ride comfort for passengers - Measurement
   and evaluation", CEN, 2009.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from railride.comfort import constants as cc
from railride.errors import ParameterError, describe
from railride.frequency.geometric_filter import check_frequency, check_speed, geometric_filter
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import PartialResponse, partial_response
from railride.model.vehicle import Vehicle
from railride.pipeline.ride import RideComfort
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum
from railride.units import m_s_to_kmh

__all__ = [
    "DEFAULT_FREQUENCY_HZ", "POINT_COLOURS", "POINT_LABELS", "COMFORT_BAND_COLOURS",
    "FIGURE_SIZE_IN", "plot_geometric_filter", "PARTIAL_RESPONSE_CURVES",
    "plot_partial_responses", "plot_response_functions", "plot_acceleration_psd",
    "plot_comfort_vs_speed", "plot_sperling_vs_speed",
]

DEFAULT_FREQUENCY_HZ = np.linspace(0.0, 20.0, 2001)
"""Default frequency grid of the frequency-domain figures: the paper's 0–20 Hz band in
0.01 Hz steps, fine enough for the geometric-filter oscillation down to 20 km/h [Hz]."""

POINT_COLOURS = {"centre": "#1f77b4", "bogie1": "#d62728", "bogie2": "#2ca02c"}
"""Line colour of each reference point, the same in every figure."""

POINT_LABELS = {
    "centre": "carbody centre",
    "bogie1": "above bogie 1 (leading)",
    "bogie2": "above bogie 2 (trailing)",
}
"""Legend text of each reference point."""

COMFORT_BAND_COLOURS = ("#d9f0d3", "#edf8c4", "#fff3c4", "#fddbc7", "#f4a582")
"""Fill colours of the EN 12299 comfort classes, best to worst."""

FIGURE_SIZE_IN = (8.0, 4.5)
"""Size of a single-panel figure created here [in]."""


# --------------------------------------------------------------------------- checks
def _solved(vehicle: object, frequency_hz: ArrayLike | None) -> tuple[Vehicle, PartialResponse]:
    """The vehicle and its partial responses: reuse a given PartialResponse (no new solve)."""
    if isinstance(vehicle, PartialResponse):
        if frequency_hz is not None:
            raise ParameterError("frequency_hz: not allowed with a PartialResponse, whose "
                                 "frequency grid is used")
        return vehicle.model.vehicle, vehicle
    checked = _check_vehicle(vehicle)
    return checked, partial_response(checked, _frequency(frequency_hz))


def _check_vehicle(vehicle: object) -> Vehicle:
    if isinstance(vehicle, PartialResponse):
        return vehicle.model.vehicle
    if not isinstance(vehicle, Vehicle):
        raise ParameterError(f"vehicle = {describe(vehicle)}: expected a railride Vehicle "
                             "(see railride.model.vehicle.preset / load_vehicle)")
    return vehicle


def _frequency(frequency_hz: ArrayLike | None) -> np.ndarray:
    return DEFAULT_FREQUENCY_HZ if frequency_hz is None else check_frequency(frequency_hz)


def _scalar_speed(speed_m_s: float) -> float:
    speed = check_speed(speed_m_s, "speed_m_s")
    if speed.ndim != 0:
        raise ParameterError(f"speed_m_s = {describe(speed_m_s)}: expected one speed [m/s]")
    return float(speed)


def _axes(ax: Axes | None, figsize: tuple[float, float] = FIGURE_SIZE_IN) -> Axes:
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig.add_subplot()
    if not isinstance(ax, Axes):
        raise ParameterError(f"ax = {describe(ax)}: expected a matplotlib Axes or None")
    return ax


def _axes_list(axes: Sequence[Axes] | None, n: int, figsize: tuple[float, float],
               **subplots: object) -> tuple[Figure, list[Axes]]:
    if axes is None:
        fig = Figure(figsize=figsize, layout="constrained")
        grid = fig.subplots(**subplots, squeeze=False)
        return fig, list(grid.ravel())
    axes = list(np.ravel(np.asarray(axes, dtype=object)))
    if len(axes) != n or not all(isinstance(a, Axes) for a in axes):
        raise ParameterError(f"axes = {describe(axes)}: expected {n} matplotlib Axes or None")
    return axes[0].figure, axes


def _check_result(result: object) -> RideComfort:
    if not isinstance(result, RideComfort):
        raise ParameterError(f"result = {describe(result)}: expected a RideComfort from "
                             "railride.pipeline.ride.ride_comfort")
    return result


def _point_line(ax: Axes, x: np.ndarray, y: np.ndarray, name: str, *, gid: str | None = None,
                label: str | None = None, **style: object) -> None:
    (line,) = ax.plot(x, y, color=POINT_COLOURS.get(name),
                      label=POINT_LABELS.get(name, name) if label is None else label, **style)
    line.set_gid(name if gid is None else gid)


# --------------------------------------------------------------------------- figures
def plot_geometric_filter(vehicle: Vehicle, speed_m_s: float,
                          frequency_hz: ArrayLike | None = None,
                          ax: Axes | None = None) -> Axes:
    """Plot the moduli of the geometric-filtering characteristics Hf1,2± (eqs 32–33 of [1]).

    |Hf1⁺| = 4|cos(ωac/V)cos(ωab/V)|, |Hf2⁺| = 4|sin(ωac/V)sin(ωab/V)|,
    |Hf1⁻| = 4|sin(ωac/V)cos(ωab/V)|, |Hf2⁻| = 4|cos(ωac/V)sin(ωab/V)|; line gids
    ``hf1_sym``, ``hf2_sym``, ``hf1_anti``, ``hf2_anti``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (only ac and ab enter) [-].
    speed_m_s : float
        Vehicle speed V [m/s].
    frequency_hz : array_like, optional
        Frequency grid; default :data:`DEFAULT_FREQUENCY_HZ` [Hz].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    vehicle = _check_vehicle(vehicle)
    speed = _scalar_speed(speed_m_s)
    f = _frequency(frequency_hz)
    ax = _axes(ax)
    hf = geometric_filter(f, speed, vehicle.carbody.bogie_semi_spacing,
                          vehicle.bogie.semi_wheelbase)
    curves = (("hf1_sym", hf.sym[0], "|Hf1⁺|  bounce (eq 32)", "#1f77b4", "-"),
              ("hf2_sym", hf.sym[1], "|Hf2⁺|  symmetric pitch (eq 32)", "#1f77b4", "--"),
              ("hf1_anti", hf.anti[0], "|Hf1⁻|  antisymmetric bounce (eq 33)", "#ff7f0e", "-"),
              ("hf2_anti", hf.anti[1], "|Hf2⁻|  pitch in phase (eq 33)", "#ff7f0e", "--"))
    for gid, h, label, colour, style in curves:
        (line,) = ax.plot(f, np.abs(h), style, color=colour, label=label, linewidth=1.2)
        line.set_gid(gid)
    ax.set_xlim(f[0], f[-1])
    ax.set_ylim(0.0, 4.2)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("|Hf| [-]")
    ax.set_title(f"Geometric filtering at {m_s_to_kmh(speed):g} km/h "
                 f"(2ac = {2 * vehicle.carbody.bogie_semi_spacing:g} m, "
                 f"2ab = {2 * vehicle.bogie.semi_wheelbase:g} m)")
    ax.legend(loc="upper right", fontsize="small", framealpha=0.9)
    ax.grid(True, alpha=0.3)
    return ax


PARTIAL_RESPONSE_CURVES = (
    ("centre_sym_bounce", "|Hcmη1⁺|  centre, bounce input (eq 49)", "#1f77b4", "-"),
    ("centre_sym_pitch", "|Hcmη2⁺|  centre, pitch input (eq 50)", "#1f77b4", "--"),
    ("bogie_sym_bounce", "|Hcbη1⁺|  bogie, sym. bounce input (eq 57)", "#d62728", "-"),
    ("bogie_sym_pitch", "|Hcbη2⁺|  bogie, sym. pitch input (eq 58)", "#d62728", "--"),
    ("bogie_anti_bounce", "|Hcbη1⁻|  bogie, antisym. bounce input (eq 59)", "#9467bd", "-"),
    ("bogie_anti_pitch", "|Hcbη2⁻|  bogie, antisym. pitch input (eq 60)", "#9467bd", "--"),
)
"""(field of ReferencePartials = line gid, legend, colour, style) of the partial responses."""


def plot_partial_responses(vehicle: Vehicle, frequency_hz: ArrayLike | None = None,
                           ax: Axes | None = None) -> Axes:
    """Plot the moduli of the partial response functions (eqs 49–50, 57–60 of [1]).

    These do not depend on speed: each is the carbody displacement at the centre or above
    a bogie per unit amplitude of one excitation mode η1,2± (eqs 17–18). Logarithmic
    ordinate; line gids are the field names of
    :class:`railride.frequency.response.ReferencePartials`.

    Parameters
    ----------
    vehicle : Vehicle or PartialResponse
        The vehicle, or its partial responses already solved on a grid (then reused, and
        ``frequency_hz`` must be None) [-].
    frequency_hz : array_like, optional
        Frequency grid; default :data:`DEFAULT_FREQUENCY_HZ` [Hz].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    vehicle, solved = _solved(vehicle, frequency_hz)
    f = solved.frequency_hz
    ax = _axes(ax)
    partials = solved.reference_partials()
    for gid, label, colour, style in PARTIAL_RESPONSE_CURVES:
        (line,) = ax.semilogy(f, np.abs(getattr(partials, gid)), style, color=colour,
                              label=label, linewidth=1.2)
        line.set_gid(gid)
    ax.set_xlim(f[0], f[-1])
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("|partial response| [-]")
    ax.set_title(f"Partial response functions, {vehicle.name} (independent of speed)")
    ax.legend(loc="lower left", fontsize="small", framealpha=0.9)
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_response_functions(vehicle: Vehicle, speeds_m_s: ArrayLike,
                            frequency_hz: ArrayLike | None = None,
                            axes: Sequence[Axes] | None = None) -> Figure:
    """Plot |Hcm|, |Hcb1|, |Hcb2| (eqs 47 and 51 of [1]) at several speeds, one panel each.

    The carbody displacement at the centre and above the leading and trailing bogies per
    unit irregularity amplitude; |H| → 1 as f → 0 (the car follows a very long wave).
    Line gids are ``"<point>@<speed in km/h>"``, e.g. ``"bogie1@160"``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
    speeds_m_s : array_like
        One or more speeds V [m/s].
    frequency_hz : array_like, optional
        Frequency grid; default :data:`DEFAULT_FREQUENCY_HZ` [Hz].
    axes : sequence of 3 matplotlib.axes.Axes, optional
        Axes for the centre, bogie 1 and bogie 2; a new figure if None [-].

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    vehicle, solved = _solved(vehicle, frequency_hz)
    speeds = np.atleast_1d(check_speed(speeds_m_s, "speeds_m_s")).ravel()
    f = solved.frequency_hz
    fig, panels = _axes_list(axes, 3, (12.0, 4.2), nrows=1, ncols=3, sharey=True)
    response = solved.carbody(speeds)
    colours = [f"C{i % 10}" for i in range(speeds.size)]
    for panel, name in zip(panels, ("centre", "bogie1", "bogie2"), strict=True):
        h = np.abs(getattr(response, name))
        for i, v in enumerate(speeds):
            kmh = m_s_to_kmh(float(v))
            (line,) = panel.plot(f, h[i], color=colours[i], linewidth=1.1,
                                 label=f"{kmh:g} km/h")
            line.set_gid(f"{name}@{kmh:g}")
        panel.set_title({"centre": "|Hcm|  carbody centre (eq 47)",
                         "bogie1": "|Hcb1|  above bogie 1, leading (eq 51)",
                         "bogie2": "|Hcb2|  above bogie 2, trailing (eq 51)"}[name],
                        fontsize="medium")
        panel.set_xlim(f[0], f[-1])
        panel.set_xlabel("frequency f [Hz]")
        panel.grid(True, alpha=0.3)
    panels[0].set_ylabel("|carbody displacement / irregularity| [m/m]")
    panels[0].legend(loc="upper right", fontsize="small")
    return fig


def plot_acceleration_psd(vehicle: Vehicle, speed_m_s: float,
                          track: str | TrackSpectrum,
                          frequency_hz: ArrayLike | None = None,
                          ax: Axes | None = None) -> Axes:
    """Plot the carbody vertical-acceleration PSD at the three points (eq 67 of [1]).

    One-sided PSD per hertz, Gᶠ(f) = 2·ω⁴|Hc|²·G(ω) with G(ω) = S(ω/V)/V (eq 64), so that
    its integral over f is the variance of eq 68. Line gids ``centre``, ``bogie1``,
    ``bogie2``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
    speed_m_s : float
        Vehicle speed V [m/s].
    track : str or TrackSpectrum
        Track spectrum name (see :data:`railride.track.spectra.TRACK_NAMES`), CSV path or object
        [-].
    frequency_hz : array_like, optional
        Frequency grid; default :data:`DEFAULT_FREQUENCY_HZ` [Hz].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    vehicle, solved = _solved(vehicle, frequency_hz)
    speed = _scalar_speed(speed_m_s)
    f = solved.frequency_hz
    spectrum = track if isinstance(track, TrackSpectrum) else track_spectrum(track)
    ax = _axes(ax)
    spectra = acceleration_psd(solved.carbody(speed), spectrum)
    for j, name in enumerate(spectra.point_names):
        _point_line(ax, f, spectra.acceleration_psd_m2_s4_hz[j], name, linewidth=1.2)
    ax.set_xlim(f[0], f[-1])
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("acceleration PSD [(m s⁻²)²/Hz]")
    ax.set_title(f"Carbody vertical acceleration PSD at {m_s_to_kmh(speed):g} km/h, "
                 f"track {spectrum.name}")
    ax.legend(loc="upper right", fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax


def _comfort_bands(ax: Axes, top: float) -> None:
    """Shade the EN 12299 comfort classes of N_MV as horizontal bands up to ``top``."""
    edges = (0.0, *cc.COMFORT_SCALE_UPPER_BOUNDS, np.inf)
    for k, label in enumerate(cc.COMFORT_SCALE_LABELS):
        lo, hi = edges[k], min(edges[k + 1], top)
        if lo >= top:
            break
        ax.axhspan(lo, hi, color=COMFORT_BAND_COLOURS[k], zorder=0, linewidth=0)
        ax.text(0.01, hi - 0.03 * top, f"EN 12299: {label}", transform=ax.get_yaxis_transform(),
                ha="left", va="top", fontsize="small", color="0.3", zorder=1)


def _speeds_kmh(result: RideComfort) -> np.ndarray:
    return np.asarray(m_s_to_kmh(np.asarray(result.speed_m_s, dtype=float)))


def plot_comfort_vs_speed(result: RideComfort,
                          axes: Sequence[Axes] | None = None) -> Figure:
    """Plot a_rms (eq 68 of [1]) and N_MV against speed, with the EN 12299 comfort scale.

    Upper panel: RMS vertical acceleration at every point (gids ``"a_rms:<point>"``).
    Lower panel: the paper's comfort index, Gaussian-quantile form of eq 72 (dashed,
    ``"n_mv:<point>"``), and the EN 12299 standard method 6·a_ZP95 (solid,
    ``"n_mv_en12299:<point>"``) over the comfort classes of EN 12299 [2] shaded as bands.

    Parameters
    ----------
    result : RideComfort
        Output of :func:`railride.pipeline.ride.ride_comfort` [-].
    axes : sequence of 2 matplotlib.axes.Axes, optional
        Axes for a_rms and N_MV; a new figure if None [-].

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    result = _check_result(result)
    fig, (top, bottom) = _axes_list(axes, 2, (8.0, 7.6), nrows=2, ncols=1, sharex=True)
    kmh = _speeds_kmh(result)
    for j, name in enumerate(result.point_names):
        _point_line(top, kmh, result.a_rms_m_s2[:, j], name, gid=f"a_rms:{name}", marker=".")
        label = POINT_LABELS.get(name, name)
        _point_line(bottom, kmh, result.n_mv_en12299[:, j], name, marker=".",
                    gid=f"n_mv_en12299:{name}", label=f"{label}, EN 12299 (6·a_ZP95)")
        _point_line(bottom, kmh, result.n_mv[:, j], name, linestyle="--",
                    gid=f"n_mv:{name}", label=f"{label}, paper eq 72")
    top.set_ylabel("a_rms [m s⁻²]")
    top.set_ylim(bottom=0.0)
    top.set_title(f"Ride comfort of {result.vehicle_name} on {result.track_name}, "
                  f"{result.band_hz[0]:g}–{result.band_hz[1]:g} Hz")
    top.legend(loc="upper left", fontsize="small")
    top.grid(True, alpha=0.3)
    peak = np.nanmax(np.concatenate([result.n_mv.ravel(), result.n_mv_en12299.ravel(), [0.0]]))
    upper = next((b for b in cc.COMFORT_SCALE_UPPER_BOUNDS if b > 1.1 * peak), 6.0)
    _comfort_bands(bottom, upper)
    bottom.set_ylim(0.0, upper)
    if kmh.size > 1:
        bottom.set_xlim(kmh.min(), kmh.max())
    bottom.set_xlabel("speed [km/h]")
    bottom.set_ylabel("mean comfort index N_MV [-]")
    bottom.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize="small", ncol=2,
                  frameon=False)
    bottom.grid(True, alpha=0.3)
    return fig


def plot_sperling_vs_speed(result: RideComfort, ax: Axes | None = None) -> Axes:
    """Plot Sperling's vertical ride index Wz against speed at the three points.

    Wz from the spectral form of Sperling's formula (see
    :func:`railride.comfort.measures.sperling_from_weighted_mean_square`); line gids ``centre``,
    ``bogie1``, ``bogie2``.

    Parameters
    ----------
    result : RideComfort
        Output of :func:`railride.pipeline.ride.ride_comfort` [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    result = _check_result(result)
    ax = _axes(ax)
    kmh = _speeds_kmh(result)
    for j, name in enumerate(result.point_names):
        _point_line(ax, kmh, result.wz[:, j], name, marker=".")
    if kmh.size > 1:
        ax.set_xlim(kmh.min(), kmh.max())
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("Sperling ride index Wz [-]")
    ax.set_title(f"Sperling ride index (vertical), {result.vehicle_name} on "
                 f"{result.track_name}")
    ax.legend(loc="upper left", fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax
