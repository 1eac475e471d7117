"""Writing results to files safely: never over a user's file, never half-written.

Every writer in railride goes through :func:`safe_output`: it refuses an existing path
unless ``overwrite`` is given, writes to a temporary file in the same folder and moves it
into place only once the content is complete.
"""

from __future__ import annotations

import contextlib
import csv
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO

import numpy as np

from railride.errors import ParameterError

__all__ = [
    "safe_output", "write_csv",
]


@contextlib.contextmanager
def safe_output(path: str | Path, *, overwrite: bool = False, mode: str = "w") -> Iterator[IO]:
    """Open a temporary file that replaces ``path`` atomically when the block succeeds.

    Parameters
    ----------
    path : str or Path
        Destination.
    overwrite : bool
        Allow replacing an existing file (``--force`` on the command line).
    mode : {"w", "wb"}
        Text or binary.

    Raises
    ------
    ParameterError
        If ``path`` exists and ``overwrite`` is false, is a folder, or its folder is missing.
    """
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"output {str(path)!r} is a folder; expected a file name")
    if path.exists() and not overwrite:
        raise ParameterError(
            f"output {str(path)!r} exists already; refusing to overwrite it (use --force)"
        )
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError(f"output {str(path)!r}: folder {str(folder)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=folder)
    try:
        with os.fdopen(fd, mode, **({"newline": "", "encoding": "utf-8"}
                                    if "b" not in mode else {})) as handle:
            yield handle
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file ordinary rights
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_csv(path: str | Path, header: Sequence[str], columns: Sequence[np.ndarray], *,
              overwrite: bool = False) -> None:
    """Write equal-length columns to a CSV file with a one-line header.

    Numbers are written with 12 significant digits (``%.12g``).
    """
    n = {len(c) for c in columns}
    if len(n) != 1 or len(header) != len(columns):
        raise ParameterError("write_csv: columns must have equal lengths and match the header")
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    with safe_output(path, overwrite=overwrite) as handle:
        csv.writer(handle, lineterminator="\n").writerow(header)
        np.savetxt(handle, data, fmt="%.12g", delimiter=",")
