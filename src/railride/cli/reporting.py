"""The main job: ``railride report`` writes the HTML report of a vehicle's ride."""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np

from railride.cli import common
from railride.report.build import write_report
from railride.track.registry import TRACK_NAMES

DEFAULT_SPEEDS_KMH = "20:300:10"
"""Default comfort sweep on the command line [km/h]."""

DEFAULT_RESPONSE_SPEEDS_KMH = "80,160,250"
"""Default speeds of the response-function figure [km/h]."""

MAX_SPEEDS = 1000
"""Most speeds a --speeds list may expand to [-]."""


def parse_speeds(text: str, name: str = "--speeds") -> np.ndarray:
    """Read ``START:STOP:STEP`` or ``V1,V2,...`` [km/h], at most MAX_SPEEDS, into m/s."""
    return common.parse_speeds(text, name, max_count=MAX_SPEEDS)


@click.command()
@common.vehicle_argument
@click.option("--speeds", default=DEFAULT_SPEEDS_KMH, show_default=True,
              help="Speeds of the comfort curves [km/h]: START:STOP:STEP or V1,V2,...")
@click.option("--response-speeds", default=DEFAULT_RESPONSE_SPEEDS_KMH, show_default=True,
              help="Speeds of the response-function figure [km/h].")
@click.option("--detail-speed", type=float, default=None,
              help="Speed of the Hf and acceleration-PSD figures [km/h] "
                   "(default: the median response speed).")
@click.option("--track", default="ore-b176-high", show_default=True,
              help="Track spectrum: " + ", ".join(TRACK_NAMES) + ", or a CSV file.")
@click.option("-o", "--output", "output", default="railride-report", show_default=True,
              type=click.Path(file_okay=False, path_type=Path),
              help="Report folder (created; an existing one must be empty or a railride "
                   "report).")
@click.option("--force", is_flag=True,
              help="Write into a non-empty folder railride did not create (deletes nothing).")
def report(vehicle_file: Path | None, speeds: str, response_speeds: str,
           detail_speed: float | None, track: str, output: Path, force: bool) -> None:
    """Write the ride report: index.html with every figure, plus PNG, SVG and CSV files.

    Runs the whole model of Dumitriu (2015) for the vehicle (default: the preset
    "coach"): parameters and modes, geometric filtering, partial and carbody response
    functions, acceleration PSDs, a_rms, N_MV (paper eq 72 and EN 12299) and Sperling's
    Wz against speed, and notes on the model's assumptions and the paper's slips.
    """
    sweep = parse_speeds(speeds)
    responses = parse_speeds(response_speeds, "--response-speeds")
    detail = None if detail_speed is None else common.speed_m_s(detail_speed, "--detail-speed")
    vehicle = common.load(vehicle_file)
    result = write_report(vehicle, output, speeds_m_s=sweep, track=track,
                          response_speeds_m_s=responses, detail_speed_m_s=detail,
                          force=force, progress=True)
    click.echo(f"wrote {result.path_index} ({len(result.figures)} figures, each as PNG, SVG "
               f"and CSV, and {len(result.tables)} tables) in {result.elapsed_s:.1f} s")


COMMANDS = (report,)
