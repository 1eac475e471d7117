"""The report's page, ``index.html``: one self-contained HTML file.

Every figure is embedded as a PNG data URI; the style sheet, the notes on the model and
the references come from the package's templates (``railride/report/templates``). No
script, no external style sheet, font or image: the page opens from disk with no network.
The page holds nothing that changes from run to run (no date, no run time), so the same
input gives the same bytes.
"""

from __future__ import annotations

import base64
import html
import itertools
import string
from collections.abc import Mapping, Sequence
from importlib.metadata import PackageNotFoundError, version
from importlib.resources import files
from typing import TYPE_CHECKING

import numpy as np

from railride.comfort import constants as cc
from railride.comfort.measures import comfort_verdict
from railride.model.assembly import derived_parameters
from railride.model.vehicle import SCHEMA
from railride.pipeline.ride import RideComfort
from railride.report.figures import FIGURES
from railride.report.plotting import POINT_LABELS
from railride.report.tables import (
    MODE_HEADER,
    comfort_page_table,
    general_rows,
    mode_rows,
    significant,
)
from railride.units import m_s_to_kmh

if TYPE_CHECKING:
    from railride.report.build import Report

__all__ = ["page", "template"]


def template(name: str) -> str:
    """The text of the template ``name`` of ``railride/report/templates``."""
    return files("railride.report").joinpath("templates", name).read_text(encoding="utf-8")


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _pretty_unit(unit: str) -> str:
    """Unit as printed in the report, e.g. ``kg*m**2`` → ``kg·m²``."""
    if unit in ("-", "dimensionless"):
        return "–"
    return unit.replace("**2", "²").replace("*", "·")


def _table(header: Sequence[str], rows: Sequence[Sequence[str]],
           numeric: Sequence[bool]) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f'<td class="num">{_e(c)}</td>' if numeric[i] else f"<td>{_e(c)}</td>"
                         for i, c in enumerate(row)) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _summary(result: RideComfort) -> str:
    items = []
    for j, point in enumerate(result.point_names):
        n = result.n_mv_en12299[:, j]
        if not np.any(np.isfinite(n)):
            continue
        i = int(np.nanargmax(n))
        items.append(
            f"<li>{_e(POINT_LABELS.get(point, point))}: highest N_MV (EN 12299, vertical) "
            f"{n[i]:.2f} at {m_s_to_kmh(float(result.speed_m_s[i])):g} km/h, "
            f"“{_e(comfort_verdict(float(n[i])))}”; paper eq 72 gives "
            f"{result.n_mv[i, j]:.2f} there; a_rms {result.a_rms_m_s2[i, j]:.3f} m/s².</li>")
    return "<ul>" + "".join(items) + "</ul>"


def _comfort_legend() -> str:
    bounds = (0.0, *cc.COMFORT_SCALE_UPPER_BOUNDS, float("inf"))
    ranges = [f"{lo:g}–{hi:g}" if hi != float("inf") else f"≥ {lo:g}"
              for lo, hi in itertools.pairwise(bounds)]
    legend = " ".join(f'<span class="c{k}">&nbsp;{_e(label)}: N {r}&nbsp;</span>'
                      for k, (label, r) in enumerate(zip(cc.COMFORT_SCALE_LABELS, ranges,
                                                         strict=True)))
    return ('<p class="legend">EN 12299 comfort scale (cell colour of N_MV EN 12299): '
            f"{legend}</p>")


def _figure_html(name: str, title: str, caption: str, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    links = " ".join(f'<a href="{_e(name)}.{ext}">{_e(kind)}</a>'
                     for kind, ext in (("PNG", "png"), ("SVG", "svg"), ("CSV data", "csv")))
    return (f'<h2 id="{_e(name)}">{_e(title)}</h2>\n<figure>'
            f'<img src="data:image/png;base64,{data}" alt="{_e(title)}">'
            f'<figcaption>{_e(caption)} <span class="files">Files: {links}</span>'
            "</figcaption></figure>\n")


def _release() -> str:
    try:
        return version("railride")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "(source tree)"


def page(report: Report, images: Mapping[str, bytes]) -> str:
    """``index.html`` of ``report``, embedding the PNG bytes ``images[name]`` of each figure.

    Parameters
    ----------
    report : Report
        The computed report [-].
    images : mapping of str to bytes
        PNG of every figure, by figure name [-].

    Returns
    -------
    str
        The page.
    """
    vehicle, result = report.vehicle, report.comfort
    release = _release()
    kmh = np.asarray(m_s_to_kmh(result.speed_m_s))
    nav = " ".join(f'<a href="#{i}">{_e(t)}</a>' for i, t in (
        ("vehicle", "Vehicle"), ("modes", "Modes"),
        *[(f.spec.name, f.spec.title.split(" (")[0]) for f in report.figures],
        ("comfort-table", "Comfort table"), ("model", "Model & slips")))
    descriptions = {(sec, spec.key): spec.description
                    for sec, specs in SCHEMA.items() for spec in specs}
    descriptions.update({("derived", p.key): p.meaning for p in derived_parameters(vehicle)})
    descriptions.update({(row[0], row[1]): row[5] for row in general_rows(vehicle)})

    def parameter_table(derived: bool) -> str:
        return _table(("section", "key", "symbol", "value", "unit", "meaning"),
                      [(s, k, y, f"{v:.6g}", _pretty_unit(u), descriptions.get((s, k), ""))
                       for s, k, y, v, u in report.vehicle_rows if (s == "derived") == derived],
                      (False, False, False, True, False, False))

    vehicle_table = (f'<div class="cols"><div class="wide">{parameter_table(False)}</div>'
                     f'<div class="wide">{parameter_table(True)}</div></div>')
    mode_table = _table(MODE_HEADER,
                        [(s, significant(a, 4), significant(b, 4), significant(c, 3), d, o)
                         for s, a, b, c, d, o in mode_rows(report.modes)],
                        (False, True, True, True, False, False))
    warn = "".join(f'<p class="warn">Warning: {_e(n)}</p>' for n in report.notes)
    model = report.figures[0].inputs.partial.model
    if model.route == "decoupled":
        derived_text = ("the derived rows follow from the carbody as a free–free beam "
                        "(eqs 2, 11, 19, 20).")
        modes_text = "Eigenvalues of the symmetric and antisymmetric 4-DOF systems (eqs 21–22)."
    else:
        derived_text = ("the derived rows are the modal mass, stiffness and damping of each "
                        "flexible mode (beam modes by eqs 2, 11; imported modes as tabulated, "
                        "kₙ = ωₙ²mₙ, cₙ = 2ζₙωₙmₙ); rows for equipment and series stiffness "
                        "are the general model's parameters (docs/general-vehicle.md).")
        halves = ("the symmetric and antisymmetric halves" if model.route == "split"
                  else "the whole coupled system (the vehicle is not symmetric)")
        modes_text = (f"Eigenvalues of the general model ({len(model.coordinates)} "
                      f"coordinates: carbody, bogies, equipment), solved as {_e(halves)}; "
                      "each mode named by its dominant coordinate.")
    heading = f"railride report: {_e(vehicle.name)} on track {_e(report.spectrum.name)}"
    body = [f"""<header><h1>{heading}</h1>
<p class="meta">Vertical ride of a two-bogie coach with a flexible carbody after Dumitriu (2015).
Comfort sweep {kmh.min():g}–{kmh.max():g} km/h ({kmh.size} speeds), band
{result.band_hz[0]:g}–{result.band_hz[1]:g} Hz, relative accuracy {result.rtol:g}.
Computed by railride {_e(release)}.</p>
<nav>{nav}</nav></header>
{warn}<div class="summary"><b>Key results</b>{_summary(result)}</div>
<h2 id="vehicle">Vehicle parameters</h2>
<p>Values in SI units as used by the model; {derived_text} Also in
<a href="vehicle.csv">vehicle.csv</a>.</p>
{vehicle_table}
<h2 id="modes">Modes of vibration</h2>
<p>{modes_text} Also in <a href="modes.csv">modes.csv</a>.</p>
<div class="wide">{mode_table}</div>
"""]
    shown = {fig.spec.name: fig for fig in report.figures}
    skipped = {name: (title, reason) for name, title, reason in report.skipped}
    for spec in FIGURES:  # registry order, a skipped figure's note in its place
        if spec.name in shown:
            fig = shown[spec.name]
            body.append(_figure_html(spec.name, spec.title, fig.caption, images[spec.name]))
        elif spec.name in skipped:
            title, reason = skipped[spec.name]
            body.append(f'<h2 id="{_e(spec.name)}">{_e(title)}</h2>\n<p class="warn">Not shown '
                        f"for this vehicle: {_e(reason)}.</p>\n")
    body.append(f"""<h2 id="comfort-table">Comfort numbers</h2>
<p>At the carbody centre and above both bogies, three significant figures; all measures, with
the weighted RMS values and a_ZP95, to 12 digits in <a href="comfort.csv">comfort.csv</a>.</p>
<div class="wide">{comfort_page_table(result)}</div>{_comfort_legend()}""")
    limits = report.limits
    body.append(string.Template(template("notes.html")).substitute(
        ratio=f"{limits['pitch_per_slope']:.3f}",
        abs_h_centre=f"{limits['abs_h_centre']:.4f}",
        abs_h_bogie1=f"{limits['abs_h_bogie1']:.4f}",
        abs_h_bogie2=f"{limits['abs_h_bogie2']:.4f}",
        low_frequency=f"{report.low_frequency_hz:g}"))
    body.append(f"<footer>railride {_e(release)} · files in this folder: index.html, "
                "*.png, *.svg, *.csv · this page needs no network.</footer>")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            f"<title>railride report: {_e(vehicle.name)}</title>\n"
            f"<style>{template('report.css')}</style>\n</head>\n<body>\n" + "\n".join(body)
            + "\n</body>\n</html>\n")
