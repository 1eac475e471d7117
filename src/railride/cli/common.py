"""Options and conversions shared by the railride commands (the unit boundary)."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import click
import numpy as np

from railride.model.vehicle import Vehicle, vehicle_or_preset
from railride.units import kmh_to_m_s


def one_line(text: str) -> str:
    """Collapse a message to one line."""
    return " ".join(text.split())


vehicle_argument = click.argument(
    "vehicle_file", metavar="[VEHICLE.toml]", required=False,
    type=click.Path(dir_okay=False, path_type=Path))


def load(vehicle_file: Path | None) -> Vehicle:
    """The vehicle from the file, or the preset "coach"."""
    return vehicle_or_preset(vehicle_file)


def positive_float(name: str, value: float, unit: str) -> float:
    """Check a positive finite command-line number; raise click.BadParameter otherwise."""
    if not math.isfinite(value) or value <= 0:
        raise click.BadParameter(f"{value:g} {unit}: expected a positive number",
                                 param_hint=f"'{name}'")
    return value


def speed_m_s(speed_kmh: float, name: str = "--speed") -> float:
    """A command-line speed [km/h] converted to m/s after checking it."""
    return float(kmh_to_m_s(positive_float(name, speed_kmh, "km/h")))


def frequency_band(fmin: float, fmax: float) -> tuple[float, float]:
    """Check --fmin/--fmax [Hz]."""
    if not (math.isfinite(fmin) and fmin >= 0):
        raise click.BadParameter(f"{fmin:g} Hz: expected >= 0", param_hint="'--fmin'")
    if not math.isfinite(fmax) or fmax <= fmin:
        raise click.BadParameter(f"{fmax:g} Hz: expected a value greater than --fmin "
                                 f"({fmin:g} Hz)", param_hint="'--fmax'")
    return fmin, fmax


def frequency_grid(fmin: float, fmax: float, n: int) -> np.ndarray:
    """Uniform grid of ``n`` points from fmin to fmax [Hz]."""
    frequency_band(fmin, fmax)
    if n < 2:
        raise click.BadParameter(f"{n}: expected at least 2 points", param_hint="'--n'")
    return np.linspace(fmin, fmax, n)


output_option = click.option(
    "-o", "--output", "output", required=True,
    type=click.Path(dir_okay=False, path_type=Path), help="File to write (must not exist).")
force_option = click.option("--force", is_flag=True, help="Overwrite an existing output.")


def parse_speed_list(text: str, name: str = "--speed") -> np.ndarray:
    """Parse ``"80,160,250"`` [km/h] into speeds in m/s (each checked)."""
    values = []
    for item in text.split(","):
        try:
            values.append(float(item))
        except ValueError:
            raise click.BadParameter(f"{item.strip()!r} in {text!r}: expected numbers in km/h "
                                     "separated by commas", param_hint=f"'{name}'") from None
    return np.array([speed_m_s(v, name) for v in values])


def parse_speed_range(text: str, name: str = "--speeds", max_count: int = 100_000
                      ) -> np.ndarray:
    """Parse ``"START:STOP:STEP"`` [km/h], STOP included when on the grid, into m/s."""
    try:
        start, stop, step = (float(p) for p in text.split(":"))
    except ValueError:
        raise click.BadParameter(f"{text!r}: expected START:STOP:STEP in km/h, e.g. 20:300:10",
                                 param_hint=f"'{name}'") from None
    if not all(math.isfinite(v) for v in (start, stop, step)) or step <= 0 or stop < start:
        raise click.BadParameter(f"{text!r}: expected finite START <= STOP and STEP > 0 "
                                 "(km/h)", param_hint=f"'{name}'")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > max_count:
        raise click.BadParameter(f"{text!r} gives {count} speeds: expected at most {max_count}",
                                 param_hint=f"'{name}'")
    return np.array([speed_m_s(v, name) for v in start + step * np.arange(count)])


def parse_speeds(text: str, name: str = "--speeds", max_count: int = 100_000) -> np.ndarray:
    """Parse either ``START:STOP:STEP`` or ``V1,V2,...`` [km/h] into speeds in m/s."""
    if ":" in text:
        return parse_speed_range(text, name, max_count)
    return parse_speed_list(text, name)


def speeds_from_options(speed: str | None, speeds: str | None) -> np.ndarray:
    """Exactly one of --speed LIST and --speeds START:STOP:STEP, as speeds in m/s."""
    if (speed is None) == (speeds is None):
        raise click.UsageError("give exactly one of --speed KMH[,KMH...] and "
                               "--speeds START:STOP:STEP")
    return parse_speed_list(speed) if speed is not None else parse_speed_range(speeds)


def check_rtol(rtol: float) -> float:
    """Check --rtol, a relative accuracy in (0, 1)."""
    if not (0 < rtol < 1):
        raise click.BadParameter(f"{rtol:g}: expected a relative accuracy in (0, 1)",
                                 param_hint="'--rtol'")
    return rtol


track_option = click.option(
    "--track", default="ore-b176-high", show_default=True,
    help="Track spectrum: ore-b176-high, ore-b176-low, german-low-interference, "
         "german-high-interference, fra-1 … fra-6, or a CSV file.")


def ride_options(command: Callable[..., None]) -> Callable[..., None]:
    """The options shared by the random-track commands: speeds, track, band, accuracy."""
    for option in reversed((
        click.option("--speed", help="Speed(s) [km/h], comma-separated, e.g. 80,160."),
        click.option("--speeds", help="Speed range START:STOP:STEP [km/h], e.g. 20:300:10."),
        track_option,
        click.option("--fmin", type=float, default=0.0, show_default=True,
                     help="Band start [Hz]."),
        click.option("--fmax", type=float, default=20.0, show_default=True,
                     help="Band end [Hz]."),
        click.option("--rtol", type=float, default=1e-4, show_default=True,
                     help="Relative accuracy of the RMS values [-]."),
    )):
        command = option(command)
    return command
