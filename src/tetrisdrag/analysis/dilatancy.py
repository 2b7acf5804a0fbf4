"""The column above the object against the force: dilatancy or compaction.

The processed column, the material the object has pushed through, may be
looser than the settled bed and heaped above the original surface
(dilatancy), or denser and sunk below it (compaction); either changes what
the object lifts at a given depth below the initial surface: a mechanism for
the force's memory of its start. The column observer
(:class:`~tetrisdrag.observables.ColumnProfile`) records per step the
column's sites and those covered (its packing fraction
``phi = covered / sites``) and its surface now and after settling (the
heave). :class:`ColumnMechanism` reads them per start at fixed depths
and relates them to ``F``:

- within a start, the correlation over runs of ``F`` with the heave and
  with ``phi`` at one depth (does a run that heaved more lift less?);
- across starts, the slope of ``<F>`` against ``<heave>`` and ``<phi>`` at
  one depth (does the start change the force as it changes the column?);
- per start, ``phi`` at the first step (the undisturbed bed above the
  object, against which the processed column is looser or denser) and the
  breakout: the depth of the last step that lifted anything, positive where
  the surface above the object has sunk and the object comes out below the
  initial surface.

Intervals resample the runs of each start.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> rng = np.random.default_rng(0)
>>> def run(H0):
...     z = H0 - 2.0 * np.arange(H0 // 2 - 4)
...     heave = rng.normal(size=len(z))
...     ex = {"column_sites": np.full(len(z), 100), "column_covered": np.full(len(z), 90),
...           "column_surface": H0 + heave, "column_surface0": np.full(len(z), H0)}
...     return Run(z=z, F=np.round(5 * z - 20 * heave).astype(int), D=2, H0=H0, extras=ex)
>>> cm = ColumnMechanism(depths=(40.0, 80.0), n_boot=20).compute([run(h) for h in (100, 200)
...                                                              for _ in range(20)])
>>> bool(np.all(cm.r_heave[:, 0] < -0.5)), round(float(cm.phi[0, 0]), 3)
(True, 0.9)
"""

from __future__ import annotations

import warnings

import numpy as np

from .depths import at_depths
from .errors import AnalysisError
from .runs import FLOOR_D, Z_MIN_D, as_runs, select
from .stats import group_means, percentile_interval, resample_runs

#: The per-step variables of the column observer.
COLUMN = ("column_sites", "column_covered", "column_surface", "column_surface0")


def has_column(run) -> bool:
    """Whether a run recorded the column above the object."""
    return all(k in run.extras for k in COLUMN)


def _centred(X, Y, axis):
    """``X`` and ``Y`` less their means along ``axis`` over the pairs without a NaN (0 at
    the others), and the number of those pairs."""
    ok = np.isfinite(X) & np.isfinite(Y)
    n = ok.sum(axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        mx = np.where(ok, X, 0).sum(axis, keepdims=True) / np.expand_dims(n, axis)
        my = np.where(ok, Y, 0).sum(axis, keepdims=True) / np.expand_dims(n, axis)
    return np.where(ok, X - mx, 0), np.where(ok, Y - my, 0), n


def _correlation(X, Y, axis):
    """Pearson's r of ``X`` and ``Y`` along ``axis``, pairs with a NaN left out."""
    dx, dy, n = _centred(X, Y, axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = (dx * dy).sum(axis) / np.sqrt((dx**2).sum(axis) * (dy**2).sum(axis))
    return np.where(n >= 3, r, np.nan)


def _slope(x, y, axis):
    """Least-squares slope of ``y`` on ``x`` along ``axis`` (NaN with fewer than 2 points)."""
    dx, dy, n = _centred(x, y, axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = (dx * dy).sum(axis) / (dx**2).sum(axis)
    return np.where(n >= 2, s, np.nan)


def _phi(run) -> np.ndarray:
    """The column's packing fraction per step (NaN where it has no site)."""
    sites = np.asarray(run.extras["column_sites"], float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(sites > 0, run.extras["column_covered"] / sites, np.nan)


def breakout_depth(run) -> float:
    """The depth ``z`` (rows) of the run's last step that lifted anything (NaN if none did).

    Straight up through a bed whose surface stays put, the object lifts dimers
    until its top nears the initial surface, ``z`` about 0 (below 0 where the
    column has heaped); a larger ``z`` means the surface above the object has
    sunk and the object came out of the bed below the initial surface.

    >>> import numpy as np
    >>> from tetrisdrag.analysis import Run
    >>> breakout_depth(Run(z=np.array([9.5, 7.5, 5.5, 3.5]), F=np.array([4, 2, 0, 0]), D=1))
    7.5
    """
    lifted = np.flatnonzero(np.asarray(run.F) > 0)
    return float(run.z[lifted[-1]]) if len(lifted) else np.nan


class ColumnMechanism:
    """Packing and heave of the column above the object against ``F``, per start, at depths.

    Parameters
    ----------
    depths : tuple of float
        Depths (rows).
    tol, z_min_D, floor_D, n_boot, level, seed
        As for :class:`~.start_depth.StartConvergence`.

    Attributes
    ----------
    D : int
    starts : list of int
        Fill heights, ascending.
    depths_used : list of float
        Depths some start reaches.
    F, phi, heave : ndarray ``(n_starts, n_depths)``, with ``*_ci`` ``(2, ...)``
    r_heave, r_phi : ndarray ``(n_starts, n_depths)``, with ``*_ci``
        Correlation over runs of ``F`` with the heave, with ``phi``.
    slope_heave, slope_phi : ndarray ``(n_depths,)``, with ``*_ci``
        ``d<F>/d<heave>`` and ``d<F>/d<phi>`` across starts.
    phi_start : ndarray ``(n_starts,)``, with ``phi_start_ci``
        ``phi`` at each run's first step: the settled bed above the object.
    breakout : ndarray ``(n_starts,)``, with ``breakout_ci``
        Mean over runs of :func:`breakout_depth` (rows).
    below_surface : ndarray ``(n_starts,)``, with ``below_surface_ci``
        The fraction of runs whose breakout is below the initial surface (``z > 0``).
    """

    def __init__(self, depths=(50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0), tol=0.05,
                 z_min_D=Z_MIN_D, floor_D=FLOOR_D, n_boot=200, level=0.95, seed=0):
        self.depths, self.tol = tuple(depths), tol
        self.z_min_D, self.floor_D = z_min_D, floor_D
        self.n_boot, self.level, self.seed = n_boot, level, seed

    def compute(self, runs) -> "ColumnMechanism":
        """``runs``: one size, each with the column recorded."""
        runs = [r for r in as_runs(runs) if has_column(r)]
        if not runs or len({r.D for r in runs}) != 1:
            raise AnalysisError("the column mechanism needs runs of one size with the column "
                                "recorded (--column)")
        by_h0: dict = {}
        for r in select(runs, self.z_min_D, self.floor_D):
            by_h0.setdefault(int(r.H0), []).append(r)
        by_h0 = dict(sorted((h, g) for h, g in by_h0.items() if len(g) >= 3))
        if not by_h0:
            raise AnalysisError("the column mechanism needs three runs or more of one start")
        self.D, self.starts = runs[0].D, list(by_h0)
        self.n_runs = {h: len(g) for h, g in by_h0.items()}
        mats = {name: [self._at(g, name) for g in by_h0.values()] for name in ("F", "phi",
                                                                               "heave")}
        reached = np.any([np.sum(np.isfinite(M), 0) >= 3 for M in mats["F"]], axis=0)
        self.depths_used = [d for d, c in zip(self.depths, reached) if c]
        if not self.depths_used:
            raise AnalysisError("no start reaches any of the column's depths with three runs")
        mats = {k: [M[:, reached] for M in v] for k, v in mats.items()}
        boots = {k: np.stack(group_means(v, self.n_boot, self.seed), axis=1)
                 for k, v in mats.items()}
        for k, v in mats.items():
            with warnings.catch_warnings():    # depths a start does not reach: NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                setattr(self, k, np.array([np.nanmean(M, 0) for M in v]))
            setattr(self, k + "_ci", percentile_interval(boots[k], self.level))
        self._within(mats)
        self._per_start(runs)
        for k in ("heave", "phi"):
            setattr(self, "slope_" + k, _slope(getattr(self, k), self.F, 0))
            setattr(self, "slope_" + k + "_ci",
                    percentile_interval(_slope(boots[k], boots["F"], 1), self.level))
        return self

    def _at(self, g, name):
        def value(r):
            e = r.extras
            if name == "F":
                return r.F
            if name == "heave":
                return np.asarray(e["column_surface"], float) - e["column_surface0"]
            return _phi(r)
        return at_depths([r.z for r in g], [value(r) for r in g], self.depths, self.tol)

    def _per_start(self, runs):
        by_h0 = {h: [r for r in runs if int(r.H0) == h] for h in self.starts}
        per_run = []
        for g in by_h0.values():
            out = np.array([breakout_depth(r) for r in g])
            per_run.append(np.column_stack([[_phi(r)[0] for r in g], out, out > 0]))
        boots = np.stack(group_means(per_run, self.n_boot, self.seed + 3), axis=1)
        ci = percentile_interval(boots, self.level)
        for k, name in enumerate(("phi_start", "breakout", "below_surface")):
            setattr(self, name, np.array([np.nanmean(M[:, k]) for M in per_run]))
            setattr(self, name + "_ci", ci[..., k])

    def _within(self, mats):
        rng = np.random.default_rng(self.seed + 2)
        for k in ("heave", "phi"):
            r, ci = [], []
            for F, X in zip(mats["F"], mats[k]):
                r.append(_correlation(F, X, 0))
                idx = resample_runs(len(F), self.n_boot, rng)
                ci.append(percentile_interval(_correlation(F[idx], X[idx], 1), self.level))
            setattr(self, "r_" + k, np.array(r))
            setattr(self, "r_" + k + "_ci", np.stack(ci, axis=1))
