"""Mean force versus depth, per object size, with standard errors across runs.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import MeanForce, Run
>>> z = 30.5 - 2.0 * np.arange(15)
>>> runs = [Run(z=z + 0.5 * i, F=np.round(0.1 * np.maximum(z, 0) ** 2).astype(int), D=4)
...         for i in range(3)]
>>> mf = MeanForce(bin_width=2.0).compute(runs)
>>> mf.sizes
[4]
>>> curve = mf.curves[4]
>>> curve.n[:3]
array([3, 3, 3])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._kernels import binned_curve
from .errors import AnalysisError
from .runs import Run, as_runs, by_size


def _nanmean(a: np.ndarray, axis: int) -> np.ndarray:
    """Mean ignoring NaN, NaN for empty slices (without numpy's warning)."""
    n = np.sum(~np.isnan(a), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.nansum(a, axis=axis) / n


def _column_stats(F: np.ndarray):
    """Per column of ``F`` (NaN: no value): count, mean, ``std(ddof=1) / sqrt(n)``."""
    n = np.sum(~np.isnan(F), axis=0)
    mean = _nanmean(F, 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        var = _nanmean((F - mean) ** 2, 0) * n / (n - 1)
        se = np.where(n > 1, np.sqrt(var / n), np.nan)
    return n, mean, se


@dataclass(frozen=True)
class ForceCurve:
    """Binned ``<F>(z)`` for one object size.

    Attributes
    ----------
    z : ndarray
        Mean depth of the runs' steps in each bin (not the bin centre: with
        one step per run per bin, the centre can be off by half a bin).
    mean : ndarray
        Mean over runs of each run's force in the bin, taken at depth ``z``
        (see :class:`BinnedRuns`).
    se : ndarray
        ``std(ddof=1) / sqrt(n)`` over runs; NaN where ``n < 2``.
    n : ndarray of int
        Number of runs with a step in the bin.
    """

    z: np.ndarray
    mean: np.ndarray
    se: np.ndarray
    n: np.ndarray


class BinnedRuns:
    """Per-run bin values on a depth grid anchored at ``z = 0``.

    Runs share the step grid only up to the offset of their ``h_s``, so
    each run is reduced to one value per depth bin; a bootstrap over runs
    then resamples rows of the matrix. A run's steps in a bin lie at
    slightly different depths than another run's; each run's bin mean is
    therefore moved to the ensemble's mean depth of the bin along the
    ensemble's local slope ``d<F>/dz``, so that this offset does not pass
    for fluctuations in the standard error (with ``F ~ z^2`` and a weak
    noise it would dominate it). What remains is the second-order bias
    ``F'' var(z) / 2`` of averaging a curved ``F`` over the spread of
    depths in a bin: ``1/(3 z^2)`` relative for ``F ~ z^2`` with one step
    per bin, which lowers a log-log slope fitted from ``z = 10`` by about
    0.001.

    Parameters
    ----------
    zs, Fs : sequence of 1-D arrays
        Depths and forces of each run.
    bin_width : float
        Width of the depth bins.

    Attributes
    ----------
    z : ndarray, shape (n_bins,)
        Mean depth of all runs' steps in each bin.
    F : ndarray, shape (n_runs, n_bins)
        Per-run force at depth ``z``, NaN where a run has no step in the bin.
    """

    def __init__(self, zs, Fs, bin_width: float):
        if bin_width <= 0:
            raise AnalysisError("bin_width must be positive")
        idx = [np.floor(np.asarray(z, float) / bin_width).astype(np.int64) for z in zs]
        lo = min(i.min() for i in idx if len(i))
        nb = max(i.max() for i in idx if len(i)) - lo + 1
        Z, F = np.full((len(idx), nb), np.nan), np.full((len(idx), nb), np.nan)
        for row, (i, z, f) in enumerate(zip(idx, zs, Fs)):
            cnt = np.bincount(i - lo, minlength=nb)
            with np.errstate(invalid="ignore", divide="ignore"):
                Z[row] = np.bincount(i - lo, weights=z, minlength=nb) / np.where(cnt, cnt, np.nan)
                F[row] = np.bincount(i - lo, weights=f, minlength=nb) / np.where(cnt, cnt, np.nan)
        self.z = _nanmean(Z, 0)
        slope = np.zeros(nb)
        have = ~np.isnan(self.z)
        if have.sum() > 1:
            slope[have] = np.gradient(_nanmean(F, 0)[have], self.z[have])
        self.F = F + slope * (self.z - Z)

    def curve(self, rows=None, drop_empty: bool = True) -> ForceCurve:
        """Mean over the runs ``rows`` (all by default; repeats allowed)."""
        if self.F.shape[1] > 1:
            rows = np.arange(len(self.F)) if rows is None else np.asarray(rows, np.int64)
            n, mean, se = binned_curve(self.F, rows)
        else:                         # one bin: NumPy sums the column pairwise
            n, mean, se = _column_stats(self.F if rows is None else self.F[rows])
        keep = n > 0 if drop_empty else slice(None)
        return ForceCurve(self.z[keep], mean[keep], se[keep], n[keep])


class MeanForce:
    """``<F>(z)`` per object size ``D``, binned in depth, with standard errors.

    Parameters
    ----------
    bin_width : float, default 2.0
        Depth bin width; 2 (one step) gives each run one point per bin.
    depth : {"z", "immersion"}, default "z"
        ``"z"`` is the depth of the object's top below the *initial*
        surface. ``"immersion"`` is its depth below the *current* surface
        above the object, ``surface_y - y_top = z + surface_y - h_s``; it
        needs the per-step extra ``surface_y`` (height of the surface above
        the object before the move, same convention as ``h_s``) and raises
        ``KeyError`` for runs without it.

    Attributes
    ----------
    sizes : list of int
        Object sizes present, ascending.
    curves : dict of int to ForceCurve
        Binned mean force per size.
    binned : dict of int to BinnedRuns
        The per-run bin matrices behind ``curves`` (for bootstraps).

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import MeanForce, Run
    >>> run = Run(z=np.array([5.0, 3.0, 1.0]), F=np.array([4, 2, 1]), D=1,
    ...           extras={"surface_y": np.array([7.0, 8.0, 8.0])})
    >>> run.z + run.extras["surface_y"] - run.h_s    # immersion depths
    array([5., 4., 2.])
    >>> MeanForce(depth="immersion").compute([run, run]).curves[1].z
    array([2. , 4.5])
    """

    def __init__(self, bin_width: float = 2.0, depth: str = "z"):
        if depth not in ("z", "immersion"):
            raise AnalysisError(f"depth must be 'z' or 'immersion', got {depth!r}")
        self.bin_width = bin_width
        self.depth = depth

    def _depth(self, run: Run) -> np.ndarray:
        if self.depth == "z":
            return run.z
        if "surface_y" not in run.extras:
            raise KeyError("depth='immersion' needs the per-step extra 'surface_y'")
        return run.z + np.asarray(run.extras["surface_y"], float) - run.h_s

    def compute(self, runs) -> "MeanForce":
        """Bin the runs (a run, Dataset, or sequence of them); returns self."""
        self.binned = {
            D: BinnedRuns([self._depth(r) for r in group], [r.F for r in group], self.bin_width)
            for D, group in by_size(as_runs(runs)).items()
        }
        self.curves = {D: b.curve() for D, b in self.binned.items()}
        self.sizes = list(self.binned)
        return self
