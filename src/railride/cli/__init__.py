"""The ``railride`` command line.

Speeds are given in km/h on the command line and converted once, in
:mod:`railride.cli.common`, to m/s; every other quantity is SI. Errors are one line on
standard error and exit status 2 (bad input) or 1 (anything else); warnings are one line
``railride: warning: …``; no command overwrites an existing file unless ``--force``.

Start-up is kept short: a command's module (and with it numpy, scipy, matplotlib) is
imported only when that command runs, and the list of commands in ``railride --help``
comes from :data:`COMMANDS` without importing any of them.
"""

from __future__ import annotations

import gc
import importlib
import os
import sys
import warnings

import click

import railride
from railride import __version__
from railride.cli.common import one_line, show_warning
from railride.errors import RailrideError

__all__ = ["COMMANDS", "cli", "main"]

COMMANDS: dict[str, tuple[str, str]] = {
    "frf": ("core", "Write the carbody response functions (eqs 46, 47, 51) to a CSV file."),
    "modes": ("core", "Print the natural frequencies, damping ratios and dominant coordinates."),
    "vehicle": ("core",
                "Print the resolved vehicle parameters with units (or write a template)."),
    "comfort": ("comfort",
                "RMS acceleration and comfort indices at the centre and above the bogies."),
    "psd": ("comfort",
            "Write the carbody acceleration PSDs at the three points (eq 67) to a CSV file."),
    "sweep": ("comfort",
              "Comfort over one vehicle parameter and speed, written as a long-format CSV."),
    "simulate": ("timedomain",
                 "Simulate a run over a synthetic track profile and write the time histories."),
    "evaluate": ("evaluate",
                 "Comfort measures of an acceleration record (EN 12299, Sperling, ISO 2631-1)."),
    "track-psd": ("track", "Spectrum of a measured track profile: Welch PSD, ORE B176 fit, "
                           "classes, D1/D2."),
    "report": ("reporting", "Write the ride report: index.html with every figure, plus PNG, "
                            "SVG and CSV files."),
    "study": ("study", "Run a design study on Dask and write its results as one long-form "
                       "Parquet table."),
    "sensitivity": ("study", "Sobol first-order and total indices (SALib) of a Sobol study, "
                             "as tables and figures."),
    "optimize": ("optimize", "Optimise a study's parameters by differential evolution on Dask."),
}
"""Command name -> (module of railride.cli defining it, its one-line summary).

The summary is the first sentence of the command's docstring (a test keeps them equal);
it is repeated here so that ``railride --help`` imports no command module.
"""


class _LazyGroup(click.Group):
    """A click group that imports a command's module on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return None
        module = importlib.import_module(f"railride.cli.{COMMANDS[cmd_name][0]}")
        _resume_collector()
        return next((c for c in module.COMMANDS if c.name == cmd_name), None)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """List the commands with their summaries, importing none of them."""
        with formatter.section("Commands"):
            formatter.write_dl([(name, summary) for name, (_, summary) in COMMANDS.items()])


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="railride")
def cli() -> None:
    """railride: vertical ride comfort of a two-bogie coach with a flexible carbody.

    Model: M. Dumitriu, J. Eng. Sci. Technol. Review 8(4) (2015) 24-31. Without a
    VEHICLE.toml, commands use the built-in preset "coach". Every command takes --help.
    """


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status (used by the console script).

    Bare ``railride`` prints the help on standard error with exit status 2: it is a
    usage error (no command given), as click 8.2 and later also treat it, so a script that
    calls railride with an empty command fails instead of reading help as data.
    """
    args = sys.argv[1:] if argv is None else list(argv)
    if "numpy" not in sys.modules:  # the process's entry point: numpy not loaded yet
        # OpenBLAS on one thread unless the user chose otherwise: railride's matrices are
        # small, and OpenBLAS's idle threads spin for a while after each product, on the
        # cores railride's own helper thread needs (9 % of simulate's CPU, measured)
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
        _pause_collector()
        railride._command_line_process = True
    with warnings.catch_warnings():
        # A command line reports railride's warnings (AccuracyWarning and the other
        # UserWarnings) as one line each, whatever filters the caller set (a test run with
        # -W error, an embedding script): they are part of the command's output.
        warnings.filterwarnings("default", category=UserWarning)
        warnings.showwarning = show_warning
        try:
            return _run(args)
        finally:
            _resume_collector()  # if no command was imported (--version, a usage error)


_collector_paused: list[bool] = []
"""Non-empty while :func:`_pause_collector` holds the cyclic garbage collector off."""


def _pause_collector() -> None:
    """Hold the cyclic garbage collector off while the command's modules are imported.

    Importing numpy and a command's modules creates some 100,000 objects and no garbage
    cycles worth collecting; the collector's passes over them were 10-15 ms of a command's
    start-up (measured). Resumed by :func:`_resume_collector` once the command is
    imported; left alone if the caller had switched it off.
    """
    if gc.isenabled():
        gc.disable()
        _collector_paused.append(True)


def _resume_collector() -> None:
    """Switch the collector back on, the objects of the imports frozen (never scanned)."""
    if _collector_paused:
        _collector_paused.clear()
        gc.freeze()
        gc.enable()


def _run(args: list[str]) -> int:
    if not args:
        with click.Context(cli, info_name="railride", **cli.context_settings) as ctx:
            click.echo(cli.get_help(ctx), err=True)
        return 2
    try:
        result = cli.main(args=args, prog_name="railride", standalone_mode=False)
    except (click.exceptions.Abort, KeyboardInterrupt):  # Ctrl-C, inside click or not
        click.echo("railride: aborted", err=True)
        return 1
    except click.ClickException as exc:
        click.echo(f"railride: error: {one_line(exc.format_message())}", err=True)
        return exc.exit_code
    except RailrideError as exc:
        click.echo(f"railride: error: {one_line(str(exc))}", err=True)
        return 2
    except OSError as exc:
        click.echo(f"railride: error: {one_line(str(exc))}", err=True)
        return 1
    return result if isinstance(result, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
