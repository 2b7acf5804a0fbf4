"""A progress bar on stderr that stays out of the way.

It appears only for runs longer than about a second, updates smoothly on a
terminal, and only every half minute when stderr is a log file, so that logs
are not flooded.
"""

from __future__ import annotations

import sys

from tqdm import tqdm


def progress_bar(total: int | None, desc: str, quiet: bool = False, unit: str = "step"):
    """A ``tqdm`` bar on stderr; ``.update(n)`` and ``.close()`` it."""
    tty = sys.stderr.isatty()
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, disable=quiet, delay=1.0,
                mininterval=0.2 if tty else 30.0, dynamic_ncols=tty, leave=tty)
