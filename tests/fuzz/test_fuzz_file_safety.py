"""Fuzz: file safety through the command line (issue 10).

tests/io/test_files.py and tests/report/test_folder.py check the rules on the library's
writers; here every writing command is driven through the CLI against every kind of
existing destination, with and without --force:

- never overwrite without --force (a file, a link to a file, a dangling link);
- never replace a FIFO, a device (through a link: /dev/null) or a folder, even with --force;
- with --force a link is replaced, never the file it points to;
- the user's own files in a report folder survive --force, byte for byte;
- SIGTERM in the middle of writing leaves no ``.part`` file (and no half file).
"""

import os
import signal
import stat
import subprocess
import sys
import textwrap
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzz.fuzzing import SRC, budget, check_outcome, run_cli
from railride.report.folder import MARKER_NAME, write_folder

WRITERS = {
    "frf": ["frf", "--speed", "100", "--n", "3"],
    "psd": ["psd", "--speed", "100", "--n", "3"],
    "sweep": ["sweep", "--parameter", "carbody.mass", "--values", "34000", "--speed", "100",
              "--rtol", "1e-2"],
    "simulate": ["simulate", "--speed", "100", "--duration", "0.05", "--fs", "100",
                 "--seed", "1"],
    "template": ["vehicle", "--template"],
}
"""Commands that write one file, each with the option naming it last."""

KINDS = ["regular", "fifo", "dangling-link", "link-to-file", "link-to-device", "folder",
         "missing"]


def make_destination(tmp_path, kind: str):
    """The path the command is told to write, made as ``kind``; and what must survive."""
    path = tmp_path / "out.csv"
    target = tmp_path / "target.csv"
    if kind == "regular":
        path.write_text("precious\n")
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "dangling-link":
        path.symlink_to(tmp_path / "nowhere.csv")
    elif kind == "link-to-file":
        target.write_text("target\n")
        path.symlink_to(target)
    elif kind == "link-to-device":
        path.symlink_to(os.devnull)
    elif kind == "folder":
        path.mkdir()
    return path, target


def snapshot(path):
    """What is at ``path`` (type, link target, content)."""
    try:
        st_ = os.lstat(path)
    except FileNotFoundError:
        return None
    if stat.S_ISLNK(st_.st_mode):
        return ("link", os.readlink(path))
    if stat.S_ISREG(st_.st_mode):
        return ("file", path.read_bytes())
    return (stat.S_IFMT(st_.st_mode), None)


@settings(max_examples=budget(40))
@given(writer=st.sampled_from(sorted(WRITERS)), kind=st.sampled_from(KINDS),
       force=st.booleans())
def test_writers_never_replace_what_they_must_not(tmp_path_factory, writer, kind, force):
    tmp_path = tmp_path_factory.mktemp("dest")
    path, target = make_destination(tmp_path, kind)
    before, target_before = snapshot(path), snapshot(target)
    option = [] if writer == "template" else ["-o"]
    args = [*WRITERS[writer], *option, str(path), *(["--force"] if force else [])]
    outcome = run_cli(args, timeout_s=10)
    check_outcome(outcome)
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.endswith(".part")
                 or (p.name.startswith(".") and p.name != ".keep")]
    assert not leftovers, (leftovers, outcome.describe())
    assert snapshot(target) == target_before, "the file a link points to was changed"
    replaceable = kind == "missing" or (force and kind in ("regular", "dangling-link",
                                                            "link-to-file"))
    if replaceable:
        assert outcome.status == 0, outcome.describe()
        assert snapshot(path)[0] == "file", snapshot(path)
    else:
        assert outcome.status == 2, outcome.describe()
        assert snapshot(path) == before, f"{kind} at the output was changed"
    if kind == "link-to-device":
        assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


REPORT_NAMES = ["index.html", "comfort.csv", "vehicle.csv", "notes.txt", "my-figure.png",
                "a.svg", MARKER_NAME + ".bak", "data"]


@settings(max_examples=budget(30))
@given(user=st.dictionaries(st.sampled_from(REPORT_NAMES), st.binary(max_size=40),
                            min_size=1, max_size=4),
       report=st.dictionaries(st.sampled_from(["index.html", "comfort.csv", "vehicle.csv",
                                               "a.svg", "b.png"]),
                              st.binary(min_size=1, max_size=40), min_size=1, max_size=4),
       rerun=st.booleans())
def test_the_users_files_in_a_report_folder_survive_force(tmp_path_factory, user, report,
                                                          rerun):
    """write_folder(force=True) into a folder of the user's files, once or twice."""
    folder = tmp_path_factory.mktemp("rep")
    for name, data in user.items():
        (folder / name).write_bytes(data)
    for _ in range(2 if rerun else 1):
        try:
            write_folder(folder, report, force=True)
        except (ValueError, OSError) as exc:  # a name of the user's: refused, one message
            assert str(exc) and "\n" not in str(exc)  # noqa: PT017 (refusal is one outcome)
            assert not set(user).isdisjoint(report)
            break
    for name, data in user.items():
        assert (folder / name).read_bytes() == data, f"the user's {name} was changed"
    assert not [p for p in folder.iterdir() if p.name.endswith(".part")
                or "staging" in p.name]


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_during_a_cli_write_leaves_no_part_file(tmp_path):
    """``railride simulate -o FILE`` killed by SIGTERM while its .part file is open."""
    out = tmp_path / "run.csv"
    env = dict(os.environ, PYTHONPATH=SRC)
    with subprocess.Popen([sys.executable, "-m", "railride", "simulate", "--speed", "100",
                           "--duration", "120", "--fs", "200", "--seed", "1", "-o", str(out)],
                          env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True) as proc:
        try:
            deadline = time.monotonic() + 60
            seen = False
            while time.monotonic() < deadline and proc.poll() is None:
                # once the .part file holds data (mkstemp has returned: the moment it is
                # being created is the race of the test below)
                if any(p.name.endswith(".part") and p.stat().st_size > 0
                       for p in tmp_path.iterdir()):
                    seen = True
                    proc.send_signal(signal.SIGTERM)
                    break
                time.sleep(0.001)
            status = proc.wait(timeout=60)
            stderr = proc.stderr.read()
        finally:
            proc.kill()
    names = sorted(p.name for p in tmp_path.iterdir())
    assert not [n for n in names if n.endswith(".part") or n.startswith(".")], (
        names, status, stderr)
    assert seen or status == 0, f"exit {status} before any .part file was seen: {stderr}"
    # Killed mid-write: nothing; the signal may also land just after the file was moved
    # into place: then the whole file. Never half a file.
    assert names in ([], ["run.csv"]), (names, status, stderr)
    if names:
        assert out.read_text().count("\n") == 24001, "half a file"


_CREATE_RACE = textwrap.dedent("""
    import signal, sys, tempfile, threading
    from railride.io.files import safe_output
    # a thread started before any signal is blocked, as BLAS starts its threads at import:
    # the kernel may deliver a process-directed SIGTERM to it
    go = threading.Event()
    def worker():
        go.wait()
        signal.pthread_kill(threading.get_ident(), signal.SIGTERM)
    other = threading.Thread(target=worker)
    other.start()
    real = tempfile.mkstemp
    def mkstemp(*args, **kwargs):
        result = real(*args, **kwargs)
        go.set()  # SIGTERM lands on the other thread as the part file is created
        other.join()
        return result
    tempfile.mkstemp = mkstemp
    with safe_output(sys.argv[1]) as handle:
        handle.write("data")
""")


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_as_the_part_file_is_created_leaves_nothing(tmp_path):
    out = tmp_path / "out.csv"
    env = dict(os.environ, PYTHONPATH=SRC)
    child = subprocess.run([sys.executable, "-c", _CREATE_RACE, str(out)], env=env,
                           capture_output=True, text=True, timeout=60, check=False)
    assert child.returncode == 128 + signal.SIGTERM, child.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == []
