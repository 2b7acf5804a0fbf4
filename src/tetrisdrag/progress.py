"""A progress bar that stays out of the way, on a terminal and in a notebook.

It is ``tqdm.auto``'s bar: a widget in a Jupyter notebook (where
``ipywidgets`` is installed), text on stderr elsewhere.  It appears only for
work longer than about a second; on a terminal it updates smoothly, and when
stderr is a log file only every half minute, so that logs are not flooded.
"""

from __future__ import annotations

import sys

from tqdm.auto import tqdm


def in_notebook() -> bool:
    """Whether this runs in a Jupyter kernel (the test ``tqdm.auto`` makes, without
    importing IPython where it is not loaded already)."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return shell is not None and "IPKernelApp" in shell.config


def progress_bar(total: int | None, desc: str, quiet: bool = False, unit: str = "step"):
    """A ``tqdm`` bar; ``.update(n)`` and ``.close()`` it."""
    live = sys.stderr.isatty() or in_notebook()
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, disable=quiet, delay=1.0,
                mininterval=0.2 if live else 30.0, dynamic_ncols=live, leave=live)
