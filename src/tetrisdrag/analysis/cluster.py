"""The lifted cluster's shape beside the object, for each drive.

The per-step extra ``interface_y(step, r)`` (record runs with
``--interface``) holds, for each column offset ``r`` from the object's
column ``xc``, the lowest row covered by a dimer of the step's lifted
cluster, ``-1`` where none is. :class:`ClusterShape` turns it into the
height of that lower boundary above the object's top row, ``u = interface_y
- (h_s - z)``, in units of D, with ``r`` oriented so that positive offsets
lie on the side the drive moves towards (the *leading* side; for ``0:1``
the right). Straight up the two sides mirror each other; at an angle the
cluster leans: how far it reaches on each side and how steeply its lower
boundary climbs there is its shape.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.cluster import ClusterShape
>>> r = np.arange(-30, 31)
>>> def run(lean):            # a wedge 10 columns wide on the left, 10 + lean on the right
...     z = 200.0 - 2 * np.arange(60)
...     prof = np.where((r >= -10) & (r <= 10 + lean), (200 - z[:, None]) + np.abs(r), -1)
...     return Run(z=z, F=np.ones(60), D=2, H0=200, W=64, extras={"interface_y": prof, "r": r})
>>> cs = ClusterShape(at_D=(50,), n_boot=10).compute({"0:1": [run(0)] * 3, "1:1": [run(6)] * 3})
>>> cs.lead_extent[:, 0], cs.trail_extent[:, 0]
(array([5., 8.]), array([5., 5.]))
>>> cs.lead_slope[:, 0]
array([1., 1.])
"""

from __future__ import annotations

import numpy as np

from .errors import AnalysisError
from .geometry import parse_drive
from .grouping import GroupSettings, one_size
from .runs import select
from .stats import percentile_interval, resample_runs, row_slopes

#: A column belongs to the cluster at a depth if it holds a lifted dimer in at least this
#: fraction of the steps there.
MIN_FRACTION = 0.5


class ClusterShape(GroupSettings):
    """Reach and flank slope of the lifted cluster on each side, per drive, at depths.

    At each depth ``q D`` of ``at_D``, each run contributes the mean of
    ``u(r)`` over its steps with ``|z - q D| <= bin_width`` (columns where a
    lifted dimer is) and the fraction of those steps with a lifted dimer in
    each column; the ensemble takes the means over runs.

    Parameters
    ----------
    at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width
        As for :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.

    Attributes
    ----------
    drives : list of str
    D : int
    r : ndarray
        Column offsets, leading side positive.
    profile, fraction : ndarray, shape (n_drives, n_at, n_r)
        Mean ``u / D`` (NaN where no run has a lifted dimer) and the fraction.
    lead_extent, trail_extent : ndarray, shape (n_drives, n_at)
        Outermost ``|r| / D`` on each side whose fraction is at least
        :data:`MIN_FRACTION` (counting out from the object, to the first
        column below it); 0 where not even the nearest column is.
    lead_slope, trail_slope : ndarray, shape (n_drives, n_at)
        Least-squares slope of ``u`` against ``|r|`` (rows per column) on each
        side, over ``D < |r| <= extent``: how steeply the lower boundary climbs
        away from the object.
    *_ci : ndarray, shape (2, n_drives, n_at)
        Percentile bootstrap intervals over runs of the four measures.
    n_runs : ndarray, shape (n_drives,)
    """

    def compute(self, groups: dict) -> "ClusterShape":
        """``groups``: ``{"a:b": runs}`` of one size, with ``interface_y``; returns self."""
        self.D = one_size(groups, "drives")
        self.drives = [str(d) for d in groups]
        per_drive = [self._per_run(groups[d], d) for d in self.drives]
        self.n_runs = np.array([len(u) for u, _ in per_drive])
        self.profile = np.stack([_nanmean(u) for u, _ in per_drive]) / self.D
        self.fraction = np.stack([f.mean(axis=0) for _, f in per_drive])
        names = ("lead_extent", "trail_extent", "lead_slope", "trail_slope")
        point = np.stack([self._measures(u, f) for u, f in per_drive], axis=1)
        boots = np.stack([self._boot(u, f, i) for i, (u, f) in enumerate(per_drive)], axis=2)
        for k, name in enumerate(names):
            setattr(self, name, point[k])
            setattr(self, name + "_ci", percentile_interval(boots[:, k], self.ci))
        return self

    def _per_run(self, runs, drive):
        """Per run: mean ``u`` and lifted fraction, ``(n_runs, n_at, n_r)`` each."""
        runs = [r for r in select(runs, self.z_min_D, self.floor_D) if len(r.z)]
        if not runs or any("interface_y" not in r.extras for r in runs):
            raise AnalysisError(f"drive {drive}: the cluster's shape needs runs with the per-step "
                             f"extra 'interface_y' (record them with --interface)")
        first = runs[0].extras
        r = np.asarray(first["r"] if "r" in first else np.arange(first["interface_y"].shape[1]))
        flip = -1 if parse_drive(drive)[0] < 0 else 1
        self.r = flip * r[::flip]
        u = np.full((len(runs), len(self.at_D), len(r)), np.nan)
        frac = np.zeros_like(u)
        for i, run in enumerate(runs):
            prof = np.asarray(run.extras["interface_y"], float)[:, ::flip]
            top = run.h_s - run.z
            for j, q in enumerate(self.at_D):
                near = np.abs(run.z - q * self.D) <= self.bin_width
                if not near.any():
                    continue
                p = prof[near]
                lifted = p >= 0
                frac[i, j] = lifted.mean(axis=0)
                height = np.where(lifted, p - top[near, None], np.nan)
                u[i, j] = _nanmean(height)
        return u, frac

    def _measures(self, u, frac):
        """The four measures of the runs' means, each ``(n_at,)``."""
        return self._measures_of(_nanmean(u)[None], frac.mean(axis=0)[None], self.r)[:, 0]

    def _sides(self, r):
        """Per side (leading, trailing): the indices of the columns ``r`` on it, counted
        out from the object."""
        out = []
        for sign in (1, -1):
            cols = np.flatnonzero(sign * r > 0)
            out.append(cols[np.argsort(sign * r[cols])])
        return out

    def _measures_of(self, u, f, r):
        """The four measures of each of ``k`` ensembles' mean ``u`` and fraction ``f``
        (``(k, n_at, len(r))`` each, at the column offsets ``r``): ``(4, k, n_at)``. The
        reach ends before the first column below :data:`MIN_FRACTION`, and the flank is
        the reach's columns beyond ``|r| = D``."""
        out = np.full((4,) + u.shape[:2], np.nan)
        for side, cols in enumerate(self._sides(r)):
            if not len(cols):        # no column on that side: the cluster cannot reach it
                out[side] = 0.0
                continue
            dist = np.abs(r[cols]).astype(float)
            inside = f[..., cols] >= MIN_FRACTION
            reach = np.where(inside.all(axis=-1), len(cols), np.argmax(~inside, axis=-1))
            out[side] = np.where(reach > 0, dist[np.maximum(reach - 1, 0)] / self.D, 0.0)
            flank = (np.arange(len(cols)) < reach[..., None]) & (dist > self.D)
            y = np.where(flank, u[..., cols], np.nan).reshape(-1, len(cols))
            out[2 + side] = row_slopes(dist, y).reshape(u.shape[:2])
        return out

    def _reachable(self, frac):
        """The columns some resample's reach can include: on each side, out to the first
        column that no run lifts in :data:`MIN_FRACTION` of its steps at any depth (a
        mean over runs is at most their largest; the margin keeps one that rounding
        could lift to the threshold)."""
        top = frac.max(axis=0) < MIN_FRACTION - 1e-9
        keep = []
        for cols in self._sides(self.r):
            out = top[:, cols]
            first = np.where(out.any(axis=1), np.argmax(out, axis=1), len(cols) - 1)
            keep.append(cols[:first.max() + 1])
        return np.sort(np.concatenate(keep))

    def _boot(self, u, frac, i):
        """The measures of every resample of the runs, ``(n_boot, 4, n_at)``: the runs'
        means over all resamples at once, as :meth:`_measures` takes them, of the
        columns a reach can include."""
        idx = resample_runs(len(u), self.n_boot, self.seed + i)
        cols = self._reachable(frac)
        u, frac = u[..., cols], frac[..., cols]
        return np.moveaxis(self._measures_of(_nanmean(u[idx], axis=1),
                                             frac[idx].mean(axis=1), self.r[cols]), 1, 0)


def _nanmean(a, axis=0):
    """Mean over ``axis`` ignoring NaN, NaN (without a warning) where every value is."""
    a = np.asarray(a, float)
    n = np.isfinite(a).sum(axis=axis)
    return np.where(n > 0, np.nansum(a, axis=axis) / np.maximum(n, 1), np.nan)
