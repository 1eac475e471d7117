"""The main job: a self-contained HTML report of a vehicle's vertical ride.

Two steps, computing apart from writing:

1. :func:`compute_report` runs the whole pipeline of Dumitriu [1] for one vehicle and one
   track and returns a :class:`Report`: every number, table and figure result, no file.
2. :meth:`Report.write` renders the figures and writes, into one folder:

   - ``index.html``: every figure embedded as a PNG data URI, the tables and the notes on
     the model (:mod:`railride.report.html`);
   - each figure as ``<name>.png`` and ``<name>.svg`` and the data behind it as
     ``<name>.csv`` (:mod:`railride.report.figures`);
   - the tables as ``vehicle.csv``, ``modes.csv`` and ``comfort.csv``
     (:mod:`railride.report.tables`).

:func:`write_report` does both. The folder rules (never overwrite a file railride did not
write; all or nothing) are those of :mod:`railride.report.folder`. The same input gives
the same bytes in every file.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from tqdm.auto import tqdm

from railride import validation as check
from railride.frequency.response import partial_response
from railride.model.modal import Mode, modal_analysis
from railride.model.vehicle import Vehicle
from railride.pipeline.ride import RideComfort, ride_comfort
from railride.report import folder as report_folder
from railride.report import html, plotting
from railride.report.figures import (
    FIGURES,
    FigureData,
    FigureInputs,
    compute_figures,
    render,
    skipped_figures,
)
from railride.report.folder import MARKER_NAME
from railride.report.tables import comfort_table, mode_table, vehicle_rows, vehicle_table
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum
from railride.units import kmh_to_m_s

__all__ = [
    "DEFAULT_RESPONSE_SPEEDS_M_S",
    "DEFAULT_SPEEDS_M_S",
    "LOW_FREQUENCY_HZ",
    "MARKER_NAME",
    "TABLE_FILES",
    "Report",
    "ReportFigure",
    "ReportResult",
    "compute_report",
    "long_wave_limits",
    "write_report",
]

DEFAULT_SPEEDS_M_S = np.asarray(kmh_to_m_s(np.arange(20.0, 301.0, 10.0)))
"""Speeds of the comfort-against-speed curves: 20–300 km/h every 10 km/h [m/s]."""

DEFAULT_RESPONSE_SPEEDS_M_S = np.asarray(kmh_to_m_s(np.array([80.0, 160.0, 250.0])))
"""Speeds of the response-function figure: 80, 160 and 250 km/h [m/s]."""

LOW_FREQUENCY_HZ = 1e-3
"""Frequency at which the long-wave (quasi-static) limits are evaluated [Hz]."""

TABLE_FILES = ("vehicle.csv", "modes.csv", "comfort.csv")
"""The report's tables, in the order of :attr:`ReportResult.tables`."""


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
    """What :meth:`Report.write` wrote.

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
        Wall-clock time of the whole report, computing and writing [s].
    """

    path_index: Path
    figures: list[ReportFigure]
    tables: list[Path]
    comfort: RideComfort
    elapsed_s: float


@dataclass(frozen=True)
class Report:
    """Everything the report shows, computed; :meth:`write` puts it into a folder.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle [-].
    spectrum : TrackSpectrum
        The track spectrum [-].
    comfort : RideComfort
        The comfort sweep (eqs 68–72 of [1], EN 12299 [2], Sperling, ISO 2631) [-].
    modes : tuple of Mode
        Modes of vibration (eqs 21–22) [-].
    vehicle_rows : tuple of tuple
        (section, key, symbol, value, unit) of the parameters and derived quantities [-].
    limits : dict of str to float
        Long-wave limits, see :func:`long_wave_limits` [-].
    low_frequency_hz : float
        Frequency at which ``limits`` were evaluated [Hz].
    figures : tuple of FigureData
        Every figure's result and table, in report order [-].
    notes : tuple of str
        Warnings raised while computing, shown at the top of the page [-].
    elapsed_s : float
        Time taken to compute [s].
    skipped : tuple of (str, str, str)
        (name, title, reason) of each figure of the registry that does not apply to the
        vehicle (e.g. the partial responses of eqs 49–60 for an asymmetric vehicle) [-].
    """

    vehicle: Vehicle
    spectrum: TrackSpectrum
    comfort: RideComfort
    modes: tuple[Mode, ...]
    vehicle_rows: tuple[tuple[str, str, str, float, str], ...]
    limits: dict[str, float]
    low_frequency_hz: float
    figures: tuple[FigureData, ...]
    notes: tuple[str, ...]
    elapsed_s: float
    skipped: tuple[tuple[str, str, str], ...] = ()

    def file_names(self) -> frozenset[str]:
        """Names of every file :meth:`files` gives (without the folder's marker)."""
        return _file_names(f.spec.name for f in self.figures)

    def files(self, progress: bool = False) -> dict[str, bytes]:
        """Render every file of the report: name → bytes (the page last).

        Parameters
        ----------
        progress : bool, optional
            Show a progress bar over the figures (on a terminal only) [-].

        Returns
        -------
        dict of str to bytes
            ``<figure>.png``, ``.svg``, ``.csv``, the tables and ``index.html`` [-].
        """
        rendered = self.__dict__.get("_rendered")  # the files depend only on the report
        if rendered is not None:
            return dict(rendered)
        out: dict[str, bytes] = {}
        images: dict[str, bytes] = {}
        bar = tqdm(self.figures, disable=None if progress else True, desc="report figures",
                   unit="figure")
        for figure in bar:
            png, svg = render(figure.draw())
            name = figure.spec.name
            images[name] = png
            out.update({f"{name}.png": png, f"{name}.svg": svg,
                        f"{name}.csv": figure.table.to_csv()})
        bar.close()
        out["vehicle.csv"] = vehicle_table(self.vehicle_rows)
        out["modes.csv"] = mode_table(self.modes)
        out["comfort.csv"] = comfort_table(self.comfort).to_csv()
        out["index.html"] = html.page(self, images).encode("utf-8")
        object.__setattr__(self, "_rendered", out)
        return dict(out)

    def write(self, out_dir: str | Path, *, force: bool = False,
              progress: bool = False) -> ReportResult:
        """Write the report into the folder ``out_dir``, all or nothing.

        Parameters
        ----------
        out_dir : str or Path
            Report folder (rules in :mod:`railride.report.folder`) [-].
        force : bool, optional
            Write into a non-empty folder railride did not create; even then no file
            railride did not write is overwritten [-].
        progress : bool, optional
            Show a progress bar (on a terminal only) [-].

        Returns
        -------
        ReportResult
            Paths written, the comfort numbers and the time taken.

        Raises
        ------
        ParameterError
            If the folder rules forbid writing (checked before anything is rendered).
        """
        start = time.perf_counter()
        folder = Path(out_dir)
        report_folder.check_folder(folder, self.file_names(), force=force)
        report_folder.write_folder(folder, self.files(progress), force=force)
        figures = [ReportFigure(f.spec.name, f.spec.title, folder / f"{f.spec.name}.png",
                                folder / f"{f.spec.name}.svg", folder / f"{f.spec.name}.csv")
                   for f in self.figures]
        return ReportResult(path_index=folder / "index.html", figures=figures,
                            tables=[folder / name for name in TABLE_FILES],
                            comfort=self.comfort,
                            elapsed_s=self.elapsed_s + time.perf_counter() - start)


# --------------------------------------------------------------------------- computing
def _speeds(value: ArrayLike, field: str) -> np.ndarray:
    speeds = np.atleast_1d(check.speeds_m_s(field, value)).astype(float).ravel()
    if speeds.size == 0:
        raise check.error(field, value, "at least one speed in m/s")
    return speeds


def _detail_speed(value: ArrayLike) -> float:
    """The one speed of the detail figures [m s⁻¹] (a one-element array is accepted)."""
    speed = check.speeds_m_s("detail_speed_m_s", value)
    if speed.size != 1:
        raise check.error("detail_speed_m_s", value, "one speed in m/s")
    return float(speed.ravel()[0])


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


def compute_report(vehicle: Vehicle, *,
                   speeds_m_s: ArrayLike = DEFAULT_SPEEDS_M_S,
                   track: str | TrackSpectrum = "ore-b176-high",
                   response_speeds_m_s: ArrayLike = DEFAULT_RESPONSE_SPEEDS_M_S,
                   detail_speed_m_s: float | None = None,
                   frequency_hz: ArrayLike | None = None,
                   progress: bool = False) -> Report:
    """Compute everything the report of ``vehicle`` shows; write nothing.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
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
    progress : bool, optional
        Show progress bars (on a terminal only) [-].

    Returns
    -------
    Report
        Every number, table and figure result of the report.

    Raises
    ------
    ParameterError
        Bad input.
    """
    start = time.perf_counter()
    check.instance_of("vehicle", vehicle, Vehicle, "a railride Vehicle")
    speeds = _speeds(speeds_m_s, "speeds_m_s")
    response_speeds = _speeds(response_speeds_m_s, "response_speeds_m_s")
    detail = (float(np.median(response_speeds)) if detail_speed_m_s is None
              else _detail_speed(detail_speed_m_s))
    f = (plotting.DEFAULT_FREQUENCY_HZ if frequency_hz is None
         else check.frequencies_hz("frequency_hz", frequency_hz))
    spectrum = track if isinstance(track, TrackSpectrum) else track_spectrum(track)

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        comfort = ride_comfort(vehicle, speeds, track=spectrum, progress=progress)
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)

    inputs = FigureInputs(partial=partial_response(vehicle, f),  # one solve for all figures
                          spectrum=spectrum, comfort=comfort, detail_speed_m_s=detail,
                          response_speeds_m_s=response_speeds)
    return Report(vehicle=vehicle, spectrum=spectrum, comfort=comfort,
                  modes=tuple(modal_analysis(vehicle)),
                  vehicle_rows=tuple(vehicle_rows(vehicle)),
                  limits=long_wave_limits(vehicle, detail), low_frequency_hz=LOW_FREQUENCY_HZ,
                  figures=compute_figures(inputs), notes=tuple(str(w.message) for w in caught),
                  elapsed_s=time.perf_counter() - start,
                  skipped=tuple((spec.name, spec.title, reason)
                                for spec, reason in skipped_figures(inputs.partial.model)))


def write_report(vehicle: Vehicle, out_dir: str | Path, *,
                 speeds_m_s: ArrayLike = DEFAULT_SPEEDS_M_S,
                 track: str | TrackSpectrum = "ore-b176-high",
                 response_speeds_m_s: ArrayLike = DEFAULT_RESPONSE_SPEEDS_M_S,
                 detail_speed_m_s: float | None = None,
                 frequency_hz: ArrayLike | None = None,
                 force: bool = False, progress: bool = False) -> ReportResult:
    """Compute everything for ``vehicle`` and write the report folder ``out_dir``.

    :func:`compute_report` then :meth:`Report.write`; the folder is checked first, so a
    refused folder costs no computation.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].
    out_dir : str or Path
        Report folder (rules in :mod:`railride.report.folder`) [-].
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
        Write into a non-empty folder railride did not create (never over a file it did
        not write) [-].
    progress : bool, optional
        Show progress bars (on a terminal only) [-].

    Returns
    -------
    ReportResult
        Paths written, the comfort numbers and the time taken.

    Raises
    ------
    ParameterError
        Bad input, or a folder the rules forbid.
    """
    check.instance_of("vehicle", vehicle, Vehicle, "a railride Vehicle")
    report_folder.check_folder(out_dir, _file_names(s.name for s in FIGURES), force=force)
    report = compute_report(vehicle, speeds_m_s=speeds_m_s, track=track,
                            response_speeds_m_s=response_speeds_m_s,
                            detail_speed_m_s=detail_speed_m_s, frequency_hz=frequency_hz,
                            progress=progress)
    return report.write(out_dir, force=force, progress=progress)


def _file_names(figures: Iterable[str]) -> frozenset[str]:
    """The report's file names for figures named ``figures``."""
    return frozenset(["index.html", *TABLE_FILES,
                      *(f"{name}.{ext}" for name in figures for ext in ("png", "svg", "csv"))])
