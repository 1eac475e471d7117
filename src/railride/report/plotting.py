"""Figures of the model's results (matplotlib, safe without a display).

Every function draws one result of the pipeline of Dumitriu [1]: the geometric filtering
(eqs 32–33, a :class:`~railride.frequency.geometric_filter.GeometricFilter`), the partial
response functions (eqs 49–60, a :class:`~railride.frequency.response.PartialResponse`),
the carbody response functions (eqs 47, 51, a
:class:`~railride.frequency.response.CarbodyResponse`), the acceleration PSDs (eq 67, a
:class:`~railride.frequency.psd.ResponseSpectra`) and the comfort measures against speed
(eqs 68–72, EN 12299 [2], Sperling [3], a :class:`~railride.pipeline.ride.RideComfort`).
They take results, never a vehicle, so nothing is computed twice: the report draws and
tabulates the same arrays. They take ``ax=None`` (or ``axes=None`` for multi-panel
figures): without one they create a :class:`matplotlib.figure.Figure` of their own (no
pyplot, so no global state and no display needed), and return the Axes (or the Figure).

Every line carries a ``gid`` naming what it shows (e.g. ``"bogie1"``, ``"hf1_sym"``,
``"centre@160"`` for 160 km/h), so callers and tests can read the plotted data back with
``line.get_xdata()`` / ``line.get_ydata()``. Legends sit below the axes, never over a
curve; logarithmic axes span only decades that hold data. Data are plotted in SI units
except speeds, shown in km/h: this module is a user-interface boundary and converts with
:func:`railride.units.m_s_to_kmh` only here.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009.
.. [3] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen," Glasers Annalen, vol. 80, pp. 314-320, 1956.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any, Literal

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from railride import validation as check
from railride.comfort import constants as cc
from railride.frequency.geometric_filter import GeometricFilter
from railride.frequency.psd import ResponseSpectra, reference_points
from railride.frequency.response import CarbodyResponse, PartialResponse
from railride.pipeline.ride import RideComfort
from railride.report.contributions import ModeContributions
from railride.units import m_s_to_kmh

__all__ = [
    "COMFORT_BAND_COLOURS",
    "DEFAULT_FREQUENCY_HZ",
    "FIGURE_SIZE_IN",
    "PAPER_EQUATIONS",
    "POINT_COLOURS",
    "POINT_LABELS",
    "LEGEND_GAP",
    "PsdScale",
    "SPERLING_BAND_COLOURS",
    "partial_response_curves",
    "plot_acceleration_psd",
    "plot_comfort_vs_speed",
    "plot_geometric_filter",
    "plot_mode_contributions",
    "plot_partial_responses",
    "plot_response_functions",
    "plot_sperling_vs_speed",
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

SPERLING_BAND_COLOURS = ("#f7fbf4", "#d9f0d3", "#edf8c4", "#fff3c4", "#fee6b0", "#fddbc7",
                         "#f8b99c", "#f4a582")
"""Fill colours below Sperling's scale and of its seven levels, best to worst."""

FIGURE_SIZE_IN = (8.0, 4.8)
"""Size of a single-panel figure created here [in]."""

PsdScale = Literal["linear", "log"]
"""Axes of a PSD plot: linear (the area is the mean square) or logarithmic (both axes)."""

PAPER_EQUATIONS = {
    "centre_sym_bounce": 49, "centre_sym_pitch": 50, "bogie_sym_bounce": 57,
    "bogie_sym_pitch": 58, "bogie_anti_bounce": 59, "bogie_anti_pitch": 60,
}
"""Equation of [1] of each partial response function, shown in the legend [-]."""

LEGEND_GAP = 4.4
"""Gap between the axes and a legend below them, clear of the tick labels and the axis
label [font sizes of the legend]."""

_LOG_DECADES = 4.0
"""Most decades a logarithmic ordinate spans below its top [-]."""


# --------------------------------------------------------------------------- checks
def _check(value: object, kind: type, field: str, source: str) -> None:
    check.instance_of(field, value, kind, f"a {kind.__name__} (from {source})")


def _one_speed(speed_m_s: np.ndarray, field: str) -> float:
    speed = np.asarray(speed_m_s, dtype=float)
    if speed.size != 1:
        raise check.error(f"{field}.speed_m_s", speed.tolist(), "one speed in m/s")
    return float(speed.ravel()[0])


def _axes(ax: Axes | None, figsize: tuple[float, float] = FIGURE_SIZE_IN) -> Axes:
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig.add_subplot()
    return check.instance_of("ax", ax, Axes, "a matplotlib Axes or None")


def _axes_list(axes: Sequence[Axes] | None, n: int, figsize: tuple[float, float],
               **subplots: Any) -> tuple[Figure, list[Axes]]:
    if axes is None:
        fig = Figure(figsize=figsize, layout="constrained")
        grid = fig.subplots(**subplots, squeeze=False)
        return fig, list(grid.ravel())
    axes = list(np.ravel(np.asarray(axes, dtype=object)))
    if len(axes) != n or not all(isinstance(a, Axes) for a in axes):
        raise check.error("axes", axes, f"{n} matplotlib Axes or None")
    figure = axes[0].get_figure()
    assert isinstance(figure, Figure)
    return figure, axes


def _point_line(ax: Axes, x: np.ndarray, y: np.ndarray, name: str, *, gid: str | None = None,
                label: str | None = None, **style: object) -> None:
    (line,) = ax.plot(x, y, color=POINT_COLOURS.get(name),
                      label=POINT_LABELS.get(name, name) if label is None else label,
                      **style)  # type: ignore[arg-type]
    line.set_gid(name if gid is None else gid)


_MINOR_SUBS = tuple(float(k) for k in range(2, 10))


def _legend_below(ax: Axes, ncol: int, **options: object) -> None:
    """A legend under the axes, never over a curve."""
    ax.legend(ncol=ncol, fontsize="small", frameon=False, loc="upper center",
              bbox_to_anchor=(0.5, 0.0), borderaxespad=LEGEND_GAP,
              **options)


def _log_range(values: Sequence[np.ndarray], x: np.ndarray, xlim: tuple[float, float]
               ) -> tuple[float, float]:
    """Ordinate limits on whole decades that hold the data plotted within ``xlim``.

    The top is the decade above the largest value; the bottom is the decade below the
    smallest, but at most :data:`_LOG_DECADES` below the top (deep notches then leave the
    axes rather than stretch it).
    """
    inside = (x >= xlim[0]) & (x <= xlim[1])
    data = np.concatenate([np.abs(np.asarray(v))[..., inside].ravel() for v in values])
    data = data[np.isfinite(data) & (data > 0)]
    if data.size == 0:
        return 0.1, 10.0
    top = math.ceil(math.log10(float(data.max())) + 0.02)
    bottom = max(math.floor(math.log10(float(data.min()))), top - _LOG_DECADES)
    return 10.0**bottom, 10.0**top


def _log_frequency_range(f: np.ndarray, lowest_hz: float | None = None
                         ) -> tuple[float, float]:
    """Frequency axis from the decade below ``lowest_hz`` / 2 to the grid's end [Hz].

    Without ``lowest_hz`` the axis starts at the first positive frequency of the grid.
    """
    positive = f[f > 0]
    if positive.size == 0:
        raise check.error("frequency_hz", f, "positive frequencies for a logarithmic "
                          "frequency axis in Hz")
    start = positive[0] if lowest_hz is None else max(positive[0], lowest_hz / 2.0)
    return max(float(positive[0]), 10.0 ** math.floor(math.log10(start))), float(f[-1])


def _log_axes(ax: Axes, *, x: bool = True, y: bool = True) -> None:
    """Logarithmic axes with few tick labels: 1-2-5 steps in hertz, decades in y.

    Points at f = 0 (or at zero) are masked, not clipped; minor ticks carry no label
    (labelling every minor tick costs seconds per figure and adds only clutter).
    """
    if x:
        ax.set_xscale("log", nonpositive="mask")
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_locator(LogLocator(subs=_MINOR_SUBS))
        ax.xaxis.set_minor_formatter(NullFormatter())
    if y:
        ax.set_yscale("log", nonpositive="mask")
        ax.yaxis.set_major_locator(LogLocator())
        ax.yaxis.set_minor_locator(LogLocator(subs=_MINOR_SUBS))
        ax.yaxis.set_minor_formatter(NullFormatter())


def _peak_frequency(values: Sequence[np.ndarray], f: np.ndarray) -> float | None:
    """Frequency of the largest value of any curve (the strongest resonance) [Hz]."""
    data = np.stack([np.abs(np.asarray(v)).reshape(-1, f.size) for v in values]
                    ).reshape(-1, f.size)
    data = np.where(np.isfinite(data), data, -np.inf)
    if not np.any(np.isfinite(data)):
        return None
    return float(f[np.unravel_index(int(np.argmax(data)), data.shape)[1]]) or None


# --------------------------------------------------------------------------- figures
def plot_geometric_filter(hf: GeometricFilter, ax: Axes | None = None, *,
                          title: str | None = None) -> Axes:
    """Plot the moduli of the geometric-filtering characteristics Hf1,2± (eqs 32–33 of [1]).

    |Hf1⁺| = 4|cos(ωac/V)cos(ωab/V)|, |Hf2⁺| = 4|sin(ωac/V)sin(ωab/V)|,
    |Hf1⁻| = 4|sin(ωac/V)cos(ωab/V)|, |Hf2⁻| = 4|cos(ωac/V)sin(ωab/V)|; line gids
    ``hf1_sym``, ``hf2_sym``, ``hf1_anti``, ``hf2_anti``.

    Parameters
    ----------
    hf : GeometricFilter
        Output of :func:`railride.frequency.geometric_filter.geometric_filter` at one
        speed [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].
    title : str, optional
        Axes title; default names the speed [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    _check(hf, GeometricFilter, "hf", "railride.frequency.geometric_filter.geometric_filter")
    speed = _one_speed(hf.speed_m_s, "hf")
    f = hf.frequency_hz
    ax = _axes(ax)
    sym, anti = hf.sym.reshape(2, -1), hf.anti.reshape(2, -1)
    curves = (("hf1_sym", sym[0], "|Hf1⁺|  bounce (eq 32)", "#1f77b4", "-"),
              ("hf2_sym", sym[1], "|Hf2⁺|  symmetric pitch (eq 32)", "#1f77b4", "--"),
              ("hf1_anti", anti[0], "|Hf1⁻|  antisymmetric bounce (eq 33)", "#ff7f0e", "-"),
              ("hf2_anti", anti[1], "|Hf2⁻|  pitch in phase (eq 33)", "#ff7f0e", "--"))
    for gid, h, label, colour, style in curves:
        (line,) = ax.plot(f, np.abs(h), style, color=colour, label=label, linewidth=1.2)
        line.set_gid(gid)
    ax.set_xlim(f[0], f[-1])
    ax.set_ylim(0.0, 4.2)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("|Hf| [-]")
    ax.set_title(title or f"Geometric filtering at {m_s_to_kmh(speed):g} km/h")
    _legend_below(ax, 2)
    ax.grid(True, alpha=0.3)
    return ax


def partial_response_curves(partial: PartialResponse
                            ) -> list[tuple[str, np.ndarray, str, str, str]]:
    """The partial response functions at the reference points, one curve each.

    Derived from the fields of :meth:`PartialResponse.reference_partials`, named
    ``<point>_<symmetry>_<input>`` (e.g. ``bogie_anti_pitch``): one colour per point and
    symmetry, one line style per input, so that a model with more coordinates or inputs
    needs no change here. The paper's equation (:data:`PAPER_EQUATIONS`) is added to the
    legend where there is one.

    Parameters
    ----------
    partial : PartialResponse
        The solved partial responses [-].

    Returns
    -------
    list of tuple
        (name = line gid, complex values (nf,), legend, colour, line style) [-].
    """
    partials = partial.reference_partials()
    names = [f.name for f in dataclasses.fields(partials)]
    point_symbol = {"centre": "cm", "bogie": "cb"}
    symmetry_text = {"sym": ("⁺", "sym."), "anti": ("⁻", "antisym.")}
    groups: list[str] = []
    inputs: list[str] = []
    curves = []
    for name in names:
        *group_parts, source = name.split("_")
        group = "_".join(group_parts)
        groups += [group] if group not in groups else []
        inputs += [source] if source not in inputs else []
        point = group_parts[0] if group_parts else group
        sign, sym_text = symmetry_text.get(group_parts[-1] if len(group_parts) > 1 else "",
                                           ("", ""))
        k = inputs.index(source) + 1
        label = (f"|H{point_symbol.get(point, point)}η{k}{sign}|  {point}, "
                 f"{sym_text + ' ' if sym_text else ''}{source} input")
        if name in PAPER_EQUATIONS:
            label += f" (eq {PAPER_EQUATIONS[name]})"
        colour = ("#1f77b4", "#d62728", "#9467bd", "#2ca02c", "#8c564b",
                  "#e377c2")[groups.index(group) % 6]
        style = ("-", "--", ":", "-.")[(k - 1) % 4]
        curves.append((name, getattr(partials, name), label, colour, style))
    return curves


def plot_partial_responses(partial: PartialResponse, ax: Axes | None = None, *,
                           title: str | None = None) -> Axes:
    """Plot the moduli of the partial response functions (eqs 49–50, 57–60 of [1]).

    These do not depend on speed: each is the carbody displacement at the centre or above
    a bogie per unit amplitude of one excitation mode η1,2± (eqs 17–18). Logarithmic axes
    from a decade below the lowest natural frequency, where the resonances are; line gids
    are the field names of :class:`railride.frequency.response.ReferencePartials` (see
    :func:`partial_response_curves`).

    Parameters
    ----------
    partial : PartialResponse
        Output of :func:`railride.frequency.response.partial_response` [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].
    title : str, optional
        Axes title; default names the vehicle [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    _check(partial, PartialResponse, "partial",
           "railride.frequency.response.partial_response")
    f = partial.frequency_hz
    ax = _axes(ax, (8.0, 5.6))
    curves = partial_response_curves(partial)
    for gid, h, label, colour, style in curves:
        (line,) = ax.plot(f, np.abs(h), style, color=colour, label=label, linewidth=1.2)
        line.set_gid(gid)
    xlim = _log_frequency_range(f, _peak_frequency([c[1] for c in curves], f))
    _log_axes(ax)
    ax.set_xlim(*xlim)
    ax.set_ylim(*_log_range([c[1] for c in curves], f, xlim))
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("|partial response| [-]")
    ax.set_title(title or f"Partial response functions, {partial.model.vehicle.name} "
                          "(independent of speed)")
    _legend_below(ax, 2)
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_response_functions(response: CarbodyResponse,
                            axes: Sequence[Axes] | None = None) -> Figure:
    """Plot |Hc| at the reference points (eqs 47 and 51 of [1]) at every speed, one panel each.

    The carbody displacement at the centre and above the leading and trailing bogies per
    unit irregularity amplitude; |H| → 1 as f → 0 (the car follows a very long wave).
    Logarithmic axes from a decade below the lowest natural frequency, so that the body
    and the bending resonances are both readable. Line gids are
    ``"<point>@<speed in km/h>"``, e.g. ``"bogie1@160"``.

    Parameters
    ----------
    response : CarbodyResponse
        Output of :meth:`railride.frequency.response.PartialResponse.carbody` at one or
        more speeds [-].
    axes : sequence of matplotlib.axes.Axes, optional
        One Axes per reference point (centre, bogie 1, bogie 2); a new figure if None [-].

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    _check(response, CarbodyResponse, "response",
           "railride.frequency.response.PartialResponse.carbody")
    x, names = reference_points(response)
    speeds = np.atleast_1d(response.speed_m_s).ravel()
    f = response.frequency_hz
    fig, panels = _axes_list(axes, len(names), (8.0, 2.9 * len(names) + 0.6),
                             nrows=len(names), ncols=1, sharex=True, sharey=True)
    colours = [f"C{i % 10}" for i in range(speeds.size)]
    titles = {"centre": "|Hcm|  carbody centre (eq 47)",
              "bogie1": "|Hcb1|  above bogie 1, leading (eq 51)",
              "bogie2": "|Hcb2|  above bogie 2, trailing (eq 51)"}
    moduli = [np.abs(response.at(float(xj))).reshape(speeds.size, -1) for xj in x]
    xlim = _log_frequency_range(f, _peak_frequency(moduli[:1], f))
    for panel, h, name in zip(panels, moduli, names, strict=True):
        for i, v in enumerate(speeds):
            kmh = m_s_to_kmh(float(v))
            (line,) = panel.plot(f, h[i], color=colours[i], linewidth=1.1,
                                 label=f"{kmh:g} km/h")
            line.set_gid(f"{name}@{kmh:g}")
        panel.set_title(titles.get(name, f"|Hc|  at {name}"), fontsize="medium")
        _log_axes(panel)
        panel.set_ylabel("|Hc| [m/m]")
        panel.grid(True, which="both", alpha=0.3)
    for panel in panels:
        panel.set_xlim(*xlim)
        panel.set_ylim(*_log_range(moduli, f, xlim))
    panels[-1].set_xlabel("frequency f [Hz]")
    _legend_below(panels[-1], min(speeds.size, 6), title="carbody displacement per unit "
                  "irregularity at", title_fontsize="small")
    return fig


def plot_acceleration_psd(spectra: ResponseSpectra, ax: Axes | None = None, *,
                          scale: PsdScale = "linear", track_name: str | None = None) -> Axes:
    """Plot the carbody vertical-acceleration PSD at the reference points (eq 67 of [1]).

    One-sided PSD per hertz, Gᶠ(f) = 2·ω⁴|Hc|²·G(ω) with G(ω) = S(ω/V)/V (eq 64), so that
    its integral over f is the variance of eq 68. Line gids are the point names
    (``centre``, ``bogie1``, ``bogie2``).

    Parameters
    ----------
    spectra : ResponseSpectra
        Output of :func:`railride.frequency.psd.acceleration_psd` at one speed [-].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None [-].
    scale : {"linear", "log"}, optional
        Linear axes (the area under a curve is its mean square) or logarithmic axes
        (frequency and PSD, on the decades that hold the data) [-].
    track_name : str, optional
        Track named in the title [-].

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    _check(spectra, ResponseSpectra, "spectra", "railride.frequency.psd.acceleration_psd")
    check.one_of("scale", scale, ("linear", "log"))
    speed = _one_speed(spectra.speed_m_s, "spectra")
    f = spectra.frequency_hz
    ax = _axes(ax)
    psd = spectra.acceleration_psd_m2_s4_hz.reshape(len(spectra.point_names), -1)
    for j, name in enumerate(spectra.point_names):
        _point_line(ax, f, psd[j], name, linewidth=1.2)
    if scale == "log":
        xlim = _log_frequency_range(f, _peak_frequency(list(psd), f))
        _log_axes(ax)
        ax.set_xlim(*xlim)
        ax.set_ylim(*_log_range(list(psd), f, xlim))
        ax.grid(True, which="both", alpha=0.3)
    else:
        ax.set_xlim(f[0], f[-1])
        ax.set_ylim(0.0, 1.08 * float(np.nanmax(psd)) if np.nanmax(psd) > 0 else 1.0)
        ax.grid(True, alpha=0.3)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("acceleration PSD [(m s⁻²)²/Hz]")
    on = f", track {track_name}" if track_name else ""
    ax.set_title(f"Carbody vertical acceleration PSD at {m_s_to_kmh(speed):g} km/h{on}"
                 + (" (log axes)" if scale == "log" else ""))
    _legend_below(ax, 3)
    return ax


def plot_mode_contributions(contributions: ModeContributions,
                            axes: Sequence[Axes] | None = None) -> Figure:
    """Plot each carbody coordinate's acceleration-PSD term at the three points (eq 67).

    One panel per point (centre, above bogie 1, above bogie 2), log–log: a line per
    coordinate (gid ``<point>_<key>``), the total PSD (black, gid ``<point>_total``) and
    the sum of the terms (dashed grey, gid ``<point>_sum_of_terms``); total and sum differ
    by the cross terms (:mod:`railride.report.contributions`).

    Parameters
    ----------
    contributions : ModeContributions
        Output of :func:`railride.report.contributions.mode_contributions` [-].
    axes : sequence of 3 matplotlib Axes, optional
        Axes to draw on; a new figure if None [-].

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    _check(contributions, ModeContributions, "contributions",
           "railride.report.contributions.mode_contributions")
    c = contributions
    fig, panels = _axes_list(axes, len(c.point_names), (8.0, 11.5), nrows=len(c.point_names))
    f = c.frequency_hz
    colours = (*matplotlib.colormaps["tab10"].colors,  # type: ignore[attr-defined]
               *matplotlib.colormaps["tab20"].colors[1::2])  # type: ignore[attr-defined]
    xlim = _log_frequency_range(f, _peak_frequency(list(c.total_m2_s4_hz), f))
    for j, (point, ax) in enumerate(zip(c.point_names, panels, strict=True)):
        for k, (key, label) in enumerate(zip(c.keys, c.labels, strict=True)):
            (line,) = ax.plot(f, c.terms_m2_s4_hz[k, j], color=colours[k % len(colours)],
                              linewidth=1.0, label=label)
            line.set_gid(f"{point}_{key}")
        (line,) = ax.plot(f, c.total_m2_s4_hz[j], color="black", linewidth=1.6,
                          label="total PSD (eq 67)")
        line.set_gid(f"{point}_total")
        (line,) = ax.plot(f, c.sum_of_terms_m2_s4_hz[j], color="0.5", linestyle="--",
                          linewidth=1.0, label="sum of the terms (no cross terms)")
        line.set_gid(f"{point}_sum_of_terms")
        _log_axes(ax)
        ax.set_xlim(*xlim)
        ax.set_ylim(*_log_range([c.total_m2_s4_hz[j]], f, xlim))
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylabel("acc. PSD [(m s⁻²)²/Hz]")
        ax.set_title(f"{POINT_LABELS.get(point, point)} at {m_s_to_kmh(c.speed_m_s):g} km/h",
                     fontsize="medium")
    panels[-1].set_xlabel("frequency f [Hz]")
    _legend_below(panels[-1], 2)
    return fig


def _bands(ax: Axes, lower: Sequence[float], labels: Sequence[str], colours: Sequence[str],
           ylim: tuple[float, float], prefix: str) -> None:
    """Shade the classes of a comfort scale as horizontal bands, each labelled.

    Labels sit at the right edge of their band, beneath the curves (lower z-order), so
    that they never hide data.
    """
    edges = (*lower, math.inf)
    for k, label in enumerate(labels):
        lo, hi = max(edges[k], ylim[0]), min(edges[k + 1], ylim[1])
        if lo >= hi:
            continue
        ax.axhspan(lo, hi, color=colours[k], zorder=0, linewidth=0)
        ax.text(0.995, hi - 0.01 * (ylim[1] - ylim[0]), f"{prefix}{label}",
                transform=ax.get_yaxis_transform(), ha="right", va="top",
                fontsize="x-small", color="0.35", zorder=0.5)


def _speeds_kmh(result: RideComfort) -> np.ndarray:
    return np.asarray(m_s_to_kmh(np.asarray(result.speed_m_s, dtype=float)))


def _speed_axis(ax: Axes, kmh: np.ndarray) -> None:
    if kmh.size > 1:
        ax.set_xlim(kmh.min(), kmh.max())
    else:  # one speed: a window of ±10 % around it
        ax.set_xlim(0.9 * kmh[0], 1.1 * kmh[0])
    ax.set_xlabel("speed [km/h]")


def plot_comfort_vs_speed(result: RideComfort,
                          axes: Sequence[Axes] | None = None) -> Figure:
    """Plot a_rms (eq 68 of [1]) and N_MV against speed, with the EN 12299 comfort scale.

    Upper panel: RMS vertical acceleration at every point (gids ``"a_rms:<point>"``).
    Lower panel: the paper's comfort index, Gaussian-quantile form of eq 72 (dashed,
    open markers, ``"n_mv:<point>"``), and the EN 12299 standard method 6·a_ZP95 (solid,
    ``"n_mv_en12299:<point>"``) over the comfort classes of EN 12299 [2] shaded as bands.
    Every series has markers, so a one-speed result shows every series it lists.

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
    _check(result, RideComfort, "result", "railride.pipeline.ride.ride_comfort")
    fig, (top, bottom) = _axes_list(axes, 2, (8.0, 8.2), nrows=2, ncols=1, sharex=True)
    kmh = _speeds_kmh(result)
    for j, name in enumerate(result.point_names):
        _point_line(top, kmh, result.a_rms_m_s2[:, j], name, gid=f"a_rms:{name}", marker=".")
        label = POINT_LABELS.get(name, name)
        _point_line(bottom, kmh, result.n_mv_en12299[:, j], name, marker=".",
                    gid=f"n_mv_en12299:{name}", label=f"{label}, EN 12299 (6·a_ZP95)")
        _point_line(bottom, kmh, result.n_mv[:, j], name, linestyle="--", marker="o",
                    markersize=3.5, markerfacecolor="none", gid=f"n_mv:{name}",
                    label=f"{label}, paper eq 72")
    top.set_ylabel("a_rms [m s⁻²]")
    top.set_ylim(0.0, 1.1 * max(float(np.nanmax(result.a_rms_m_s2, initial=0.0)), 1e-12))
    top.set_title(f"Ride comfort of {result.vehicle_name} on {result.track_name}, "
                  f"{result.band_hz[0]:g}–{result.band_hz[1]:g} Hz")
    top.legend(ncol=3, fontsize="small", frameon=False, loc="lower center",
               bbox_to_anchor=(0.5, 1.07))
    top.grid(True, alpha=0.3)
    values = np.concatenate([result.n_mv.ravel(), result.n_mv_en12299.ravel(), [0.0]])
    peak = float(np.nanmax(values))
    upper = next((b for b in cc.COMFORT_SCALE_UPPER_BOUNDS if b > 1.1 * peak), 6.0)
    bottom.set_ylim(0.0, upper)
    _bands(bottom, (0.0, *cc.COMFORT_SCALE_UPPER_BOUNDS), cc.COMFORT_SCALE_LABELS,
           COMFORT_BAND_COLOURS, (0.0, upper), "EN 12299: ")
    _speed_axis(bottom, kmh)
    bottom.set_ylabel("mean comfort index N_MV [-]")
    _legend_below(bottom, 2)
    bottom.grid(True, alpha=0.3)
    return fig


def plot_sperling_vs_speed(result: RideComfort, ax: Axes | None = None) -> Axes:
    """Plot Sperling's vertical ride index Wz against speed over Sperling's comfort scale.

    Wz from the spectral form of Sperling's formula (see
    :func:`railride.comfort.measures.sperling_from_weighted_mean_square`); the perception
    levels of Sperling's scale [3] (:data:`railride.comfort.constants.SPERLING_SCALE_LABELS`)
    are shaded as bands. Line gids ``centre``, ``bogie1``, ``bogie2``.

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
    _check(result, RideComfort, "result", "railride.pipeline.ride.ride_comfort")
    ax = _axes(ax)
    kmh = _speeds_kmh(result)
    for j, name in enumerate(result.point_names):
        _point_line(ax, kmh, result.wz[:, j], name, marker=".")
    finite = result.wz[np.isfinite(result.wz)]
    lo = math.floor(2 * float(finite.min())) / 2 if finite.size else 0.0
    hi = math.ceil(2 * float(finite.max()) + 0.2) / 2 if finite.size else 5.0
    ax.set_ylim(max(lo, 0.0), max(hi, lo + 0.5))
    _bands(ax, (0.0, *cc.SPERLING_SCALE_LOWER_BOUNDS), ("below noticeable",
                                                        *cc.SPERLING_SCALE_LABELS),
           SPERLING_BAND_COLOURS, ax.get_ylim(), "")
    _speed_axis(ax, kmh)
    ax.set_ylabel("Sperling ride index Wz [-]")
    ax.set_title(f"Sperling ride index (vertical), {result.vehicle_name} on "
                 f"{result.track_name}; scale: Sperling & Betzhold (1956)", fontsize="medium")
    _legend_below(ax, 3)
    ax.grid(True, alpha=0.3)
    return ax
