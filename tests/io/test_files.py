"""Tests of railride.io.files: output never over a user's file, never half-written.

References: the rules stated in the module (issue 10: special files, dangling links,
SIGTERM, error messages) checked on real files, links, a named pipe, a device node and a
real subprocess ended by SIGTERM; numpy.savetxt for the CSV text.
"""

from __future__ import annotations

import errno
import io
import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import railride
from railride.errors import ParameterError
from railride.io import files
from railride.io.files import safe_output, write_csv, write_table

SRC = str(Path(railride.__file__).resolve().parents[1])


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_refuses_an_existing_file_unless_overwrite(tmp_path):
    path = tmp_path / "out.txt"
    path.write_text("mine")
    with pytest.raises(ParameterError, match=r"out.txt' exists already; refusing to overwrite "
                                             r"it \(use --force\)"):
        with safe_output(path) as fh:
            fh.write("new")
    assert path.read_text() == "mine"
    with safe_output(path, overwrite=True) as fh:
        fh.write("new")
    assert path.read_text() == "new" and listing(tmp_path) == ["out.txt"]
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_refuses_a_folder(tmp_path):
    with pytest.raises(ParameterError, match=r"is a folder; expected a file name"):
        with safe_output(tmp_path, overwrite=True):
            pass


@pytest.mark.parametrize("overwrite", [False, True])
def test_refuses_a_named_pipe_even_with_overwrite(tmp_path, overwrite):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(ParameterError, match=r"'.*pipe' is a named pipe \(FIFO\), not a "
                                             r"regular file; refusing to replace it"):
        with safe_output(fifo, overwrite=overwrite):
            pass
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and listing(tmp_path) == ["pipe"]


def test_refuses_a_link_to_a_device(tmp_path):
    link = tmp_path / "null"
    link.symlink_to("/dev/null")
    with pytest.raises(ParameterError, match=r"is a character device \(through a symbolic "
                                             r"link\), not a regular file"):
        with safe_output(link, overwrite=True):
            pass
    assert link.is_symlink() and stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="creating a device node needs root")
def test_refuses_a_device_node_as_root(tmp_path):
    # the same device as /dev/null, made here so that a failure cannot replace the real one
    node = tmp_path / "devnull"
    os.mknod(node, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    with pytest.raises(ParameterError, match=r"is a character device, not a regular file"):
        write_csv(node, ["a"], [np.zeros(2)], overwrite=True)
    assert stat.S_ISCHR(os.lstat(node).st_mode) and listing(tmp_path) == ["devnull"]


def test_dangling_link_counts_as_existing(tmp_path):
    link = tmp_path / "out.csv"
    link.symlink_to(tmp_path / "missing.csv")
    with pytest.raises(ParameterError, match=r"exists already as a symbolic link to a missing "
                                             r"file; refusing to overwrite it"):
        write_csv(link, ["a"], [np.zeros(2)])
    assert link.is_symlink() and listing(tmp_path) == ["out.csv"]
    write_csv(link, ["a"], [np.zeros(2)], overwrite=True)
    # the link itself is replaced; nothing is created where it pointed
    assert not link.is_symlink() and link.read_text() == "a\n0\n0\n"
    assert listing(tmp_path) == ["out.csv"]


def test_link_to_a_file_is_replaced_and_its_target_kept(tmp_path):
    target, link = tmp_path / "target.csv", tmp_path / "link.csv"
    target.write_text("keep")
    link.symlink_to(target)
    with pytest.raises(ParameterError, match=r"exists already as a symbolic link; refusing"):
        write_csv(link, ["a"], [np.zeros(1)])
    write_csv(link, ["a"], [np.zeros(1)], overwrite=True)
    assert not link.is_symlink() and link.read_text() == "a\n0\n"
    assert target.read_text() == "keep"


def test_missing_folder_and_file_as_folder(tmp_path):
    with pytest.raises(ParameterError, match=r"folder '.*nowhere' does not exist"):
        write_csv(tmp_path / "nowhere" / "x.csv", ["a"], [np.zeros(1)])
    (tmp_path / "file").write_text("")
    with pytest.raises(ParameterError, match=r"a parent of it is a file, not a folder"):
        write_csv(tmp_path / "file" / "x.csv", ["a"], [np.zeros(1)])


def test_errors_name_the_users_path_not_the_part_file(tmp_path, monkeypatch):
    path = tmp_path / "out.csv"

    def refuse_replace(src, dst):
        raise PermissionError(13, "Permission denied", src, dst)

    monkeypatch.setattr(files.os, "replace", refuse_replace)
    with pytest.raises(PermissionError) as info:
        write_csv(path, ["a"], [np.zeros(1)])
    assert str(info.value) == f"[Errno 13] Permission denied: {str(path)!r}"
    assert listing(tmp_path) == []
    monkeypatch.undo()

    def refuse_create(prefix, suffix, dir):
        raise PermissionError(13, "Permission denied", os.path.join(dir, prefix + "x" + suffix))

    monkeypatch.setattr(files.tempfile, "mkstemp", refuse_create)
    with pytest.raises(PermissionError, match=r"Permission denied: '.*out.csv'$") as info:
        write_csv(path, ["a"], [np.zeros(1)])
    assert ".part" not in str(info.value)


def test_a_full_disk_while_writing_names_the_users_path(tmp_path):
    path = tmp_path / "out.txt"
    with pytest.raises(OSError, match=r"^\[Errno 28\] No space left on device: '.*out.txt'$"):
        with safe_output(path) as fh:
            fh.write("half")
            raise OSError(errno.ENOSPC, "No space left on device")  # as write() raises it
    assert listing(tmp_path) == []


def test_errors_of_the_callers_block_pass_unchanged_and_clean_up(tmp_path):
    path = tmp_path / "out.txt"
    with pytest.raises(FileNotFoundError, match=r"'elsewhere.txt'"):
        with safe_output(path) as fh:
            fh.write("half")
            raise FileNotFoundError(2, "No such file or directory", "elsewhere.txt")
    with pytest.raises(KeyboardInterrupt):  # Ctrl-C
        with safe_output(path) as fh:
            fh.write("half")
            raise KeyboardInterrupt
    assert listing(tmp_path) == []


def test_sigterm_handler_is_installed_only_while_writing(tmp_path):
    if sys.platform == "win32":  # pragma: no cover
        pytest.skip("POSIX signals")
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    with safe_output(tmp_path / "a") as fa, safe_output(tmp_path / "b") as fb:
        assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
        fa.write("a")
        fb.write("b")
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    assert listing(tmp_path) == ["a", "b"]


WRITER = textwrap.dedent("""
    import signal, sys, time
    from railride.io.files import safe_output
    if sys.argv[2] == "own-handler":
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(7))
    with safe_output(sys.argv[1]) as handle:
        handle.write("half a file" * 1000)
        handle.flush()
        print("writing", flush=True)
        time.sleep(60)
""")


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize(("handler", "status"), [("default", 128 + signal.SIGTERM),
                                                 ("own-handler", 7)])
def test_sigterm_leaves_no_part_file(tmp_path, handler, status):
    out = tmp_path / "out.csv"
    env = dict(os.environ, PYTHONPATH=SRC)
    with subprocess.Popen([sys.executable, "-c", WRITER, str(out), handler], env=env,
                          stdout=subprocess.PIPE, text=True) as proc:
        try:
            assert proc.stdout.readline() == "writing\n"
            assert [p for p in listing(tmp_path) if p.endswith(".part")]  # mid-write
            proc.send_signal(signal.SIGTERM)
            assert proc.wait(timeout=30) == status
        finally:
            proc.kill()
    assert listing(tmp_path) == []


def test_write_table_text_is_savetxt_text():
    rng = np.random.default_rng(0)
    n = 3 * files._ROWS_PER_BLOCK + 5  # several blocks and a partial one
    columns = [np.arange(n) / 200.0, rng.normal(size=n) * 1e-5, rng.normal(size=n) * 1e3]
    columns[1][:4] = [0.0, -0.0, 1e300, -1e-300]
    # ±inf only where the caller allows it (NaN is always refused: see the test below)
    columns[2][:3] = [-np.inf, np.inf, -np.inf]
    expected = io.StringIO()
    expected.write("t_s,a_m,b_m\n")
    np.savetxt(expected, np.column_stack(columns), fmt="%.12g", delimiter=",")
    got = io.StringIO()
    write_table(got, ["t_s", "a_m", "b_m"], columns, allow_infinite=["b_m"])
    assert got.getvalue() == expected.getvalue()
    empty = io.StringIO()
    write_table(empty, ["a"], [np.zeros(0)])
    assert empty.getvalue() == "a\n"
    with pytest.raises(ParameterError,
                       match=r"(?s)columns = .*: expected one or more columns of equal "
                             r"lengths; their lengths are \[2, 3\]"):
        write_table(io.StringIO(), ["a", "b"], [np.zeros(2), np.zeros(3)])


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_writers_refuse_non_finite_numbers_naming_the_column(tmp_path, value):
    columns = [np.arange(4.0), np.array([1.0, 2.0, value, 4.0])]
    got = io.StringIO()
    with pytest.raises(ParameterError, match=r"^column 'b_m' = .* at index 2: expected finite"):
        write_table(got, ["t_s", "b_m"], columns)
    assert got.getvalue() == ""                      # refused before a byte is written
    path = tmp_path / "out.csv"
    with pytest.raises(ParameterError, match=r"column 'b_m'"):
        write_csv(path, ["t_s", "b_m"], columns)
    assert not path.exists()
    if np.isnan(value):                              # NaN is refused even where inf is allowed
        with pytest.raises(ParameterError, match=r"column 'b_m' = nan"):
            write_table(io.StringIO(), ["t_s", "b_m"], columns, allow_infinite=["b_m"])


def test_a_column_not_computed_is_written_as_nan():
    # a whole column of NaN is a measure not computed (e.g. not requested), not a failure
    got = io.StringIO()
    write_table(got, ["a", "b"], [np.arange(2.0), np.full(2, np.nan)])
    assert got.getvalue() == "a,b\n0,nan\n1,nan\n"


def test_a_table_mapping_writes_the_same_bytes_as_names_and_columns(tmp_path):
    table = {"time_s": np.array([0.0, 0.5]), "centre_acc_m_s2": np.array([1e-3, -2.5e-2])}
    write_csv(tmp_path / "a.csv", table)
    write_csv(tmp_path / "b.csv", list(table), list(table.values()))
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    with pytest.raises(ParameterError, match=r"columns = .*: expected no columns beside"):
        files.table_columns(table, [np.zeros(2)])
    with pytest.raises(ParameterError, match="columns = None: expected one column per"):
        files.table_columns(["a"], None)
