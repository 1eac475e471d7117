"""Ctrl-C (SIGINT) in the middle of a command that writes a file (issue 10's fuzz brief).

The command runs in a subprocess (a shell's background job would ignore SIGINT); the
signal arrives once the command is writing (its temporary ``.part`` file exists). It must
end with ``railride: aborted`` and exit status 1, no traceback, no ``.part`` file left, and
an existing output replaced with ``--force`` still intact.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[2] / "src")

VALUES = ";".join(f"{3.0e4 + 50.0 * i:g}" for i in range(200))
"""Carbody masses of a sweep that runs far longer than the test waits [kg]."""


def _interrupt_while_writing(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    proc = subprocess.Popen([sys.executable, "-m", "railride", *args], cwd=cwd,
                            env=dict(os.environ, PYTHONPATH=SRC), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while not any(p.name.endswith(".part") for p in cwd.iterdir()):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            out, err = proc.communicate()
            pytest.fail(f"the command ended or stalled before writing:\n{err}")
        time.sleep(0.005)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
@pytest.mark.parametrize("force", [False, True])
def test_ctrl_c_while_a_sweep_writes_leaves_nothing_half_written(tmp_path, force):
    target = tmp_path / "sweep.csv"
    if force:
        target.write_text("an earlier sweep\n")
    args = ["sweep", "--parameter", "carbody.mass", "--values", VALUES, "--speed", "100:200:1",
            "-o", target.name, *(["--force"] if force else [])]
    done = _interrupt_while_writing(args, tmp_path)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines()[-1] == "railride: aborted", done.stderr
    assert "Traceback" not in done.stderr, done.stderr
    assert not any(p.name.endswith(".part") for p in tmp_path.iterdir())
    if force:
        assert target.read_text() == "an earlier sweep\n"
    else:
        assert not target.exists()
