"""Options and conversions shared by the railride commands (the unit boundary).

Each option that several commands take is defined here once, so that it means the same
on every command:

- ``--speed`` [km/h]: one speed ``160``, a list ``80,160,200`` or a range
  ``START:STOP:STEP`` (STOP included when on the grid); ``--speeds`` is its old spelling,
  still accepted where it existed. A command that runs at one speed refuses a list.
- ``-o/--output FILE``: the file to write, never over an existing one without
  ``--force``; ``-o -`` writes to standard output (the summary line then goes to standard
  error).
- ``--json``: print JSON instead of the table.
- ``--track``: a name from :data:`railride.track.registry.TRACK_NAMES` or a CSV file.
- ``--force``: replace an existing output.

Values are parsed here and converted once to SI (km/h → m/s); the library checks what it
is given, and its :class:`~railride.errors.ParameterError` is shown as one line by
:func:`railride.cli.main`. The CLI checks only what the library never sees: the km/h
value as typed, the syntax of lists and ranges, and the frequency grid it builds itself.

This module imports nothing heavy at load time: ``railride --version`` and ``--help``
import it without numpy or the model.
"""

from __future__ import annotations

import itertools
import math
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click

if TYPE_CHECKING:
    import numpy as np

    from railride.model.vehicle import Vehicle

__all__ = [
    "DEFAULT_TRACK",
    "MAX_FREQUENCIES",
    "MAX_FREQUENCY_HZ",
    "MAX_SPEEDS",
    "MAX_TABLE_ROWS",
    "MAX_VALUES",
    "SpeedType",
    "check_rows",
    "echo_written",
    "force_folder_option",
    "force_option",
    "frequency_band",
    "frequency_grid",
    "grid_options",
    "json_option",
    "json_text",
    "load",
    "one_line",
    "output_option",
    "parse_speeds",
    "parse_values",
    "positive_float",
    "reuse_freed_memory",
    "ride_options",
    "show_warning",
    "speed_m_s",
    "speed_option",
    "speeds_from_options",
    "stdout_output_option",
    "template_option",
    "track_help",
    "track_option",
    "vehicle_argument",
    "write_csv",
    "write_text",
]

F = TypeVar("F", bound=Callable[..., Any])

MAX_SPEEDS = 10_000
"""Most speeds a ``--speed`` list or range may expand to, unless a command says less [-]
(1 to 1200 km/h in steps of 0.12 km/h): :data:`railride.speed_text.MAX_SPEEDS`, written
again here so that ``--help`` loads no numpy (a test asserts the two agree)."""

MAX_FREQUENCIES = 1_000_000
"""Most points of a ``--n`` frequency grid [-] (0-20 Hz every 20 µHz)."""

MAX_TABLE_ROWS = 10_000_000
"""Most rows (speeds × frequencies) of a written table [-], about 1 GB of CSV."""

MAX_VALUES = 1000
"""Most values of ``sweep --values`` [-]."""

DEFAULT_TRACK = "ore-b176-high"
"""Track spectrum used when ``--track`` is not given."""


def one_line(text: str) -> str:
    """Collapse a message to one line."""
    return " ".join(text.split())


def show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                 file: Any = None, line: str | None = None) -> None:
    """Show a warning as one readable line, ``railride: warning: …``, on standard error.

    Installed as :func:`warnings.showwarning` by :func:`railride.cli.main`; Python's raw
    ``file:line: Category: message`` format names our source files, not the user's input.
    A message repeated in one run is shown once: the same value checked by several stages
    under another name; and a plausibility bound, once whatever the value (the speeds of a
    long range, checked again block by block under two names: the first line, over all
    the speeds, names the largest).
    """
    from railride.errors import PlausibilityWarning  # light: errors imports nothing heavy

    text = one_line(str(message))
    ctx = click.get_current_context(silent=True)
    if ctx is not None:  # one line per message and run: stages check the same value again
        shown = ctx.find_root().meta.setdefault("railride.warnings_shown", set())
        body = text.partition(" = ")[2]
        keys: set[str | tuple[str, str]] = {body or text}
        requirement = body.partition(": expected ")[2].partition(";")[0]
        if requirement and issubclass(category, PlausibilityWarning):
            keys.add(("plausibility", requirement))
        if keys & shown:
            return
        shown.update(keys)
    click.echo(f"railride: warning: {text}", err=True)


# --- the vehicle --------------------------------------------------------------------------

vehicle_argument = click.argument(
    "vehicle_file", metavar="[VEHICLE.toml]", required=False,
    type=click.Path(dir_okay=False, path_type=Path))


def load(vehicle_file: Path | None) -> Vehicle:
    """The vehicle from the file, or the preset "coach" (the library checks it)."""
    from railride.errors import VehicleFileError
    from railride.model.vehicle import vehicle_or_preset

    try:
        return vehicle_or_preset(vehicle_file)
    except RecursionError:  # tomllib recurses once per nesting level
        raise VehicleFileError(f"{vehicle_file}: not a valid vehicle file (arrays or tables "
                               "nested too deeply to read)") from None


# --- speeds [km/h] ------------------------------------------------------------------------

def positive_float(name: str, value: float, unit: str) -> float:
    """Check a positive finite command-line number; raise click.BadParameter otherwise."""
    if not math.isfinite(value) or value <= 0:
        raise click.BadParameter(f"{value:g} {unit}: expected a positive number",
                                 param_hint=f"'{name}'")
    return value


@contextmanager
def _speed_text_error(name: str) -> Iterator[None]:
    """A :class:`railride.speed_text.SpeedTextError` inside, as click.BadParameter of ``name``."""
    from railride.speed_text import SpeedTextError

    try:
        yield
    except SpeedTextError as exc:
        raise click.BadParameter(exc.message, param_hint=f"'{name}'") from None


def speed_m_s(speed_kmh: float, name: str = "--speed") -> float:
    """A command-line speed [km/h] converted to m/s (:func:`railride.speed_text.checked_kmh`).

    The value is checked in km/h, as the user typed it: the library's own check would
    report it in m/s.
    """
    from railride.speed_text import checked_kmh
    from railride.units import kmh_to_m_s

    with _speed_text_error(name):
        return float(kmh_to_m_s(checked_kmh(speed_kmh)))


def _kmh_values(text: str, name: str, max_count: int) -> list[float]:
    """The speeds of ``text`` [km/h] (:func:`railride.speed_text.speeds_kmh`)."""
    from railride.speed_text import speeds_kmh

    with _speed_text_error(name):
        return speeds_kmh(text, max_count)


def parse_speeds(text: str, name: str = "--speed", max_count: int = MAX_SPEEDS) -> np.ndarray:
    """Parse one speed, ``V1,V2,...`` or ``START:STOP:STEP`` [km/h] into speeds in m/s."""
    from railride.speed_text import speeds_m_s

    with _speed_text_error(name):
        return speeds_m_s(text, max_count)


class SpeedType(click.ParamType):
    """The value of ``--speed``: one speed, a list or a range [km/h].

    Converts to speeds in m/s (a 1-D array), or, for a command that runs at one speed
    (``single``), to that one speed in km/h as typed.
    """

    name = "speed"

    def __init__(self, *, single: bool = False, max_count: int = MAX_SPEEDS) -> None:
        self.single = single
        self.max_count = max_count

    def get_metavar(self, param: click.Parameter, ctx: click.Context | None = None) -> str:
        """How the help shows the value."""
        return "KMH" if self.single else "KMH[,KMH...]|START:STOP:STEP"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        """Parse the text; raise click.BadParameter naming the option otherwise."""
        if not isinstance(value, str):
            return value  # already converted (a default given as a value)
        name = param.opts[0] if param is not None and param.opts else "--speed"
        if not self.single:
            return parse_speeds(value, name, self.max_count)
        values = _kmh_values(value, name, self.max_count)
        if len(values) != 1:
            command = ctx.info_name if ctx is not None else "this command"
            raise click.BadParameter(f"{value!r} gives {len(values)} speeds: {command} runs at "
                                     "one speed; expected one value in km/h",
                                     param_hint=f"'{name}'")
        return values[0]


def speed_option(*, single: bool = False, default: str | None = None,
                 max_count: int = MAX_SPEEDS, help: str = "Speed(s) [km/h]") -> Callable[[F], F]:
    """Decorator adding ``--speed`` (and, for several speeds, its old spelling ``--speeds``).

    Parameters
    ----------
    single : bool
        The command runs at one speed: ``--speed`` is required (unless ``default``) and
        the command receives that speed in km/h as a float; a list or range of more than
        one speed is refused.
    default : str, optional
        Default speeds, in the option's syntax.
    max_count : int
        Most speeds a list or range may expand to [-].
    help : str
        What the speeds are for; the accepted forms are appended.

    Notes
    -----
    For several speeds the command receives ``speed`` and ``speeds`` (arrays in m/s, or
    None) and calls :func:`speeds_from_options`, which insists on exactly one of them.
    """
    if single:
        # No default=None: click 8.3+ takes an explicit None as a default, so the option
        # was no longer required and a missing --speed reached the command as None.
        defaults: dict[str, Any] = {} if default is None else {"default": default}
        return click.option(
            "--speed", type=SpeedType(single=True, max_count=max_count),
            required=default is None, show_default=default is not None,
            help=f"{help}: one value, e.g. 160.", **defaults)
    forms = "one value, a list 80,160,200 or a range START:STOP:STEP, e.g. 20:300:10"

    def decorate(command: F) -> F:
        command = click.option(
            "--speeds", "speeds", type=SpeedType(max_count=max_count), default=None,
            hidden=True, help="Old spelling of --speed, still accepted.")(command)
        return click.option(
            "--speed", "speed", type=SpeedType(max_count=max_count), default=default,
            show_default=default is not None,
            help=f"{help}: {forms} (--speeds, the old spelling, works too).")(command)

    return decorate


def speeds_from_options(speed: np.ndarray | str | None, speeds: np.ndarray | str | None
                        ) -> np.ndarray:
    """Exactly one of ``--speed`` and its old spelling ``--speeds``, as speeds in m/s.

    Strings are parsed as on the command line; a ``--speed`` that holds its default
    gives way to an explicit ``--speeds``.
    """
    ctx = click.get_current_context(silent=True)
    if (speed is not None and speeds is not None and ctx is not None
            and ctx.get_parameter_source("speed") is click.core.ParameterSource.DEFAULT):
        speed = None
    if speed is not None and speeds is not None:
        raise click.UsageError("give exactly one of --speed and its old spelling --speeds")
    value, name = (speed, "--speed") if speed is not None else (speeds, "--speeds")
    if value is None:
        raise click.UsageError("missing --speed: give exactly one of --speed KMH[,KMH...] or "
                               "START:STOP:STEP and its old spelling --speeds")
    return parse_speeds(value, name) if isinstance(value, str) else value


def check_rows(n_speeds: int, n_points: int) -> None:
    """Refuse a table of more than :data:`MAX_TABLE_ROWS` rows (speeds × --n)."""
    if n_speeds * n_points > MAX_TABLE_ROWS:
        raise click.BadParameter(
            f"{n_points} points x {n_speeds} speeds = {n_speeds * n_points} rows: expected at "
            f"most {MAX_TABLE_ROWS}; use fewer speeds or points, or several runs",
            param_hint="'--n'")


# --- sweep values -------------------------------------------------------------------------

def parse_values(text: str, name: str = "--values") -> list[str]:
    """Split a ``--values`` list on ';', or on ',' when it holds no ';'.

    A comma list whose item is a bare unit (``"1,5 t"`` → ``"1"``, ``"5 t"``) is refused
    with the decimal-comma hint: write ``1.5 t``, or separate with ';'.
    """
    import re

    items = [item.strip() for item in text.split(";" if ";" in text else ",")]
    if len(items) > MAX_VALUES:
        raise click.BadParameter(f"{len(items)} values: expected at most {MAX_VALUES}",
                                 param_hint=f"'{name}'")
    if any(not item for item in items):
        raise click.BadParameter(f"{text[:60]!r}: an empty value; expected values separated "
                                 "by ';' or ','", param_hint=f"'{name}'")
    if ";" not in text:
        for first, second in itertools.pairwise(items):
            if re.fullmatch(r"[+-]?\d+", first) and re.fullmatch(r"\d+\s*[^\d\s.eE].*", second):
                raise click.BadParameter(
                    f"{first!r}, {second!r} in {text[:60]!r}: a number then a number with a "
                    f"unit is ambiguous; did you mean '{first}.{second}' (a decimal point, not "
                    "a comma)? Separate values with ';' to be unambiguous",
                    param_hint=f"'{name}'")
    return items


# --- frequencies [Hz] ---------------------------------------------------------------------

MAX_FREQUENCY_HZ = 1000.0
"""Highest --fmax of a grid the command line builds [Hz]: ride comfort ends at 80 Hz
(EN 12299 band limiting), and far above it the model's rigid contact and bogie frames do not
hold; beyond 1 kHz only overflow is left to compute."""


def frequency_band(fmin: float, fmax: float) -> tuple[float, float]:
    """Check --fmin/--fmax [Hz] of a grid the command line builds itself."""
    if not (math.isfinite(fmin) and fmin >= 0):
        raise click.BadParameter(f"{fmin:g} Hz: expected >= 0", param_hint="'--fmin'")
    if not math.isfinite(fmax) or fmax <= fmin:
        raise click.BadParameter(f"{fmax:g} Hz: expected a value greater than --fmin "
                                 f"({fmin:g} Hz)", param_hint="'--fmax'")
    if fmax > MAX_FREQUENCY_HZ:
        raise click.BadParameter(
            f"{fmax:g} Hz: expected at most {MAX_FREQUENCY_HZ:g} Hz (the model is a "
            "low-frequency ride model: rigid wheel-rail contact and rigid bogie frames)",
            param_hint="'--fmax'")
    return fmin, fmax


def frequency_grid(fmin: float, fmax: float, n: int) -> np.ndarray:
    """Uniform grid of ``n`` points from fmin to fmax [Hz]."""
    import numpy as np

    frequency_band(fmin, fmax)
    if n < 2:
        raise click.BadParameter(f"{n}: expected at least 2 points", param_hint="'--n'")
    if n > MAX_FREQUENCIES:
        raise click.BadParameter(f"{n}: expected at most {MAX_FREQUENCIES} points",
                                 param_hint="'--n'")
    grid = np.linspace(fmin, fmax, n)
    if not np.all(np.diff(grid) > 0):  # a band of a few ulps (5e-324 to 1e-323 Hz)
        raise click.BadParameter(f"{fmax!r} Hz: expected a band from --fmin ({fmin!r} Hz) wide "
                                 f"enough for {n} distinct frequencies", param_hint="'--fmax'")
    return grid


def _band_options(start_help: str, end_help: str) -> tuple[Callable[[F], F], ...]:
    return (click.option("--fmin", type=float, default=0.0, show_default=True, help=start_help),
            click.option("--fmax", type=float, default=20.0, show_default=True, help=end_help))


def _apply(command: F, options: Sequence[Callable[[F], F]]) -> F:
    for option in reversed(options):
        command = option(command)
    return command


def grid_options(command: F) -> F:
    """``--fmin``, ``--fmax`` and ``--n``: the uniform frequency grid of a written table."""
    return _apply(command, (
        *_band_options("Lowest frequency [Hz].", "Highest frequency [Hz]."),
        click.option("--n", "n_points", type=int, default=2001, show_default=True,
                     help="Number of frequency points."),
    ))


# --- track spectra and measures (the help texts come from the registries) -----------------

def track_help() -> str:
    """Help of ``--track``: :data:`railride.track.registry.TRACK_HELP` (names and CSV form)."""
    from railride.track.registry import TRACK_HELP

    return TRACK_HELP


def track_option(command: F) -> F:
    """``--track NAME|FILE.csv``, default :data:`DEFAULT_TRACK`."""
    return click.option("--track", default=DEFAULT_TRACK, show_default=True,
                        metavar="NAME|FILE.csv", help=track_help())(command)


def ride_options(command: F) -> F:
    """The options shared by the random-track commands: speeds, track, band, accuracy.

    The band and the accuracy are checked by :func:`railride.pipeline.ride.ride_comfort`.
    """
    return _apply(command, (
        speed_option(),
        track_option,
        *_band_options("Band start [Hz].", "Band end [Hz]."),
        click.option("--rtol", type=float, default=1e-4, show_default=True,
                     help="Relative accuracy of the RMS values [-]."),
    ))


# --- output -------------------------------------------------------------------------------

def _dash_is_stdout(ctx: click.Context, param: click.Parameter, value: Path | None
                    ) -> Path | None:
    return None if value is not None and str(value) == "-" else value


def output_option(command: F) -> F:
    """``-o/--output FILE`` (required); ``-o -`` gives None, meaning standard output."""
    return click.option(
        "-o", "--output", "output", required=True, callback=_dash_is_stdout,
        type=click.Path(dir_okay=False, allow_dash=True, path_type=Path),
        help="File to write (must not exist); '-' for standard output.")(command)


def stdout_output_option(command: F) -> F:
    """``-o/--output FILE``, standard output when absent or ``-`` (the value is then None)."""
    return click.option(
        "-o", "--output", "output", default=None, callback=_dash_is_stdout,
        type=click.Path(dir_okay=False, allow_dash=True, path_type=Path),
        help="CSV file to write (must not exist); default or '-': standard output.")(command)


def template_option(command: F) -> F:
    """``--template FILE`` of ``railride vehicle``; ``--template -`` prints it (None)."""
    return click.option(
        "--template", "template", default=None, callback=_dash_is_stdout,
        type=click.Path(dir_okay=False, allow_dash=True, path_type=Path),
        help="Write the preset as a commented TOML file to start from ('-': standard "
             "output).")(command)


def write_csv(output: Path | None, header: Sequence[str] | Mapping[str, np.ndarray],
              columns: Sequence[np.ndarray] | None = None, *, overwrite: bool = False,
              allow_infinite: Sequence[str] = ()) -> None:
    """Write columns as :func:`railride.io.files.write_csv` does, or to standard output (None).

    ``header`` may be a whole table (a result's ``to_table()``). Standard output gets the
    same bytes as the file would (12 significant digits); both refuse a NaN or an infinity
    outside ``allow_infinite`` before writing anything.
    """
    from railride.io import files

    if output is not None:
        files.write_csv(output, header, columns, overwrite=overwrite,
                        allow_infinite=allow_infinite)
        return
    files.write_table(sys.stdout, header, columns, allow_infinite=allow_infinite)
    sys.stdout.flush()


def json_text(data: object, *, ensure_ascii: bool = True) -> str:
    """``data`` as indented JSON, refusing a NaN or an infinity (named by its key path).

    ``ensure_ascii`` is passed to :func:`json.dumps` (its default: non-ASCII escaped).

    Raises
    ------
    ParameterError
        If a float in ``data`` is not finite (``json.dumps`` would write ``NaN``, which is
        not JSON); ``None`` (JSON null: a measure not computed) is kept.
    """
    import json
    import math

    from railride import validation

    def check(value: object, path: str) -> None:
        if isinstance(value, float) and not math.isfinite(value):
            raise validation.error(path or "value", value,
                                   "a finite number (railride writes no NaN or infinity; "
                                   "the computation failed for this input)")
        if isinstance(value, dict):
            for key, item in value.items():
                check(item, f"{path}.{key}" if path else str(key))
        elif isinstance(value, (list, tuple)):
            for i, item in enumerate(value):
                check(item, f"{path}[{i}]")

    try:
        return json.dumps(data, indent=2, ensure_ascii=ensure_ascii, allow_nan=False)
    except ValueError:
        # json names no key: find the first non-finite value's path (walking every value
        # up front cost more than the dump itself, 0.1 s for a 1000-speed comfort map)
        check(data, "")
        raise


def write_text(output: Path | None, text: str, *, overwrite: bool = False) -> None:
    """Write ``text`` to a file safely (:func:`railride.io.files.safe_output`) or to stdout."""
    if output is None:
        click.echo(text, nl=False)
        return
    from railride.io.files import safe_output

    with safe_output(output, overwrite=overwrite) as handle:
        handle.write(text)


def echo_written(output: Path | None, details: str) -> None:
    """``wrote FILE: details`` on standard output, or on standard error for ``-o -``."""
    if output is None:
        click.echo(f"wrote standard output: {details}", err=True)
    else:
        click.echo(f"wrote {output}: {details}")


force_option = click.option("--force", is_flag=True, help="Overwrite an existing output.")
"""``--force``: replace an existing output file."""

force_folder_option = click.option(
    "--force", is_flag=True,
    help="Write into a non-empty folder railride did not create: adds the report's files; "
         "never overwrites or deletes a file railride did not write.")
"""``--force`` of a command that writes a folder."""

json_option = click.option("--json", "as_json", is_flag=True,
                           help="Print JSON instead of a table.")
"""``--json``: print the table as one JSON object."""


_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD, _M_ARENA_MAX = -1, -3, -8
"""glibc's ``mallopt`` parameters (malloc.h)."""


def reuse_freed_memory() -> None:
    """Let glibc's allocator keep and reuse freed blocks for the rest of this command.

    A long run allocates and frees arrays of a few MB many times (chunks, FFT work
    arrays, CSV blocks, a sweep's spectra). By default glibc returns each to the system
    and the next one is page-faulted in again: about 80,000 page faults and 0.1-0.2 s of
    system time for a 20-minute record at 200 Hz (``simulate``), 150,000 and 0.4 s for a
    100-value × 100-speed ``sweep``. Blocks up to 32 MB (the largest threshold glibc accepts)
    are therefore served from the heap, and the heap is not trimmed below 1 GB: 27,000
    faults (46,000 for the sweep), about 10 MB (30 MB) more peak memory. A no-op where the C
    library has no ``mallopt``. For commands only: a library call leaves the process's
    allocator alone.
    """
    try:
        import ctypes

        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError, TypeError):  # not glibc (macOS, Windows, musl)
        return
    mallopt(_M_MMAP_THRESHOLD, 32 * 2**20)
    mallopt(_M_TRIM_THRESHOLD, 2**30)
    # one arena: a helper thread would get its own, and each kept at its peak (untrimmed)
    # doubled the held memory: 12 values x 2000 speeds of a sweep peaked at 382 MB, 254 MB
    # with one arena (280 MB with glibc's defaults; measured)
    mallopt(_M_ARENA_MAX, 1)
