"""The report folder's rules (issue 5, issue 10): no model is computed, each test takes ms.

Never overwrite a file railride did not write (even with --force); all or nothing on an
error, Ctrl-C or SIGTERM; no folder holding only a marker; no hidden temporary file; errors
name the user's path.
"""

import errno
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from railride.cli import main
from railride.errors import ParameterError
from railride.report import folder as rf
from railride.report.folder import MARKER_NAME, check_folder, read_marker, write_folder

OLD = {"index.html": b"<p>old</p>\n", "comfort.csv": b"speed [km/h]\n1\n", "a.png": b"png-old"}
NEW = {"index.html": b"<p>new</p>\n", "comfort.csv": b"speed [km/h]\n2\n", "a.png": b"png-new",
       "b.svg": b"<svg/>"}


def contents(folder):
    return {p.name: p.read_bytes() for p in sorted(Path(folder).iterdir())}


def no_staging(*folders):
    for folder in folders:
        for p in Path(folder).iterdir():
            assert "railride-staging" not in p.name and not p.name.endswith(".part"), p


def test_a_new_folder_gets_the_files_and_a_marker_listing_them(tmp_path):
    out = write_folder(tmp_path / "a" / "b" / "rep", NEW)
    assert contents(out) == {**NEW, MARKER_NAME: (out / MARKER_NAME).read_bytes()}
    marker = read_marker(out)
    assert marker is not None and set(marker.digests) == set(NEW)
    assert all(marker.owns(out / name) for name in NEW)
    mask = os.umask(0)
    os.umask(mask)
    assert (out.stat().st_mode & 0o777) == (0o777 & ~mask)
    assert ((out / "index.html").stat().st_mode & 0o777) == (0o666 & ~mask)
    no_staging(tmp_path / "a" / "b")


def test_rerun_replaces_its_own_files_and_keeps_the_users(tmp_path):
    out = write_folder(tmp_path / "rep", OLD)
    (out / "my-notes.txt").write_text("kept\n")
    write_folder(out, NEW)
    got = contents(out)
    assert got["my-notes.txt"] == b"kept\n"
    assert {k: got[k] for k in NEW} == NEW
    assert set(read_marker(out).digests) == set(NEW)  # a.png, comfort.csv, index.html, b.svg
    no_staging(out, tmp_path)


def test_refuses_a_foreign_folder_without_force_and_touches_nothing(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my notes\n")
    before = contents(out)
    with pytest.raises(ParameterError, match=r"output folder '.*mine' is not empty and was not "
                                             r"created by railride report.*--force"):
        write_folder(out, NEW)
    assert contents(out) == before


@pytest.mark.parametrize("force", [False, True])
def test_never_overwrites_a_file_railride_did_not_write(tmp_path, force):
    out = tmp_path / "mine"
    out.mkdir()
    for name in ("index.html", "comfort.csv"):
        (out / name).write_text(f"my own {name}\n")
    before = contents(out)
    message = (r"holds comfort\.csv, index\.html, which railride did not write.*even with --force"
               if force else "not created by railride report")
    with pytest.raises(ParameterError, match=message):
        write_folder(out, NEW, force=force)
    assert contents(out) == before


def test_force_adds_the_report_to_a_foreign_folder(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my notes\n")
    write_folder(out, NEW, force=True)
    got = contents(out)
    assert got["notes.txt"] == b"my notes\n" and {k: got[k] for k in NEW} == NEW
    assert "notes.txt" not in read_marker(out).digests  # still the user's
    (out / "notes.txt").write_text("changed\n")
    write_folder(out, NEW)  # now a railride folder: no --force needed
    assert (out / "notes.txt").read_text() == "changed\n"


def test_a_file_changed_since_railride_wrote_it_is_kept(tmp_path):
    out = write_folder(tmp_path / "rep", OLD)
    (out / "comfort.csv").write_text("my edits\n")
    with pytest.raises(ParameterError, match=r"holds comfort\.csv, which railride did not write "
                                             r"or which changed since"):
        write_folder(out, NEW, force=True)
    assert (out / "comfort.csv").read_text() == "my edits\n"
    assert (out / "index.html").read_bytes() == OLD["index.html"]


def test_a_link_or_fifo_in_place_of_a_report_file_is_never_replaced(tmp_path):
    out = write_folder(tmp_path / "rep", OLD)
    target = tmp_path / "elsewhere.html"
    target.write_text("precious\n")
    (out / "index.html").unlink()
    (out / "index.html").symlink_to(target)
    os.mkfifo(out / "a.png.tmp")
    (out / "a.png").unlink()
    os.rename(out / "a.png.tmp", out / "a.png")
    with pytest.raises(ParameterError, match=r"holds a\.png, index\.html"):
        write_folder(out, NEW, force=True)
    assert target.read_text() == "precious\n" and (out / "index.html").is_symlink()


def test_a_0_1_marker_stands_for_the_0_1_report_files(tmp_path):
    out = tmp_path / "old-report"
    out.mkdir()
    (out / MARKER_NAME).write_text("This folder holds a report written by `railride report`.\n")
    (out / "index.html").write_text("<p>0.1.0</p>\n")
    (out / "mine.txt").write_text("mine\n")
    assert read_marker(out).legacy
    write_folder(out, {"index.html": b"<p>new</p>\n"})
    assert (out / "index.html").read_bytes() == b"<p>new</p>\n"
    assert (out / "mine.txt").read_text() == "mine\n"
    assert not read_marker(out).legacy


def test_a_path_that_is_a_file_is_refused(tmp_path):
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    with pytest.raises(ParameterError, match=r"output folder '.*file\.txt' is a file"):
        write_folder(a_file, NEW)
    with pytest.raises(ParameterError, match="expected plain file names"):
        write_folder(tmp_path / "r", {"../x": b""})


def _failing_after(n, exc):
    real = rf._write_file
    calls = []

    def write(path, data):
        calls.append(path)
        if len(calls) > n:
            raise exc
        real(path, data)
    return write


def test_a_write_failing_midway_into_a_new_folder_leaves_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(rf, "_write_file", _failing_after(2, OSError(errno.ENOSPC,
                                                                     "No space left")))
    with pytest.raises(OSError, match=r"cannot write the report into '.*/a/rep'") as info:
        write_folder(tmp_path / "a" / "rep", NEW)
    assert "staging" not in str(info.value)  # the user's path, never a temporary name
    assert list(tmp_path.iterdir()) == []  # not even the parent folder it created


def test_a_write_failing_midway_leaves_the_old_report(tmp_path, monkeypatch):
    out = write_folder(tmp_path / "rep", OLD)
    before = contents(out)
    monkeypatch.setattr(rf, "_write_file", _failing_after(2, RuntimeError("disk full")))
    with pytest.raises(RuntimeError, match="disk full"):
        write_folder(out, NEW)
    assert contents(out) == before
    no_staging(out, tmp_path)


def test_a_swap_failing_midway_puts_the_old_report_back(tmp_path, monkeypatch):
    out = write_folder(tmp_path / "rep", OLD)
    (out / "notes.txt").write_text("mine\n")
    before = contents(out)
    real, calls = rf._rename, []

    def rename(source, destination):
        calls.append(source)
        if len(calls) == 4:  # the marker, then index.html out and in, then comfort.csv out
            raise OSError(errno.EIO, "I/O error")
        real(source, destination)

    monkeypatch.setattr(rf, "_rename", rename)
    with pytest.raises(OSError, match=r"cannot write the report into '.*rep': I/O error"):
        write_folder(out, NEW)
    assert contents(out) == before
    no_staging(out, tmp_path)


def test_cli_force_keeps_the_users_files_and_says_so_in_one_line(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    for name in ("index.html", "comfort.csv", "vehicle.csv"):
        (out / name).write_text("mine\n")
    before = contents(out)
    assert main(["report", "--speeds", "100", "-o", str(out), "--force"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "comfort.csv, index.html, vehicle.csv" in err
    assert contents(out) == before


# --------------------------------------------------------------------------- SIGTERM
_CHILD = textwrap.dedent("""
    import os, signal, sys
    from railride.report import folder as rf
    out, phase = sys.argv[1], sys.argv[2]
    new = {"index.html": b"<p>new</p>", "comfort.csv": b"new", "a.png": b"new" * 100000,
           "b.svg": b"<svg/>"}
    real_write, real_rename, calls = rf._write_file, rf._rename, []
    def write(path, data):
        real_write(path, data)
        calls.append(path)
        if phase == "staging" and len(calls) == 2:
            os.kill(os.getpid(), signal.SIGTERM)
    def rename(source, destination):
        real_rename(source, destination)
        calls.append(source)
        if phase == "swap" and source.name == "index.html" and str(destination.parent) == out:
            os.kill(os.getpid(), signal.SIGTERM)  # held back until the swap is complete
    rf._write_file, rf._rename = write, rename
    rf.write_folder(out, new)
    print("finished")
""")


@pytest.mark.parametrize("phase", ["staging", "swap"])
def test_sigterm_leaves_the_old_or_the_new_report_and_no_temporary_file(tmp_path, phase):
    out = write_folder(tmp_path / "rep", OLD)
    before = contents(out)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    child = subprocess.run([sys.executable, "-c", _CHILD, str(out), phase], env=env,
                           capture_output=True, text=True, timeout=60, check=False)
    assert child.returncode == -signal.SIGTERM, child.stderr
    assert "finished" not in child.stdout and child.stderr == ""
    got = contents(out)
    if phase == "staging":
        assert got == before
    else:  # the signal came during the swap: it waited until the new report was complete
        assert got["index.html"] == b"<p>new</p>" and got["a.png"] == b"new" * 100000
        assert set(read_marker(out).digests) == {"index.html", "comfort.csv", "a.png", "b.svg"}
        assert all(read_marker(out).owns(out / n) for n in read_marker(out).digests)
    no_staging(out, tmp_path)


def test_check_folder_writes_nothing(tmp_path):
    assert check_folder(tmp_path / "new", {"index.html"}) is None
    assert not (tmp_path / "new").exists()
