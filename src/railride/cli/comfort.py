"""Commands of the random-track response: ``comfort`` and ``psd``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click
import numpy as np

from railride.cli import common
from railride.comfort import registry
from railride.frequency.psd import INFINITE_AT_0_HZ, acceleration_psd, track_wavenumber_warning
from railride.frequency.response import partial_response
from railride.model.vehicle import SCHEMA, Vehicle
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import LEGACY_COLUMNS, write_sweep, write_sweep_csv
from railride.track.registry import track_spectrum
from railride.units import to_si

__all__ = [
    "comfort", "psd", "sweep", "COMMANDS",
]

def _measures_epilog(title: str, measures: tuple[registry.Measure, ...],
                     result: str | None = None) -> str:
    """Help epilog listing measures from the registry (in a block click does not rewrap)."""
    return f"{title}:\n\n\b\n" + registry.measures_help(measures, result)


@click.command(epilog=_measures_epilog(
    "Measures per point (JSON keys; the 0.1 keys a_w_rms_m_s2, n_mv and n_mv_en12299 are "
    "kept beside the canonical names)", registry.ride_measures()))
@common.vehicle_argument
@common.ride_options
@common.json_option
def comfort(vehicle_file: Path | None, speed: str | None, speeds: str | None, track: str,
            fmin: float, fmax: float, rtol: float, as_json: bool) -> None:
    """RMS acceleration and comfort indices at the centre and above the bogies.

    n_mv is the paper's eq 72 (Gaussian quantile 1.645 of the Wa·Wb-weighted RMS);
    n_mv_en12299 is the EN 12299 standard method (6·a_ZP95, vertical only), estimated
    from the PSD; wz is Sperling's index; a_w_iso2631 uses ISO 2631-1 Wk.
    """
    v = common.speeds_from_options(speed, speeds)
    band = (fmin, fmax)
    vehicle = common.load(vehicle_file)
    result = ride_comfort(vehicle, v, track=track_spectrum(track), band_hz=band, rtol=rtol,
                          progress=True)
    data = result.as_dict()
    if as_json:
        click.echo(common.json_text(data))
        return
    click.echo(f"vehicle {data['vehicle']}, track {data['track']}, band {fmin:g}-{fmax:g} Hz, "
               f"estimated relative error <= {np.max(result.error_estimate):.1g}")
    click.echo(f"{'speed':>7} {'point':<7} {'a_rms':>8} {'a_w':>8} {'N_MV':>6} {'N_MV':>6} "
               f"{'Wz':>5} {'a_w':>8}  EN 12299 comfort")
    click.echo(f"{'[km/h]':>7} {'':<7} {'[m/s2]':>8} {'[m/s2]':>8} {'eq72':>6} {'EN':>6} "
               f"{'[-]':>5} {'ISO2631':>8}")
    for row in data["results"]:
        for name, p in row["points"].items():
            click.echo(f"{row['speed_kmh']:7.1f} {name:<7} {p['a_rms_m_s2']:8.4f} "
                       f"{p['a_w_rms_m_s2']:8.4f} {p['n_mv']:6.3f} {p['n_mv_en12299']:6.3f} "
                       f"{p['wz']:5.2f} {p['a_w_iso2631_m_s2']:8.4f}  {p['comfort_en12299']}")


@click.command()
@common.vehicle_argument
@common.speed_option(single=True, help="Vehicle speed [km/h]")
@common.track_option
@common.grid_options
@common.output_option
@common.force_option
def psd(vehicle_file: Path | None, speed: float, track: str, fmin: float, fmax: float,
        n_points: int, output: Path | None, force: bool) -> None:
    """Write the carbody acceleration PSDs at the three points (eq 67) to a CSV file.

    One-sided PSDs per hertz, (m/s²)²/Hz: variance = ∫ PSD df. The track's temporal PSD
    (m²/Hz, same convention) is included.
    """
    v = common.speed_m_s(speed)
    f = common.frequency_grid(fmin, fmax, n_points)
    vehicle = common.load(vehicle_file)
    spectrum = track_spectrum(track)
    track_wavenumber_warning(spectrum, (fmin, fmax), np.atleast_1d(v))
    spectra = acceleration_psd(partial_response(vehicle, f).carbody(v), spectrum)
    table = spectra.to_table()
    common.write_csv(output, table, overwrite=force,
                     allow_infinite=INFINITE_AT_0_HZ)
    common.echo_written(output, f"one-sided acceleration PSDs [(m/s^2)^2/Hz] at {speed:g} "
                        f"km/h on track {spectrum.name}")


@click.command(epilog=_measures_epilog(
    "Measure columns", tuple(registry.measure(c, "ride") for c in LEGACY_COLUMNS), "ride"))
@common.vehicle_argument
@click.option("--parameter", "parameter", required=True,
              help="Vehicle parameter as in the TOML file, e.g. secondary.vertical_stiffness, "
                   "carbody.first_bending_frequency, carbody.bending_modes, "
                   "secondary.vertical_damper_series_stiffness or "
                   "equipment.<name>.stiffness (mass, position, stiffness, damping).")
@click.option("--values", "values", required=True,
              help='Values separated by ";" (or ","), SI or with units, e.g. "200 kN/m; 300 kN/m".')
@common.ride_options
@common.output_option
@common.force_option
def sweep(vehicle_file: Path | None, parameter: str, values: str, speed: str | None,
          speeds: str | None, track: str, fmin: float, fmax: float, rtol: float,
          output: Path | None, force: bool) -> None:
    """Comfort over one vehicle parameter and speed, written as a long-format CSV.

    One row per (value, speed, point) with the measures of `railride comfort`; the value
    column carries the parameter's SI unit.
    """
    v = common.speeds_from_options(speed, speeds)
    band = (fmin, fmax)
    vehicle = common.load(vehicle_file)
    name, unit = _sweep_parameter(parameter, vehicle)
    common.reuse_freed_memory()
    numbers = [to_si(parameter, _number_or_text(item), unit)
               for item in common.parse_values(values)]
    # each value's rows are written as computed (memory bounded whatever the sweep's size);
    # the label carries the unit of a general-model parameter too, from the table here
    args = (vehicle, name, numbers, v)
    options: dict[str, Any] = {"legacy_names": True, "label": f"{parameter} [{unit}]",
                               "track": track_spectrum(track), "band_hz": band, "rtol": rtol,
                               "progress": True}
    if output is None:
        written = write_sweep(sys.stdout, *args, **options)
        sys.stdout.flush()
    else:
        written = write_sweep_csv(output, *args, overwrite=force, **options)
    x = written.x_m
    common.echo_written(output, f"{len(numbers)} values of {parameter} x "
                        f"{written.speed_m_s.size} speeds x {x.size} points (point_x_m: centre "
                        f"{x[0]:g} m, bogie1 {x[1]:g} m, bogie2 {x[2]:g} m)")


GENERAL_PARAMETERS: dict[str, str] = {
    "carbody.bending_modes": "dimensionless",
    "secondary.vertical_damper_series_stiffness": "N/m",
    "primary.vertical_damper_series_stiffness": "N/m",
}
"""Parameters of the general model (issue 9) a sweep may vary beside :data:`SCHEMA`'s, with
their units as the vehicle file reads them (:mod:`railride.model.components`)."""

EQUIPMENT_UNITS: dict[str, str] = {"mass": "kg", "position": "m", "stiffness": "N/m",
                                   "damping": "N*s/m"}
"""Units of the parameters of an ``[[equipment]]`` item, swept as
``equipment.<name>.<key>`` (:data:`railride.model.components.EQUIPMENT_KEYS`)."""


def _sweep_parameter(parameter: str, vehicle: Vehicle) -> tuple[str, str]:
    """``Vehicle.replace`` name and unit of ``--parameter``, or a usage error listing all."""
    section, _, key = parameter.partition(".")
    spec = next((f for f in SCHEMA.get(section, ()) if f.key == key), None)
    if spec is not None:
        return f"{section}__{key}", spec.unit
    if parameter in GENERAL_PARAMETERS:
        return f"{section}__{key}", GENERAL_PARAMETERS[parameter]
    items = [e.name for e in vehicle.equipment]
    item, _, field = key.partition(".")
    if section == "equipment" and item in items and field in EQUIPMENT_UNITS:
        return f"equipment__{item}__{field}", EQUIPMENT_UNITS[field]
    known = [f"{s}.{f.key}" for s, specs in SCHEMA.items() for f in specs]
    known += list(GENERAL_PARAMETERS)
    known += [f"equipment.{name}.{k}" for name in items for k in EQUIPMENT_UNITS]
    if not items:
        known.append("equipment.<name>.<key> (the vehicle has no [[equipment]])")
    raise click.BadParameter(f"{parameter!r}: unknown; expected one of {', '.join(known)}",
                             param_hint="'--parameter'")


def _number_or_text(item: str) -> float | str:
    """A plain number is SI already; anything else is read as a quantity with units."""
    try:
        return float(item)
    except ValueError:
        return item.strip()


COMMANDS = (comfort, psd, sweep)
