"""``python -m railride`` and the ``railride`` script: the command line (:mod:`railride.cli`).

The command line's modules (click first) are imported inside :func:`run`, so that a
Ctrl-C while they load ends with the one line ``railride: aborted`` (exit status 1), as
it does later, not a traceback.
"""

from __future__ import annotations

import sys

__all__ = ["run"]


def run() -> int:
    """Import the command line and run it; return the exit status."""
    try:
        from railride.cli import main
    except KeyboardInterrupt:
        sys.stderr.write("railride: aborted\n")
        return 1
    return main()


if __name__ == "__main__":
    sys.exit(run())
