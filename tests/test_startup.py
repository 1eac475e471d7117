"""Start-up cost of the command line: what each quick command imports (issue 11, item 3).

A wall-time assertion would be flaky on a loaded CI machine; the modules a command imports
are not. Each case runs ``railride`` in a fresh interpreter and reports ``sys.modules``.
The figures themselves (seconds, against ``python -c pass`` and ``import numpy,
scipy.linalg``) are measured by ``benchmarks/bench_startup_sweep.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[1] / "src")

_PROBE = """
import json, sys
from railride.cli import main
status = main(sys.argv[1:])
print("\\n" + json.dumps(sorted(sys.modules)), file=sys.stderr)
sys.exit(status)
"""

HEAVY = ("scipy.optimize", "scipy.interpolate", "scipy.signal", "scipy.stats", "scipy.special",
         "matplotlib", "pint", "tqdm", "dask", "pandas", "pyarrow", "SALib",
         "railride.comfort", "railride.report", "railride.timedomain", "railride.track",
         "railride.pipeline", "railride.io.records")
"""Modules (and their submodules) that no quick command may import."""


def imported_by(args: list[str], cwd: Path) -> tuple[int, set[str]]:
    """Exit status of ``railride *args`` and the modules loaded when it ended."""
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    run = subprocess.run([sys.executable, "-c", _PROBE, *args], capture_output=True,
                         text=True, cwd=cwd, env=env, timeout=60, check=False)
    modules = json.loads(run.stderr.strip().splitlines()[-1])
    return run.returncode, set(modules)


def loaded(modules: set[str], package: str) -> bool:
    return any(m == package or m.startswith(package + ".") for m in modules)


@pytest.mark.parametrize("args", [["--version"], ["--help"], ["no-such-command"],
                                  ["--no-such-option"]])
def test_version_help_and_usage_errors_import_no_numpy(args: list[str], tmp_path: Path) -> None:
    status, modules = imported_by(args, tmp_path)
    assert status == (0 if args[0] in ("--version", "--help") else 2)
    assert not loaded(modules, "numpy")
    assert not loaded(modules, "scipy")
    assert not loaded(modules, "railride.model")


@pytest.mark.parametrize(("args", "expected_status"), [
    (["modes"], 0), (["modes", "--json"], 0), (["frf", "--speed", "160", "-o", "f.csv"], 0),
    (["modes", "--no-such-option"], 2), (["frf", "--speed", "fast"], 2)])
def test_modes_and_frf_import_no_heavy_module(args: list[str], expected_status: int,
                                              tmp_path: Path) -> None:
    # a command's own argument error loads its module (numpy), but nothing heavy either
    status, modules = imported_by(args, tmp_path)
    assert status == expected_status
    assert loaded(modules, "numpy")  # the probe sees what the command needed
    heavy = sorted(p for p in HEAVY if loaded(modules, p))
    assert heavy == []


def test_a_unit_string_still_loads_pint(tmp_path: Path) -> None:
    # pint is imported on the first quantity string with a unit, not at start-up
    text = (Path(SRC) / "railride" / "data" / "coach.toml").read_text(encoding="utf-8")
    vehicle = tmp_path / "v.toml"
    vehicle.write_text(text.replace("vertical_stiffness = 0.3e6",
                                    'vertical_stiffness = "300 kN/m"', 1), encoding="utf-8")
    assert 'vertical_stiffness = "300 kN/m"' in vehicle.read_text(encoding="utf-8")
    status, modules = imported_by(["modes", str(vehicle)], tmp_path)
    assert status == 0
    assert loaded(modules, "pint")
    # ... without dask (0.1 s), which pint loads for quantities of dask arrays
    assert not loaded(modules, "dask")


_PINT_PROBE = """
import json, sys
{before}
from railride.units import to_si, unit_registry
value = to_si("k", "300 kN/m", "N/m")
import pint.compat
import dask  # importable afterwards: the real module
print("\\n" + json.dumps({{"value": value, "dask_support": pint.compat.HAS_DASK,
                          "cache": str(unit_registry().cache_folder)}}), file=sys.stderr)
"""


@pytest.mark.parametrize(("command_line", "dask_support"), [(True, False), (False, True)])
def test_pint_without_dask_only_in_the_command_lines_own_process(
        tmp_path: Path, command_line: bool, dask_support: bool) -> None:
    # a library user may use pint with dask arrays: only railride's own command-line
    # process (railride.cli.main its entry) imports pint without dask
    before = ("from railride.cli import main\nmain(['--version'])" if command_line
              else "")
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "XDG_CACHE_HOME": str(tmp_path / "cache")}
    run = subprocess.run([sys.executable, "-c", _PINT_PROBE.format(before=before)],
                         capture_output=True, text=True, env=env, timeout=60, check=False)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stderr.strip().splitlines()[-1])
    assert found["value"] == 300000.0
    assert found["dask_support"] is dask_support
    assert found["cache"].startswith(str(tmp_path / "cache"))  # pint's own disk cache


def test_an_unusable_pint_cache_folder_falls_back_to_parsing(tmp_path: Path) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the cache folder should be", encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "XDG_CACHE_HOME": str(blocker)}
    run = subprocess.run([sys.executable, "-c", _PINT_PROBE.format(before="")],
                         capture_output=True, text=True, env=env, timeout=60, check=False)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stderr.strip().splitlines()[-1])
    assert found["value"] == 300000.0 and found["cache"] == "None"


def test_a_comfort_map_loads_no_interpolation_optimisation_or_statistics(tmp_path: Path
                                                                          ) -> None:
    # 40 speeds: the EN 12299 estimate interpolated over speed (railride.comfort.
    # p95_over_speed), whose spline once pulled in scipy.interpolate (with scipy.optimize
    # and scipy.sparse: 0.3-0.6 s of the command)
    status, modules = imported_by(["comfort", "--speed", "40:235:5", "--json"], tmp_path)
    assert status == 0
    assert loaded(modules, "railride.comfort.p95_over_speed")
    heavy = sorted(p for p in ("scipy.optimize", "scipy.interpolate", "scipy.sparse",
                               "scipy.signal", "scipy.stats", "matplotlib", "pint", "pandas",
                               "dask", "tqdm") if loaded(modules, p))
    assert heavy == []


_BLAS_PROBE = """
import json, os, sys
from railride.cli import main
status = main(sys.argv[1:])
from threadpoolctl import threadpool_info
blas = [p["num_threads"] for p in threadpool_info() if p["internal_api"] == "openblas"]
print("\\n" + json.dumps({"env": os.environ.get("OPENBLAS_NUM_THREADS"), "blas": blas}),
      file=sys.stderr)
sys.exit(status)
"""


@pytest.mark.parametrize(("preset", "expected"), [(None, 1), ("2", 2)])
def test_the_command_line_runs_openblas_on_one_thread_unless_told(tmp_path: Path, preset,
                                                                   expected) -> None:
    # OpenBLAS's idle threads spin after each product on the cores the helper thread needs;
    # the command line starts it with one thread, and a user's own setting wins
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    env["PYTHONPATH"] = SRC + os.pathsep + os.environ.get("PYTHONPATH", "")
    if preset is not None:
        env["OPENBLAS_NUM_THREADS"] = preset
    run = subprocess.run([sys.executable, "-c", _BLAS_PROBE, "modes"], capture_output=True,
                         text=True, cwd=tmp_path, env=env, timeout=60, check=False)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stderr.strip().splitlines()[-1])
    assert found["env"] == str(expected)
    if found["blas"]:  # numpy's OpenBLAS (absent where numpy uses another BLAS)
        assert all(n == min(expected, os.cpu_count() or 1) for n in found["blas"]), found


def test_the_command_line_leaves_blas_alone_where_numpy_is_loaded_already() -> None:
    # called from a program that imported numpy first (a script, a test): no change
    probe = ("import os, numpy; os.environ.pop('OPENBLAS_NUM_THREADS', None)\n"
             "from railride.cli import main; main(['--version'])\n"
             "print(os.environ.get('OPENBLAS_NUM_THREADS'))")
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         env=env, timeout=60, check=True)
    assert run.stdout.strip().splitlines()[-1] == "None"


@pytest.mark.parametrize("args", [["modes"], ["--version"], ["no-such-command"]])
def test_the_collector_is_on_again_after_the_command_line(args: list[str]) -> None:
    # main() holds the cyclic collector off while a command's modules are imported
    probe = ("import gc, sys\nfrom railride.cli import main\n"
             f"main({args!r})\nprint('\\n', gc.isenabled())")
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         env=env, timeout=60, check=True)
    assert run.stdout.strip().splitlines()[-1].strip() == "True"


@pytest.mark.skipif(sys.platform == "win32", reason="a POSIX pseudo-terminal")
@pytest.mark.parametrize("args", [["comfort", "--speed", "100:200:20", "--json"],
                                  ["simulate", "--speed", "100", "--duration", "2", "--seed",
                                   "1", "-o", "r.csv"]])
def test_a_progress_bar_on_a_terminal_only(tmp_path: Path, args: list[str]) -> None:
    # standard error a pipe: no bar, tqdm not imported; a terminal (a real pty): the bar
    import fcntl
    import pty
    import struct
    import termios

    status, modules = imported_by(args, tmp_path)
    assert status == 0 and not loaded(modules, "tqdm")
    (tmp_path / "r.csv").unlink(missing_ok=True)
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    leader, follower = pty.openpty()
    # a terminal of 80 columns (a new pty has 0: tqdm would draw a bar of no width)
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    try:
        run = subprocess.run([sys.executable, "-m", "railride", *args], stdout=subprocess.PIPE,
                             stderr=follower, cwd=tmp_path, env=env, timeout=120, check=False)
        os.close(follower)
        follower = -1
        chunks = []
        while True:
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # the terminal's other end is closed: all read
                break
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        if follower >= 0:
            os.close(follower)
        os.close(leader)
    shown = b"".join(chunks).decode("utf-8", "replace")
    assert run.returncode == 0, shown
    assert ("ride comfort" if args[0] == "comfort" else "simulate:") in shown, shown
    assert "100%" in shown, shown


def test_the_script_entry_point_is_run() -> None:
    import tomllib

    project = tomllib.loads((Path(SRC).parent / "pyproject.toml").read_text(encoding="utf-8"))
    assert project["project"]["scripts"]["railride"] == "railride.__main__:run"


def test_ctrl_c_while_the_command_line_loads_is_one_line() -> None:
    # a KeyboardInterrupt raised by the import of click (Ctrl-C in the first ~50 ms, while
    # the command line's modules load): "railride: aborted", exit 1, no traceback
    probe = ("import sys\n"
             "class Interrupt:\n"
             "    def find_spec(self, name, path=None, target=None):\n"
             "        if name == 'click':\n"
             "            raise KeyboardInterrupt\n"
             "sys.meta_path.insert(0, Interrupt())\n"
             "from railride.__main__ import run\n"
             "sys.exit(run())\n")
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    run = subprocess.run([sys.executable, "-c", probe, "--version"], capture_output=True,
                         text=True, env=env, timeout=60, check=False)
    assert run.returncode == 1
    assert run.stderr == "railride: aborted\n"
