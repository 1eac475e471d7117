"""Shared machinery of the fuzz suite (issue 10): run the CLI, check the outcome.

:func:`run_cli` drives the real command line in-process (``railride.cli.main``) with its
standard output and error captured, a wall-clock alarm (a hang becomes a failure, not a
stuck CI job) and an address-space limit (unbounded work becomes a failure, not the kernel
killing the test run). :func:`run_isolated` runs a case in a subprocess instead, for inputs
whose work cannot be interrupted from Python (a huge integer power inside the parser).

:func:`check_outcome` is the property every case must satisfy:

- exit status 2 and, on standard error, exactly one line ``railride: error: …``, after
  any number of ``railride: warning: …`` lines (no traceback); or
- exit status 0 and every number written or printed finite and plausible (comfort
  indices in [0, 100), accelerations below 1e3 m s⁻²).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import resource
import signal
import subprocess
import sys
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import railride

__all__ = [
    "MAX_ACCELERATION_M_S2",
    "MAX_COMFORT_INDEX",
    "Outcome",
    "budget",
    "check_outcome",
    "check_plausible",
    "csv_numbers",
    "error_line",
    "json_numbers",
    "run_cli",
    "run_isolated",
]

SRC = str(Path(railride.__file__).resolve().parents[1])

MAX_COMFORT_INDEX = 100.0
"""Largest plausible comfort index (N_MV, N_MVZ, Wz) [-]; EN 12299's scale ends near 5."""

MAX_ACCELERATION_M_S2 = 1e3
"""Largest plausible carbody acceleration (RMS, weighted, 95th percentile) [m s⁻²]."""

MEMORY_HEADROOM_BYTES = 3 * 2**30
"""Address space a case may add to the test process before it fails as unbounded [B]."""

TIMEOUT_S = 20.0
"""Wall-clock time after which a case fails as a hang [s]."""


class Hang(BaseException):
    """Raised by the alarm inside a case that ran past its time."""


@dataclass(frozen=True)
class Outcome:
    """What one command-line run did."""

    args: tuple[str, ...]
    status: int | None
    stdout: str
    stderr: str
    crash: str | None = None  # the traceback of an exception that escaped main()

    def describe(self) -> str:
        """The case and what happened, for an assertion message."""
        head = f"railride {' '.join(_short(a) for a in self.args)}"
        if self.crash is not None:
            return f"{head}\n-> escaped main():\n{self.crash}"
        return (f"{head}\n-> exit {self.status}\nstderr:\n{self.stderr[-2000:]}"
                f"\nstdout (start):\n{self.stdout[:500]}")


def _short(text: str) -> str:
    return text if len(text) <= 80 else text[:60] + f"...({len(text)} chars)"


def _vm_size() -> int:
    with open("/proc/self/status") as handle:
        for line in handle:
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    return 0  # pragma: no cover


@contextlib.contextmanager
def _limits(timeout_s: float):
    """Alarm after ``timeout_s`` and cap the address space for the duration of a case."""
    def ring(signum, frame):  # noqa: ARG001 (a signal handler's fixed signature)
        raise Hang(f"no answer after {timeout_s:g} s")

    old_handler = signal.signal(signal.SIGALRM, ring)
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = _vm_size() + MEMORY_HEADROOM_BYTES
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    signal.setitimer(signal.ITIMER_REAL, timeout_s)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old_handler)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def run_cli(args: Sequence[str], *, timeout_s: float = TIMEOUT_S,
            cwd: Path | None = None) -> Outcome:
    """Run ``railride ARGS`` in-process; never raises (an escape is recorded as a crash)."""
    from railride.cli import main

    out, err = io.StringIO(), io.StringIO()
    status: int | None = None
    crash = None
    here = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            with _limits(timeout_s):
                status = main(list(args))
    except (Exception, Hang, SystemExit):
        crash = traceback.format_exc(limit=-6)
    finally:
        os.chdir(here)
    return Outcome(tuple(args), status, out.getvalue(), err.getvalue(), crash)


def run_isolated(args: Sequence[str], *, timeout_s: float = 15.0,
                 cwd: Path | None = None) -> Outcome:
    """Run ``python -m railride ARGS`` in a subprocess, killed after ``timeout_s``."""
    env = dict(os.environ, PYTHONPATH=SRC)
    try:
        proc = subprocess.run([sys.executable, "-m", "railride", *args], env=env, cwd=cwd,
                              capture_output=True, text=True, timeout=timeout_s, check=False)
    except subprocess.TimeoutExpired:
        return Outcome(tuple(args), None, "", "", f"killed: no answer after {timeout_s:g} s")
    if proc.returncode < 0:
        return Outcome(tuple(args), None, proc.stdout, proc.stderr,
                       f"killed by signal {-proc.returncode}\n{proc.stderr[-2000:]}")
    return Outcome(tuple(args), proc.returncode, proc.stdout, proc.stderr)


# --- reading what a command wrote ---------------------------------------------------------

def json_numbers(data: object, path: str = "") -> Iterable[tuple[str, float]]:
    """Every number in a JSON document, with its key path (booleans excluded)."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from json_numbers(value, f"{path}.{key}")
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from json_numbers(value, f"{path}[{i}]")
    elif isinstance(data, (int, float)) and not isinstance(data, bool):
        yield path, float(data)


def csv_numbers(text: str) -> tuple[list[str], list[list[float]]]:
    """The header and the rows of a CSV text (every cell after the header a number)."""
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    return header, [[float(cell) for cell in row] for row in body]


# --- the property -------------------------------------------------------------------------

def _comfort_key(key: str) -> bool:
    last = key.rsplit(".", 1)[-1].lower()
    return (last.startswith(("n_mv", "wz", "n_va", "n_vd"))
            and not last.endswith(("_s", "_hz")))


def _acceleration_key(key: str) -> bool:
    last = key.rsplit(".", 1)[-1].lower()
    return "acc" in last or last.endswith("m_s2") or last.startswith(("a_w", "a_rms", "a_zp"))


def check_plausible(name: str, value: float) -> str | None:
    """Why a named output number is not finite or not plausible (None if it is)."""
    if not math.isfinite(value):
        return f"{name} = {value!r} is not finite"
    if _comfort_key(name) and not 0.0 <= value < MAX_COMFORT_INDEX:
        return f"{name} = {value!r}: a comfort index outside [0, {MAX_COMFORT_INDEX:g})"
    if _acceleration_key(name) and abs(value) >= MAX_ACCELERATION_M_S2:
        return f"{name} = {value!r}: an acceleration above {MAX_ACCELERATION_M_S2:g} m s⁻²"
    return None


def check_outcome(outcome: Outcome, *, output: Path | None = None,
                  output_format: str | None = None) -> None:
    """Assert the fuzz property for one run (module notes).

    ``output`` is the file the command was asked to write; ``output_format`` is ``"json"``
    (standard output is a JSON document), ``"csv"`` (standard output, or ``output`` when
    given, is a CSV table) or None (nothing to parse; only the exit discipline is checked).
    """
    assert outcome.crash is None, outcome.describe()
    if outcome.status == 2:
        lines = outcome.stderr.splitlines()
        assert lines, outcome.describe()
        assert lines[-1].startswith("railride: error: "), outcome.describe()
        assert all(line.startswith("railride: warning: ") for line in lines[:-1]), \
            outcome.describe()
        assert "Traceback" not in outcome.stderr, outcome.describe()
        if output is not None:
            assert not any(p.name.endswith(".part") for p in output.parent.iterdir()), \
                outcome.describe()
        return
    assert outcome.status == 0, outcome.describe()
    assert all(line.startswith(("railride: warning: ", "wrote ", "simulated "))
               for line in outcome.stderr.splitlines()), outcome.describe()
    problems: list[str] = []
    if output_format == "json":
        for name, value in json_numbers(json.loads(outcome.stdout)):
            problem = check_plausible(name, value)
            if problem:
                problems.append(problem)
    elif output_format == "csv":
        text = output.read_text() if output is not None else outcome.stdout
        header, rows = csv_numbers(text)
        assert rows, f"no data rows\n{outcome.describe()}"
        for row in rows:
            assert len(row) == len(header), outcome.describe()
            for name, value in zip(header, row, strict=True):
                problem = check_plausible(name, value)
                if problem:
                    problems.append(problem)
                    break
            if len(problems) > 3:
                break
    assert not problems, "; ".join(problems[:3]) + "\n" + outcome.describe()


def error_line(outcome: Outcome) -> str:
    """The ``railride: error:`` line of a refused case."""
    return outcome.stderr.splitlines()[-1]


def budget(n: int) -> int:
    """Examples of a test: ``n`` in the CI profile, 20 n in the ``explore`` profile."""
    return n * (20 if os.environ.get("HYPOTHESIS_PROFILE") == "explore" else 1)
