"""The main job: a self-contained HTML report of a vehicle's vertical ride.

:func:`write_report` runs the whole pipeline of Dumitriu [1] for one vehicle and one
track and writes, into one folder:

- ``index.html``: every figure embedded as a PNG data URI, the tables and the notes on
  the model; no script, no external style sheet, font or image, so it opens from disk
  with no network;
- each figure as ``<name>.png`` and ``<name>.svg`` and the data behind it as
  ``<name>.csv`` (one header line, every column named with its unit in brackets);
- the tables as ``vehicle.csv``, ``modes.csv`` and ``comfort.csv``.

Folder rules. A folder that railride creates is marked with the file :data:`MARKER_NAME`;
railride writes again into a folder so marked, or into an empty or new one, and refuses an
existing non-empty folder it did not create unless ``force`` is given. It never deletes a
file. Every file is written to a temporary name and moved into place when complete, and
``index.html`` is written last, so a run that fails leaves no half-written report.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements", J. Eng. Sci. Technol. Review
   8(4) (2015) 24-31.
.. [2] EN 12299:2009, "Railway applications - Ride comfort for passengers - Measurement
   and evaluation", CEN, 2009.
"""

from __future__ import annotations

import base64
import contextlib
import csv
import html
import io
import math
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import IO

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike
from tqdm.auto import tqdm

from railride.comfort import constants as cc
from railride.comfort.measures import comfort_verdict
from railride.errors import ParameterError, describe
from railride.frequency.geometric_filter import check_frequency, check_speed, geometric_filter
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import PartialResponse, partial_response
from railride.io.files import safe_output, write_csv
from railride.model.assembly import derived_parameters
from railride.model.modal import Mode, modal_analysis
from railride.model.vehicle import SCHEMA, Vehicle
from railride.pipeline.ride import RideComfort, ride_comfort
from railride.report import plotting
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum
from railride.units import kmh_to_m_s, m_s_to_kmh

__all__ = [
    "MARKER_NAME", "DEFAULT_SPEEDS_M_S", "DEFAULT_RESPONSE_SPEEDS_M_S", "PNG_DPI",
    "LOW_FREQUENCY_HZ", "ReportFigure", "ReportResult", "prepare_folder", "vehicle_rows",
    "MODE_HEADER", "COMFORT_COLUMNS", "FIGURES", "long_wave_limits", "write_report",
]

MARKER_NAME = ".railride-report"
"""File that marks a folder as written by :func:`write_report`."""

DEFAULT_SPEEDS_M_S = np.asarray(kmh_to_m_s(np.arange(20.0, 301.0, 10.0)))
"""Speeds of the comfort-against-speed curves: 20–300 km/h every 10 km/h [m/s]."""

DEFAULT_RESPONSE_SPEEDS_M_S = np.asarray(kmh_to_m_s(np.array([80.0, 160.0, 250.0])))
"""Speeds of the response-function figure: 80, 160 and 250 km/h [m/s]."""

PNG_DPI = 110
"""Resolution of the PNG figures [dots per inch]."""

LOW_FREQUENCY_HZ = 1e-3
"""Frequency at which the long-wave (quasi-static) limits are evaluated [Hz]."""


@dataclass(frozen=True)
class ReportFigure:
    """One figure of the report and its files.

    Attributes
    ----------
    name : str
        File stem, e.g. ``"comfort_vs_speed"`` [-].
    title : str
        Section title in the report [-].
    png, svg, csv : Path
        The figure as PNG and SVG, and the data behind it [-].
    """

    name: str
    title: str
    png: Path
    svg: Path
    csv: Path


@dataclass(frozen=True)
class ReportResult:
    """What :func:`write_report` wrote.

    Attributes
    ----------
    path_index : Path
        The report, ``<out_dir>/index.html`` [-].
    figures : list of ReportFigure
        Every figure with its PNG, SVG and CSV files [-].
    tables : list of Path
        The CSV tables (vehicle parameters, modes, comfort numbers) [-].
    comfort : RideComfort
        The comfort measures shown in the report [-].
    elapsed_s : float
        Wall-clock time of the whole report [s].
    """

    path_index: Path
    figures: list[ReportFigure]
    tables: list[Path]
    comfort: RideComfort
    elapsed_s: float


# --------------------------------------------------------------------------- folder
def prepare_folder(out_dir: str | Path, *, force: bool = False) -> Path:
    """Create or check the report folder and mark it as railride's.

    Parameters
    ----------
    out_dir : str or Path
        The folder; created (with its parents) if missing [-].
    force : bool
        Write into an existing non-empty folder that railride did not create [-].

    Returns
    -------
    Path
        The folder.

    Raises
    ------
    ParameterError
        If ``out_dir`` is a file, or a non-empty folder without the marker file
        :data:`MARKER_NAME` and ``force`` is false (nothing is written then).
    """
    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise ParameterError(f"output folder {str(folder)!r} is a file; expected a folder "
                             "name (new, empty or an earlier railride report)")
    if folder.is_dir():
        ours = (folder / MARKER_NAME).is_file()
        if not ours and any(folder.iterdir()) and not force:
            raise ParameterError(
                f"output folder {str(folder)!r} is not empty and was not created by "
                "railride report (no .railride-report marker); refusing to write into it "
                "(choose another -o, or use --force to add the report's files; nothing is "
                "deleted)")
    else:
        folder.mkdir(parents=True)
    marker = folder / MARKER_NAME
    if not marker.is_file():
        with _output(marker) as handle:
            handle.write("This folder holds a report written by `railride report`.\n"
                         "railride may overwrite index.html and the *.png, *.svg and *.csv "
                         "files it wrote here; it never deletes files.\n")
    return folder


# --------------------------------------------------------------------------- files
@contextlib.contextmanager
def _output(path: Path, mode: str = "w") -> Iterator[IO]:
    """:func:`railride.io.files.safe_output` over the report's own files."""
    with safe_output(path, overwrite=True, mode=mode) as handle:
        yield handle


def _write_bytes(path: Path, data: bytes) -> None:
    with _output(path, mode="wb") as handle:
        handle.write(data)


def _save_figure(fig: Figure, folder: Path, name: str) -> tuple[bytes, Path, Path]:
    """Write ``fig`` as PNG and SVG (reproducible: no date, no software tag)."""
    png, svg = io.BytesIO(), io.BytesIO()
    fig.savefig(png, format="png", dpi=PNG_DPI, metadata={"Software": None})
    fig.savefig(svg, format="svg", metadata={"Date": None, "Creator": None})
    png_path, svg_path = folder / f"{name}.png", folder / f"{name}.svg"
    _write_bytes(png_path, png.getvalue())
    _write_bytes(svg_path, svg.getvalue())
    return png.getvalue(), png_path, svg_path


def _write_text_table(path: Path, header: Sequence[str], rows: Sequence[Sequence[object]]
                      ) -> None:
    with _output(path) as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)


def _fmt(value: float, digits: int = 4) -> str:
    return "–" if not math.isfinite(value) else f"{value:.{digits}g}"


# --------------------------------------------------------------------------- tables
def vehicle_rows(vehicle: Vehicle) -> list[tuple[str, str, str, float, str]]:
    """The vehicle's parameters and derived quantities as table rows.

    Rows are (section, key, symbol, value, unit), the parameters of
    :data:`railride.model.vehicle.SCHEMA` (EI and µI as stored, whichever way they were given)
    then the derived beam quantities of eqs 2, 11, 19 and 20 of [1].

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].

    Returns
    -------
    list of tuple
        (section, key, symbol, value in SI, unit) [-].
    """
    skip = {"first_bending_frequency", "first_bending_damping_ratio"}
    rows = [(section, spec.key, spec.symbol, float(getattr(getattr(vehicle, section), spec.key)),
             spec.unit)
            for section, specs in SCHEMA.items() for spec in specs if spec.key not in skip]
    derived = [(p.key, p.symbol, p.value, p.unit) for p in derived_parameters(vehicle)]
    return rows + [("derived", k, s, float(v), u) for k, s, v, u in derived]


def _mode_rows(modes: list[Mode]) -> list[tuple[object, ...]]:
    return [(m.symmetry, m.frequency_hz, m.damped_frequency_hz, m.damping_ratio,
             m.dominant_coordinate, "yes" if m.overdamped else "no") for m in modes]


MODE_HEADER = ("system", "frequency [Hz]", "damped frequency [Hz]", "damping ratio [-]",
               "dominant coordinate", "overdamped")
"""Header of ``modes.csv``."""

COMFORT_COLUMNS = (
    ("a_rms_m_s2", "a_rms", "m s^-2", "RMS acceleration, eq 68"),
    ("a_w_rms_m_s2", "a_w_rms", "m s^-2", "Wa·Wb-weighted RMS (EN 12299 Wb), eqs 70-71"),
    ("n_mv", "n_mv_eq72", "-", "N_MV, paper eq 72 (6·1.645·a_w)"),
    ("a_zp95_m_s2", "a_zp95", "m s^-2", "95th percentile of 5 s RMS, EN 12299"),
    ("n_mv_en12299", "n_mv_en12299", "-", "N_MV, EN 12299 standard method (6·a_ZP95)"),
    ("wz", "wz", "-", "Sperling Wz, vertical"),
    ("a_w_iso2631_m_s2", "a_w_iso2631", "m s^-2", "ISO 2631-1 Wk-weighted RMS"),
)
"""(RideComfort field, CSV column stem, unit, description) of ``comfort.csv``."""


def _comfort_table(result: RideComfort) -> tuple[list[str], list[np.ndarray]]:
    header = ["speed [km/h]", "speed [m/s]"]
    columns = [np.asarray(m_s_to_kmh(result.speed_m_s)), result.speed_m_s]
    for j, point in enumerate(result.point_names):
        for field, stem, unit, _ in COMFORT_COLUMNS:
            header.append(f"{point}_{stem} [{unit}]")
            columns.append(getattr(result, field)[:, j])
    return header, columns


# --------------------------------------------------------------------------- figure data
def _figure_data(name: str, solved: PartialResponse, detail_speed: float,
                 response_speeds: np.ndarray, spectrum: TrackSpectrum,
                 result: RideComfort) -> tuple[list[str], list[np.ndarray]]:
    """Header and columns of the CSV behind figure ``name`` (from the library, SI)."""
    vehicle, f = solved.model.vehicle, solved.frequency_hz
    points = ("centre", "bogie1", "bogie2")
    if name == "geometric_filter":
        hf = geometric_filter(f, detail_speed, vehicle.carbody.bogie_semi_spacing,
                              vehicle.bogie.semi_wheelbase)
        return (["frequency [Hz]", "abs_hf1_sym [-]", "abs_hf2_sym [-]", "abs_hf1_anti [-]",
                 "abs_hf2_anti [-]"],
                [f, *np.abs(hf.sym), *np.abs(hf.anti)])
    if name == "partial_responses":
        partials = solved.reference_partials()
        return (["frequency [Hz]"] + [f"abs_{c[0]} [-]" for c in plotting.PARTIAL_RESPONSE_CURVES],
                [f] + [np.abs(getattr(partials, c[0])) for c in plotting.PARTIAL_RESPONSE_CURVES])
    if name == "response_functions":
        response = solved.carbody(response_speeds)
        header, columns = ["frequency [Hz]"], [f]
        for point in points:
            h = np.abs(getattr(response, point))
            for i, v in enumerate(response_speeds):
                header.append(f"abs_{point}_at_{m_s_to_kmh(float(v)):g}_kmh [m/m]")
                columns.append(h[i])
        return header, columns
    if name == "acceleration_psd":
        spectra = acceleration_psd(solved.carbody(detail_speed), spectrum)
        return (["frequency [Hz]"] + [f"{p}_acceleration_psd [(m s^-2)^2/Hz]" for p in points]
                + ["track_psd [m^2/Hz]"],
                [f, *spectra.acceleration_psd_m2_s4_hz, spectra.track_psd_m2_hz])
    kmh = np.asarray(m_s_to_kmh(result.speed_m_s))
    header, columns = ["speed [km/h]", "speed [m/s]"], [kmh, result.speed_m_s]
    fields = ((("a_rms_m_s2", "a_rms", "m s^-2"), ("n_mv", "n_mv_eq72", "-"),
               ("n_mv_en12299", "n_mv_en12299", "-")) if name == "comfort_vs_speed"
              else (("wz", "wz", "-"),))
    for j, point in enumerate(result.point_names):
        for field, stem, unit in fields:
            header.append(f"{point}_{stem} [{unit}]")
            columns.append(getattr(result, field)[:, j])
    return header, columns


FIGURES = (
    ("vehicle", "geometric_filter", "Geometric filtering Hf± (eqs 32–33)"),
    ("vehicle", "partial_responses", "Partial response functions (eqs 49–60)"),
    ("vehicle", "response_functions", "Carbody response functions (eqs 47, 51)"),
    ("vehicle", "acceleration_psd", "Acceleration PSD at the three points (eq 67)"),
    ("result", "comfort_vs_speed", "RMS acceleration and N_MV against speed (eqs 68–72, "
     "EN 12299)"),
    ("result", "sperling_vs_speed", "Sperling ride index against speed"),
)
"""(input, file stem, section title) of every figure, in report order."""


def _draw(name: str, solved: PartialResponse, detail_speed: float,
          response_speeds: np.ndarray, spectrum: TrackSpectrum, result: RideComfort) -> Figure:
    vehicle, f = solved.model.vehicle, solved.frequency_hz
    drawers: dict[str, Callable[[], object]] = {
        "geometric_filter": lambda: plotting.plot_geometric_filter(vehicle, detail_speed, f),
        "partial_responses": lambda: plotting.plot_partial_responses(solved),
        "response_functions": lambda: plotting.plot_response_functions(
            solved, response_speeds),
        "acceleration_psd": lambda: plotting.plot_acceleration_psd(
            solved, detail_speed, spectrum),
        "comfort_vs_speed": lambda: plotting.plot_comfort_vs_speed(result),
        "sperling_vs_speed": lambda: plotting.plot_sperling_vs_speed(result),
    }
    drawn = drawers[name]()
    return drawn if isinstance(drawn, Figure) else drawn.figure  # type: ignore[attr-defined]


# --------------------------------------------------------------------------- checks
def _speeds(value: ArrayLike, field: str) -> np.ndarray:
    speeds = np.atleast_1d(check_speed(value, field)).astype(float).ravel()
    if speeds.size == 0:
        raise ParameterError(f"{field}: expected at least one speed [m/s]")
    return speeds


def long_wave_limits(vehicle: Vehicle, speed_m_s: float) -> dict[str, float]:
    """Quasi-static limits at :data:`LOW_FREQUENCY_HZ`: |Hc| at the points, pitch/slope.

    The track slope under the car for ηj = η0·exp(iω(t + dj/V)) is (iω/V)·η0, so the
    carbody pitch per unit slope is H1⁻/(iω/V) (eq 44 over the slope). Without a
    longitudinal degree of freedom the links (hc, hb) resist the pitch and the ratio is
    below 1, while |Hc| → 1 at every point (DESIGN.md, slip 1 check).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
    speed_m_s : float
        Speed V; the limits do not depend on it [m/s].

    Returns
    -------
    dict
        ``abs_h_centre``, ``abs_h_bogie1``, ``abs_h_bogie2`` [-] and
        ``pitch_per_slope`` [-].
    """
    f = np.array([LOW_FREQUENCY_HZ])
    response = partial_response(vehicle, f).carbody(speed_m_s)
    slope = 2j * np.pi * f / speed_m_s
    return {"abs_h_centre": float(np.abs(response.centre[0])),
            "abs_h_bogie1": float(np.abs(response.bogie1[0])),
            "abs_h_bogie2": float(np.abs(response.bogie2[0])),
            "pitch_per_slope": float((response.pitch / slope)[0].real)}


# --------------------------------------------------------------------------- main job
def write_report(vehicle: Vehicle, out_dir: str | Path, *,
                 speeds_m_s: ArrayLike = DEFAULT_SPEEDS_M_S,
                 track: str | TrackSpectrum = "ore-b176-high",
                 response_speeds_m_s: ArrayLike = DEFAULT_RESPONSE_SPEEDS_M_S,
                 detail_speed_m_s: float | None = None,
                 frequency_hz: ArrayLike | None = None,
                 force: bool = False, progress: bool = False) -> ReportResult:
    """Compute everything for ``vehicle`` and write the report folder ``out_dir``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
    out_dir : str or Path
        Report folder (see the folder rules in the module docstring) [-].
    speeds_m_s : array_like, optional
        Speeds of the comfort sweep (eqs 68–72, EN 12299); default 20–300 km/h every
        10 km/h [m/s].
    track : str or TrackSpectrum, optional
        Track spectrum (eq 62 by default, ORE B176 high quality) [-].
    response_speeds_m_s : array_like, optional
        Speeds of the response-function figure; default 80, 160, 250 km/h [m/s].
    detail_speed_m_s : float, optional
        Speed of the geometric-filter and acceleration-PSD figures; default the median of
        ``response_speeds_m_s`` (160 km/h) [m/s].
    frequency_hz : array_like, optional
        Grid of the frequency-domain figures; default
        :data:`railride.report.plotting.DEFAULT_FREQUENCY_HZ`, 0–20 Hz [Hz].
    force : bool, optional
        Write into a non-empty folder railride did not create [-].
    progress : bool, optional
        Show progress bars (on a terminal only) [-].

    Returns
    -------
    ReportResult
        Paths written, the comfort numbers and the time taken.

    Raises
    ------
    ParameterError
        Bad input, or a foreign non-empty folder without ``force``.
    """
    start = time.perf_counter()
    if not isinstance(vehicle, Vehicle):
        raise ParameterError(f"vehicle = {describe(vehicle)}: expected a railride Vehicle")
    speeds = _speeds(speeds_m_s, "speeds_m_s")
    response_speeds = _speeds(response_speeds_m_s, "response_speeds_m_s")
    detail = (float(np.median(response_speeds)) if detail_speed_m_s is None
              else float(check_speed(detail_speed_m_s, "detail_speed_m_s")))
    f = (plotting.DEFAULT_FREQUENCY_HZ if frequency_hz is None
         else check_frequency(frequency_hz))
    spectrum = track if isinstance(track, TrackSpectrum) else track_spectrum(track)
    folder = prepare_folder(out_dir, force=force)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = ride_comfort(vehicle, speeds, track=spectrum, progress=progress)
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    notes = [str(w.message) for w in caught]

    solved = partial_response(vehicle, f)  # one solve for every frequency-domain figure
    figures: list[ReportFigure] = []
    images: dict[str, bytes] = {}
    bar = tqdm(FIGURES, disable=None if progress else True, desc="report figures",
               unit="figure")
    for _, name, title in bar:
        fig = _draw(name, solved, detail, response_speeds, spectrum, result)
        png, png_path, svg_path = _save_figure(fig, folder, name)
        header, columns = _figure_data(name, solved, detail, response_speeds, spectrum, result)
        csv_path = folder / f"{name}.csv"
        write_csv(csv_path, header, columns, overwrite=True)
        images[name] = png
        figures.append(ReportFigure(name, title, png_path, svg_path, csv_path))
    bar.close()

    modes = modal_analysis(vehicle)
    rows = vehicle_rows(vehicle)
    tables = [folder / "vehicle.csv", folder / "modes.csv", folder / "comfort.csv"]
    _write_text_table(tables[0], ("section", "key", "symbol", "value", "unit"),
                      [(s, k, y, f"{v:.12g}", u) for s, k, y, v, u in rows])
    _write_text_table(tables[1], MODE_HEADER,
                      [(s, f"{a:.12g}", f"{b:.12g}", f"{c:.12g}", d, o)
                       for s, a, b, c, d, o in _mode_rows(modes)])
    header, columns = _comfort_table(result)
    write_csv(tables[2], header, columns, overwrite=True)

    limits = long_wave_limits(vehicle, detail)
    elapsed = time.perf_counter() - start
    page = _html(vehicle, spectrum, result, rows, modes, figures, images, limits, detail,
                 response_speeds, notes, elapsed)
    index = folder / "index.html"
    with _output(index) as handle:
        handle.write(page)
    return ReportResult(path_index=index, figures=figures, tables=tables, comfort=result,
                        elapsed_s=time.perf_counter() - start)


# --------------------------------------------------------------------------- HTML
_CSS = """
body { font: 15px/1.45 "DejaVu Sans", Arial, Helvetica, sans-serif; color: #222;
       max-width: 1180px; margin: 0 auto; padding: 0 24px 48px; background: #fff; }
header { border-bottom: 3px solid #1f4e79; margin-bottom: 8px; padding: 18px 0 10px; }
h1 { font-size: 26px; margin: 0 0 4px; color: #1f4e79; }
h2 { font-size: 19px; margin: 32px 0 8px; color: #1f4e79; border-bottom: 1px solid #ccd;
     padding-bottom: 3px; }
h3 { font-size: 16px; margin: 18px 0 6px; }
.meta { color: #555; margin: 0; }
nav { font-size: 14px; margin: 10px 0 0; }
nav a { margin-right: 12px; color: #1f4e79; }
figure { margin: 8px 0 16px; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 13px; color: #444; margin-top: 4px; }
table { border-collapse: collapse; font-size: 13px; margin: 6px 0 12px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; }
th { background: #eef2f7; text-align: center; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.summary { background: #f4f7fb; border: 1px solid #d5deea; padding: 10px 16px;
           margin: 14px 0; }
.files a { margin-right: 8px; }
.c0 { background: #d9f0d3; } .c1 { background: #edf8c4; } .c2 { background: #fff3c4; }
.c3 { background: #fddbc7; } .c4 { background: #f4a582; }
.cols { display: flex; flex-wrap: wrap; gap: 0 28px; align-items: flex-start; }
.legend span { white-space: nowrap; margin-right: 4px; }
.warn { background: #fff3c4; border: 1px solid #e0c060; padding: 6px 12px; }
footer { margin-top: 40px; font-size: 12px; color: #666; border-top: 1px solid #ccc;
         padding-top: 8px; }
"""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _pretty_unit(unit: str) -> str:
    """Unit as printed in the report, e.g. ``kg*m**2`` → ``kg·m²``."""
    if unit in ("-", "dimensionless"):
        return "–"
    return unit.replace("**2", "²").replace("*", "·")


def _class_of(n: float) -> str:
    if not math.isfinite(n):
        return ""
    k = int(np.searchsorted(np.asarray(cc.COMFORT_SCALE_UPPER_BOUNDS), n, side="right"))
    return f"c{k}"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]],
           numeric: Sequence[bool] | None = None) -> str:
    numeric = numeric or [False] * len(header)
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f'<td class="num">{_e(c)}</td>' if numeric[i] else f"<td>{_e(c)}</td>"
                         for i, c in enumerate(row)) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"




_CAPTIONS = {
    "geometric_filter": (
        "Moduli of the four geometric-filtering characteristics at {detail:g} km/h. Their "
        "zeros, where a track wavelength fits the bogie spacing 2ac or the wheelbase 2ab, "
        "leave the corresponding carbody motion unexcited."),
    "partial_responses": (
        "Carbody displacement at the centre and above the bogies per unit amplitude of each "
        "excitation mode η1,2± (independent of speed). Resonances: body bounce and pitch "
        "near 1 Hz, bending, bogie bounce and pitch higher up."),
    "response_functions": (
        "Carbody displacement per unit irregularity amplitude at the centre and above the "
        "two bogies, at {speeds}. |H| → 1 as f → 0: the car follows a very long wave."),
    "acceleration_psd": (
        "One-sided PSD per hertz of the vertical acceleration at the three points at "
        "{detail:g} km/h; its integral over 0–20 Hz is the mean square of eq 68."),
    "comfort_vs_speed": (
        "Top: RMS vertical acceleration (eq 68). Bottom: mean comfort index N_MV by the "
        "paper's eq 72 (dashed, Gaussian quantile 1.645·a_w) and by the EN 12299 standard "
        "method (solid, 6 × the 95th percentile of 5 s RMS values), over the EN 12299 "
        "comfort scale."),
    "sperling_vs_speed": "Sperling's vertical ride index Wz at the three points.",
}


def _figure_html(fig: ReportFigure, png: bytes, caption: str) -> str:
    data = base64.b64encode(png).decode("ascii")
    links = " ".join(f'<a href="{_e(p.name)}">{_e(kind)}</a>'
                     for kind, p in (("PNG", fig.png), ("SVG", fig.svg), ("CSV data", fig.csv)))
    return (f'<h2 id="{_e(fig.name)}">{_e(fig.title)}</h2>\n<figure>'
            f'<img src="data:image/png;base64,{data}" alt="{_e(fig.title)}">'
            f'<figcaption>{_e(caption)} <span class="files">Files: {links}</span>'
            "</figcaption></figure>\n")


def _summary(result: RideComfort) -> str:
    items = []
    for j, point in enumerate(result.point_names):
        n = result.n_mv_en12299[:, j]
        if not np.any(np.isfinite(n)):
            continue
        i = int(np.nanargmax(n))
        items.append(
            f"<li>{_e(plotting.POINT_LABELS.get(point, point))}: highest N_MV (EN 12299, vertical) "
            f"{n[i]:.2f} at {m_s_to_kmh(float(result.speed_m_s[i])):g} km/h, "
            f"“{_e(comfort_verdict(float(n[i])))}”; paper eq 72 gives "
            f"{result.n_mv[i, j]:.2f} there; a_rms {result.a_rms_m_s2[i, j]:.3f} m/s².</li>")
    return "<ul>" + "".join(items) + "</ul>"


def _comfort_html(result: RideComfort) -> str:
    quantities = (("a_rms_m_s2", "a_rms [m/s²]", 3), ("n_mv", "N_MV eq 72 [-]", 3),
                  ("n_mv_en12299", "N_MV EN 12299 [-]", 3), ("wz", "Wz [-]", 3))
    top = '<tr><th rowspan="2">speed [km/h]</th>' + "".join(
        f'<th colspan="{len(quantities)}">{_e(plotting.POINT_LABELS.get(p, p))}</th>'
        for p in result.point_names) + "</tr>"
    second = "<tr>" + "".join(f"<th>{_e(q[1])}</th>" for _ in result.point_names
                              for q in quantities) + "</tr>"
    body = []
    for i, v in enumerate(result.speed_m_s):
        cells = [f'<td class="num">{m_s_to_kmh(float(v)):g}</td>']
        for j in range(len(result.point_names)):
            for field, _, digits in quantities:
                value = float(getattr(result, field)[i, j])
                cls = f" {_class_of(value)}" if field == "n_mv_en12299" else ""
                title = (f' title="{_e(comfort_verdict(value))}"'
                         if field == "n_mv_en12299" and math.isfinite(value) else "")
                cells.append(f'<td class="num{cls}"{title}>{_fmt(value, digits)}</td>')
        body.append("<tr>" + "".join(cells) + "</tr>")
    bounds = (0.0, *cc.COMFORT_SCALE_UPPER_BOUNDS, math.inf)
    ranges = [f"{lo:g}–{hi:g}" if math.isfinite(hi) else f"≥ {lo:g}"
              for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    legend = " ".join(f'<span class="c{k}">&nbsp;{_e(label)}: N {r}&nbsp;</span>'
                      for k, (label, r) in enumerate(zip(cc.COMFORT_SCALE_LABELS, ranges,
                                                         strict=True)))
    return (f"<table><thead>{top}{second}</thead><tbody>{''.join(body)}</tbody></table>"
            '<p class="legend">EN 12299 comfort scale (cell colour of N_MV EN 12299): '
            f"{legend}</p>")


def _notes_html(limits: dict[str, float]) -> str:
    ratio = limits["pitch_per_slope"]
    return f"""
<h2 id="model">Model, conventions and the paper's slips</h2>
<h3>Assumptions of the model (Dumitriu 2015, §2)</h3>
<ul>
<li>Vertical plane only, linear, small motions; constant speed on straight track; both rails
carry the same irregularity, a stationary Gaussian random process with the spectrum chosen
(ORE B176 by default, eq 62).</li>
<li>Rigid wheel–rail contact: every axle follows the irregularity exactly; the track does
not deflect. The leading axle sees the track first: ηj(t) = η0·exp(iω(t + dj/V)) with
axle positions d = (ac+ab, ac−ab, −ac+ab, −ac−ab) from the carbody centre.</li>
<li>Carbody: free–free Euler–Bernoulli beam with uniform mass and stiffness; rigid bounce
and pitch plus the first symmetric (n = 2) and antisymmetric (n = 3) bending modes, with
Kelvin–Voigt structural damping (eq 4), so ζ3 = (ω3/ω2)·ζ2. Bogie frames are rigid.</li>
<li>The model has no longitudinal degree of freedom. The longitudinal links (kxc, cxc at
heights hc below the carbody neutral fibre and hb above the bogie centre of gravity) are
stretched by the pitch of carbody and bogies and therefore act as a pitch spring to
ground. <b>Consequence found here:</b> on a very long wave the car pitches less than the
track slope — {ratio:.3f} of the slope for this vehicle (about 0.71 for the preset) —
while its vertical displacement still follows the track: |Hc(f → 0)| =
{limits["abs_h_centre"]:.4f} at the centre, {limits["abs_h_bogie1"]:.4f} and
{limits["abs_h_bogie2"]:.4f} above the bogies (evaluated at {LOW_FREQUENCY_HZ:g} Hz). A
real train, free to move longitudinally, would not resist this pitch; the effect matters
only at the lowest frequencies and is kept to stay faithful to the paper's model.</li>
</ul>
<h3>Conventions</h3>
<ul>
<li>Abscissa x from the rear end of the carbody towards the front (direction of travel);
leading bogie 1 at L/2 + ac, trailing bogie 2 at L/2 − ac. Pitch positive nose-up;
deflection w(x) = zc + (x − L/2)·θc + X2(x)·T2 + X3(x)·T3.</li>
<li>Per-side suspension values: kzc, czc one secondary spring and damper (two per bogie),
kxc, cxc one longitudinal link (two per bogie), kzb, czb one primary spring and damper (two
per axle).</li>
<li>Track PSD S(Ω) in m²/(rad/m) with variance (1/π)∫S dΩ; temporal PSD G(ω) = S(ω/V)/V.
Response PSDs in this report and its CSV files are one-sided per hertz (variance = ∫G df).
SI units throughout; speeds are shown in km/h.</li>
</ul>
<h3>Slips in the paper and how railride resolves them</h3>
<ol>
<li>Eqs 34–35 drop the factor 1/4 that eqs 30–31 carry; with Hf± as in eqs 32–33 the
excitation is η± = (η0/4)·Hf±. Check: |Hc(ω → 0)| → 1 at every point (values above).</li>
<li>Eq 46 prints (L/2 − x) for the pitch term; the matrices K⁻, C⁻, eq 8 and eq 51 are
consistent only with (x − L/2) and bogie 1 at L/2 + ac, which railride uses.</li>
<li>Eq 63 drops the 1/V of the temporal PSD (eq 64 is right); eq 70 prints “Q1̀”:
Q1 = 0.71 in both factors of Wa.</li>
<li>Eq 71 omits the quality factor of the f5 term of Wb; railride uses the EN 12299 Wb
(0.8 for f5, with the paper's Q2 = 0.63 and Q4 = 0.8). The ISO 2631-4 / ISO 8041-1 Wb
(Q = 0.55, 0.9, 0.95) is offered separately by name.</li>
<li>Eq 72 uses the Gaussian quantile Φ⁻¹(0.95) = 1.645 of the instantaneous weighted
acceleration. EN 12299 takes the 95th percentile of consecutive 5 s RMS values, which for
a stationary Gaussian process lies between σ and 1.645σ. Both are shown, each under its
own name: “N_MV eq 72” and “N_MV EN 12299”.</li>
<li>The missing longitudinal degree of freedom (above): the car pitches about 0.71 of a
long-wave track slope for the preset; |Hc| → 1 still holds.</li>
</ol>
<p>The built-in vehicle “coach” is a representative passenger coach made up for railride's
examples and tests; it is not taken from a publication.</p>
"""


def _html(vehicle: Vehicle, spectrum: TrackSpectrum, result: RideComfort,
          rows: list[tuple[str, str, str, float, str]], modes: list[Mode],
          figures: list[ReportFigure], images: dict[str, bytes], limits: dict[str, float],
          detail: float, response_speeds: np.ndarray, notes: list[str],
          elapsed: float) -> str:
    try:
        release = version("railride")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        release = "(source tree)"
    kmh = np.asarray(m_s_to_kmh(result.speed_m_s))
    speeds_text = ", ".join(f"{m_s_to_kmh(float(v)):g}" for v in response_speeds) + " km/h"
    nav = " ".join(f'<a href="#{i}">{_e(t)}</a>' for i, t in (
        ("vehicle", "Vehicle"), ("modes", "Modes"), *[(f.name, f.title.split(" (")[0])
                                                       for f in figures],
        ("comfort-table", "Comfort table"), ("model", "Model & slips")))
    descriptions = {(sec, spec.key): spec.description
                    for sec, specs in SCHEMA.items() for spec in specs}
    descriptions.update({("derived", p.key): p.meaning for p in derived_parameters(vehicle)})

    def parameter_table(selected: list[tuple[str, str, str, float, str]]) -> str:
        return _table(("section", "key", "symbol", "value", "unit", "meaning"),
                      [(s, k, y, f"{v:.6g}", _pretty_unit(u), descriptions.get((s, k), ""))
                       for s, k, y, v, u in selected],
                      (False, False, False, True, False, False))

    vehicle_table = ('<div class="cols"><div>' + parameter_table(
        [r for r in rows if r[0] != "derived"]) + "</div><div>" + parameter_table(
        [r for r in rows if r[0] == "derived"]) + "</div></div>")
    mode_table = _table(MODE_HEADER,
                        [(s, f"{a:.3f}", f"{b:.3f}", f"{c:.4f}", d, o)
                         for s, a, b, c, d, o in _mode_rows(modes)],
                        (False, True, True, True, False, False))
    warn = "".join(f'<p class="warn">Warning: {_e(n)}</p>' for n in notes)
    body = [f"""<header><h1>railride report: {_e(vehicle.name)} on track {_e(spectrum.name)}</h1>
<p class="meta">Vertical ride of a two-bogie coach with a flexible carbody after Dumitriu (2015).
Comfort sweep {kmh.min():g}–{kmh.max():g} km/h ({kmh.size} speeds), band
{result.band_hz[0]:g}–{result.band_hz[1]:g} Hz, relative accuracy {result.rtol:g}.
Computed in {elapsed:.1f} s by railride {_e(release)}.</p>
<nav>{nav}</nav></header>
{warn}<div class="summary"><b>Key results</b>{_summary(result)}</div>
<h2 id="vehicle">Vehicle parameters</h2>
<p>Values in SI units as used by the model; the derived rows follow from the carbody as a
free–free beam (eqs 2, 11, 19, 20). Also in <a href="vehicle.csv">vehicle.csv</a>.</p>
{vehicle_table}
<h2 id="modes">Modes of vibration</h2>
<p>Eigenvalues of the symmetric and antisymmetric 4-DOF systems (eqs 21–22). Also in
<a href="modes.csv">modes.csv</a>.</p>
{mode_table}
"""]
    for fig in figures:
        caption = _CAPTIONS[fig.name].format(detail=m_s_to_kmh(detail), speeds=speeds_text)
        body.append(_figure_html(fig, images[fig.name], caption))
    body.append(f"""<h2 id="comfort-table">Comfort numbers</h2>
<p>At the carbody centre and above both bogies; all measures, with the weighted RMS values
and a_ZP95, are in <a href="comfort.csv">comfort.csv</a>.</p>
{_comfort_html(result)}""")
    body.append(_notes_html(limits))
    body.append("""<h2 id="references">References</h2>
<ol>
<li>M. Dumitriu, “Dynamic response of a two-bogie railway vehicle to the track vertical
irregularities. Part I: theoretical elements,” J. Eng. Sci. Technol. Review, vol. 8, no. 4,
pp. 24–31, 2015.</li>
<li>EN 12299:2009, Railway applications – Ride comfort for passengers – Measurement and
evaluation. CEN, 2009.</li>
<li>ISO 2631-1:1997, Mechanical vibration and shock – Evaluation of human exposure to
whole-body vibration – Part 1: General requirements. ISO, 1997.</li>
</ol>""")
    body.append(f"<footer>railride {_e(release)} · files in this folder: index.html, "
                "*.png, *.svg, *.csv · this page needs no network.</footer>")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            f"<title>railride report: {_e(vehicle.name)}</title>\n"
            f"<style>{_CSS}</style>\n</head>\n<body>\n" + "\n".join(body)
            + "\n</body>\n</html>\n")
