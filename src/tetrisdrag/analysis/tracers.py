"""Tracer tracks and the mean displacement field over initial positions.

Tracers come as the per-step extras ``tracer_x, tracer_y`` (shape
``(step, tracer)``, positions after each step) and the initial positions
``tracer_x0, tracer_y0``. Columns are periodic with period ``W``; tracks
are unwrapped so that a tracer crossing the boundary does not jump.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run, tracks
>>> run = Run(z=np.array([3.0, 1.0]), F=np.array([1, 0]), D=1, W=8,
...           extras={"tracer_x0": np.array([7]), "tracer_y0": np.array([0]),
...                   "tracer_x": np.array([[0], [1]]), "tracer_y": np.array([[2], [2]])})
>>> t = tracks(run)
>>> t.x0, t.dx[:, 0]             # axis at x = 4; 7 -> 0 -> 1 is two steps right
(array([3]), array([1, 2]))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .runs import Run, as_runs


def _wrap(d, W):
    return d if W is None else (d + W // 2) % W - W // 2


def _axis(W):
    """Column of the object's axis (MODEL.md section 3)."""
    return W // 2 if (W // 2) % 2 == 0 else W // 2 + 1


@dataclass(frozen=True)
class Tracks:
    """Tracer tracks of one run.

    Attributes
    ----------
    x0 : ndarray, shape (n_tracer,)
        Initial column offset from the object's axis, in ``[-W/2, W/2)``.
    y0 : ndarray, shape (n_tracer,)
        Initial row.
    dx, dy : ndarray, shape (n_step, n_tracer)
        Displacement from the initial position after each step (``dx``
        unwrapped across the periodic boundary).
    """

    x0: np.ndarray
    y0: np.ndarray
    dx: np.ndarray
    dy: np.ndarray


def tracks(run) -> Tracks:
    """Tracer tracks of a run (:class:`Run` or Dataset).

    Without ``W`` (``run.W is None``) nothing is unwrapped and offsets are
    from column 0.
    """
    run = run if isinstance(run, Run) else as_runs(run)[0]
    e, W = run.extras, run.W
    x0, y0 = np.asarray(e["tracer_x0"]), np.asarray(e["tracer_y0"])
    x = np.vstack([x0, np.asarray(e["tracer_x"])])
    # Unwrap step by step: a tracer moves far less than W/2 per step.
    dx = np.cumsum(_wrap(np.diff(x, axis=0), W), axis=0)
    offset = _wrap(x0 - (0 if W is None else _axis(W)), W)
    return Tracks(offset, y0, dx, np.asarray(e["tracer_y"]) - y0)


class DisplacementField:
    """Mean tracer displacement on a coarse grid of initial positions.

    Parameters
    ----------
    cell : tuple of float, default (4.0, 4.0)
        Cell size in initial column offset and initial row.
    fold : bool, default True
        Fold the two sides of the axis together: bin by ``|x0|`` and flip
        ``dx`` on the left, so ``dx > 0`` means outward. Doubles the
        statistics of a field that is mirror-symmetric on average.
    step : int, default -1
        Step after which the displacement is taken (-1: the end of the run).

    Attributes
    ----------
    x_edges, y_edges : ndarray
        Cell edges in initial offset and initial row.
    dx, dy : ndarray, shape (n_x, n_y)
        Mean displacement per cell, NaN in empty cells.
    count : ndarray of int, shape (n_x, n_y)
        Tracers per cell.

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import DisplacementField, Run
    >>> run = Run(z=np.array([1.0]), F=np.array([0]), D=1, W=8,
    ...           extras={"tracer_x0": np.array([2, 6]), "tracer_y0": np.array([0, 0]),
    ...                   "tracer_x": np.array([[1, 7]]), "tracer_y": np.array([[2, 2]])})
    >>> f = DisplacementField(cell=(4, 4)).compute(run)
    >>> f.dx, f.count
    (array([[1.]]), array([[2]]))
    """

    def __init__(self, cell=(4.0, 4.0), fold=True, step=-1):
        self.cell, self.fold, self.step = cell, fold, step

    def compute(self, runs) -> "DisplacementField":
        """Bin all tracers of all runs (runs, or their :class:`Tracks`); returns self."""
        items = list(runs) if isinstance(runs, (list, tuple)) else [runs]
        parts = [t if isinstance(t, Tracks) else tracks(t) for t in items]
        x0 = np.concatenate([t.x0 for t in parts]).astype(float)
        y0 = np.concatenate([t.y0 for t in parts]).astype(float)
        dx = np.concatenate([t.dx[self.step] for t in parts]).astype(float)
        dy = np.concatenate([t.dy[self.step] for t in parts]).astype(float)
        if self.fold:
            dx = np.where(x0 < 0, -dx, dx)
            x0 = np.abs(x0)
        cx, cy = self.cell
        self.x_edges = cx * np.arange(np.floor(x0.min() / cx), np.floor(x0.max() / cx) + 2)
        self.y_edges = cy * np.arange(np.floor(y0.min() / cy), np.floor(y0.max() / cy) + 2)
        bins = (self.x_edges, self.y_edges)
        self.count = np.histogram2d(x0, y0, bins)[0].astype(np.int64)
        with np.errstate(invalid="ignore", divide="ignore"):
            self.dx = np.histogram2d(x0, y0, bins, weights=dx)[0] / self.count
            self.dy = np.histogram2d(x0, y0, bins, weights=dy)[0] / self.count
        return self
