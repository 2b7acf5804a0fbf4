"""Which code made a result: tetrisdrag's version, its git commit, and whether the tree was dirty.

The version comes from the git tags (setuptools-scm): ``0.1.devN+g<commit>``
before the first tag, ``.d<date>`` appended when the tree had uncommitted
changes.  setuptools-scm writes it, with the commit, into ``_version.py``
when the package is built, so that importing tetrisdrag runs no git and
reads no package metadata.  An install without git metadata (an archive
of the source) gets the fallback ``0.1.dev0``, which names no commit.

A release is tagged ``vX.Y.Z`` on the commit released
(``git tag -a v0.2.0 -m "tetrisdrag 0.2.0"``); builds of that commit are
then ``X.Y.Z``.

In a source checkout (an editable install), ``_version.py`` was written by
the last ``pip install -e``: commits made since then leave it stale.
:func:`provenance` therefore asks git for the commit and the dirty flag
when the package is imported from a checkout, once per process, and only
when a result is written (never on import).

Examples
--------
>>> info = provenance()
>>> sorted(info)
['git_commit', 'git_dirty', 'tetrisdrag_version']
>>> info["tetrisdrag_version"] == __version__
True
"""

from __future__ import annotations

import functools
import re
import subprocess
from pathlib import Path

from . import __version__

try:
    from ._version import __commit_id__ as _BUILD_COMMIT
except ImportError:  # run from a source tree that was never built
    _BUILD_COMMIT = None

__all__ = ["__version__", "provenance", "provenance_attrs", "version_text"]

#: The repository's root when the package is imported from a source checkout.
_CHECKOUT = Path(__file__).resolve().parents[2]


def _build_commit() -> str | None:
    """The short commit the build recorded (setuptools-scm writes ``g<hash>``)."""
    if not _BUILD_COMMIT:
        return None
    return _BUILD_COMMIT[1:] if _BUILD_COMMIT.startswith("g") else _BUILD_COMMIT


def _build_dirty() -> bool | None:
    """Whether the build's tree was dirty: setuptools-scm's ``d<date>`` local segment."""
    if _build_commit() is None:
        return None
    local = __version__.partition("+")[2]
    return any(re.fullmatch(r"d\d{8}", part) for part in local.split("."))


def _git(*args) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(_CHECKOUT), *args], capture_output=True,
                             text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _from_checkout() -> tuple[str, bool] | None:
    """``(commit, dirty)`` of the checkout the package is imported from, else None."""
    if not ((_CHECKOUT / ".git").exists() and (_CHECKOUT / "pyproject.toml").is_file()
            and (_CHECKOUT / "src" / "tetrisdrag").is_dir()):
        return None
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no")
    if not commit or status is None:
        return None
    return commit, bool(status)


@functools.lru_cache(maxsize=1)
def provenance() -> dict:
    """The code that makes a result: ``tetrisdrag_version``, ``git_commit``, ``git_dirty``.

    ``git_commit`` is the full hash in a source checkout, the short hash the
    build recorded otherwise, and None for an install without git metadata
    (``git_dirty`` is None then too).  Computed once per process.

    Returns
    -------
    dict
        JSON values: a string, a string or None, a bool or None.
    """
    live = _from_checkout()
    commit, dirty = live if live is not None else (_build_commit(), _build_dirty())
    return {"tetrisdrag_version": __version__, "git_commit": commit, "git_dirty": dirty}


def provenance_attrs() -> dict:
    """:func:`provenance` as HDF5/netCDF attributes: the dirty flag as 0 or 1, unknowns left out.

    Readers find ``git_commit`` and ``git_dirty`` only where they were known
    (and not at all in files written before they were recorded).
    """
    info = provenance()
    out = {"tetrisdrag_version": info["tetrisdrag_version"]}
    if info["git_commit"] is not None:
        out["git_commit"] = info["git_commit"]
    if info["git_dirty"] is not None:
        out["git_dirty"] = int(info["git_dirty"])
    return out


def version_text() -> str:
    """What ``tetrisdrag --version`` prints: the version, the commit and the dirty flag.

    >>> version_text().startswith("tetrisdrag ")
    True
    """
    info = provenance()
    if info["git_commit"] is None:
        return f"tetrisdrag {__version__} (no git commit recorded: installed without git metadata)"
    dirty = ", with uncommitted changes" if info["git_dirty"] else ""
    return f"tetrisdrag {__version__} (git commit {info['git_commit']}{dirty})"
