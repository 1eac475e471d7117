"""The report's tables: vehicle parameters, modes and comfort numbers, as CSV and HTML.

CSV files have one header line, every column named with its unit in brackets; numbers
are written with 12 significant digits, as :func:`railride.io.files.write_csv` writes them.
On the page, numbers of one quantity carry the same number of significant figures.
"""

from __future__ import annotations

import csv
import html
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from railride.comfort import constants as cc
from railride.comfort import registry
from railride.comfort.measures import comfort_verdict
from railride.comfort.registry import Measure
from railride.model.assembly import derived_parameters
from railride.model.modal import Mode
from railride.model.vehicle import SCHEMA, Vehicle
from railride.pipeline.ride import RideComfort
from railride.units import m_s_to_kmh

__all__ = [
    "COMFORT_CSV_STEMS",
    "COMFORT_PAGE_HEADS",
    "COMFORT_PAGE_MEASURES",
    "MODE_HEADER",
    "VEHICLE_HEADER",
    "Table",
    "comfort_page_table",
    "comfort_table",
    "general_rows",
    "mode_rows",
    "mode_table",
    "significant",
    "text_csv",
    "vehicle_rows",
    "vehicle_table",
]


@dataclass(frozen=True)
class Table:
    """Equal-length numeric columns under a one-line header.

    Attributes
    ----------
    header : tuple of str
        Column names with their units in brackets, e.g. ``"frequency [Hz]"`` [-].
    columns : tuple of numpy.ndarray
        The columns, in SI units unless the header says otherwise [-].
    """

    header: tuple[str, ...]
    columns: tuple[np.ndarray, ...]

    def to_csv(self) -> bytes:
        """The CSV file: the header line, then rows of ``%.12g`` numbers."""
        data = np.column_stack([np.asarray(c, dtype=float) for c in self.columns])
        handle = io.StringIO(newline="")
        csv.writer(handle, lineterminator="\n").writerow(self.header)
        np.savetxt(handle, data, fmt="%.12g", delimiter=",")
        return handle.getvalue().encode("utf-8")


def text_csv(header: Sequence[str], rows: Sequence[Sequence[object]]) -> bytes:
    """A CSV file of text cells: the header line, then the rows."""
    handle = io.StringIO(newline="")
    writer = csv.writer(handle, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return handle.getvalue().encode("utf-8")


def significant(value: float, digits: int = 3) -> str:
    """``value`` with ``digits`` significant figures, trailing zeros kept (``0.100``).

    Non-finite values are shown as a dash.
    """
    if not math.isfinite(value):
        return "–"
    if value == 0:
        return "0"
    decimals = max(digits - 1 - math.floor(math.log10(abs(value))), 0)
    text = f"{value:.{decimals}f}"
    if len(text.replace("-", "").replace(".", "").lstrip("0")) > digits:  # rounded up a decade
        text = f"{value:.{max(decimals - 1, 0)}f}"
    return text


# --------------------------------------------------------------------------- vehicle
VEHICLE_HEADER = ("section", "key", "symbol", "value", "unit")
"""Header of ``vehicle.csv``."""


def vehicle_rows(vehicle: Vehicle) -> list[tuple[str, str, str, float, str]]:
    """The vehicle's parameters and derived quantities as table rows.

    Rows are (section, key, symbol, value, unit), the parameters of
    :data:`railride.model.vehicle.SCHEMA` (EI and µI as stored, whichever way they were
    given) then the derived beam quantities of eqs 2, 11, 19 and 20 of Dumitriu (2015).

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
    if vehicle.carbody_modes:  # imported modes: EI and µI do not enter the model
        skip |= {"bending_stiffness", "bending_damping"}
    rows = [(section, spec.key, spec.symbol,
             float(getattr(getattr(vehicle, section), spec.key)), spec.unit)
            for section, specs in SCHEMA.items() for spec in specs if spec.key not in skip]
    rows += [row[:5] for row in general_rows(vehicle)]
    derived = [(p.key, p.symbol, p.value, p.unit) for p in derived_parameters(vehicle)]
    return rows + [("derived", k, s, float(v), u) for k, s, v, u in derived]


def general_rows(vehicle: Vehicle) -> list[tuple[str, str, str, float, str, str]]:
    """Rows of the general model's parameters that differ from the paper's vehicle.

    The number of beam modes (when not the paper's 2) or of imported modes, the series
    stiffness of the vertical dampers (when finite) and every equipment item's mass,
    position, stiffness and damping; nothing for the paper's vehicle, so its table is
    unchanged.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle [-].

    Returns
    -------
    list of tuple
        (section, key, symbol, value in SI, unit, meaning) [-].
    """
    rows: list[tuple[str, str, str, float, str, str]] = []
    if vehicle.carbody_modes:
        rows.append(("carbody", "mode", "N", float(len(vehicle.carbody_modes)), "-",
                     "flexible modes imported from tables [[carbody.mode]] (derived rows)"))
    elif vehicle.bending_modes != 2:
        rows.append(("carbody", "bending_modes", "N", float(vehicle.bending_modes), "-",
                     "free–free beam modes kept, paper numbering n = 2 … N + 1"))
    for section, value, symbol in (
            ("secondary", vehicle.secondary_damper_series_stiffness, "kszc"),
            ("primary", vehicle.primary_damper_series_stiffness, "kszb")):
        if math.isfinite(value):
            rows.append((section, "vertical_damper_series_stiffness", symbol, float(value),
                         "N/m", "stiffness in series with each vertical damper (Maxwell)"))
    for item in vehicle.equipment:
        section = f"equipment.{item.name}"
        rows += [(section, "mass", "me", float(item.mass), "kg", "equipment mass (not in mc)"),
                 (section, "position", "xe", float(item.position), "m",
                  "abscissa of its mounts from the rear end"),
                 (section, "stiffness", "ke", float(item.stiffness), "N/m",
                  "total vertical stiffness of its mounts"),
                 (section, "damping", "ce", float(item.damping), "N*s/m",
                  "total vertical damping of its mounts")]
    return rows


def vehicle_table(rows: Sequence[tuple[str, str, str, float, str]]) -> bytes:
    """``vehicle.csv``: the rows of :func:`vehicle_rows`, values to 12 digits."""
    return text_csv(VEHICLE_HEADER, [(s, k, y, f"{v:.12g}", u) for s, k, y, v, u in rows])


# --------------------------------------------------------------------------- modes
MODE_HEADER = ("system", "frequency [Hz]", "damped frequency [Hz]", "damping ratio [-]",
               "dominant coordinate", "overdamped")
"""Header of ``modes.csv``."""


def mode_rows(modes: Sequence[Mode]) -> list[tuple[str, float, float, float, str, str]]:
    """(system, frequency, damped frequency, damping ratio, dominant coordinate, overdamped)."""
    return [(m.symmetry, m.frequency_hz, m.damped_frequency_hz, m.damping_ratio,
             m.dominant_coordinate, "yes" if m.overdamped else "no") for m in modes]


def mode_table(modes: Sequence[Mode]) -> bytes:
    """``modes.csv``: one row per mode, numbers to 12 digits."""
    return text_csv(MODE_HEADER, [(s, f"{a:.12g}", f"{b:.12g}", f"{c:.12g}", d, o)
                                  for s, a, b, c, d, o in mode_rows(modes)])


# --------------------------------------------------------------------------- comfort
COMFORT_CSV_STEMS: dict[str, str] = {"a_wb_rms_m_s2": "a_w_rms", "n_mvz": "n_mv_en12299"}
"""Column stems of ``comfort.csv`` that differ from the measure's canonical name less its
unit suffix: the 0.1 column names, kept (issue 8: documented columns keep their names)."""

COMFORT_PAGE_MEASURES: tuple[str, ...] = ("a_rms_m_s2", "n_mv_eq72", "n_mvz", "wz")
"""Canonical names of the measures in the comfort table on the page (it must fit 800 px)."""

COMFORT_PAGE_HEADS = {"n_mv_eq72": "N_MV eq 72", "n_mvz": "N_MV EN 12299"}
"""Short column heads on the page where the registry's symbol is not the usual one."""


def _csv_stem(measure: Measure) -> str:
    return COMFORT_CSV_STEMS.get(measure.name, measure.name.removesuffix("_m_s2"))


def _csv_unit(measure: Measure) -> str:
    return "m s^-2" if measure.unit == "m s⁻²" else measure.unit


def _computed(result: RideComfort) -> tuple[Measure, ...]:
    """The registry's frequency-domain measures that ``result`` holds, in table order."""
    return tuple(m for m in registry.ride_measures() if m.name in result.values)


def comfort_table(result: RideComfort) -> Table:
    """``comfort.csv``: every measure of the registry the result holds, per point and speed.

    Columns ``<point>_<stem> [<unit>]`` per measure of
    :func:`railride.comfort.registry.ride_measures` (stems: :data:`COMFORT_CSV_STEMS`).
    """
    header = ["speed [km/h]", "speed [m/s]"]
    columns = [np.asarray(m_s_to_kmh(result.speed_m_s)), result.speed_m_s]
    measures = _computed(result)
    for j, point in enumerate(result.point_names):
        for m in measures:
            header.append(f"{point}_{_csv_stem(m)} [{_csv_unit(m)}]")
            columns.append(result.values[m.name][:, j])
    return Table(tuple(header), tuple(columns))


POINT_HEADS = {"centre": "carbody centre", "bogie1": "above bogie 1",
               "bogie2": "above bogie 2"}
"""Short column-group heads of the reference points (the table must fit 800 px)."""


def comfort_page_table(result: RideComfort, digits: int = 3) -> str:
    """The comfort numbers as an HTML table: speeds down, measures per point across.

    Every number has ``digits`` significant figures; N_MV EN 12299 cells are coloured by
    the EN 12299 comfort class and carry its verdict as a tooltip.
    """
    e = html.escape
    quantities = [(m.name, COMFORT_PAGE_HEADS.get(m.name, m.symbol),
                   "–" if m.unit == "-" else m.unit)
                  for m in (registry.measure(name) for name in COMFORT_PAGE_MEASURES)
                  if m.name in result.values]
    top = '<tr><th rowspan="2">speed<br>[km/h]</th>' + "".join(
        f'<th colspan="{len(quantities)}">{e(POINT_HEADS.get(p, p))}</th>'
        for p in result.point_names) + "</tr>"
    second = "<tr>" + "".join(
        f"<th>{e(head)}<br>[{e(unit)}]</th>" for _ in result.point_names
        for _, head, unit in quantities) + "</tr>"
    body = []
    bounds = np.asarray(cc.COMFORT_SCALE_UPPER_BOUNDS)
    for i, v in enumerate(result.speed_m_s):
        cells = [f'<td class="num">{m_s_to_kmh(float(v)):g}</td>']
        for j in range(len(result.point_names)):
            for field, _, _ in quantities:
                value = float(result.values[field][i, j])
                extra = ""
                if field == "n_mvz" and math.isfinite(value):
                    k = int(np.searchsorted(bounds, value, side="right"))
                    extra = f' c{k}" title="{e(str(comfort_verdict(value)))}'
                cells.append(f'<td class="num{extra}">{significant(value, digits)}</td>')
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (f'<table class="comfort"><thead>{top}{second}</thead>'
            f"<tbody>{''.join(body)}</tbody></table>")
