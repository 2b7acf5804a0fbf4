"""A sweep's directory: its results files checked, rejected ones moved aside, the index.

Several processes may fill one directory at once (the shards of a job
array, :mod:`tetrisdrag.sweep.shard`).  Each writes only its own runs'
results files, and ``index.csv`` and ``sweep.toml`` are rewritten only under
an exclusive POSIX record lock (``fcntl.lockf``) on the file ``.lock`` in the
directory: a writer takes the lock, reads the index as the others left it,
replaces the rows of its own runs, and moves the new index into place with
one rename.  POSIX locks and renames within a directory are what NFS (v3
with its lock manager, v4 natively) and the parallel file systems of
clusters provide between nodes; advisory ``flock`` and lock files created
with ``O_EXCL`` are not reliable there on every version.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import os
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

from ..io import REQUIRED_ATTRS, atomic_write, checksum_problem, params_from_results
from ..model import Params, TetrisError

INDEX, SWEEP_TOML, LOCK = "index.csv", "sweep.toml", ".lock"
INDEX_COLUMNS = ("file",) + tuple(f.name for f in dataclasses.fields(Params)) + (
    "n_steps", "finished", "error", "wall_time_s", "status", "cpu_time_s")
#: The suffix of a results file moved aside by a sweep (never read as a results file).
REJECTED = ".rejected"


@contextlib.contextmanager
def locked(out_dir: Path):
    """Hold the directory's exclusive lock (blocking until the other writers release it)."""
    fd = os.open(out_dir / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # releases the lock


def read_finished(path: Path, params: Params):
    """The index's fields from the results file of ``params``, or why it does not count.

    The file must open, hold every attribute of a results file, hold
    ``params`` (the run its name says) and, where it stores a checksum of its
    data, match it.
    """
    try:
        with h5py.File(path, "r") as f:
            missing = [a for a in REQUIRED_ATTRS if a not in f.attrs]
            if missing:
                return f"not a complete results file (no attribute {missing[0]!r})"
            theirs = params_from_results(f)
            attrs = {k: np.asarray(f.attrs[k]).item() for k in ("n_steps", "finished",
                                                                 "wall_time_s")}
            attrs["cpu_time_s"] = float(np.asarray(f.attrs.get("cpu_time_s", np.nan)).item())
            error = f.attrs.get("error")
            damaged = checksum_problem(f)
    except (OSError, TetrisError) as e:
        return f"cannot be read as a results file ({e})"
    diff = [f"{k}={getattr(theirs, k)!r}, not {getattr(params, k)!r}"
            for k in params.as_dict() if getattr(theirs, k) != getattr(params, k)]
    if diff:
        return f"its attributes say {diff[0]}"
    if damaged:
        return damaged
    return {**attrs, "finished": bool(attrs["finished"]), "error": error}


def move_aside(path: Path) -> Path:
    """Rename a rejected results file to ``<name>.rejected`` (``.rejected-2``, ... if taken)."""
    target, n = path.with_name(path.name + REJECTED), 1
    while target.exists():
        n += 1
        target = path.with_name(f"{path.name}{REJECTED}-{n}")
    os.replace(path, target)
    return target


def remove_temporaries(out_dir: Path, names):
    """Remove what killed writers of ``names`` left (atomic_write's temporaries)."""
    names = set(names)
    for tmp in out_dir.glob(".*.tmp-*"):
        if tmp.name[1:].split(".tmp-")[0] in names:
            tmp.unlink(missing_ok=True)


def blank_row(params: Params, name: str) -> dict:
    """A pending run's row of the index."""
    row = dict.fromkeys(INDEX_COLUMNS)
    row.update(file=name, **params.as_dict(), status="pending")
    row["drive"] = params.drive_text
    return row


def write_index(out_dir: Path, rows: list, mine=None):
    """Write ``index.csv`` from ``rows``; with ``mine`` (row numbers), only those rows are
    this writer's: the others are kept as the directory's index has them.  Call under
    :func:`locked`.
    """
    if mine is not None:
        rows = _merged(out_dir / INDEX, rows, set(mine))
    remove_temporaries(out_dir, [INDEX])
    # Objects, not inferred dtypes: a count is written "12" whether or not
    # other rows are still blank, so the shards' rows read the same.
    with atomic_write(out_dir / INDEX) as tmp:
        pd.DataFrame(rows, columns=INDEX_COLUMNS, dtype=object).to_csv(tmp, index=False)


def _merged(index: Path, rows: list, mine: set) -> list:
    if not index.is_file():
        return rows
    # As text: the other writers' rows are copied as they wrote them.
    theirs = pd.read_csv(index, dtype=str, keep_default_na=False)
    if list(theirs.columns) != list(INDEX_COLUMNS):
        return rows
    by_file = {row["file"]: row for row in theirs.to_dict("records")}
    return [row if i in mine else by_file.get(row["file"], row) for i, row in enumerate(rows)]


def write_text(out_dir: Path, name: str, text: str):
    """Replace ``out_dir/name`` by ``text`` atomically.  Call under :func:`locked`."""
    remove_temporaries(out_dir, [name])
    with atomic_write(out_dir / name) as tmp:
        tmp.write_text(text)
