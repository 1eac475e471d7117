"""Writing results to files safely: never over a user's file, never half-written.

Every writer in railride goes through :func:`safe_output`. It

* refuses a path that exists (a dangling symbolic link counts) unless ``overwrite`` is
  given, and refuses always a path that is not a regular file (a folder, a named pipe, a
  device such as ``/dev/null``, a socket, or a link to one);
* writes to a hidden temporary ``.NAME.*.part`` file in the same folder and moves it into
  place only once the content is complete;
* removes that temporary file when the block fails, is interrupted (Ctrl-C) or the process
  receives SIGTERM (while a file is being written, SIGTERM raises ``SystemExit(143)`` in
  the main thread so that the clean-up runs; an application's own SIGTERM handler is left
  alone);
* names the user's path, never the temporary one, in its errors.

:func:`write_csv` and :func:`write_table` write equal-length columns with a one-line
header, numbers as ``%.12g``, and refuse a NaN or an infinity (naming the column and row)
before anything is written: a non-finite number in a result is a failed computation, never
data. Two exceptions: a column that is NaN in every row is a measure that was not computed
(e.g. not requested, or an axis the record lacks) and is written as ``nan`` as before; and a
column the caller names in ``allow_infinite`` may hold ±inf (the PSD of a track spectrum
that diverges at 0 Hz, S ∝ Ω⁻², is +inf there by definition).
"""

from __future__ import annotations

import contextlib
import csv
import errno
import io
import os
import signal
import stat
import tempfile
import threading
from collections.abc import Collection, Iterator, Mapping, Sequence
from pathlib import Path
from types import FrameType
from typing import IO, Any

import numpy as np

from railride import validation
from railride.errors import DataFileError, ParameterError
from railride.threads import map_in_two_threads

__all__ = ["CSV_NUMBER_FORMAT", "RECORD_DIGITS", "check_output", "format_record_rows",
           "read_text_file", "safe_output",
           "table_columns", "write_csv", "write_parquet", "write_record_csv",
           "write_record_table", "write_table"]

CSV_NUMBER_FORMAT = "%.12g"
"""printf format of every number railride writes to a CSV file (12 significant digits)."""

_ROWS_PER_BLOCK = 4096
"""Rows formatted by one string operation in :func:`write_table`."""

RECORD_DIGITS = 13
"""Significant digits of the numbers :func:`write_record_csv` writes [-]: a value read back
differs from the one written by at most half a unit in the 13th digit, 5e-13 relative."""

_RECORD_ROWS_PER_BLOCK = 4096
"""Rows formatted at once by :func:`format_record_rows` (work arrays of ~0.3 MB that stay
in the cache and in the allocator's free lists: larger blocks measured slower)."""

_RECORD_BLOCKS_PER_WRITE = 8
"""Blocks per batch: the batches are formatted on two threads (alternately by the caller
and a helper, :func:`railride.threads.map_in_two_threads`) and written in order."""

_RECORD_WIDTH = 24
"""Bytes reserved per number by :func:`format_record_rows`: sign, digit, point, pad,
12 digits (three aligned 4-byte groups), 'e', exponent sign, 3 digits, separator, pad."""

_SIGTERM_EXIT_STATUS = 128 + signal.SIGTERM
"""Exit status of a process ended by SIGTERM, as the shells report it."""

_KINDS = ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))

_WRITE_ERRNOS = frozenset(getattr(errno, name) for name in
                          ("ENOSPC", "EDQUOT", "EFBIG", "EIO", "EROFS") if hasattr(errno, name))
"""Errors of writing to the open file (it names no file): reported with the user's path."""

_sigterm_lock = threading.Lock()
_sigterm_users = 0
_creating = False
"""True while a part file is being created: a SIGTERM then waits until its name is known."""
_pending = False
"""A SIGTERM arrived while a part file was being created."""


def _raise_system_exit(signum: int, frame: FrameType | None) -> None:  # noqa: ARG001 (signal API)
    """SIGTERM handler while a part file is open: unwind, so that it is removed.

    Blocking SIGTERM in the main thread is not enough while the file is created: the
    kernel may deliver it to another thread (a BLAS worker), and Python then runs this
    handler in the main thread inside ``mkstemp``, before the file's name is known. Such a
    signal is noted and raised as soon as the name is known (:func:`_raise_pending`).
    """
    global _pending
    if _creating:
        _pending = True
        return
    raise SystemExit(_SIGTERM_EXIT_STATUS)


def _raise_pending() -> None:
    """End the creation window; raise a SIGTERM that arrived during it."""
    global _creating, _pending
    _creating = False
    if _pending:
        _pending = False
        raise SystemExit(_SIGTERM_EXIT_STATUS)


@contextlib.contextmanager
def _sigterm_unwinds() -> Iterator[None]:
    """While the block runs, SIGTERM raises SystemExit(143) instead of killing at once.

    Only in the main thread (where Python delivers signals), and only if SIGTERM has its
    default disposition (an application that handles SIGTERM itself is left alone).
    Nested blocks share one installation.
    """
    global _sigterm_users
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    installed = False
    with _sigterm_lock:
        if _sigterm_users > 0 or signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
            if _sigterm_users == 0:
                signal.signal(signal.SIGTERM, _raise_system_exit)
            _sigterm_users += 1
            installed = True
    try:
        yield
    finally:
        if installed:
            with _sigterm_lock:
                _sigterm_users -= 1
                if _sigterm_users == 0:
                    signal.signal(signal.SIGTERM, signal.SIG_DFL)


@contextlib.contextmanager
def _sigterm_deferred() -> Iterator[None]:
    """Hold SIGTERM back during the block (where a temporary file is created)."""
    block = getattr(signal, "pthread_sigmask", None)
    if block is None or threading.current_thread() is not threading.main_thread():
        yield
        return
    global _creating
    previous = block(signal.SIG_BLOCK, {signal.SIGTERM})
    _creating = True
    try:
        yield
    finally:
        _creating = False
        block(signal.SIG_SETMASK, previous)


def _kind(mode: int) -> str | None:
    """What a non-regular, non-folder file is, or None for a regular file."""
    return next((name for test, name in _KINDS if test(mode)), None)


def _check_destination(path: Path, overwrite: bool) -> None:
    """Refuse a folder, a special file, and an existing path without ``overwrite``."""
    try:
        link = os.lstat(path)  # does not follow links: a dangling link exists
    except FileNotFoundError:
        return
    except NotADirectoryError:
        raise ParameterError(
            f"output {str(path)!r}: a parent of it is a file, not a folder; expected a path "
            "in an existing folder"
        ) from None
    try:
        target: os.stat_result | None = os.stat(path)
    except OSError:  # a dangling (or looping) symbolic link
        target = None
    if target is not None and stat.S_ISDIR(target.st_mode):
        raise ParameterError(f"output {str(path)!r} is a folder; expected a file name")
    kind = None if target is None else _kind(target.st_mode)
    if kind is not None:
        via = " (through a symbolic link)" if stat.S_ISLNK(link.st_mode) else ""
        raise ParameterError(
            f"output {str(path)!r} is {kind}{via}, not a regular file; refusing to replace "
            "it (even with --force): expected a regular file name"
        )
    if not overwrite:
        what = (" as a symbolic link to a missing file" if target is None
                else " as a symbolic link" if stat.S_ISLNK(link.st_mode) else "")
        raise ParameterError(
            f"output {str(path)!r} exists already{what}; refusing to overwrite it "
            "(use --force)"
        )


def check_output(path: str | os.PathLike[str], *, overwrite: bool = False) -> None:
    """Refuse ``path`` as an output now, before a long computation, as :func:`safe_output` would.

    Raises
    ------
    ParameterError
        If ``path`` is a folder or a special file, or exists and ``overwrite`` is false.
    """
    _check_destination(Path(path), overwrite)


def _renamed(exc: OSError, path: Path) -> OSError:
    """The same error, naming the user's path instead of the temporary file."""
    return type(exc)(exc.errno, exc.strerror or str(exc), str(path))


@contextlib.contextmanager
def safe_output(path: str | os.PathLike[str], *, overwrite: bool = False,
                mode: str = "w") -> Iterator[IO[Any]]:
    """Open a temporary file that replaces ``path`` atomically when the block succeeds.

    Parameters
    ----------
    path : str or path-like
        Destination. A symbolic link to a regular file (given ``overwrite``) is replaced
        by the new file; the file it pointed to is left as it was.
    overwrite : bool
        Allow replacing an existing regular file or symbolic link (``--force`` on the
        command line).
    mode : {"w", "wb"}
        Text (UTF-8, newline line ends, no translation) or binary.

    Yields
    ------
    file object
        The open temporary file.

    Raises
    ------
    ParameterError
        If ``path`` exists (a dangling symbolic link included) and ``overwrite`` is false;
        if it is a folder, a named pipe, a device, a socket or a link to one (whatever
        ``overwrite``); or if its folder is missing.
    OSError
        If the file cannot be created, written or moved into place; the message names
        ``path``.
    """
    path = Path(path)
    _check_destination(path, overwrite)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError(f"output {str(path)!r}: folder {str(folder)!r} does not exist")
    binary = "b" in mode
    with _sigterm_unwinds():
        tmp: str | None = None
        body_done = False
        try:
            with _sigterm_deferred():
                fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part",
                                           dir=folder)
                _raise_pending()  # tmp is known: a SIGTERM noted meanwhile unwinds now
            with (os.fdopen(fd, mode) if binary
                  else os.fdopen(fd, mode, newline="", encoding="utf-8")) as handle:
                yield handle
                body_done = True  # errors from here on are ours (flush, chmod, replace)
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give ordinary rights
            os.replace(tmp, path)
            tmp = None
        except BaseException as exc:
            if tmp is not None:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(tmp)
            if isinstance(exc, OSError) and (
                    body_done or tmp is None or tmp in (exc.filename, exc.filename2)
                    or (exc.filename is None and exc.errno in _WRITE_ERRNOS)):
                raise _renamed(exc, path) from None
            raise


def read_text_file(path: str | os.PathLike[str], what: str) -> tuple[Path, str]:
    """The path and UTF-8 text (a byte-order mark dropped) of an existing regular file.

    Parameters
    ----------
    path : str or path-like
        The file.
    what : str
        What it should be, for the message (e.g. ``"a CSV file of a track spectrum"``).

    Raises
    ------
    DataFileError
        Naming a directory or a device as such, a missing file as missing, and a file
        that cannot be read or is not UTF-8 text.
    """
    file = Path(path)
    if not file.is_file():  # a directory or a device is named as such, not as missing
        found = ("a directory" if file.is_dir() else "not a regular file" if file.exists()
                 else validation.MISSING)
        raise validation.error(str(file), found, f"an existing {what}",
                               hint="the file does not exist" if found is validation.MISSING
                               else None, kind=DataFileError)
    try:
        return file, file.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise validation.error(str(file), "(unreadable)", "a CSV file of UTF-8 text",
                               hint=str(exc), kind=DataFileError) from exc


def _check_table_shape(header: Sequence[str], columns: Sequence[np.ndarray]) -> None:
    """One or more columns of equal lengths, one name per column."""
    lengths = [len(c) for c in columns]
    if len(set(lengths)) != 1:
        raise validation.error("columns", columns, "one or more columns of equal lengths",
                               hint=f"their lengths are {lengths}")
    if len(header) != len(columns):
        raise validation.error("header", list(header), f"one name per column ({len(columns)})")


def _not_finite(name: str, value: float, row: int) -> ParameterError:
    """The error for a NaN or an infinity at ``row`` of column ``name``."""
    return validation.error(
        f"column {name!r}", value,
        "finite numbers (railride writes no NaN or infinity; the computation failed "
        "there, e.g. a singular or overflowing solve for an extreme input)", index=(row,))


def _as_data(header: Sequence[str], columns: Sequence[np.ndarray],
             allow_infinite: Collection[str] = ()) -> np.ndarray:
    _check_table_shape(header, columns)
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    bad = ~np.isfinite(data)
    if np.any(bad):
        allowed = np.array([name in allow_infinite for name in header])
        nan = np.isnan(data)
        not_computed = np.all(nan, axis=0)           # a whole column of NaN: not computed
        bad &= (nan & ~not_computed[None, :]) | (~nan & ~allowed[None, :])
    if np.any(bad):
        row, col = (int(i[0]) for i in np.nonzero(bad.T)[::-1])
        raise _not_finite(header[col], float(data[row, col]), row)
    return data


def _record_columns(header: Sequence[str], columns: Sequence[np.ndarray]) -> list[np.ndarray]:
    """The columns of a record as 1-D float64 arrays, checked, without stacking them.

    Equal lengths, one per name, every value finite (a column of NaN included: the record
    formats have no "not computed"); the error names the first column holding a NaN or an
    infinity and its first such row, as :func:`_as_data` does.
    """
    _check_table_shape(header, columns)
    arrays = [np.ascontiguousarray(c, dtype=np.float64) for c in columns]
    shapes = [a.shape for a in arrays]
    if any(len(shape) != 1 for shape in shapes):
        raise validation.error("column shapes", shapes, "one 1-D array (shape (n,)) per name")
    for name, a in zip(header, arrays, strict=True):
        finite = np.isfinite(a)
        if not finite.all():
            row = int(np.argmin(finite))
            raise _not_finite(name, float(a[row]), row)
    return arrays


def write_table(handle: IO[str], header: Sequence[str] | Mapping[str, np.ndarray],
                columns: Sequence[np.ndarray] | None = None, *,
                allow_infinite: Collection[str] = (), header_line: bool = True) -> None:
    """Write equal-length columns as CSV text to an open stream (e.g. ``sys.stdout``).

    The same text as :func:`numpy.savetxt` with ``fmt="%.12g"`` after a header line, in
    blocks of rows formatted by one string operation each (about 1.5 times faster).

    Parameters
    ----------
    handle : text stream
        Where to write.
    header : sequence of str, or mapping of str to array_like
        Column names, written as one CSV line; or the whole table (a ``to_table()``).
    columns : sequence of array_like, optional
        One 1-D array per name, of equal lengths (omitted with a mapping).
    allow_infinite : collection of str, optional
        Columns where ±inf (never NaN) is a legitimate value and is written as ``inf``.
    header_line : bool, optional
        Write the header line; False appends rows to a table already begun (a table
        written in blocks, :func:`railride.pipeline.sweep.write_sweep`).

    Raises
    ------
    ParameterError
        If the columns do not match the header or differ in length, or hold a NaN (in a
        column not NaN throughout) or an infinity (outside ``allow_infinite``); nothing is
        written then.
    """
    header, columns = table_columns(header, columns)
    _write_rows(handle, header, _as_data(header, columns, allow_infinite), header_line)


def _write_rows(handle: IO[str], header: Sequence[str], data: np.ndarray,
                header_line: bool = True) -> None:
    if header_line:
        csv.writer(handle, lineterminator="\n").writerow(header)
    line = ",".join([CSV_NUMBER_FORMAT] * data.shape[1]) + "\n"
    for start in range(0, data.shape[0], _ROWS_PER_BLOCK):
        block = data[start:start + _ROWS_PER_BLOCK]
        handle.write((line * block.shape[0]) % tuple(block.ravel().tolist()))


def table_columns(header: Sequence[str] | Mapping[str, np.ndarray],
                  columns: Sequence[np.ndarray] | None) -> tuple[list[str], list[np.ndarray]]:
    """Header and columns of a table given as names and columns, or as one mapping.

    The mapping form is what every result's ``to_table()`` returns (name -> column).
    """
    if isinstance(header, Mapping):
        if columns is not None:
            raise validation.error("columns", columns, "no columns beside a table mapping")
        return list(header), list(header.values())
    if columns is None:
        raise validation.error("columns", columns, "one column per header name")
    return list(header), list(columns)


def write_csv(path: str | os.PathLike[str], header: Sequence[str] | Mapping[str, np.ndarray],
              columns: Sequence[np.ndarray] | None = None, *, overwrite: bool = False,
              allow_infinite: Collection[str] = ()) -> None:
    """Write equal-length columns to a CSV file with a one-line header.

    Numbers are written with 12 significant digits (``%.12g``); the file is written
    through :func:`safe_output`.

    Parameters
    ----------
    path : str or path-like
        Destination (must not exist unless ``overwrite``).
    header : sequence of str, or mapping of str to array_like
        Column names; or the whole table, name -> column (a result's ``to_table()``).
    columns : sequence of array_like, optional
        One 1-D array per name, of equal lengths (omitted with a mapping).
    overwrite : bool, optional
        Allow replacing an existing regular file.
    allow_infinite : collection of str, optional
        As in :func:`write_table`.

    Raises
    ------
    ParameterError
        As :func:`write_table`, before the file is created.
    """
    header, columns = table_columns(header, columns)
    data = _as_data(header, columns, allow_infinite)  # checked before the file is created
    with safe_output(path, overwrite=overwrite) as handle:
        _write_rows(handle, header, data)


def _word(text: bytes) -> int:
    """Four ASCII bytes as the uint32 numpy stores them (native byte order)."""
    return int(np.frombuffer(text, dtype=np.uint32)[0])


_EXPONENT_OFFSET = 400
"""Index of exponent 0 in the exponent tables (decimal exponents run from -324 to 308)."""


def _record_tables() -> dict[str, np.ndarray]:
    """Look-up tables of :func:`format_record_rows` (built once, at import, by numpy).

    ``lead``: the word pad + "-d." for the leading digit d; ``groups``: the four ASCII
    digits of 0000…9999; ``zeros``: their trailing zeros (4 for 0000); ``exponent``: the
    word "e±to" (or "e±ht" for a three-digit exponent) and ``ones``: the last exponent
    digit, for exponents −400…400; ``powers``: 10^k [-], k = −400…400 (0 and inf beyond
    the double range); ``keep``: which of the 24 bytes of a number are written, for each
    (sign, fraction digits 0…12, 3-digit exponent) and for zero.
    """
    numbers = np.arange(10000)
    digits = np.stack([numbers // 1000, numbers // 100 % 10, numbers // 10 % 10, numbers % 10],
                      axis=1).astype(np.uint8) + ord("0")
    zeros = np.zeros(10000, dtype=np.int8)
    zeros[0] = 4
    for k, step in ((1, 10), (2, 100), (3, 1000)):
        zeros[(numbers % step == 0) & (numbers != 0)] = k
    exponents = np.arange(-_EXPONENT_OFFSET, _EXPONENT_OFFSET + 1)
    size = np.abs(exponents)
    exponent = np.array([_word(b"e" + (b"-" if v < 0 else b"+") + bytes(
        [48 + a // 100 % 10, 48 + a // 10 % 10] if a >= 100 else [48 + a // 10 % 10, 48 + a % 10]))
                         for v, a in zip(exponents, size, strict=True)], dtype=np.uint32)
    with np.errstate(over="ignore", under="ignore"):
        powers = 10.0 ** exponents.astype(float)
    # byte layout: 0 pad, 1 '-', 2 digit, 3 '.', 4-15 fraction, 16-19 "e±to" (or "e±ht"),
    # 20 ',' (or the exponent's last digit o), 21 ',': a number's bytes are one run, unless
    # its fraction has trailing zeros (a boolean index copies a run at a time)
    keep = np.zeros((2, 13, 2, _RECORD_WIDTH), dtype=bool)
    for negative in (0, 1):
        for fraction in range(13):
            for big in (0, 1):
                row = keep[negative, fraction, big]
                row[1] = bool(negative)
                row[2] = True
                row[3] = fraction > 0
                row[4:4 + fraction] = True
                row[16:21] = True
                row[21] = bool(big)
    zero = np.zeros((1, _RECORD_WIDTH), dtype=bool)
    zero[0, [2, 20]] = True
    return {"lead": np.array([_word(b" -" + bytes([48 + d]) + b".") for d in range(10)],
                             dtype=np.uint32),
            "groups": np.ascontiguousarray(digits).view(np.uint32).ravel(), "zeros": zeros,
            "exponent": exponent, "ones": (size % 10 + ord("0")).astype(np.uint8),
            "powers": powers, "keep": np.vstack([keep.reshape(-1, _RECORD_WIDTH), zero])}


_TABLES = _record_tables()

_SEPARATORS = tuple(int(np.frombuffer(pair, dtype=np.uint16)[0]) for pair in (b",,", b"\n\n"))
"""Bytes 20-21 of a number (",," or two line feeds) as the uint16 numpy stores them."""


def format_record_rows(data: np.ndarray) -> bytes:
    r"""CSV rows of finite numbers with 13 significant digits, formatted by numpy at once.

    Each number is written as ``[-]d[.ddd…]e±XX`` (scientific, the mantissa's trailing
    zeros dropped: ``5e-03``, ``-1.25e+00``; zero as ``0``), rounded to
    :data:`RECORD_DIGITS` significant digits, so that ``float(text)`` differs from the
    value by at most 5e-13 relative (half a unit of the 13th digit, plus a few ulp of the
    scaling by a power of ten). Python's ``float``, numpy, pandas and pyarrow read it.

    Parameters
    ----------
    data : numpy.ndarray
        Finite numbers, shape (rows, columns) (checked by the callers).

    Returns
    -------
    bytes
        The rows, numbers separated by ``,``, each row ended by a line feed.
    """
    return _record_text(data).tobytes()


def _record_text(data: np.ndarray) -> np.ndarray:
    """The text of :func:`format_record_rows` as a uint8 array (written without a copy)."""
    tables = _TABLES
    cols = data.shape[1]
    x = np.ascontiguousarray(data, dtype=float).ravel()
    n = x.size
    a = np.abs(x)
    zero = a == 0.0
    has_zero = bool(zero.any())
    if has_zero:
        a[zero] = 1.0
    e = np.log10(a)
    np.floor(e, out=e)
    e = e.astype(np.int64)
    m = _mantissa(a, e)
    low, high = 10 ** (RECORD_DIGITS - 1), 10 ** RECORD_DIGITS
    for fix, shift in ((m >= high, 1), (m < low, -1)):  # log10 one off at a power of ten
        if np.any(fix):
            e[fix] += shift
            m[fix] = _mantissa(a[fix], e[fix])
    # np.take, not fancy indexing, for the table look-ups: the same values, 2-10x faster
    lead = m // 10**12
    rest = m - lead * 10**12
    g1 = rest // 10**8
    rest -= g1 * 10**8
    g2 = rest // 10**4
    g3 = rest - g2 * 10**4
    index = e + _EXPONENT_OFFSET
    buf = np.empty((n, _RECORD_WIDTH), dtype=np.uint8)
    words = buf.view(np.uint32)
    groups = tables["groups"]
    words[:, 0] = np.take(tables["lead"], lead)
    words[:, 1] = np.take(groups, g1)
    words[:, 2] = np.take(groups, g2)
    words[:, 3] = np.take(groups, g3)
    words[:, 4] = np.take(tables["exponent"], index)
    pairs = buf.view(np.uint16)  # bytes 20-21 as one uint16: two separators at once
    pairs[:, 10] = _SEPARATORS[0]
    pairs[cols - 1::cols, 10] = _SEPARATORS[1]  # the last number of each row
    big = np.abs(e) >= 100
    if big.any():  # e±ht: the last digit before the separator
        buf[big, 20] = np.take(tables["ones"], index[big])
    # fraction digits kept: 12 minus the trailing zeros of the groups g1 g2 g3
    zeros = tables["zeros"]
    dropped = np.take(zeros, g3)
    empty = g3 == 0
    if empty.any():  # whole arrays, not the subsets: 2x faster where a column is time
        empty_too = np.take(zeros, g2)
        empty_too *= empty
        dropped += empty_too
        empty &= g2 == 0
        empty_too = np.take(zeros, g1)
        empty_too *= empty
        dropped += empty_too
    # the row of the keep table: (negative * 13 + fraction) * 2 + 3-digit exponent, in int8
    code = (x < 0.0).view(np.int8) * np.int8(26)
    code += np.int8(24)
    code -= dropped
    code -= dropped
    code += big
    if has_zero:
        code[zero] = 2 * 13 * 2
        buf[zero, 2] = ord("0")
    keep = np.take(tables["keep"], code, axis=0)
    # a boolean index copies each run of kept bytes at once (np.compress lists the indices)
    return buf.ravel()[keep.ravel()]


def _mantissa(a: np.ndarray, e: np.ndarray) -> np.ndarray:
    """round(a · 10^(12 − e)) as int64, the scale split in two factors (no overflow) [-]."""
    power = (RECORD_DIGITS - 1) - e
    half = power // 2
    powers = _TABLES["powers"]
    scaled = a * np.take(powers, half + _EXPONENT_OFFSET)
    scaled *= np.take(powers, power - half + _EXPONENT_OFFSET)
    return np.rint(scaled, out=scaled).astype(np.int64)


def write_record_table(handle: IO[str] | IO[bytes],
                       header: Sequence[str] | Mapping[str, np.ndarray],
                       columns: Sequence[np.ndarray] | None = None) -> None:
    """Write finite, equal-length columns as CSV (:func:`format_record_rows`) to a stream.

    The fast form of :func:`write_table` for long records (a simulation's time histories):
    13 significant digits in scientific notation, formatted by numpy in blocks of rows.

    Parameters
    ----------
    handle : text or binary stream
        Where to write (``sys.stdout`` or an open file).
    header : sequence of str, or mapping of str to array_like
        Column names; or the whole table (a ``to_table()``).
    columns : sequence of array_like, optional
        One 1-D array per name, of equal lengths (omitted with a mapping).

    Raises
    ------
    ParameterError
        If the columns do not match the header, differ in length or hold a NaN or an
        infinity; nothing is written then.
    """
    header, columns = table_columns(header, columns)
    _write_record_rows(handle, header, _record_columns(header, columns))


def _write_record_rows(handle: IO[str] | IO[bytes], header: Sequence[str],
                       columns: Sequence[np.ndarray]) -> None:
    text = isinstance(handle, io.TextIOBase) or not isinstance(
        handle, (io.RawIOBase, io.BufferedIOBase))
    line = io.StringIO()
    csv.writer(line, lineterminator="\n").writerow(header)
    first = line.getvalue().encode("utf-8")
    handle.write(first.decode("utf-8") if text else first)  # type: ignore[arg-type]
    rows = _RECORD_ROWS_PER_BLOCK
    batch = rows * _RECORD_BLOCKS_PER_WRITE

    n_rows = columns[0].size

    def formatted(start: int) -> list[np.ndarray]:
        stop = min(start + batch, n_rows)
        # the rows of a block stacked there (the whole table stacked at once was 15 MB more
        # for a 20-minute record)
        return [_record_text(np.column_stack([c[i:i + rows] for c in columns]))
                for i in range(start, stop, rows)]

    # the batches formatted on two threads, written in order as they come
    for blocks in map_in_two_threads(formatted, range(0, n_rows, batch)):
        if text:
            joined = b"".join([block.tobytes() for block in blocks]).decode("ascii")
            handle.write(joined)  # type: ignore[call-overload]
        else:
            for block in blocks:
                handle.write(memoryview(block))  # type: ignore[arg-type]


def write_record_csv(path: str | os.PathLike[str],
                     header: Sequence[str] | Mapping[str, np.ndarray],
                     columns: Sequence[np.ndarray] | None = None, *,
                     overwrite: bool = False) -> None:
    """Write finite columns to a CSV file, 13 significant digits, through :func:`safe_output`.

    Parameters
    ----------
    path : str or path-like
        Destination (must not exist unless ``overwrite``).
    header : sequence of str, or mapping of str to array_like
        Column names; or the whole table, name -> column.
    columns : sequence of array_like, optional
        One 1-D array per name, of equal lengths (omitted with a mapping).
    overwrite : bool, optional
        Allow replacing an existing regular file.

    Raises
    ------
    ParameterError
        As :func:`write_record_table`, before the file is created.
    """
    header, columns = table_columns(header, columns)
    arrays = _record_columns(header, columns)  # checked before the file is created
    with safe_output(path, overwrite=overwrite, mode="wb") as handle:
        _write_record_rows(handle, header, arrays)


def write_parquet(path: str | os.PathLike[str],
                  header: Sequence[str] | Mapping[str, np.ndarray],
                  columns: Sequence[np.ndarray] | None = None, *, overwrite: bool = False,
                  metadata: Mapping[str, str] | None = None) -> None:
    """Write finite columns to a Parquet file (float64, bit-exact) through :func:`safe_output`.

    Parameters
    ----------
    path : str or path-like
        Destination (must not exist unless ``overwrite``).
    header : sequence of str, or mapping of str to array_like
        Column names (units in the names, as in the CSV); or the whole table.
    columns : sequence of array_like, optional
        One 1-D array per name, of equal lengths (omitted with a mapping).
    overwrite : bool, optional
        Allow replacing an existing regular file.
    metadata : mapping of str to str, optional
        Key-value metadata stored in the file's schema (``pyarrow.parquet.read_schema(path)
        .metadata``, keys and values as UTF-8 bytes).

    Raises
    ------
    ParameterError
        As :func:`write_record_table`, before the file is created.
    """
    import pyarrow as pa  # a lazy import (no stubs: pyproject mypy override)
    import pyarrow.parquet as pq

    header, columns = table_columns(header, columns)
    checked = _record_columns(header, columns)  # checked before the file is created
    # from_buffers, not pa.array/pa.table: those probe for pandas objects and import pandas
    # (~0.4 s); a float64 column is a plain buffer
    arrays = [pa.Array.from_buffers(pa.float64(), column.size, [None, pa.py_buffer(column)])
              for column in checked]
    table = pa.Table.from_arrays(arrays, names=list(header))
    if metadata:
        table = table.replace_schema_metadata({str(k): str(v) for k, v in metadata.items()})
    with safe_output(path, overwrite=overwrite, mode="wb") as handle:
        pq.write_table(table, handle, use_dictionary=False)  # floats: a dictionary is waste
