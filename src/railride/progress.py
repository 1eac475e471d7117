"""A progress bar where someone can see it: tqdm, imported only then.

Long computations take ``progress`` (bool). The bar is drawn by tqdm [1]_ on standard
error when ``progress`` is true and standard error is a terminal, or in a Jupyter kernel
(tqdm.auto draws its widget there); otherwise a silent stand-in takes the updates and tqdm
is not imported (0.03-0.1 s of a command's start-up: a command writing to a file or a
pipe, and a library call, never load it).

References
----------
.. [1] tqdm developers, "tqdm: a fast, extensible progress bar for Python and CLI",
   https://tqdm.github.io
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["progress_bar"]


class _NoBar:
    """Stands in for a tqdm bar when none is shown (tqdm is then not imported)."""

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def update(self, n: float = 1) -> None:
        """Ignore progress."""

    def close(self) -> None:
        """Nothing to close."""


def _visible() -> bool:
    stderr = sys.stderr
    interactive = stderr is not None and hasattr(stderr, "isatty") and stderr.isatty()
    return interactive or "ipykernel" in sys.modules


def progress_bar(total: int, progress: bool, *, unit: str, desc: str,
                 initial: int = 0) -> Any:
    """A tqdm bar (``tqdm.auto``) when ``progress`` and it can be seen, else a stand-in.

    Parameters
    ----------
    total : int
        Steps of the whole computation [-].
    progress : bool
        The caller's wish for a bar.
    unit, desc : str
        tqdm's unit name and description.
    initial : int, optional
        Steps already done (a resumed study) [-].

    Returns
    -------
    object
        An object with ``update(n)``, ``close()`` and the context-manager protocol.
    """
    if not (progress and _visible()):
        return _NoBar()
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, unit=unit, desc=desc)
