"""The report's figures: one registry, each figure's data computed once.

Every entry of :data:`FIGURES` names a figure and says how to compute the result it
shows from the report's inputs (:class:`FigureInputs`), how that result becomes the CSV
table behind the figure, and how it is drawn (with :mod:`railride.report.plotting`).
:func:`compute_figures` computes each result once; the same arrays then feed the PNG, the
SVG and the CSV. Adding a figure to the report is one entry here.

PNG and SVG are rendered reproducibly: the same input gives the same bytes (no date, no
software tag, SVG ids from a fixed salt).
"""

from __future__ import annotations

import io
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from railride.frequency.geometric_filter import GeometricFilter, geometric_filter
from railride.frequency.psd import ResponseSpectra, acceleration_psd, reference_points
from railride.frequency.response import CarbodyResponse, PartialResponse
from railride.model.assembly import VehicleModel
from railride.pipeline.ride import RideComfort
from railride.report import plotting
from railride.report.contributions import ModeContributions, mode_contributions
from railride.report.tables import Table
from railride.track.spectra import TrackSpectrum
from railride.units import m_s_to_kmh

__all__ = [
    "FIGURES",
    "PNG_DPI",
    "SVG_HASH_SALT",
    "FigureData",
    "FigureInputs",
    "FigureSpec",
    "compute_figures",
    "render",
    "skipped_figures",
]

PNG_DPI = 110
"""Resolution of the PNG figures [dots per inch]."""

SVG_HASH_SALT = "railride"
"""Salt of the ids matplotlib writes into an SVG (fixed, so the bytes are reproducible)."""


@dataclass(frozen=True)
class FigureInputs:
    """What the report's figures are computed from.

    Attributes
    ----------
    partial : PartialResponse
        The vehicle's partial responses on the figures' frequency grid (one solve) [-].
    spectrum : TrackSpectrum
        The track spectrum [-].
    comfort : RideComfort
        The comfort sweep [-].
    detail_speed_m_s : float
        Speed of the geometric-filter and acceleration-PSD figures [m/s].
    response_speeds_m_s : numpy.ndarray
        Speeds of the response-function figure [m/s].
    """

    partial: PartialResponse
    spectrum: TrackSpectrum
    comfort: RideComfort
    detail_speed_m_s: float
    response_speeds_m_s: np.ndarray


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes
    ----------
    name : str
        File stem, e.g. ``"comfort_vs_speed"`` [-].
    title : str
        Section title in the report [-].
    caption : str
        Caption; ``{detail}`` and ``{speeds}`` are replaced by the detail speed and the
        response speeds [-].
    compute : callable
        ``compute(inputs)``: the result the figure shows, computed once [-].
    table : callable
        ``table(result)``: the CSV table behind the figure [-].
    draw : callable
        ``draw(result, inputs)``: the matplotlib Figure [-].
    skip : callable, optional
        ``skip(model)``: why the figure does not apply to the assembled vehicle, or None
        when it does (the default: it applies to every vehicle) [-].
    """

    name: str
    title: str
    caption: str
    compute: Callable[[FigureInputs], Any]
    table: Callable[[Any], Table]
    draw: Callable[[Any, FigureInputs], Figure]
    skip: Callable[[VehicleModel], str | None] | None = None

    def reason_skipped(self, model: VehicleModel) -> str | None:
        """Why this figure is left out of the report of ``model``, or None [-]."""
        return None if self.skip is None else self.skip(model)


@dataclass(frozen=True)
class FigureData:
    """A figure's computed result and its table, ready to render.

    Attributes
    ----------
    spec : FigureSpec
        Which figure [-].
    result : object
        The result drawn (e.g. a RideComfort) [-].
    table : Table
        The CSV table behind the figure, from the same result [-].
    caption : str
        The caption, filled in [-].
    inputs : FigureInputs
        What it was computed from [-].
    """

    spec: FigureSpec
    result: Any
    table: Table
    caption: str
    inputs: FigureInputs

    def draw(self) -> Figure:
        """Draw the figure (a new matplotlib Figure)."""
        return self.spec.draw(self.result, self.inputs)


def render(fig: Figure) -> tuple[bytes, bytes]:
    """``fig`` as PNG and SVG bytes, the same bytes for the same figure on every run."""
    png, svg = io.BytesIO(), io.BytesIO()
    engine = fig.get_layout_engine()
    fig.draw_without_rendering()  # lay the figure out once, for both formats
    fig.set_layout_engine("none")
    try:
        with matplotlib.rc_context({"svg.hashsalt": SVG_HASH_SALT, "svg.fonttype": "path"}):
            fig.savefig(png, format="png", dpi=PNG_DPI, metadata={"Software": None})
            fig.savefig(svg, format="svg", metadata={"Date": None, "Creator": None})
    finally:
        fig.set_layout_engine(engine)
    return png.getvalue(), svg.getvalue()


# --------------------------------------------------------------------------- entries
def _geometric_filter(inputs: FigureInputs) -> GeometricFilter:
    vehicle = inputs.partial.model.vehicle
    return geometric_filter(inputs.partial.frequency_hz, inputs.detail_speed_m_s,
                            vehicle.carbody.bogie_semi_spacing, vehicle.bogie.semi_wheelbase)


def _geometric_filter_table(hf: GeometricFilter) -> Table:
    return Table(("frequency [Hz]", "abs_hf1_sym [-]", "abs_hf2_sym [-]", "abs_hf1_anti [-]",
                  "abs_hf2_anti [-]"),
                 (hf.frequency_hz, *np.abs(hf.sym), *np.abs(hf.anti)))


def _draw_geometric_filter(hf: GeometricFilter, inputs: FigureInputs) -> Figure:
    vehicle = inputs.partial.model.vehicle
    ax = plotting.plot_geometric_filter(hf, title=(
        f"Geometric filtering at {m_s_to_kmh(inputs.detail_speed_m_s):g} km/h "
        f"(2ac = {2 * vehicle.carbody.bogie_semi_spacing:g} m, "
        f"2ab = {2 * vehicle.bogie.semi_wheelbase:g} m)"))
    return _figure_of(ax)


def _partial_table(partial: PartialResponse) -> Table:
    curves = plotting.partial_response_curves(partial)
    return Table(("frequency [Hz]", *(f"abs_{c[0]} [-]" for c in curves)),
                 (partial.frequency_hz, *(np.abs(c[1]) for c in curves)))


def _response_table(response: CarbodyResponse) -> Table:
    x, names = reference_points(response)
    speeds = np.atleast_1d(response.speed_m_s).ravel()
    header, columns = ["frequency [Hz]"], [response.frequency_hz]
    for xj, point in zip(x, names, strict=True):
        h = np.abs(response.at(float(xj))).reshape(speeds.size, -1)
        for i, v in enumerate(speeds):
            header.append(f"abs_{point}_at_{m_s_to_kmh(float(v)):g}_kmh [m/m]")
            columns.append(h[i])
    return Table(tuple(header), tuple(columns))


def _psd_table(spectra: ResponseSpectra) -> Table:
    return Table(("frequency [Hz]",
                  *(f"{p}_acceleration_psd [(m s^-2)^2/Hz]" for p in spectra.point_names),
                  "track_psd [m^2/Hz]"),
                 (spectra.frequency_hz, *spectra.acceleration_psd_m2_s4_hz,
                  spectra.track_psd_m2_hz))


def _draw_psd(spectra: ResponseSpectra, inputs: FigureInputs) -> Figure:
    fig = Figure(figsize=(8.0, 9.4), layout="constrained")
    linear, log = fig.subplots(2, 1)
    plotting.plot_acceleration_psd(spectra, linear, track_name=inputs.spectrum.name)
    plotting.plot_acceleration_psd(spectra, log, scale="log", track_name=inputs.spectrum.name)
    return fig


def _contributions(inputs: FigureInputs) -> ModeContributions:
    return mode_contributions(inputs.partial.carbody(inputs.detail_speed_m_s), inputs.spectrum)


def _contributions_table(c: ModeContributions) -> Table:
    unit = "[(m s^-2)^2/Hz]"
    header, columns = ["frequency [Hz]"], [c.frequency_hz]
    sums = c.sum_of_terms_m2_s4_hz
    for j, point in enumerate(c.point_names):
        header += [f"{point}_{key} {unit}" for key in c.keys]
        columns += list(c.terms_m2_s4_hz[:, j])
        header += [f"{point}_total {unit}", f"{point}_sum_of_terms {unit}"]
        columns += [c.total_m2_s4_hz[j], sums[j]]
    return Table(tuple(header), tuple(columns))


def _skip_unless_symmetric(model: VehicleModel) -> str | None:
    """The partial responses above bogie 2 are those above bogie 1 only by symmetry."""
    if model.route in ("decoupled", "split"):
        return None
    return (f"vehicle {model.vehicle.name!r} is not symmetric about the carbody centre, so "
            "the partial responses above the two bogies differ and the forms of eqs 49–60 "
            "(one curve for both bogies, ± for the antisymmetric part) do not hold; the "
            "response functions, acceleration PSD and mode contributions of this report are "
            "computed from the whole coupled model")


def _speed_table(fields: tuple[tuple[str, str, str], ...]) -> Callable[[RideComfort], Table]:
    def table(result: RideComfort) -> Table:
        header = ["speed [km/h]", "speed [m/s]"]
        columns = [np.asarray(m_s_to_kmh(result.speed_m_s)), result.speed_m_s]
        for j, point in enumerate(result.point_names):
            for field, stem, unit in fields:
                header.append(f"{point}_{stem} [{unit}]")
                columns.append(getattr(result, field)[:, j])
        return Table(tuple(header), tuple(columns))
    return table


def _figure_of(drawn: object) -> Figure:
    fig = drawn if isinstance(drawn, Figure) else drawn.get_figure()  # type: ignore[attr-defined]
    assert isinstance(fig, Figure)
    return fig


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "geometric_filter", "Geometric filtering Hf± (eqs 32–33)",
        "Moduli of the four geometric-filtering characteristics at {detail:g} km/h. Their "
        "zeros, where a track wavelength fits the bogie spacing 2ac or the wheelbase 2ab, "
        "leave the corresponding carbody motion unexcited.",
        _geometric_filter, _geometric_filter_table, _draw_geometric_filter),
    FigureSpec(
        "partial_responses", "Partial response functions (eqs 49–60)",
        "Carbody displacement at the centre and above the bogies per unit amplitude of each "
        "excitation mode η1,2± (independent of speed), on logarithmic axes. Resonances: body "
        "bounce and pitch near 1 Hz, bending, bogie bounce and pitch higher up.",
        lambda inputs: inputs.partial, _partial_table,
        lambda partial, _: _figure_of(plotting.plot_partial_responses(partial)),
        _skip_unless_symmetric),
    FigureSpec(
        "response_functions", "Carbody response functions (eqs 47, 51)",
        "Carbody displacement per unit irregularity amplitude at the centre and above the "
        "two bogies, at {speeds}, on logarithmic axes. |H| → 1 as f → 0: the car follows a "
        "very long wave.",
        lambda inputs: inputs.partial.carbody(inputs.response_speeds_m_s), _response_table,
        lambda response, _: plotting.plot_response_functions(response)),
    FigureSpec(
        "acceleration_psd", "Acceleration PSD at the three points (eq 67)",
        "One-sided PSD per hertz of the vertical acceleration at the three points at "
        "{detail:g} km/h; its integral over 0–20 Hz is the mean square of eq 68. Top: linear "
        "axes (the area under a curve is its mean square); bottom: logarithmic axes.",
        lambda inputs: acceleration_psd(inputs.partial.carbody(inputs.detail_speed_m_s),
                                        inputs.spectrum),
        _psd_table, _draw_psd),
    FigureSpec(
        "mode_contributions", "Contribution of each carbody coordinate to the acceleration PSD",
        "Acceleration PSD at {detail:g} km/h at the three points, split by carbody "
        "coordinate: for each of rigid bounce, pitch and every flexible mode, ω⁴|hₖ(x)|²·G, "
        "the PSD its term hₖ(x) of the response function Hc(x) = Σₖ hₖ(x) (eq 46) would give "
        "alone. Black: the total PSD of eq 67; dashed grey: the sum of the terms. The two "
        "differ by the cross terms 2ω⁴Re(hₖh̄ₗ)·G, which may have either sign, so the terms "
        "are not a partition of the total. Bogie and equipment coordinates move the carbody "
        "only through the suspension and have no term of their own.",
        _contributions, _contributions_table,
        lambda result, _: plotting.plot_mode_contributions(result)),
    FigureSpec(
        "comfort_vs_speed", "RMS acceleration and N_MV against speed (eqs 68–72, EN 12299)",
        "Top: RMS vertical acceleration (eq 68). Bottom: mean comfort index N_MV by the "
        "paper's eq 72 (dashed, Gaussian quantile 1.645·a_w) and by the EN 12299 standard "
        "method (solid, 6 × the 95th percentile of 5 s RMS values), over the EN 12299 "
        "comfort scale.",
        lambda inputs: inputs.comfort,
        _speed_table((("a_rms_m_s2", "a_rms", "m s^-2"), ("n_mv", "n_mv_eq72", "-"),
                      ("n_mv_en12299", "n_mv_en12299", "-"))),
        lambda result, _: plotting.plot_comfort_vs_speed(result)),
    FigureSpec(
        "sperling_vs_speed", "Sperling ride index against speed",
        "Sperling's vertical ride index Wz at the three points, over Sperling's comfort "
        "scale (perception levels from Sperling and Betzhold, 1956).",
        lambda inputs: inputs.comfort, _speed_table((("wz", "wz", "-"),)),
        lambda result, _: _figure_of(plotting.plot_sperling_vs_speed(result))),
)
"""Every figure of the report, in report order."""


def compute_figures(inputs: FigureInputs) -> tuple[FigureData, ...]:
    """Compute every figure's result and table once (nothing is drawn or written).

    Parameters
    ----------
    inputs : FigureInputs
        The report's inputs [-].

    Returns
    -------
    tuple of FigureData
        In the order of :data:`FIGURES`, without those that do not apply to the vehicle
        (:func:`skipped_figures`).
    """
    speeds = ", ".join(f"{m_s_to_kmh(float(v)):g}" for v in inputs.response_speeds_m_s)
    figures = []
    for spec in FIGURES:
        if spec.reason_skipped(inputs.partial.model) is not None:
            continue
        result = spec.compute(inputs)
        caption = spec.caption.format(detail=m_s_to_kmh(inputs.detail_speed_m_s),
                                      speeds=speeds + " km/h")
        figures.append(FigureData(spec, result, spec.table(result), caption, inputs))
    return tuple(figures)


def skipped_figures(model: VehicleModel) -> tuple[tuple[FigureSpec, str], ...]:
    """The figures of :data:`FIGURES` that do not apply to ``model``, each with the reason.

    Parameters
    ----------
    model : VehicleModel
        The assembled vehicle [-].

    Returns
    -------
    tuple of (FigureSpec, str)
        In report order [-].
    """
    out = []
    for spec in FIGURES:
        reason = spec.reason_skipped(model)
        if reason is not None:
            out.append((spec, reason))
    return tuple(out)
