"""Benchmark of railride simulate: end to end, and against straightforward implementations.

Run:  PYTHONPATH=src /work/venv/bin/python benchmarks/bench_simulate.py [--json] [--help]

0. End to end (issue 11 item 5): ``python -m railride simulate --speed 200 --duration 1200
   --fs 200 -o run.csv`` in a subprocess (start-up, imports, profile synthesis, simulation,
   writing the file), wall and CPU time, best of --repeat; the same with ``-o run.parquet``;
   the same for a "hidden" vehicle (the template with its masses and stiffnesses changed)
   and the general vehicle of tests/report/data/general.toml (10 imported modes, equipment,
   series dampers: unit strings and mode tables, so pint and scipy.interpolate are
   imported). The reference, measured in the same run: the same simulation through the
   library written by ``numpy.savetxt(fmt="%.12g")``, as railride wrote it up to 0.2 (a
   subprocess too). Prints the real-time factor (target >= 2000, i.e. <= 0.6 s). Also
   ``simulate --profile`` over a 20 km measured profile file (0.5 m spacing), against the
   library run over the same file written by numpy.savetxt.
1. railride.timedomain.simulate on the preset coach at 200 km/h, fs = 200 Hz, a 300 s
   record over a synthetic ORE B176 "high quality" profile (railride.track.profile),
   including the track evaluation and the default run-in.
2. A Python-loop time stepper with the same exact cubic-Hermite-input discretisation but
   built from the full 8x8 matrix exponential of each system (no diagonalisation, no
   modal recursion), on the same input samples: checks the fast path over the whole 300 s.
3. scipy.integrate.solve_ivp (DOP853, rtol 1e-10) on the second-order equations with the
   profile evaluated continuously inside the right-hand side, over a shorter window
   (--ivp-seconds), both started from the static equilibrium at t = 0: measures the
   discretisation error itself.
4. Writing the CSV of a --csv-seconds record (default 1200 s) to memory with
   numpy.savetxt (fmt "%.12g"), railride.io.files.write_table (its byte-identical block
   formatter, every other command's writer) and write_record_table (the record's 13-digit
   numpy formatter, ``simulate``'s writer).

With --json the narrative goes to standard error and standard output gets a list of
{"figure", "seconds", "reference", "reference_seconds", "ratio", "target"} rows (ratio =
reference_seconds / seconds: how many times faster than the straightforward path).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from railride.frequency.geometric_filter import (
    ANTISYMMETRIC_MODE_SIGNS,
    SYMMETRIC_MODE_SIGNS,
    axle_positions,
)
from railride.io.files import write_record_table, write_table
from railride.model.assembly import assemble_model
from railride.model.vehicle import preset, preset_text
from railride.timedomain.integrator import state_space
from railride.timedomain.random_track import simulate_on_track
from railride.timedomain.simulate import default_run_in, simulate

ROOT = Path(__file__).resolve().parents[1]
GENERAL_VEHICLE = ROOT / "tests" / "report" / "data" / "general.toml"
ROWS: list[dict[str, object]] = []
say = print


def row(figure: str, seconds: float, reference: str, reference_seconds: float,
        target: str) -> None:
    """Record one figure of the --json output."""
    ROWS.append({"figure": figure, "seconds": round(seconds, 4), "reference": reference,
                 "reference_seconds": round(reference_seconds, 4),
                 "ratio": round(reference_seconds / seconds, 2), "target": target})


def timed_subprocess(argv: list[str], repeat: int, cwd: str) -> tuple[float, float]:
    """Best wall and CPU (user + sys of the child) time of ``argv`` over ``repeat`` runs [s]."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    walls, cpus = [], []
    for _ in range(repeat):
        for name in os.listdir(cwd):
            if name.startswith("run."):
                os.unlink(os.path.join(cwd, name))
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, cwd=cwd, env=env, check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return min(walls), min(cpus)


SAVETXT_PATH = """
import sys
import numpy as np
from railride.model.vehicle import vehicle_or_preset
from railride.timedomain.random_track import simulate_on_track
vehicle = vehicle_or_preset(sys.argv[1] or None)
result = simulate_on_track(vehicle, "ore-b176-high", 200 / 3.6, duration_s=1200.0, fs_hz=200.0,
                           seed=int(sys.argv[2]))
table = result.to_table()
with open("run.csv", "w") as handle:
    handle.write(",".join(table) + "\\n")
    np.savetxt(handle, np.column_stack(list(table.values())), fmt="%.12g", delimiter=",")
"""
"""The straightforward path: the library's simulation written by numpy.savetxt."""


PROFILE_SAVETXT_PATH = """
import numpy as np
from railride.model.vehicle import preset
from railride.timedomain.measured_track import simulate_on_profile
from railride.track.measured import read_profile_csv
result = simulate_on_profile(preset(), read_profile_csv("measured.csv"), 200 / 3.6, fs_hz=200.0)
table = result.to_table()
with open("run.csv", "w") as handle:
    handle.write(",".join(table) + "\\n")
    np.savetxt(handle, np.column_stack(list(table.values())), fmt="%.12g", delimiter=",")
"""
"""The straightforward path for ``simulate --profile``: the library run, numpy.savetxt."""

MEASURED_LENGTH_M = 20000.0
"""Length of the measured profile of ``simulate --profile`` (0.5 m spacing) [m]."""


def measured_profile(folder: str, seed: int) -> str:
    """A 20 km "measured" profile file (a synthetic ORE B176 profile, 0.5 m spacing)."""
    profile = make_profile(MEASURED_LENGTH_M, seed)
    distance = np.arange(0.0, MEASURED_LENGTH_M, 0.5)  # lambda >= 1 m: 56 Hz at 200 km/h
    path = os.path.join(folder, "measured.csv")
    with open(path, "w", encoding="utf-8") as handle:
        handle.write("distance_m,longitudinal_level_m\n")
        np.savetxt(handle, np.column_stack([distance, profile.elevation(distance)]),
                   fmt=("%.2f", "%.6e"), delimiter=",")
    return path


def hidden_vehicle(folder: str) -> str:
    """The template with masses, stiffnesses and dampings scaled by 1.17: a "hidden" vehicle."""
    lines = []
    for line in preset_text().splitlines():
        match = re.match(r"^(\w+) = ([0-9.eE+-]+)(.*)$", line)
        if match and match.group(1) in ("mass", "vertical_stiffness", "vertical_damping",
                                        "bending_stiffness"):
            line = f"{match.group(1)} = {float(match.group(2)) * 1.17!r}{match.group(3)}"
        lines.append(line)
    path = os.path.join(folder, "hidden.toml")
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def bench_end_to_end(args: argparse.Namespace) -> None:
    """Section 0: the whole command in a subprocess, against the savetxt path."""
    duration = 1200.0
    with tempfile.TemporaryDirectory() as folder:
        vehicles = [("preset", ""), ("hidden vehicle", hidden_vehicle(folder))]
        if GENERAL_VEHICLE.exists():
            vehicles.append(("general vehicle (10 imported modes)", str(GENERAL_VEHICLE)))
        for label, vehicle in vehicles:
            command = [sys.executable, "-m", "railride", "simulate", *([vehicle] if vehicle
                       else []), "--speed", "200", "--duration", f"{duration:g}", "--fs", "200",
                       "--seed", str(args.seed)]
            reference = timed_subprocess([sys.executable, "-c", SAVETXT_PATH, vehicle,
                                          str(args.seed)], args.repeat, folder)
            formats = (".csv", ".parquet") if label == "preset" else (".csv",)
            for suffix in formats:
                wall, cpu = timed_subprocess([*command, "-o", "run" + suffix], args.repeat,
                                             folder)
                say(f"railride simulate {label} -> run{suffix}: {wall:.3f} s wall, {cpu:.3f} s "
                    f"CPU (best of {args.repeat}) = {duration / wall:.0f}x real time "
                    f"({'PASS' if wall <= 0.6 else 'FAIL'} >= 2000x); library + "
                    f"numpy.savetxt: {reference[0]:.3f} s wall, {reference[1]:.3f} s CPU "
                    f"-> {reference[0] / wall:.1f}x faster")
                row(f"railride simulate --duration 1200 --fs 200 -o run{suffix}, {label}, "
                    "end to end (wall)", wall, "same run, library + numpy.savetxt %.12g "
                    "(subprocess)", reference[0], "<= 0.6 s (>= 2000x real time)")
                row(f"railride simulate --duration 1200 --fs 200 -o run{suffix}, {label}, "
                    "end to end (CPU)", cpu, "same run, library + numpy.savetxt %.12g "
                    "(subprocess, CPU)", reference[1], "<= 0.6 s")
        measured_profile(folder, args.seed)
        command = [sys.executable, "-m", "railride", "simulate", "--profile", "measured.csv",
                   "--speed", "200", "--fs", "200", "-o", "run.csv"]
        reference = timed_subprocess([sys.executable, "-c", PROFILE_SAVETXT_PATH], args.repeat,
                                     folder)
        wall, cpu = timed_subprocess(command, args.repeat, folder)
        say(f"railride simulate --profile ({MEASURED_LENGTH_M / 1000:g} km measured profile) -> "
            f"run.csv: {wall:.3f} s wall, {cpu:.3f} s CPU (best of {args.repeat}); library + "
            f"numpy.savetxt: {reference[0]:.3f} s wall, {reference[1]:.3f} s CPU -> "
            f"{reference[0] / wall:.1f}x faster")
        for what, mine, theirs in (("wall", wall, reference[0]), ("CPU", cpu, reference[1])):
            row(f"railride simulate --profile (20 km measured) -o run.csv, preset, end to end "
                f"({what})", mine, "same run, library + numpy.savetxt %.12g (subprocess"
                f"{', CPU' if what == 'CPU' else ''})", theirs, "not slower than before")


def make_profile(length_m: float, seed: int):
    from railride.track.profile import synthesize_profile
    from railride.track.registry import track_spectrum

    return synthesize_profile(track_spectrum("ore-b176-high"), length_m, seed=seed)


def loop_stepper(system, fs_hz, eta, eta_dot):
    """x[k+1] = Phi x[k] + sum_k Gamma_k a_k, one Python iteration per time step."""
    h = 1.0 / fs_hz
    a, b = state_space(system)
    n, m = a.shape[0], b.shape[1]
    big = np.zeros((n + 4 * m, n + 4 * m))
    big[:n, :n] = a * h
    big[:n, n:n + m] = b * h
    for j in range(3):
        big[n + j * m:n + (j + 1) * m, n + (j + 1) * m:n + (j + 2) * m] = np.eye(m)
    e = expm(big)
    phi = e[:n, :n]
    gam = [math.factorial(k) * e[:n, n + k * m:n + (k + 1) * m] for k in range(4)]
    m_inv = np.linalg.inv(system.mass)
    mp = m_inv @ system.input_damping
    x = np.concatenate([np.linalg.solve(system.stiffness, system.input_stiffness @ eta[:, 0]),
                        -mp @ eta[:, 0]])
    states = np.empty((n, eta.shape[1]))
    states[:, 0] = x
    for k in range(eta.shape[1] - 1):
        u0, u1, d0, d1 = eta[:, k], eta[:, k + 1], h * eta_dot[:, k], h * eta_dot[:, k + 1]
        x = (phi @ x + gam[0] @ u0 + gam[1] @ d0 + gam[2] @ (3 * (u1 - u0) - 2 * d0 - d1)
             + gam[3] @ (2 * (u0 - u1) + d0 + d1))
        states[:, k + 1] = x
    p = states[:4]
    v = states[4:] + mp @ eta
    acc = m_inv @ (system.input_damping @ eta_dot + system.input_stiffness @ eta
                   - system.stiffness @ p - system.damping @ v)
    return p[:2], acc[:2]


def ivp_reference(model, profile, speed, time_s):
    d = axle_positions(model.vehicle.carbody.bogie_semi_spacing,
                       model.vehicle.bogie.semi_wheelbase)
    out = []
    for system, signs in ((model.symmetric, SYMMETRIC_MODE_SIGNS),
                          (model.antisymmetric, ANTISYMMETRIC_MODE_SIGNS)):
        m_inv = np.linalg.inv(system.mass)

        def inputs(t, signs=signs):
            s = speed * np.atleast_1d(t)[None, :] + d[:, None]
            return (signs / 4) @ profile.elevation(s), (signs / 4) @ (speed * profile.slope(s))

        def rhs(t, y, system=system, m_inv=m_inv, inputs=inputs):
            eta, eta_dot = inputs(t)
            force = (system.input_damping @ eta_dot[:, 0] + system.input_stiffness @ eta[:, 0]
                     - system.stiffness @ y[:4] - system.damping @ y[4:])
            return np.concatenate([y[4:], m_inv @ force])

        eta0, _ = inputs(0.0)
        y0 = np.concatenate([np.linalg.solve(system.stiffness,
                                             system.input_stiffness @ eta0[:, 0]), np.zeros(4)])
        sol = solve_ivp(rhs, (0.0, time_s[-1]), y0, method="DOP853", t_eval=time_s,
                        rtol=1e-10, atol=1e-14)
        eta, eta_dot = inputs(time_s)
        acc = m_inv @ (system.input_damping @ eta_dot + system.input_stiffness @ eta
                       - system.stiffness @ sol.y[:4] - system.damping @ sol.y[4:])
        out.append((sol.y[:2], acc[:2]))
    return out


def carbody(model, x_m, sym, anti):
    x2, x3 = model.mode_shapes(x_m)
    length = model.vehicle.carbody.length
    return sym[0] + np.outer(x_m - length / 2, anti[0]) + np.outer(x2, sym[1]) \
        + np.outer(x3, anti[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=300.0, help="record length [s]")
    parser.add_argument("--fs", type=float, default=200.0, help="sampling rate [Hz]")
    parser.add_argument("--speed-kmh", type=float, default=200.0, help="speed [km/h]")
    parser.add_argument("--ivp-seconds", type=float, default=3.0,
                        help="window of the solve_ivp comparison [s]")
    parser.add_argument("--repeat", type=int, default=3, help="timing repeats (best taken)")
    parser.add_argument("--seed", type=int, default=12345)
    parser.add_argument("--csv-seconds", type=float, default=1200.0,
                        help="record length of the CSV-writing comparison [s]")
    parser.add_argument("--json", action="store_true",
                        help="print the figures as JSON rows (narrative on stderr)")
    parser.add_argument("--end-to-end-only", action="store_true",
                        help="only section 0 (the command in a subprocess)")
    args = parser.parse_args()
    global say
    if args.json:
        def say(*values: object) -> None:
            print(*values, file=sys.stderr)

    bench_end_to_end(args)
    if not args.end_to_end_only:
        sections(args)
    if args.json:
        print(json.dumps(ROWS, indent=2))


def sections(args: argparse.Namespace) -> None:
    """Sections 1-4, in this process."""

    speed = args.speed_kmh / 3.6
    model = assemble_model(preset())
    run_in = default_run_in(model)
    profile = make_profile(speed * (args.duration + run_in) + 200.0, args.seed)
    say(f"preset coach, V = {speed:.3f} m/s, fs = {args.fs:g} Hz, record {args.duration:g} s"
          f" + default run-in {run_in:.2f} s; profile: {profile.spectrum_name}, "
          f"{profile.wavenumber_rad_m.size} components, band {profile.wavelength_band_m} m")

    walls = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = simulate(model, profile, speed, duration_s=args.duration, fs_hz=args.fs)
        walls.append(time.perf_counter() - t0)
    wall = min(walls)
    n_total = round((res.run_in_s + args.duration) * args.fs)
    d = axle_positions(model.vehicle.carbody.bogie_semi_spacing,
                       model.vehicle.bogie.semi_wheelbase)
    t_all = (np.arange(n_total) - round(res.run_in_s * args.fs)) / args.fs
    s = speed * t_all[None, :] + d[:, None]
    t0 = time.perf_counter()
    eta, slope = profile.elevation(s.ravel()).reshape(s.shape), profile.slope(s.ravel())
    track_wall = time.perf_counter() - t0
    eta_dot = speed * slope.reshape(s.shape)
    say(f"simulate: {wall:.3f} s wall (best of {args.repeat}), of which track evaluation "
        f"~{track_wall:.3f} s")
    say(f"  {args.duration / wall:.0f} simulated s per wall s (record only); "
        f"{(args.duration + res.run_in_s) / wall:.0f} including the run-in")

    t0 = time.perf_counter()
    sym = loop_stepper(model.symmetric, args.fs, (SYMMETRIC_MODE_SIGNS / 4) @ eta,
                       (SYMMETRIC_MODE_SIGNS / 4) @ eta_dot)
    anti = loop_stepper(model.antisymmetric, args.fs, (ANTISYMMETRIC_MODE_SIGNS / 4) @ eta,
                        (ANTISYMMETRIC_MODE_SIGNS / 4) @ eta_dot)
    loop_wall = time.perf_counter() - t0 + track_wall
    n_run = n_total - res.time_s.size
    acc_loop = carbody(model, res.x_m, (sym[1][0, n_run:], sym[1][1, n_run:]),
                       (anti[1][0, n_run:], anti[1][1, n_run:]))
    disp_loop = carbody(model, res.x_m, (sym[0][0, n_run:], sym[0][1, n_run:]),
                        (anti[0][0, n_run:], anti[0][1, n_run:]))
    say(f"python-loop stepper (same discretisation, 8x8 expm, no diagonalisation): "
        f"{loop_wall:.3f} s wall incl. track -> simulate is {loop_wall / wall:.1f}x faster")
    row(f"simulate(), preset, {args.duration:g} s at {args.fs:g} Hz, in process", wall,
        "Python-loop stepper, 8x8 expm, same inputs", loop_wall, "-")
    say(f"  max |diff| acceleration {np.max(np.abs(acc_loop - res.acceleration_m_s2)):.3e} "
          f"m/s^2 (max |a| {np.max(np.abs(res.acceleration_m_s2)):.3f}); displacement "
          f"{np.max(np.abs(disp_loop - res.displacement_m)):.3e} m "
          f"(max |w| {np.max(np.abs(res.displacement_m)):.4f})")

    window = args.ivp_seconds
    t0 = time.perf_counter()
    short = simulate(model, profile, speed, duration_s=window, fs_hz=args.fs, run_in_s=0.0)
    fast_wall = time.perf_counter() - t0
    t0 = time.perf_counter()
    (ds, as_), (da, aa) = ivp_reference(model, profile, speed, short.time_s)
    ivp_wall = time.perf_counter() - t0
    acc_ivp = carbody(model, short.x_m, (as_[0], as_[1]), (aa[0], aa[1]))
    disp_ivp = carbody(model, short.x_m, (ds[0], ds[1]), (da[0], da[1]))
    say(f"solve_ivp DOP853 (continuous input, {window:g} s window): {ivp_wall:.2f} s wall "
          f"-> simulate is {ivp_wall / fast_wall:.0f}x faster on the same window")
    say(f"  max |diff| acceleration {np.max(np.abs(acc_ivp - short.acceleration_m_s2)):.3e} "
          f"m/s^2 (max |a| {np.max(np.abs(acc_ivp)):.3f}); displacement "
          f"{np.max(np.abs(disp_ivp - short.displacement_m)):.3e} m "
          f"(max |w| {np.max(np.abs(disp_ivp)):.4f})")

    bench_csv(model, speed, args)


def bench_csv(model, speed, args) -> None:
    """Section 4: numpy.savetxt against write_table and write_record_table, same table."""
    record = simulate_on_track(model, "ore-b176-high", speed, duration_s=args.csv_seconds,
                               fs_hz=args.fs, seed=args.seed)
    table = record.to_table()
    header, columns = list(table), list(table.values())
    data = np.column_stack(columns)
    walls = {}
    texts = {}
    for name in ("savetxt", "write_table", "write_record_table"):
        best = math.inf
        for _ in range(args.repeat):
            buffer = io.StringIO()
            t0 = time.perf_counter()
            if name == "savetxt":
                buffer.write(",".join(header) + "\n")
                np.savetxt(buffer, data, fmt="%.12g", delimiter=",")
            elif name == "write_table":
                write_table(buffer, header, columns)
            else:
                write_record_table(buffer, header, columns)
            best = min(best, time.perf_counter() - t0)
        walls[name], texts[name] = best, buffer.getvalue()
    same = texts["savetxt"] == texts["write_table"]
    lines = texts["write_record_table"].splitlines()[1:]
    back = np.array([line.split(",") for line in lines], dtype=float)
    worst = float(np.max(np.abs(back - data) / np.maximum(np.abs(data), 1e-300)))
    say(f"CSV of {data.shape[0]} rows x {data.shape[1]} columns ({args.csv_seconds:g} s at "
        f"{args.fs:g} Hz, {len(texts['savetxt']) / 1e6:.1f} MB): numpy.savetxt "
        f"{walls['savetxt']:.3f} s, write_table {walls['write_table']:.3f} s "
        f"({walls['savetxt'] / walls['write_table']:.2f}x, byte-identical: {same}), "
        f"write_record_table {walls['write_record_table']:.3f} s "
        f"({walls['savetxt'] / walls['write_record_table']:.2f}x, 13 digits, read back "
        f"within {worst:.2e} relative)")
    row(f"CSV text of a {args.csv_seconds:g} s record, write_record_table (13 digits)",
        walls["write_record_table"], "numpy.savetxt %.12g", walls["savetxt"], "-")


if __name__ == "__main__":
    main()
