"""The issue 11 table, measured on two source trees in one run (before and after).

Run:  python benchmarks/before_after.py OLD_TREE NEW_TREE [--repeat 3] [--json OUT.json]

Each row runs the same command or library call in a fresh Python process for each tree
(``PYTHONPATH=TREE/src``), interleaving the trees and keeping the fastest of ``--repeat``
runs, so that both sides see the same machine state. Columns: wall time of the whole
process (start-up, imports, computation and output included) [s], the time of the library
call alone where the row is one [s], and the peak resident memory of the process [MiB]
(``ru_maxrss`` from ``os.wait4``). The ratio is old / new.

The rows are the "what it must deliver" figures of issue 11: the comfort map over 1001
speeds (by measure group and for the command), EN 12299 memory over 100/300/1001 speeds,
start-up, ``modes``/``frf``, a 100 × 100 sweep, a 1200 s simulation written as CSV and the
evaluation of a 30 min, 200 Hz record; then the same simulation to Parquet, and ``modes``
and ``simulate`` of the general vehicle of tests/report/data (10 imported FE modes, unit
strings). Rows marked "new only" are too costly on an old tree of 0.1 (10 000 speeds:
≈ 10 GB there; the 100 × 100 sweep: ≈ 220 s there) and are run on the new tree only,
unless ``--both`` (for an old tree as fast as the new).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

GENERAL_VEHICLE = Path(__file__).resolve().parents[1] / "tests" / "report" / "data" / "general.toml"
"""A general vehicle: 10 modes imported from an FE table, equipment, unit strings."""

LIB = """
import sys, time, numpy as np
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
v = preset()
speeds = np.linspace({lo}, {hi}, {n}) / 3.6
t0 = time.perf_counter()
ride_comfort(v, speeds, measures={measures!r})
sys.stderr.write("LIBTIME %.6f\\n" % (time.perf_counter() - t0))
"""


def run(tree: Path, argv: list[str], cwd: Path) -> tuple[float, float | None, float, int]:
    """Run ``argv`` with ``tree``'s source first on the path: (wall s, lib s, peak MiB, rc)."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), MPLBACKEND="Agg")
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    lib = None
    for line in err.splitlines():
        if line.startswith("LIBTIME "):
            lib = float(line.split()[1])
    return wall, lib, usage.ru_maxrss / 1024.0, proc.returncode


def machine() -> str:
    """CPU model, core count, memory and Python version of this machine."""
    cpu = platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
        mem = Path("/proc/meminfo").read_text().split()[1]
        memory = f"{int(mem) / 2**20:.0f} GiB"
    except OSError:
        memory = "? GiB"
    return (f"{cpu}, {os.cpu_count()} cores, {memory}, Python {platform.python_version()}, "
            f"{platform.system()} {platform.release()}")


def main() -> None:
    """Measure every row on both trees and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--only", default="", help="comma-separated row keys to run")
    ap.add_argument("--both", action="store_true",
                    help="run the rows marked new only on the old tree as well")
    args = ap.parse_args()
    py = sys.executable
    work = Path(tempfile.mkdtemp(prefix="rr-before-after-"))
    rr = [py, "-m", "railride"]
    # inputs shared by both trees (written by the new tree once)
    rec = work / "rec30min.csv"
    subprocess.run([*rr, "simulate", "--speed", "160", "--duration", "1800", "--fs", "200",
                    "--seed", "3", "-o", str(rec)], check=True, cwd=work,
                   env=dict(os.environ, PYTHONPATH=str(args.new / "src")),
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    values = "; ".join(f"{200 + 2 * i} kN/m" for i in range(100))
    speeds100 = "20:317:3"

    def out(name: str) -> str:
        return str(work / name)

    rows: list[tuple[str, str, list[str], bool]] = [
        ("lib_rms", "ride_comfort, 1001 speeds, a_rms + N_MV eq 72",
         [py, "-c", LIB.format(lo=20, hi=350, n=1001, measures=("a_rms", "n_mv"))], False),
        ("lib_wz_iso", "the same with Wz and ISO 2631 a_w",
         [py, "-c", LIB.format(lo=20, hi=350, n=1001,
                               measures=("a_rms", "n_mv", "wz", "a_w_iso2631"))], False),
        ("lib_p95_100", "EN 12299 estimate only, 100 speeds",
         [py, "-c", LIB.format(lo=20, hi=350, n=100, measures=("n_mv_en12299",))], False),
        ("lib_p95_300", "EN 12299 estimate only, 300 speeds",
         [py, "-c", LIB.format(lo=20, hi=350, n=300, measures=("n_mv_en12299",))], False),
        ("lib_p95_1001", "EN 12299 estimate only, 1001 speeds",
         [py, "-c", LIB.format(lo=20, hi=350, n=1001, measures=("n_mv_en12299",))], False),
        ("comfort_1001", "railride comfort --speed 20:350:0.33 --json (every measure)",
         [*rr, "comfort", "--speed", "20:350:0.33", "--json"], False),
        ("comfort_10000", "railride comfort, 10 000 speeds, --json (new only)",
         [*rr, "comfort", "--speed", "20:349.97:0.033", "--json"], True),
        ("version", "railride --version", [*rr, "--version"], False),
        ("help", "railride --help", [*rr, "--help"], False),
        ("argerror", "railride frob (argument error, exit 2)", [*rr, "frob"], False),
        ("modes", "railride modes", [*rr, "modes"], False),
        ("frf", "railride frf --speed 160 -o frf.csv",
         [*rr, "frf", "--speed", "160", "-o", out("frf.csv"), "--force"], False),
        ("sweep", "railride sweep, 100 values x 100 speeds, every measure",
         [*rr, "sweep", "--parameter", "secondary.vertical_stiffness", "--values", values,
          "--speed", speeds100, "-o", "-"], True),
        ("simulate", "railride simulate --duration 1200 --fs 200 -o run.csv",
         [*rr, "simulate", "--speed", "160", "--duration", "1200", "--fs", "200",
          "--seed", "1", "-o", out("run.csv"), "--force"], False),
        ("evaluate", "railride evaluate of a 30 min, 200 Hz record",
         [*rr, "evaluate", str(rec)], False),
        ("simulate_parquet", "railride simulate, the same run -o run.parquet",
         [*rr, "simulate", "--speed", "160", "--duration", "1200", "--fs", "200",
          "--seed", "1", "-o", out("run.parquet"), "--force"], False),
        ("modes_general", "railride modes, general vehicle (10 imported modes, unit strings)",
         [*rr, "modes", str(GENERAL_VEHICLE)], False),
        ("simulate_general", "railride simulate, general vehicle, 1200 s at 200 Hz -o run.csv",
         [*rr, "simulate", str(GENERAL_VEHICLE), "--speed", "160", "--duration", "1200",
          "--fs", "200", "--seed", "1", "-o", out("run_general.csv"), "--force"], False),
    ]
    if args.both:  # the new-only rows on the old tree too (an old tree as fast as the new)
        rows = [(key, label.replace(" (new only)", ""), argv, False)
                for key, label, argv, _ in rows]
    only = {k for k in args.only.split(",") if k}
    results = []
    print(f"# {machine()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print("| what | old wall s | new wall s | old/new | old lib s | new lib s | "
          "old MiB | new MiB |")
    print("|---|---|---|---|---|---|---|---|")
    for key, label, argv, new_only in rows:
        if only and key not in only:
            continue
        best: dict[str, tuple[float, float | None, float, int]] = {}
        trees = {"new": args.new} if new_only else {"old": args.old, "new": args.new}
        for _ in range(args.repeat):
            for side, tree in trees.items():
                r = run(tree, argv, work)
                if side not in best or r[0] < best[side][0]:
                    best[side] = r
        o = best.get("old")
        n = best["new"]

        def fmt(x: float | None, spec: str = ".3f") -> str:
            return "—" if x is None else format(x, spec)

        ratio = f"{o[0] / n[0]:.1f}" if o else "—"
        print(f"| {label} | {fmt(o[0] if o else None)} | {fmt(n[0])} | {ratio} | "
              f"{fmt(o[1] if o else None)} | {fmt(n[1])} | "
              f"{fmt(o[2] if o else None, '.0f')} | {fmt(n[2], '.0f')} |", flush=True)
        if (o and o[3] not in (0, 2)) or n[3] not in (0, 2):
            print(f"  (exit status old {o[3] if o else '-'}, new {n[3]})")
        results.append({"key": key, "what": label, "old": o, "new": n})
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
