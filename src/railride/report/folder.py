"""The report folder: which folders railride may write into, and writing all or nothing.

Rules (issue 5, issue 10):

- A folder railride writes a report into holds the marker file :data:`MARKER_NAME`, which
  lists every file railride wrote there with its SHA-256 digest.
- railride writes into a new folder, an empty one, or one holding its marker. It refuses an
  existing non-empty folder without the marker unless ``force`` is given.
- It never overwrites a file it did not write, even with ``force``: a file of the report
  may replace only a file the marker lists with the digest it has now (so a file the user
  edited since is kept, and the run refuses with its name). It never deletes a file of
  the user's, and it replaces only regular files (never a link, a folder, a FIFO or a
  device).
- All or nothing: every file is first written into a hidden staging folder; a new report
  folder then appears by one rename, and an existing one has its files swapped in with
  SIGINT, SIGTERM and SIGHUP held back, then the staging folder is removed. A run that
  fails (an error, Ctrl-C or SIGTERM) leaves the old report, or no folder at all; never a
  mix of old and new files, never a folder holding only a marker, never a hidden
  temporary file. Errors name the user's path, never a temporary one.

A marker written by railride 0.1.0 lists no files; it stands for the file names of a
0.1.0 report (:data:`LEGACY_FILES`), whose contents cannot be checked.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import FrameType

from railride.errors import ParameterError

__all__ = [
    "LEGACY_FILES",
    "MARKER_NAME",
    "Marker",
    "check_folder",
    "marker_text",
    "read_marker",
    "write_folder",
]

MARKER_NAME = ".railride-report"
"""File that marks a folder as holding a report railride wrote, and lists its files."""

_MARKER_HEADER = (
    "This folder holds a report written by `railride report`.\n"
    "railride may replace the files listed below, which it wrote (SHA-256, name); it never\n"
    "overwrites or deletes any other file, nor a listed file changed since.\n"
    "files:\n")

_FIGURES_0_1 = ("geometric_filter", "partial_responses", "response_functions",
                "acceleration_psd", "comfort_vs_speed", "sperling_vs_speed")
LEGACY_FILES = frozenset(
    ["index.html", "vehicle.csv", "modes.csv", "comfort.csv"]
    + [f"{name}.{ext}" for name in _FIGURES_0_1 for ext in ("png", "svg", "csv")])
"""Files of a railride 0.1.0 report, whose marker listed none [-]."""

_STAGING_PREFIX = ".railride-staging-"
_HELD_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                      if hasattr(signal, name))


@dataclass(frozen=True)
class Marker:
    """What the marker file of a report folder says.

    Attributes
    ----------
    digests : dict of str to frozenset of str
        For every file railride wrote, the SHA-256 digests (hex) it may have; empty sets
        for a 0.1.0 marker, which recorded none [-].
    legacy : bool
        The marker was written by railride 0.1.0 (no file list) [-].
    """

    digests: dict[str, frozenset[str]]
    legacy: bool = False

    def owns(self, path: Path) -> bool:
        """Whether the file ``path`` in the folder is one railride wrote, unchanged since."""
        allowed = self.digests.get(path.name)
        if allowed is None:
            return False
        return self.legacy or _digest(path.read_bytes()) in allowed


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def marker_text(digests: Mapping[str, frozenset[str] | set[str]]) -> str:
    """The marker file's text for ``digests`` (file name → SHA-256 digests), sorted."""
    lines = [f"{d}  {name}\n" for name in sorted(digests) for d in sorted(digests[name])]
    return _MARKER_HEADER + "".join(lines)


def read_marker(folder: str | Path) -> Marker | None:
    """Read the marker of ``folder``; None if it has none.

    Raises
    ------
    ParameterError
        If the marker is not a regular file or cannot be read as one railride wrote.
    """
    path = Path(folder) / MARKER_NAME
    try:
        mode = path.lstat().st_mode
    except FileNotFoundError:
        return None
    if not stat.S_ISREG(mode):
        raise ParameterError(f"output folder {str(folder)!r}: {MARKER_NAME} is not a regular "
                             "file; expected the marker railride writes (choose another -o)")
    text = path.read_text(encoding="utf-8", errors="replace")
    if "\nfiles:\n" not in text:
        return Marker({name: frozenset() for name in LEGACY_FILES}, legacy=True)
    digests: dict[str, set[str]] = {}
    for line in text.split("\nfiles:\n", 1)[1].splitlines():
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64 or not name or "/" in name:
            raise ParameterError(f"output folder {str(folder)!r}: {MARKER_NAME} is damaged "
                                 f"(line {line[:40]!r}); expected 'SHA-256  name' lines "
                                 "(choose another -o)")
        digests.setdefault(name, set()).add(digest)
    return Marker({k: frozenset(v) for k, v in digests.items()})


# --------------------------------------------------------------------------- rules
def check_folder(out_dir: str | Path, names: frozenset[str] | set[str], *,
                 force: bool = False) -> Marker | None:
    """Check that a report with files ``names`` may be written into ``out_dir``.

    Writes nothing; :func:`write_folder` checks again before it writes.

    Parameters
    ----------
    out_dir : str or Path
        The report folder; it need not exist [-].
    names : set of str
        File names the report will write (no folders) [-].
    force : bool
        Allow an existing non-empty folder without the marker (adding files only) [-].

    Returns
    -------
    Marker or None
        The folder's marker, or None for a new, empty or (with ``force``) foreign folder.

    Raises
    ------
    ParameterError
        If ``out_dir`` is not a folder, or a non-empty folder without the marker and
        ``force`` is false, or holds a file of the same name as one of ``names`` that
        railride did not write (or that changed since).
    """
    folder = Path(out_dir)
    if not folder.exists() and not folder.is_symlink():
        return None
    if not folder.is_dir():
        raise ParameterError(f"output folder {str(folder)!r} is a file; expected a folder "
                             "name (new, empty or an earlier railride report)")
    marker = read_marker(folder)
    if marker is None and any(folder.iterdir()) and not force:
        raise ParameterError(
            f"output folder {str(folder)!r} is not empty and was not created by "
            "railride report (no .railride-report marker); refusing to write into it "
            "(choose another -o, or use --force to add the report's files; nothing is "
            "deleted or overwritten)")
    foreign = []
    for name in sorted(names):
        path = folder / name
        if not path.exists() and not path.is_symlink():
            continue
        if not (stat.S_ISREG(path.lstat().st_mode) and marker is not None
                and marker.owns(path)):
            foreign.append(name)
    if foreign:
        raise ParameterError(
            f"output folder {str(folder)!r} holds {', '.join(foreign)}, which railride did "
            "not write or which changed since; refusing to overwrite "
            f"{'it' if len(foreign) == 1 else 'them'}, even with --force (move "
            f"{'it' if len(foreign) == 1 else 'them'} away, or choose another -o)")
    return marker


# --------------------------------------------------------------------------- writing
class _Terminated(BaseException):
    """SIGTERM arrived while the report was being written (turned into a clean exit)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


@contextlib.contextmanager
def _sigterm_as_exception() -> Iterator[None]:
    """Turn SIGTERM into :class:`_Terminated` so that ``finally`` blocks clean up.

    Once the block has been left (its clean-up done), the signal is raised again with the
    disposition it had before, so the process ends as SIGTERM would have ended it.
    Outside the main thread signals cannot be handled and nothing changes.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:  # noqa: ARG001 (signal API)
        raise _Terminated(signum)

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    except _Terminated:
        signal.signal(signal.SIGTERM, previous)
        signal.raise_signal(signal.SIGTERM)
        raise  # only reached if the previous disposition ignores SIGTERM
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold back SIGINT, SIGTERM and SIGHUP until the block ends, then deliver them.

    Python runs signal handlers in the main thread, whichever thread the signal reached
    (a mask would not do: numpy's BLAS threads would take the signal), so the handlers
    installed here only note the signal; it is raised again, for the handlers that were
    in place before, once the block is complete.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []

    def note(signum: int, frame: FrameType | None) -> None:  # noqa: ARG001 (signal API)
        pending.append(signum)

    previous = {signum: signal.signal(signum, note) for signum in _HELD_SIGNALS}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(pending):
            signal.raise_signal(signum)


def _write_file(path: Path, data: bytes) -> None:
    """Write one file of the staging folder (ordinary rights: 0666 less the umask)."""
    with open(path, "xb") as handle:
        handle.write(data)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _os_error(exc: OSError, folder: Path) -> OSError:
    """``exc`` re-worded with the user's folder instead of any temporary name."""
    return OSError(exc.errno, f"cannot write the report into {str(folder)!r}: "
                              f"{exc.strerror or exc}")


def _stage(parent: Path, prefix: str, files: Mapping[str, bytes],
           digests: Mapping[str, set[str]]) -> Path:
    staging = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    try:
        for name, data in files.items():
            _write_file(staging / name, data)
        _write_file(staging / MARKER_NAME, marker_text(digests).encode("utf-8"))
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return staging


def write_folder(out_dir: str | Path, files: Mapping[str, bytes], *,
                 force: bool = False) -> Path:
    """Write ``files`` into the report folder ``out_dir``, all or nothing.

    Applies the rules of this module (see :func:`check_folder`); the marker
    :data:`MARKER_NAME` is written with them and lists the files railride wrote there.

    Parameters
    ----------
    out_dir : str or Path
        The report folder; created with its parents if missing [-].
    files : mapping of str to bytes
        File name (no folder) → content [-].
    force : bool
        Allow an existing non-empty folder without the marker (adding files only) [-].

    Returns
    -------
    Path
        The folder.

    Raises
    ------
    ParameterError
        As :func:`check_folder`; nothing is written then.
    OSError
        If the disk refuses; the message names ``out_dir``. Nothing is left behind.
    """
    folder = Path(out_dir)
    bad = [n for n in files if n != Path(n).name or n in (MARKER_NAME, "", ".", "..")]
    if bad:
        raise ParameterError(f"report file names {bad!r}: expected plain file names")
    new = {name: _digest(data) for name, data in files.items()}
    with _sigterm_as_exception():
        marker = check_folder(folder, set(files), force=force)
        try:
            if not folder.exists():
                _write_new(folder, files, new)
            else:
                _write_existing(folder, files, new, marker)
        except OSError as exc:
            raise _os_error(exc, folder) from None
    return folder


def _write_new(folder: Path, files: Mapping[str, bytes], new: Mapping[str, str]) -> None:
    """A new folder: stage it beside, then one rename makes it appear complete."""
    created = []
    parent = folder.parent
    while not parent.exists():
        created.append(parent)
        parent = parent.parent
    try:
        for path in reversed(created):
            path.mkdir()
        staging = _stage(folder.parent, f".{folder.name}{_STAGING_PREFIX}", files,
                         {k: {v} for k, v in new.items()})
        try:
            os.chmod(staging, 0o777 & ~_umask())  # mkdtemp makes 0700
            with _signals_held():
                _rename(staging, folder)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
    except BaseException:
        for path in created:  # innermost first; only the folders made here, if still empty
            with contextlib.suppress(OSError):
                path.rmdir()
        raise


def _write_existing(folder: Path, files: Mapping[str, bytes], new: Mapping[str, str],
                    marker: Marker | None) -> None:
    """An existing folder: stage inside it, then swap the files in with signals held.

    The marker is replaced first by one listing the old and the new digest of every file
    swapped, so that even a kill -9 half-way leaves a folder railride recognises as its
    own; it lists only the new digests once every file is in place.
    """
    marker_path = folder / MARKER_NAME
    old_marker = marker_path.read_bytes() if marker is not None else None
    kept: dict[str, set[str]] = {}
    if marker is not None:
        for name, digests in marker.digests.items():
            path = folder / name
            if path.is_file() and not path.is_symlink():
                kept[name] = ({_digest(path.read_bytes())} if marker.legacy else set(digests))
    during = {k: set(v) for k, v in kept.items()}
    for name, digest in new.items():
        during.setdefault(name, set()).add(digest)
    final = {**kept, **{k: {v} for k, v in new.items()}}
    staging = _stage(folder, _STAGING_PREFIX, files, final)
    try:
        old = staging / ".old"
        old.mkdir()
        _write_file(staging / ".during", marker_text(during).encode("utf-8"))
        if old_marker is not None:
            _write_file(staging / ".before", old_marker)
        with _signals_held():
            moved: list[str] = []
            try:
                _rename(staging / ".during", marker_path)
                for name in files:
                    if (folder / name).exists():
                        _rename(folder / name, old / name)
                    moved.append(name)
                    _rename(staging / name, folder / name)
                _rename(staging / MARKER_NAME, marker_path)
            except BaseException:
                for name in reversed(moved):  # put the old report back as it was
                    with contextlib.suppress(OSError):
                        os.replace(folder / name, staging / name)
                    with contextlib.suppress(OSError):
                        os.rename(old / name, folder / name)
                with contextlib.suppress(OSError):
                    if old_marker is None:
                        marker_path.unlink()
                    else:
                        os.replace(staging / ".before", marker_path)
                raise
            finally:
                shutil.rmtree(staging, ignore_errors=True)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _rename(source: Path, destination: Path) -> None:
    """``os.replace`` (one place, so that tests can interrupt the swap)."""
    os.replace(source, destination)
