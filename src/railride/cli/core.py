"""Commands of the core model: ``frf``, ``modes``, ``vehicle``."""

from __future__ import annotations

import json
from pathlib import Path

import click
import numpy as np

from railride.cli import common
from railride.frequency.response import partial_response
from railride.io.files import safe_output, write_csv
from railride.model.assembly import assemble_model, derived_parameters
from railride.model.modal import modal_analysis
from railride.model.vehicle import SCHEMA, preset_text


@click.command()
@common.vehicle_argument
@click.option("--speed", type=float, required=True, help="Vehicle speed [km/h].")
@click.option("--fmin", type=float, default=0.0, show_default=True, help="Lowest frequency [Hz].")
@click.option("--fmax", type=float, default=20.0, show_default=True,
              help="Highest frequency [Hz].")
@click.option("--n", "n_points", type=int, default=2001, show_default=True,
              help="Number of frequency points.")
@click.option("--x", "x_m", type=float, multiple=True,
              help="Extra abscissa from the rear end [m]; repeatable.")
@common.output_option
@common.force_option
def frf(vehicle_file: Path | None, speed: float, fmin: float, fmax: float, n_points: int,
        x_m: tuple[float, ...], output: Path, force: bool) -> None:
    """Write the carbody response functions (eqs 46, 47, 51) to a CSV file.

    Columns: complex displacement per unit irregularity amplitude [-], e^{iωt} convention,
    phase relative to the irregularity under the carbody centre, at the centre, above
    the leading bogie (bogie1), the trailing bogie (bogie2) and each --x.
    """
    v = common.speed_m_s(speed)
    f = common.frequency_grid(fmin, fmax, n_points)
    vehicle = common.load(vehicle_file)
    response = partial_response(vehicle, f).carbody(v)
    header = ["frequency_hz"]
    columns = [f]
    points = [("centre", response.centre), ("bogie1", response.bogie1),
              ("bogie2", response.bogie2)]
    if x_m:
        extra = response.at(np.array(x_m))
        points += [(f"x{x:g}", extra[i]) for i, x in enumerate(x_m)]
    for name, h in points:
        header += [f"{name}_re", f"{name}_im"]
        columns += [h.real, h.imag]
    write_csv(output, header, columns, overwrite=force)
    click.echo(f"wrote {output}: {n_points} frequencies {fmin:g}-{fmax:g} Hz at {speed:g} km/h; "
               "carbody displacement per unit irregularity amplitude [m/m]")


@click.command()
@common.vehicle_argument
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def modes(vehicle_file: Path | None, as_json: bool) -> None:
    """Print the natural frequencies, damping ratios and dominant coordinates."""
    table = modal_analysis(common.load(vehicle_file))
    if as_json:
        click.echo(json.dumps({"modes": [m.as_dict() for m in table]}, indent=2))
        return
    click.echo(f"{'system':<14} {'f [Hz]':>8} {'zeta [-]':>9}  dominant coordinate")
    for m in table:
        note = "  (overdamped)" if m.overdamped else ""
        click.echo(f"{m.symmetry:<14} {m.frequency_hz:8.3f} {m.damping_ratio:9.4f}  "
                   f"{m.dominant_coordinate}{note}")


@click.command()
@common.vehicle_argument
@click.option("--template", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the preset as a commented TOML file to start from.")
@common.force_option
def vehicle(vehicle_file: Path | None, template: Path | None, force: bool) -> None:
    """Print the resolved vehicle parameters with units (or write a template)."""
    if template is not None:
        with safe_output(template, overwrite=force) as handle:
            handle.write(preset_text("coach"))
        click.echo(f"wrote {template}: the preset 'coach' as a commented vehicle file")
        return
    v = common.load(vehicle_file)
    model = assemble_model(v)
    click.echo(f"vehicle: {v.name}")
    skip = {"first_bending_frequency", "first_bending_damping_ratio"}
    for section, specs in SCHEMA.items():
        click.echo(f"[{section}]")
        for spec in specs:
            if spec.key in skip:
                continue
            value = getattr(getattr(v, section), spec.key)
            click.echo(f"  {spec.key:<24} {spec.symbol:>4} = {value:<14.6g} [{spec.unit}]")
    click.echo("[derived]")
    for p in derived_parameters(model):
        click.echo(f"  {p.key:<27} {p.symbol:>4} = {p.value:<14.6g} [{p.unit}]")

COMMANDS = (frf, modes, vehicle)
