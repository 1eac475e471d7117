"""Commands of the core model: ``frf``, ``modes``, ``vehicle``."""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np
from click.core import ParameterSource

from railride.cli import common
from railride.frequency.response import partial_response
from railride.model.assembly import assemble_model, derived_parameters
from railride.model.modal import modal_analysis
from railride.model.vehicle import SCHEMA, preset_text

__all__ = [
    "frf", "modes", "vehicle", "COMMANDS",
]


@click.command()
@common.vehicle_argument
@common.speed_option(help="Vehicle speed(s) [km/h]")
@common.grid_options
@click.option("--x", "x_m", type=float, multiple=True,
              help="Extra abscissa from the rear end [m]; repeatable.")
@common.output_option
@common.force_option
def frf(vehicle_file: Path | None, speed: np.ndarray | None, speeds: np.ndarray | None,
        fmin: float, fmax: float, n_points: int, x_m: tuple[float, ...], output: Path | None,
        force: bool) -> None:
    """Write the carbody response functions (eqs 46, 47, 51) to a CSV file.

    Columns: complex displacement per unit irregularity amplitude [-], e^{iωt} convention,
    phase relative to the irregularity under the carbody centre, at the centre, above
    the leading bogie (bogie1), the trailing bogie (bogie2) and each --x. With more than
    one speed, one row per (speed, frequency) and a first column speed_kmh.
    """
    v = common.speeds_from_options(speed, speeds)
    f = common.frequency_grid(fmin, fmax, n_points)
    common.check_rows(v.size, n_points)
    vehicle = common.load(vehicle_file)
    response = partial_response(vehicle, f).carbody(v[0] if v.size == 1 else v)
    table = response.to_table(x_m)
    common.write_csv(output, table, overwrite=force)
    kmh = (",".join(f"{s * 3.6:g}" for s in v) if v.size <= 3
           else f"{v.size} speeds {v.min() * 3.6:g}-{v.max() * 3.6:g}")
    common.echo_written(output, f"{n_points} frequencies {fmin:g}-{fmax:g} Hz at {kmh} km/h; "
                        "carbody displacement per unit irregularity amplitude [m/m]")


@click.command()
@common.vehicle_argument
@common.json_option
def modes(vehicle_file: Path | None, as_json: bool) -> None:
    """Print the natural frequencies, damping ratios and dominant coordinates.

    Every mode of the model: carbody rigid and flexible modes (beam or imported), bogie
    and equipment modes. With --json, ``coordinates`` names the entries of each mode's
    ``energy_share`` (a split symmetric vehicle: those of its half system).
    """
    v = common.load(vehicle_file)
    table = modal_analysis(v)
    data: dict[str, object] = {"modes": [m.as_dict() for m in table]}
    shares = {len(m.energy_share) for m in table}
    coordinates = assemble_model(v).coordinates
    if shares == {len(coordinates)}:
        data["coordinates"] = list(coordinates)
    text = common.json_text(data)  # refuses NaN, for the table too
    if as_json:
        click.echo(text)
        return
    click.echo(f"{'system':<14} {'f [Hz]':>8} {'zeta [-]':>9}  dominant coordinate")
    for m in table:
        note = "  (overdamped)" if m.overdamped else ""
        click.echo(f"{m.symmetry:<14} {m.frequency_hz:8.3f} {m.damping_ratio:9.4f}  "
                   f"{m.dominant_coordinate}{note}")
    if not v.is_paper_vehicle and any(m.overdamped for m in table):
        click.echo("overdamped: real poles (f = |λ|/2π); with series-stiffness dampers these "
                   "include each damper's internal state, named by the coordinate it moves most")


_SKIPPED = frozenset({"first_bending_frequency", "first_bending_damping_ratio"})
"""Schema keys the parameter table leaves to the derived rows (they are repeated there)."""


@click.command()
@common.vehicle_argument
@common.template_option
@common.force_option
@common.json_option
def vehicle(vehicle_file: Path | None, template: Path | None, force: bool,
            as_json: bool) -> None:
    """Print the resolved vehicle parameters with units (or write a template).

    With --json, one object: the vehicle's name, its parameters by section and the
    derived quantities, each as {"symbol", "value", "unit"} in SI.
    """
    if click.get_current_context().get_parameter_source("template") is not ParameterSource.DEFAULT:
        common.write_text(template, preset_text("coach"), overwrite=force)
        common.echo_written(template, "the preset 'coach' as a commented vehicle file")
        return
    v = common.load(vehicle_file)
    parameters = {
        section: {spec.key: (spec.symbol, getattr(getattr(v, section), spec.key), spec.unit)
                  for spec in specs if spec.key not in _SKIPPED}
        for section, specs in SCHEMA.items()}
    derived = {p.key: (p.symbol, p.value, p.unit) for p in derived_parameters(assemble_model(v))}
    if as_json:
        def entry(row: tuple[str, float, str]) -> dict[str, object]:
            return {"symbol": row[0], "value": float(row[1]), "unit": row[2]}

        click.echo(common.json_text({
            "vehicle": v.name,
            "parameters": {section: {key: entry(row) for key, row in rows.items()}
                           for section, rows in parameters.items()},
            "derived": {key: entry(row) for key, row in derived.items()},
        }, ensure_ascii=False))
        return
    click.echo(f"vehicle: {v.name}")
    for section, rows in parameters.items():
        click.echo(f"[{section}]")
        for key, (symbol, value, unit) in rows.items():
            click.echo(f"  {key:<24} {symbol:>4} = {value:<14.6g} [{unit}]")
    click.echo("[derived]")
    for key, (symbol, value, unit) in derived.items():
        click.echo(f"  {key:<27} {symbol:>4} = {value:<14.6g} [{unit}]")


COMMANDS = (frf, modes, vehicle)
