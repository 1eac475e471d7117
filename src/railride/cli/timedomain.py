"""Time-domain command ``simulate``: a run over a synthetic track.

(``evaluate`` has its own module, :mod:`railride.cli.evaluate`, which imports no model.)

``simulate`` runs :func:`railride.timedomain.random_track.simulate_on_track` (a seeded
synthetic profile long enough not to repeat over the run, run-in included, and the
time-domain simulation over it) and writes the record with
:meth:`railride.timedomain.result.SimulationResult.to_csv` (or ``to_parquet`` for
``-o FILE.parquet``); it imports neither scipy nor the comfort measures. ``simulate
--profile`` runs :func:`railride.timedomain.measured_track.simulate_on_profile` instead.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from railride.cli import common
from railride.track.spectra import DEFAULT_WAVELENGTH_BAND_M

__all__ = [
    "simulate_command", "COMMANDS",
]



def _wavelengths(text: str) -> tuple[float, float]:
    """Parse --wavelengths MIN:MAX [m]."""
    parts = text.split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise click.BadParameter(f"{text!r}: expected MIN:MAX in metres, e.g. 1:200",
                                 param_hint="'--wavelengths'") from None
    return lo, hi  # railride.track.profile.synthesis_band checks the band


@click.command(name="simulate")
@common.vehicle_argument
@common.speed_option(single=True, help="Vehicle speed [km/h]")
@click.option("--duration", "duration_s", type=float, help="Record length [s].")
@click.option("--length", "length_m", type=float, help="Track length run over [m].")
@common.track_option
@click.option("--wavelengths", default=f"{DEFAULT_WAVELENGTH_BAND_M[0]:g}:"
              f"{DEFAULT_WAVELENGTH_BAND_M[1]:g}", show_default=True,
              help="Wavelength band MIN:MAX of the synthetic profile [m].")
@click.option("--fs", "fs_hz", type=float, default=200.0, show_default=True,
              help="Sampling rate [Hz].")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Seed of the profile's random phases (default: drawn and printed).")
@click.option("--profile", "profile_file", default=None, metavar="PROFILE.csv",
              type=click.Path(dir_okay=False, path_type=Path),
              help="Run over this measured profile (distance, longitudinal level) to its "
              "end instead of a synthetic track; see docs/measured-track.md.")
@common.stdout_output_option
@common.force_option
def simulate_command(vehicle_file: Path | None, speed: float, duration_s: float | None,
                     length_m: float | None, track: str, wavelengths: str, fs_hz: float,
                     seed: int | None, profile_file: Path | None, output: Path | None,
                     force: bool) -> None:
    """Simulate a run over a synthetic track profile and write the time histories.

    Columns: time_s, eta1_m..eta4_m (irregularity under axles 1-4, axle 1 leading),
    centre_acc_m_s2, bogie1_acc_m_s2 (above the leading bogie), bogie2_acc_m_s2.
    Give exactly one of --duration and --length; with --profile PROFILE.csv (a measured
    profile without gaps) neither: the run covers the profile, after the run-in. The CSV
    holds 13 significant digits; -o FILE.parquet writes Parquet instead (bit-exact, with
    the run's parameters as metadata: railride version, vehicle, speed, track, fs, seed).
    """
    from railride.timedomain.random_track import simulate_on_track

    common.reuse_freed_memory()
    v = common.speed_m_s(speed)
    if profile_file is not None:
        _simulate_profile(vehicle_file, profile_file, v, speed, fs_hz, output, force)
        return
    if (duration_s is None) == (length_m is None):
        raise click.UsageError("give exactly one of --duration S and --length M")
    if duration_s is not None:
        duration = common.positive_float("--duration", duration_s, "s")
    else:
        duration = common.positive_float("--length", length_m, "m") / v  # type: ignore[arg-type]
    fs = common.positive_float("--fs", fs_hz, "Hz")
    band = _wavelengths(wavelengths)
    result = simulate_on_track(common.load(vehicle_file), track, v, duration_s=duration,
                               fs_hz=fs, seed=seed, wavelength_band_m=band, progress=True)
    profile = result.profile
    summary = (f"{result.time_s.size} samples at {fs:g} Hz ({duration:.6g} s, "
               f"{v * duration:.6g} m) at {speed:g} km/h over "
               f"{getattr(profile, 'spectrum_name', track)} {band[0]:g}-{band[1]:g} m, "
               f"seed {getattr(profile, 'seed', seed)}")
    if output is None or str(output) == "-":
        result.to_csv(sys.stdout)
        click.echo(f"simulated {summary}", err=True)
        return
    result.to_file(output, overwrite=force, metadata={  # .parquet: Parquet, else CSV
        "vehicle": "preset coach" if vehicle_file is None else str(vehicle_file),
        "fs_hz": repr(float(fs))})
    click.echo(f"wrote {output}: {summary}")


def _simulate_profile(vehicle_file: Path | None, profile_file: Path, v: float, speed: float,
                      fs_hz: float, output: Path | None, force: bool) -> None:
    """``simulate --profile``: the run over a measured profile (measured_track module)."""
    from railride.timedomain.measured_track import simulate_on_profile
    from railride.track.measured import read_profile_csv

    ctx = click.get_current_context()
    for name in ("duration_s", "length_m", "track", "wavelengths", "seed"):
        if ctx.get_parameter_source(name) not in (None, click.core.ParameterSource.DEFAULT):
            option = "--" + name.removesuffix("_s").removesuffix("_m")
            raise click.UsageError(f"{option} is for a synthetic track; with --profile the "
                                   "run covers the measured profile")
    fs = common.positive_float("--fs", fs_hz, "Hz")
    result = simulate_on_profile(common.load(vehicle_file), read_profile_csv(profile_file), v,
                                 fs_hz=fs, progress=True)
    summary = (f"{result.time_s.size} samples at {fs:g} Hz "
               f"({result.time_s.size / fs:.6g} s, {v * result.time_s.size / fs:.6g} m) at "
               f"{speed:g} km/h over the measured profile {profile_file} after a run-in of "
               f"{result.run_in_s:.4g} s")
    if output is None or str(output) == "-":
        result.to_csv(sys.stdout)
        click.echo(f"simulated {summary}", err=True)
        return
    result.to_file(output, overwrite=force, metadata={  # .parquet: Parquet, else CSV
        "vehicle": "preset coach" if vehicle_file is None else str(vehicle_file),
        "fs_hz": repr(float(fs)), "profile": str(profile_file)})
    click.echo(f"wrote {output}: {summary}")


COMMANDS = (simulate_command,)
