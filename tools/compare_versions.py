"""Check that every railride command gives the same numbers with two source trees.

Usage::

    python tools/compare_versions.py OLD_TREE NEW_TREE [--workdir DIR] [--rtol RTOL]

e.g. ``python tools/compare_versions.py /work/baseline /work/main``. Each tree is a
checkout with the package under ``<tree>/src/railride``; the command line is run in a
subprocess with ``PYTHONPATH=<tree>/src`` as::

    python -c "import sys; from railride.cli import main; sys.exit(main())" ARGS...

The script

1. writes three vehicle files: the built-in preset (``railride vehicle --template`` of
   the OLD tree) and two variants that differ from it in every group of parameters
   (``stiff-long-links-negative-hb`` and ``short-car``, as in ``tests/vehicles.py``);
2. runs every command that produces numbers (``frf``, ``modes``, ``vehicle``,
   ``comfort``, ``psd``, ``sweep``, ``simulate``, ``evaluate``, ``report``) with a few sets
   of options, for each vehicle, with each tree, each tree in its own folder;
3. compares the outputs: CSV files cell by cell (columns matched by name), JSON
   recursively, text line by line through the numbers in each line. A number matches
   when ``|a - b| <= rtol * max(|a|, |b|) + 1e-300``. Every column, key, line and file
   of the OLD output must be present in the NEW one; additions are reported but allowed.
   Exit statuses must be equal (and zero for the OLD tree);
4. prints a summary table and exits with status 0 only if everything matches.

Notes
-----
Text and CSV outputs hold rounded numbers (CSV cells have 12 significant digits), so a
change of the computed value far below ``rtol`` can still flip a last printed digit;
JSON outputs carry full precision. The exit status is 0 when everything matches, 1 when
something differs and 2 when the comparison could not be set up.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import dataclasses
import difflib
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

RTOL = 1e-12
"""Default relative tolerance of every number."""
ATOL = 1e-300
"""Absolute floor of the tolerance, so that zeros compare equal to zeros."""
RUNNER = "import sys; from railride.cli import main; sys.exit(main())"
"""Python code run with ``-c``: the railride command line of the tree on PYTHONPATH."""
TIMEOUT_S = 600.0
"""Longest a single command may run."""
VEHICLE = "{vehicle}"
"""Placeholder in a job's arguments for the vehicle file."""
GLOBAL = "no-vehicle"
"""Vehicle label (and folder) of the jobs that do not take a vehicle."""

# Variants of the preset (tests/vehicles.py): (section, key) -> new TOML value, or -> (new
# key, value) to replace the line's key too; section "" is the top level. "{name}" in a value
# stands for the preset's carbody attribute `name` (see `preset_carbody`). Each variant
# differs from the preset in every group of parameters. "short-car" keeps the preset's EI
# and µI (not its bending frequency and damping ratio), as dataclasses.replace does there.
VARIANTS: dict[str, dict[tuple[str, str], str | tuple[str, str]]] = {
    "coach": {},
    "stiff-long-links-negative-hb": {
        ("secondary", "longitudinal_stiffness"): "2e7",
        ("secondary", "link_height_bogie"): "-0.35",
        ("secondary", "vertical_damping"): "30e3",
        ("carbody", "first_bending_frequency"): "8.0",
        ("carbody", "first_bending_damping_ratio"): "0.05",
    },
    "short-car": {
        ("", "name"): '"short"',
        ("carbody", "length"): "19.0",
        ("carbody", "bogie_semi_spacing"): "6.5",
        ("carbody", "mass"): "25000.0",
        ("carbody", "pitch_inertia"): "8.0e5",
        ("carbody", "first_bending_frequency"): ("bending_stiffness", "{bending_stiffness}"),
        ("carbody", "first_bending_damping_ratio"): ("bending_damping", "{bending_damping}"),
        ("bogie", "semi_wheelbase"): "1.1",
        ("bogie", "mass"): "2500.0",
    },
}
PRESET = "coach"
"""Vehicle of the jobs marked ``preset_only``."""


@dataclasses.dataclass(frozen=True)
class Job:
    """One railride invocation whose outputs are compared between the trees.

    Parameters
    ----------
    label : str
        Short name shown in the summary.
    args : tuple of str
        Command-line arguments; ``VEHICLE`` is replaced by the vehicle file.
    stdout : {"text", "json", "csv"}
        How standard output is compared.
    files : tuple of str
        Outputs written by the command, relative to its run folder. A folder stands for
        every file in it; its CSV files are compared cell by cell, other files must exist.
    ignore : str or None
        Regular expression of volatile standard output (e.g. a run time), removed before
        comparing.
    preset_only : bool
        Run only for the preset (option variants whose code does not depend on the
        vehicle, kept to one vehicle to save time).
    """

    label: str
    args: tuple[str, ...]
    stdout: str = "text"
    files: tuple[str, ...] = ()
    ignore: str | None = None
    preset_only: bool = False


def vehicle_chains() -> list[tuple[Job, ...]]:
    """Jobs run for every vehicle, grouped in chains run in order.

    Returns
    -------
    list of tuple of Job
        The jobs of a chain run one after the other in the same folder (``evaluate``
        reads what ``simulate`` wrote); chains run in parallel, slowest first. Every
        command runs for every vehicle in its plain form; the variants that exercise more
        options (``preset_only``) run for the preset only, to keep the run short.
    """
    v = VEHICLE
    return [
        (Job("report", ("report", "-o", "report", v), files=("report",),
             ignore=r"\bin [0-9.]+ s\b"),),
        (Job("report options", ("report", "--speeds", "40,80,120,160,200,240,280",
                                "--response-speeds", "100,200", "--detail-speed", "140",
                                "--track", "fra-3", "-o", "report-options", v),
             files=("report-options",), ignore=r"\bin [0-9.]+ s\b", preset_only=True),),
        (Job("simulate --duration", ("simulate", "--speed", "160", "--duration", "30",
                                     "--seed", "1", "-o", "sim.csv", v), files=("sim.csv",)),
         Job("evaluate --json", ("evaluate", "sim.csv", "--json"), stdout="json"),
         Job("evaluate", ("evaluate", "sim.csv"), preset_only=True),
         Job("evaluate --column", ("evaluate", "sim.csv", "--column", "az=bogie1_acc_m_s2",
                                   "--json"), stdout="json", preset_only=True)),
        (Job("simulate --length (stdout)", ("simulate", "--speed", "120", "--length", "500",
                                            "--track", "fra-2", "--wavelengths", "2:100",
                                            "--fs", "100", "--seed", "7", v), stdout="csv"),),
        (Job("sweep", ("sweep", "--parameter", "secondary.vertical_stiffness",
                       "--values", "200 kN/m,300 kN/m,400 kN/m", "--speeds", "80:240:80",
                       "-o", "sweep.csv", v), files=("sweep.csv",)),),
        (Job("sweep options", ("sweep", "--parameter", "carbody.first_bending_frequency",
                               "--values", "8 Hz,12", "--speed", "120,200",
                               "--track", "german-high-interference", "--fmin", "0.5",
                               "--fmax", "25", "--rtol", "1e-5", "-o", "sweep-options.csv", v),
             files=("sweep-options.csv",), preset_only=True),),
        (Job("comfort --speed 160 --json", ("comfort", "--speed", "160", "--json", v),
             stdout="json"),),
        (Job("comfort --speed list --json", ("comfort", "--speed", "80,160,250", "--json", v),
             stdout="json", preset_only=True),),
        (Job("comfort --speeds --json", ("comfort", "--speeds", "20:300:40", "--json", v),
             stdout="json"),),
        (Job("comfort options --json", ("comfort", "--speed", "120",
                                        "--track", "german-low-interference", "--fmin", "0.5",
                                        "--fmax", "30", "--rtol", "1e-6", "--json", v),
             stdout="json", preset_only=True),),
        (Job("comfort (table)", ("comfort", "--speed", "160,250", v), preset_only=True),),
        (Job("psd", ("psd", "--speed", "160", "-o", "psd.csv", v), files=("psd.csv",)),),
        (Job("psd options", ("psd", "--speed", "200", "--track", "fra-3", "--fmin", "0.5",
                             "--fmax", "25", "--n", "801", "-o", "psd-options.csv", v),
             files=("psd-options.csv",), preset_only=True),),
        (Job("frf", ("frf", "--speed", "160", "-o", "frf.csv", v), files=("frf.csv",)),),
        (Job("frf options", ("frf", "--speed", "80", "--fmin", "0.5", "--fmax", "30",
                             "--n", "501", "--x", "5", "--x", "13.2", "-o", "frf-options.csv",
                             v), files=("frf-options.csv",)),),
        (Job("modes", ("modes", v)),),
        (Job("modes --json", ("modes", "--json", v), stdout="json"),),
        (Job("vehicle", ("vehicle", v)),),
    ]


def global_chains(record: Path) -> list[tuple[Job, ...]]:
    """Jobs run once per tree, without a vehicle.

    Parameters
    ----------
    record : Path
        Three-axis acceleration record without a time column (see `write_record`).

    Returns
    -------
    list of tuple of Job
        Chains as in `vehicle_chains`.
    """
    columns = ("--column", "az=acc_z", "--column", "ax=acc_x", "--column", "ay=acc_y")
    return [
        (Job("vehicle --template", ("vehicle", "--template", "template.toml"),
             files=("template.toml",)),),
        (Job("evaluate --fs 3 axes --json", ("evaluate", str(record), "--fs", "200",
                                            *columns, "--json"), stdout="json"),),
        (Job("evaluate --fs 3 axes", ("evaluate", str(record), "--fs", "200", *columns)),),
    ]


# ---------------------------------------------------------------------------------------
# Running the trees
# ---------------------------------------------------------------------------------------


@dataclasses.dataclass
class Run:
    """What one command did.

    Parameters
    ----------
    returncode : int or None
        Exit status; None if the command timed out.
    stdout, stderr : str
        Its outputs.
    folder : Path
        The folder it ran in.
    seconds : float
        Its run time.
    """

    returncode: int | None
    stdout: str
    stderr: str
    folder: Path
    seconds: float


def tree_env(tree: Path) -> dict[str, str]:
    """Environment selecting the code of `tree` (``PYTHONPATH=<tree>/src``).

    Parameters
    ----------
    tree : Path
        Source tree.

    Returns
    -------
    dict
        A copy of this process's environment with PYTHONPATH replaced.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = str(tree / "src")
    env.pop("PYTHONSTARTUP", None)
    return env


def railride(tree: Path, args: list[str] | tuple[str, ...], folder: Path) -> Run:
    """Run the railride command line of `tree` in `folder`.

    Parameters
    ----------
    tree : Path
        Source tree.
    args : sequence of str
        Command-line arguments.
    folder : Path
        Working directory (created).

    Returns
    -------
    Run
        Exit status and outputs.
    """
    folder.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    try:
        done = subprocess.run([sys.executable, "-c", RUNNER, *args], cwd=folder,
                              env=tree_env(tree), capture_output=True, text=True,
                              timeout=TIMEOUT_S, check=False)
    except subprocess.TimeoutExpired as exc:
        return Run(None, str(exc.stdout or ""), str(exc.stderr or ""), folder, TIMEOUT_S)
    return Run(done.returncode, done.stdout, done.stderr, folder, time.perf_counter() - start)


def check_tree(tree: Path) -> str | None:
    """Check that ``PYTHONPATH=<tree>/src`` imports railride from `tree`.

    Parameters
    ----------
    tree : Path
        Source tree.

    Returns
    -------
    str or None
        What is wrong, or None.
    """
    if not (tree / "src" / "railride").is_dir():
        return f"{tree}: no src/railride package"
    code = "import railride.cli, os; print(os.path.realpath(railride.__file__))"
    done = subprocess.run([sys.executable, "-c", code], cwd=tempfile.gettempdir(),
                          env=tree_env(tree), capture_output=True, text=True, check=False)
    if done.returncode != 0:
        return f"{tree}: cannot import railride.cli:\n{done.stderr.strip()}"
    where = Path(done.stdout.strip())
    if not where.is_relative_to((tree / "src").resolve()):
        return f"{tree}: PYTHONPATH={tree / 'src'} imports railride from {where}"
    return None


def run_chains(work: list[tuple[Path, Path, tuple[Job, ...], str | None]],
               workers: int) -> dict[tuple[str, str], Run]:
    """Run chains of jobs in parallel.

    Parameters
    ----------
    work : list of (tree, folder, chain, vehicle file or None)
        What to run; the jobs of a chain run in order in its folder.
    workers : int
        Number of chains run at once.

    Returns
    -------
    dict
        ``(folder, job label) -> Run``.
    """

    def run_chain(tree: Path, folder: Path, chain: tuple[Job, ...],
                  vehicle: str | None) -> list[tuple[Job, Run]]:
        runs = []
        for job in chain:
            args = [vehicle if a == VEHICLE else a for a in job.args]
            runs.append((job, railride(tree, args, folder)))
        return runs

    results: dict[tuple[str, str], Run] = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run_chain, *item): item for item in work}
        for future in concurrent.futures.as_completed(futures):
            folder = futures[future][1]
            for job, run in future.result():
                results[(str(folder), job.label)] = run
    return results


# ---------------------------------------------------------------------------------------
# Inputs
# ---------------------------------------------------------------------------------------


def set_toml_values(text: str, changes: dict[tuple[str, str], str]) -> str:
    """Change values in a TOML file's text, keeping its layout and comments.

    Parameters
    ----------
    text : str
        TOML text with one ``key = value`` per line.
    changes : dict
        ``(section, key) -> new TOML value`` or ``-> (new key, new value)``; section ``""``
        is the top level.

    Returns
    -------
    str
        The changed text.

    Raises
    ------
    ValueError
        If a key is not found exactly once.
    """
    section = ""
    done: dict[tuple[str, str], int] = dict.fromkeys(changes, 0)
    entry = re.compile(r'^(\s*)([A-Za-z_][\w-]*)(\s*=\s*)("(?:[^"\\]|\\.)*"|[^\s#]+)(.*)$')
    lines = []
    for line in text.splitlines(keepends=True):
        header = re.match(r"^\s*\[([^\]]+)\]", line)
        match = entry.match(line)
        if header:
            section = header.group(1).strip()
        elif match and (section, match.group(2)) in changes:
            key = (section, match.group(2))
            indent, name, equals, old, rest = match.groups()
            new = changes[key]
            if isinstance(new, tuple):  # another key: its comment would be wrong
                (name, new), equals, rest = new, " = ", ""
            # keep a trailing comment where it was if the new value is not longer
            pad = rest[:len(rest) - len(rest.lstrip())]
            pad = " " * max(1, len(pad) + len(old) - len(new)) if rest.strip() else ""
            line = f"{indent}{name}{equals}{new}{pad}{rest.lstrip()}\n"
            done[key] += 1
        lines.append(line)
    wrong = [f"{s or '<top>'}.{k} ({n} times)" for (s, k), n in done.items() if n != 1]
    if wrong:
        raise ValueError("keys not found exactly once in the template: " + ", ".join(wrong))
    return "".join(lines)


def preset_carbody(old_tree: Path, folder: Path) -> dict[str, str]:
    """Exact EI and µI of the preset's carbody, from the OLD tree's ``railride.vehicle``.

    The one use of the library's Python API (the template gives the bending frequency and
    damping ratio, from which EI and µI are derived): run on the OLD tree only.

    Parameters
    ----------
    old_tree : Path
        Reference source tree.
    folder : Path
        Working directory.

    Returns
    -------
    dict
        ``bending_stiffness`` and ``bending_damping`` as exact decimal strings.

    Raises
    ------
    RuntimeError
        If they cannot be read.
    """
    names = ("bending_stiffness", "bending_damping")
    code = ("from railride.vehicle import preset; c = preset().carbody; "
            f"print(*(repr(float(getattr(c, n))) for n in {names!r}))")
    done = subprocess.run([sys.executable, "-c", code], cwd=folder, env=tree_env(old_tree),
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"cannot read the preset's EI and µI:\n{done.stderr}")
    return dict(zip(names, done.stdout.split(), strict=True))


def write_vehicles(old_tree: Path, folder: Path) -> dict[str, Path]:
    """Write the preset and its variants as vehicle files.

    Parameters
    ----------
    old_tree : Path
        Tree whose ``railride vehicle --template`` gives the preset's text.
    folder : Path
        Where to write ``<name>.toml``.

    Returns
    -------
    dict
        Vehicle name -> file.

    Raises
    ------
    RuntimeError
        If the template cannot be written.
    """
    template = folder / "template.toml"
    run = railride(old_tree, ["vehicle", "--template", str(template)], folder)
    if run.returncode != 0 or not template.is_file():
        raise RuntimeError(f"railride vehicle --template failed:\n{run.stderr}")
    text = template.read_text(encoding="utf-8")
    carbody = preset_carbody(old_tree, folder)
    files = {}
    for name, changes in VARIANTS.items():
        filled = {k: (v[0], v[1].format(**carbody)) if isinstance(v, tuple) else v
                  for k, v in changes.items()}
        files[name] = folder / f"{name}.toml"
        files[name].write_text(set_toml_values(text, filled), encoding="utf-8")
    return files


def write_record(path: Path, fs: float = 200.0, duration: float = 60.0) -> Path:
    """Write a reproducible three-axis acceleration record without a time column.

    Parameters
    ----------
    path : Path
        CSV file to write, columns ``acc_x, acc_y, acc_z`` [m/s^2].
    fs : float
        Sampling rate [Hz].
    duration : float
        Length [s].

    Returns
    -------
    Path
        `path`.
    """
    rng = np.random.default_rng(12299)
    t = np.arange(round(fs * duration)) / fs
    data = {
        "acc_x": 0.05 * np.sin(2 * np.pi * 0.7 * t) + 0.02 * rng.standard_normal(t.size),
        "acc_y": 0.08 * np.sin(2 * np.pi * 1.3 * t) + 0.03 * rng.standard_normal(t.size),
        "acc_z": 0.10 * np.sin(2 * np.pi * 1.1 * t) + 0.05 * rng.standard_normal(t.size),
    }
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(data)
        writer.writerows(zip(*(np.char.mod("%.17g", col) for col in data.values()),
                             strict=True))
    return path


# ---------------------------------------------------------------------------------------
# Comparing
# ---------------------------------------------------------------------------------------


@dataclasses.dataclass
class Outcome:
    """Result of comparing the outputs of one job.

    Attributes
    ----------
    rtol : float
        Relative tolerance of the numbers.
    problems : list of str
        Differences that fail the comparison (missing columns, exit status, ...).
    added : list of str
        Columns, keys, lines or files only in the NEW output (allowed).
    n_numbers : int
        Numbers compared.
    n_bad : int
        Numbers that differ by more than the tolerance.
    max_rel : float
        Largest relative difference ``|a - b| / max(|a|, |b|)``.
    worst : str
        Where the largest difference beyond the tolerance is (or the largest difference if
        all are within it), with both values.
    seconds : tuple of float
        Run times with the OLD and NEW trees.
    """

    rtol: float = RTOL
    problems: list[str] = dataclasses.field(default_factory=list)
    added: list[str] = dataclasses.field(default_factory=list)
    n_numbers: int = 0
    n_bad: int = 0
    max_rel: float = 0.0
    worst: str = ""
    _worst_key: tuple[bool, float] = dataclasses.field(default=(False, 0.0), repr=False)
    seconds: tuple[float, float] = (0.0, 0.0)

    @property
    def ok(self) -> bool:
        """True if nothing differs beyond the tolerance and nothing is missing."""
        return not self.problems and self.n_bad == 0

    def number(self, old: float, new: float, where: str) -> None:
        """Compare two numbers.

        Parameters
        ----------
        old, new : float
            The values of the OLD and NEW outputs.
        where : str
            Their location, for the report.
        """
        self.n_numbers += 1
        if old == new or (math.isnan(old) and math.isnan(new)):
            return
        scale = max(abs(old), abs(new))
        diff = abs(old - new)
        rel = math.inf if math.isnan(diff) or math.isinf(scale) else diff / scale
        bad = not diff <= self.rtol * scale + ATOL
        self.n_bad += bad
        self.max_rel = max(self.max_rel, rel)
        if (bad, rel) > self._worst_key or not self.worst:
            self._worst_key = (bad, rel)
            self.worst = f"{where}: old {old!r} new {new!r}"

    def problem(self, message: str, limit: int = 20, unique: bool = False) -> None:
        """Record a failing difference (at most `limit` of them).

        Parameters
        ----------
        message : str
            What differs.
        limit : int
            Number of messages kept.
        unique : bool
            Skip the message if it is recorded already.
        """
        if unique and message in self.problems:
            return
        if len(self.problems) < limit:
            self.problems.append(message)
        elif len(self.problems) == limit:
            self.problems.append("... (more differences)")


def as_number(text: str) -> float | None:
    """Parse a CSV cell as a number.

    Parameters
    ----------
    text : str
        The cell.

    Returns
    -------
    float or None
        The number, or None if the cell is not one.
    """
    text = text.strip()
    if not re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|[-+]?(nan|inf|infinity)", text,
                        re.IGNORECASE):
        return None
    return float(text)


def read_csv(text: str) -> tuple[list[str], list[list[str]]]:
    """Split CSV text into a header with unique names and rows.

    Parameters
    ----------
    text : str
        CSV text, header first.

    Returns
    -------
    header : list of str
        Column names; a repeated name gets a suffix ``#2``, ``#3``, ...
    rows : list of list of str
        The other lines.
    """
    rows = [row for row in csv.reader(io.StringIO(text)) if row]
    if not rows:
        return [], []
    header, seen = [], {}
    for name in rows[0]:
        seen[name] = seen.get(name, 0) + 1
        header.append(name if seen[name] == 1 else f"{name}#{seen[name]}")
    return header, rows[1:]


def compare_csv(old_text: str, new_text: str, name: str, out: Outcome) -> None:
    """Compare two CSV tables cell by cell, matching columns by name.

    Parameters
    ----------
    old_text, new_text : str
        The OLD and NEW tables.
    name : str
        Name of the table, for the report.
    out : Outcome
        Where differences are recorded.
    """
    old_header, old_rows = read_csv(old_text)
    new_header, new_rows = read_csv(new_text)
    missing = [c for c in old_header if c not in new_header]
    if missing:
        out.problem(f"{name}: missing columns {missing}")
    added = [c for c in new_header if c not in old_header]
    if added:
        out.added.append(f"{name}: columns {added}")
    if len(old_rows) != len(new_rows):
        out.problem(f"{name}: {len(old_rows)} rows in old, {len(new_rows)} in new")
    index = {c: i for i, c in enumerate(new_header)}
    for r, (old_row, new_row) in enumerate(zip(old_rows, new_rows, strict=False), start=2):
        if len(old_row) != len(old_header) or len(new_row) != len(new_header):
            out.problem(f"{name} line {r}: wrong number of cells")
            continue
        for c, old_cell in zip(old_header, old_row, strict=True):
            if c not in index:
                continue
            new_cell = new_row[index[c]]
            a, b = as_number(old_cell), as_number(new_cell)
            if a is not None and b is not None:
                out.number(a, b, f"{name} line {r} [{c}]")
            elif old_cell.strip() != new_cell.strip():
                out.problem(f"{name} line {r} [{c}]: {old_cell!r} -> {new_cell!r}")


def compare_json(old: object, new: object, where: str, out: Outcome) -> None:
    """Compare two JSON values recursively.

    Parameters
    ----------
    old, new : object
        Decoded JSON of the OLD and NEW outputs.
    where : str
        Path of the values, e.g. ``results[0].points.centre``.
    out : Outcome
        Where differences are recorded.
    """
    is_num = [isinstance(x, int | float) and not isinstance(x, bool) for x in (old, new)]
    if all(is_num):
        out.number(float(old), float(new), where or "<top>")
    elif isinstance(old, dict) and isinstance(new, dict):
        # one message for the same keys in every item of a list: results[*].points
        general = re.sub(r"\[\d+\]", "[*]", where) or "<top>"
        missing = [k for k in old if k not in new]
        if missing:
            out.problem(f"{general}: missing keys {missing}", unique=True)
        added = f"{general}: keys {[k for k in new if k not in old]}"
        if len(new) > len(old) - len(missing) and added not in out.added:
            out.added.append(added)
        for key in old:
            if key in new:
                compare_json(old[key], new[key], f"{where}.{key}" if where else key, out)
    elif isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            out.problem(f"{where}: {len(old)} items in old, {len(new)} in new")
        for i, (a, b) in enumerate(zip(old, new, strict=False)):
            compare_json(a, b, f"{where}[{i}]", out)
    elif type(old) is not type(new) or old != new:
        out.problem(f"{where or '<top>'}: {old!r} -> {new!r}")


NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
"""A number in text, not part of a name such as ``mm2`` or ``aXP95``."""


def compare_text(old_text: str, new_text: str, name: str, out: Outcome,
                 ignore: str | None = None) -> None:
    """Compare two texts line by line through the numbers in each line.

    Lines are matched by their wording with the numbers taken out and blanks collapsed;
    the numbers of matched lines are compared one by one. An OLD line whose wording is
    not found in the NEW text is a difference; NEW lines are allowed.

    Parameters
    ----------
    old_text, new_text : str
        The OLD and NEW texts.
    name : str
        Name of the text, for the report.
    out : Outcome
        Where differences are recorded.
    ignore : str or None
        Regular expression of text removed from both before comparing.
    """

    def parse(text: str) -> tuple[list[str], list[list[float]], list[str]]:
        if ignore:
            text = re.sub(ignore, "", text)
        lines = [line.rstrip() for line in text.splitlines() if line.strip()]
        words = [" ".join(NUMBER.sub("#", line).split()) for line in lines]
        numbers = [[float(x) for x in NUMBER.findall(line)] for line in lines]
        return words, numbers, lines

    old_words, old_numbers, old_lines = parse(old_text)
    new_words, new_numbers, new_lines = parse(new_text)
    matcher = difflib.SequenceMatcher(None, old_words, new_words, autojunk=False)
    for tag, i1, i2, j1, j2 in matcher.get_opcodes():
        if tag == "equal":
            for i, j in zip(range(i1, i2), range(j1, j2), strict=True):
                for k, (a, b) in enumerate(zip(old_numbers[i], new_numbers[j], strict=True)):
                    out.number(a, b, f"{name} line {i + 1} number {k + 1}")
            continue
        for i in range(i1, i2):
            out.problem(f"{name} line {i + 1} not in new: {old_lines[i].strip()!r}")
        if j2 > j1:
            out.added.append(f"{name}: {j2 - j1} lines, e.g. {new_lines[j1].strip()!r}")


def compare_file(old: Path, new: Path, name: str, out: Outcome) -> None:
    """Compare one output file (CSV cell by cell, TOML and text through their numbers).

    Parameters
    ----------
    old, new : Path
        The OLD and NEW files.
    name : str
        Name of the file, for the report.
    out : Outcome
        Where differences are recorded.
    """
    if not old.is_file():
        out.problem(f"{name}: not written by the old tree")
        return
    if not new.is_file():
        out.problem(f"{name}: not written by the new tree")
        return
    if old.suffix == ".csv":
        compare_csv(old.read_text(encoding="utf-8"), new.read_text(encoding="utf-8"), name, out)
    elif old.suffix in (".toml", ".txt"):
        compare_text(old.read_text(encoding="utf-8"), new.read_text(encoding="utf-8"), name,
                     out)


def compare_outputs(old: Path, new: Path, name: str, out: Outcome) -> None:
    """Compare an output file, or every file of an output folder.

    Parameters
    ----------
    old, new : Path
        The OLD and NEW outputs.
    name : str
        Name of the output, for the report.
    out : Outcome
        Where differences are recorded. Only CSV, TOML and text files are compared by
        content; any other file of the OLD folder must exist in the NEW one.
    """
    if not old.is_dir():
        compare_file(old, new, name, out)
        return
    old_files = sorted(p.relative_to(old) for p in old.rglob("*") if p.is_file())
    new_files = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
    added = sorted(str(p) for p in new_files - set(old_files))
    if added:
        out.added.append(f"{name}: files {added}")
    for rel in old_files:
        if rel not in new_files:
            out.problem(f"{name}/{rel}: not written by the new tree")
        else:
            compare_file(old / rel, new / rel, f"{name}/{rel}", out)


def compare_job(job: Job, old: Run, new: Run, rtol: float) -> Outcome:
    """Compare the exit status, standard output and files of one job.

    Parameters
    ----------
    job : Job
        What ran.
    old, new : Run
        How it ran with the OLD and NEW trees.
    rtol : float
        Relative tolerance of the numbers.

    Returns
    -------
    Outcome
        The differences.
    """
    out = Outcome(rtol=rtol, seconds=(old.seconds, new.seconds))
    if old.returncode != 0:
        out.problem(f"old tree failed (exit {old.returncode}): {old.stderr.strip()[-300:]}")
        return out
    if new.returncode != old.returncode:
        out.problem(f"exit status {old.returncode} -> {new.returncode}: "
                    f"{new.stderr.strip()[-300:]}")
        return out
    if job.stdout == "json":
        try:
            compare_json(json.loads(old.stdout), json.loads(new.stdout), "", out)
        except json.JSONDecodeError as exc:
            out.problem(f"stdout is not JSON: {exc}")
    elif job.stdout == "csv":
        compare_csv(old.stdout, new.stdout, "stdout", out)
    else:
        compare_text(old.stdout, new.stdout, "stdout", out, job.ignore)
    for name in job.files:
        compare_outputs(old.folder / name, new.folder / name, name, out)
    if out.n_numbers == 0:
        out.problem("no numbers compared")
    return out


# ---------------------------------------------------------------------------------------
# Coverage of the command line
# ---------------------------------------------------------------------------------------


def help_options(tree: Path, folder: Path, workers: int) -> dict[str, set[str]]:
    """Commands of a tree's command line and their long options, from ``--help``.

    Parameters
    ----------
    tree : Path
        Source tree.
    folder : Path
        Working directory.
    workers : int
        Number of help texts read at once.

    Returns
    -------
    dict
        Command -> its options (``--speed``, ...), without ``--help``.
    """
    top = railride(tree, ["--help"], folder).stdout
    listing = top.split("Commands:", 1)[1] if "Commands:" in top else ""
    commands = re.findall(r"^\s{2}(\S+)", listing, re.MULTILINE)
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        texts = pool.map(lambda c: railride(tree, [c, "--help"], folder).stdout, commands)
        return {c: set(re.findall(r"(?<![\w-])--[a-z][\w-]*", t)) - {"--help"}
                for c, t in zip(commands, texts, strict=True)}


def uncovered(options: dict[str, set[str]], jobs: list[Job]) -> list[str]:
    """Commands and options of the OLD command line that no job uses.

    Parameters
    ----------
    options : dict
        Command -> options, from `help_options`.
    jobs : list of Job
        Every job.

    Returns
    -------
    list of str
        ``command`` or ``command --option`` not exercised. ``--force`` is left out on
        purpose: every command writes into a new folder.
    """
    used: dict[str, set[str]] = {}
    for job in jobs:
        used.setdefault(job.args[0], {"--force"}).update(
            "--output" if a == "-o" else a for a in job.args if a.startswith("-"))
    missing = []
    for command, opts in options.items():
        if command not in used:
            missing.append(command)
        else:
            missing += [f"{command} {o}" for o in sorted(opts - used[command])]
    return missing


# ---------------------------------------------------------------------------------------
# Main
# ---------------------------------------------------------------------------------------


def format_table(rows: list[list[str]]) -> str:
    """Format rows as a plain text table, the first row being the header.

    Parameters
    ----------
    rows : list of list of str
        Cells.

    Returns
    -------
    str
        The table.
    """
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip()
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def print_summary(outcomes: list[tuple[Job, str, Outcome]], vehicles: list[str],
                  missing: list[str]) -> None:
    """Print the summary table, the commands run and the details of every difference.

    Parameters
    ----------
    outcomes : list of (Job, vehicle, Outcome)
        The comparisons, in the order shown.
    vehicles : list of str
        Names of the vehicles.
    missing : list of str
        Commands and options of the OLD command line that no job uses.
    """
    table = [["command", "vehicle", "status", "max rel diff", "numbers", "old/new [s]",
              "details"]]
    failures, notes, legend = [], [], {}
    for job, name, out in outcomes:
        legend[job.label] = " ".join("VEHICLE" if a == VEHICLE else a for a in job.args)
        legend[job.label] += f"   [{PRESET} only]" if job.preset_only else ""
        details = [f"{out.n_bad} numbers differ > rtol"] if out.n_bad else []
        details += out.problems[:1]
        details += ["added: " + "; ".join(out.added)] if out.added else []
        table.append([job.label, name, "OK" if out.ok else "FAIL", f"{out.max_rel:.3g}",
                      str(out.n_numbers), "{:.1f}/{:.1f}".format(*out.seconds),
                      "; ".join(details)[:90]])
        if not out.ok:
            lines = [f"{job.label} [{name}]: railride {legend[job.label]}"]
            if out.n_bad:
                lines.append(f"  {out.n_bad} of {out.n_numbers} numbers differ by more than "
                             f"rtol={out.rtol:g}; largest: {out.worst}")
            failures.append("\n".join(lines + [f"  {p}" for p in out.problems]))
        notes += [f"{job.label} [{name}]: {a}" for a in out.added]

    print(format_table(table))
    print(f"\ncommands (VEHICLE is each of {', '.join(vehicles)}):")
    for label, line in legend.items():
        print(f"  {label:28s} railride {line}")
    if missing:
        print("\nold command line not exercised: " + ", ".join(missing))
    if notes:
        print("\nadded in new (allowed):\n  " + "\n  ".join(notes))
    if failures:
        print("\ndifferences:\n" + "\n".join(failures))


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """Read the command line of this script.

    Parameters
    ----------
    argv : list of str or None
        Arguments; None for ``sys.argv[1:]``.

    Returns
    -------
    argparse.Namespace
        ``old``, ``new``, ``workdir``, ``rtol``, ``jobs``.
    """
    parser = argparse.ArgumentParser(
        description="Check that every railride command gives the same numbers with two "
                    "source trees (each with the package in <tree>/src).")
    parser.add_argument("old", type=Path, help="reference source tree, e.g. /work/baseline")
    parser.add_argument("new", type=Path, help="source tree to check, e.g. /work/main")
    parser.add_argument("--workdir", type=Path,
                        help="empty or new folder for inputs and outputs, kept afterwards "
                             "(default: a temporary folder, kept only if something differs)")
    parser.add_argument("--rtol", type=float, default=RTOL,
                        help=f"relative tolerance of every number (default {RTOL:g})")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="commands run at once (default: number of CPUs)")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    """Run the comparison and print the summary.

    Parameters
    ----------
    argv : list of str or None
        Arguments; None for ``sys.argv[1:]``.

    Returns
    -------
    int
        0 if everything matches, 1 if something differs, 2 if the comparison could not
        be set up.
    """
    args = parse_args(argv)
    start = time.perf_counter()
    trees = {"old": args.old.resolve(), "new": args.new.resolve()}
    for tree in trees.values():
        error = check_tree(tree)
        if error:
            print(f"error: {error}", file=sys.stderr)
            return 2
    if args.workdir:
        workdir = args.workdir.resolve()
        if workdir.exists() and any(workdir.iterdir()):
            print(f"error: --workdir {workdir} is not empty", file=sys.stderr)
            return 2
        workdir.mkdir(parents=True, exist_ok=True)
    else:
        workdir = Path(tempfile.mkdtemp(prefix="railride-compare-"))
    inputs = workdir / "inputs"
    inputs.mkdir()
    try:
        vehicles = write_vehicles(trees["old"], inputs)
    except (RuntimeError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    record = write_record(inputs / "acceleration_xyz_no_time.csv")

    # every (vehicle label, chain, vehicle file); report chains first, they are slowest
    plan = [(GLOBAL, chain, None) for chain in global_chains(record)]
    for chain in vehicle_chains():
        for name, path in vehicles.items():
            jobs = tuple(job for job in chain if name == PRESET or not job.preset_only)
            if jobs:
                plan.append((name, jobs, str(path)))
    plan.sort(key=lambda item: not item[1][0].label.startswith("report"))
    work = [(trees[side], workdir / side / name, chain, vehicle)
            for name, chain, vehicle in plan for side in trees]
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        coverage = pool.submit(help_options, trees["old"], workdir / "help", args.jobs)
        runs = run_chains(work, args.jobs)
        options = coverage.result()

    # one comparison per (job, vehicle), in the order of the job list and of VARIANTS
    order = {label: i for i, label in enumerate(
        job.label for chain in [*global_chains(record), *vehicle_chains()] for job in chain)}
    rank = {name: i for i, name in enumerate([GLOBAL, *vehicles])}
    pairs = sorted(((job, name) for name, chain, _ in plan for job in chain),
                   key=lambda pair: (order[pair[0].label], rank[pair[1]]))
    outcomes = [(job, name, compare_job(job, *(runs[(str(workdir / side / name), job.label)]
                                                for side in trees), args.rtol))
                for job, name in pairs]
    print(f"railride: {trees['old']} (old) vs {trees['new']} (new), rtol {args.rtol:g}\n")
    print_summary(outcomes, list(vehicles), uncovered(options, [job for job, _ in pairs]))

    failed = any(not out.ok for _, _, out in outcomes)
    n_ok = sum(out.ok for _, _, out in outcomes)
    print(f"\n{n_ok} of {len(outcomes)} comparisons OK in {time.perf_counter() - start:.0f} s; "
          f"outputs in {workdir}" + ("" if failed or args.workdir else " (removed)"))
    if not (failed or args.workdir):
        shutil.rmtree(workdir, ignore_errors=True)
    print("RESULT: " + ("DIFFERENCES FOUND" if failed else "all numbers match"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
