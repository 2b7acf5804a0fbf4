"""Slanted drives: the work against gravity, and where the model stops applying.

For a drive at an angle the force ``F = |lifted set|`` counts every dimer
the step moves, sideways as well as up; the work done against gravity is
the lifted mass times its rise.  A step's push ``(vx, vy)`` lifts its
cluster by ``vy`` rows, so the work per row risen over a stretch of steps
is ``sum F_k vy_k / sum vy_k``: ``<F>`` for every drive whose steps all
rise alike (straight up, ``(0, 2)``; ``1:1``, ``(1, 1)``), weighed towards
the rising steps where they differ.

A drive with ``|a| > b`` has pushes ``(2g, 0)`` (MODEL.md section 7):
these move the object sideways through the settled bed, rows of which are
then pushed around the periodic width instead of relieved at the open
surface, where the paper's model applies; :func:`pushes_sideways` flags them.

Examples
--------
>>> pushes_sideways(2, 1), pushes_sideways(1, 2), pushes_sideways(0, 1)
(True, False, False)
>>> rises(1, 2, 3)
array([1, 2, 1])
>>> float(work_per_row(np.array([10, 20, 30]), rises(1, 2, 3)))
20.0
"""

from __future__ import annotations

import itertools

import numpy as np

from ..model import drive_path, parse_drive


def pushes_sideways(a: int, b: int) -> bool:
    """Whether drive ``a:b`` has pushes without a rise, ``(2g, 0)``."""
    a, b = parse_drive((a, b))
    return abs(a) > b


def rises(a: int, b: int, n: int) -> np.ndarray:
    """The rows each of the first ``n`` pushes of drive ``a:b`` lifts its cluster by."""
    a, b = parse_drive((a, b))
    return np.fromiter((vy for _, vy, _, _ in itertools.islice(drive_path(a, b), n)),
                       dtype=np.int64, count=n)


def work_per_row(F, vy) -> float:
    """``sum F vy / sum vy``: the work against gravity per row risen (in dimers).

    Parameters
    ----------
    F, vy : 1-D arrays of the steps' forces and rises (:func:`rises`).
    """
    F, vy = np.asarray(F, dtype=float), np.asarray(vy, dtype=float)
    if F.shape != vy.shape:
        raise ValueError(f"F has {F.shape} steps, vy {vy.shape}")
    total = vy.sum()
    return float((F * vy).sum() / total) if total > 0 else float("nan")
