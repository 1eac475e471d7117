"""``python -m railride``: the same command line as the ``railride`` script."""

from __future__ import annotations

import sys

from railride.cli import main

__all__: list[str] = []

if __name__ == "__main__":
    sys.exit(main())
