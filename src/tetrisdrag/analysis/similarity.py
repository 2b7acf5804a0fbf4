"""The collapse ``F / D^2`` versus ``z / D`` as a spread across sizes, with intervals.

A chi-square against standard errors of 0.1 % rejects any real collapse
that has corrections to scaling, so this module measures how far apart
the sizes are instead: at each depth ``z = q D``, the relative spread of
``y_D = <F>(q D) / D^2`` across sizes (their standard deviation over their
mean), each size's deviation from the largest size, and the difference
between consecutive sizes, all with bootstrap intervals over runs
(resampled per size). Corrections to scaling show as differences that
shrink with ``D``; an effective size ``D + d0`` is fitted to absorb the
leading one.

The design matters: ``<F>`` at a depth depends on where the run started,
so sizes compared at one ``z / D`` should start at one ``z0 / D`` (fill
height proportional to ``D``); :func:`start_depths_D` reports it.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.similarity import SizeSpread
>>> def run(D):
...     z = 40.0 * D - 2.0 * np.arange(20 * D)
...     return Run(z=z, F=rng.poisson(0.5 * z**2), D=D)
>>> rng = np.random.default_rng(0)
>>> sp = SizeSpread(z_D=(5, 10), n_boot=50).compute([run(D) for D in (2, 4, 8) for _ in range(20)])
>>> bool(np.all(sp.spread < 0.05))
True
"""

from __future__ import annotations

import numpy as np
from scipy import optimize

from .errors import AnalysisError
from .force import BinnedRuns
from .runs import FLOOR_D, Z_MIN_D, as_runs, by_size, select
from .stats import percentile_interval

#: The cost of a ``d0`` that moves a depth outside a size's window.
_OUTSIDE = 1e12


def start_depths_D(runs) -> dict[int, float]:
    """Mean start depth ``z0 / D`` (``z0`` the first step's depth) of each size."""
    return {D: float(np.mean([r.z[0] / D for r in g if len(r.z)]))
            for D, g in by_size(as_runs(runs)).items()}


def _at(curve, z):
    """The curve's mean at depths ``z`` (NaN outside its range)."""
    ok = np.isfinite(curve.mean)
    zc, mc = curve.z[ok], curve.mean[ok]
    if len(zc) < 2:
        return np.full(np.shape(z), np.nan)
    return np.interp(z, zc, mc, left=np.nan, right=np.nan)


def _cv(y):
    """Relative spread ``std / mean`` across the last axis (NaN if any value is missing)."""
    return np.std(y, axis=-1, ddof=1) / np.mean(y, axis=-1)


class SizeSpread:
    """Spread of ``<F> / (D + d0)^2`` at ``z = q (D + d0)`` across sizes, for each ``q``.

    Parameters
    ----------
    z_D : sequence of float, default (5, 10, 20)
        Depths in units of ``D`` at which the sizes are compared.
    d0 : float, default 0
        Shift of the effective size; see :meth:`fit_d0`.
    n_boot : int, default 200
    ci : float, default 0.95
    seed : int, default 0
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window of each run, see :func:`~tetrisdrag.analysis.runs.select`.
    bin_width : float, default 2.0

    Attributes
    ----------
    sizes : list of int
    z_D : ndarray
    value : ndarray, shape (n_z, n_sizes)
        ``<F> / D^2`` at each depth and size (NaN outside a size's window).
    value_ci : ndarray, shape (2, n_z, n_sizes)
    samples : ndarray, shape (n_boot, n_z, n_sizes)
        ``value`` from each resample of runs (each size resampled on its own).
    spread, spread_ci : ndarray, shape (n_z,), (2, n_z)
        Relative spread across all sizes and its interval.
    deviation, deviation_ci : ndarray, shape (n_z, n_sizes), (2, n_z, n_sizes)
        ``y_D / y_Dmax - 1``.
    step, step_ci : ndarray, shape (n_z, n_sizes - 1), (2, ...)
        ``y_D' / y_D - 1`` between consecutive sizes ``D < D'``.
    """

    def __init__(self, z_D=(5, 10, 20), d0=0.0, n_boot=200, ci=0.95, seed=0,
                 z_min_D=Z_MIN_D, floor_D=FLOOR_D, bin_width=2.0):
        self.z_D = np.asarray(z_D, float)
        self.d0, self.n_boot, self.ci, self.seed = d0, n_boot, ci, seed
        self.z_min_D, self.floor_D, self.bin_width = z_min_D, floor_D, bin_width

    def compute(self, runs) -> "SizeSpread":
        """Values, spreads and their intervals; returns self."""
        groups = by_size(select(runs, self.z_min_D, self.floor_D))
        self.sizes = list(groups)
        self.binned = {D: BinnedRuns([r.z for r in g], [r.F for r in g], self.bin_width)
                       for D, g in groups.items()}
        self._evaluate()
        return self

    def _evaluate(self):
        self.value = self._values(self.d0)
        self.samples = samples = self._samples(self.d0)
        self.value_ci = self._interval(samples)
        self._derived(self.value, samples)

    def _values(self, d0, rows=None):
        """``(n_z, n_sizes)`` of ``<F>/(D+d0)^2`` at ``q (D+d0)``; ``rows[D]`` resamples runs."""
        cols = []
        for D, b in self.binned.items():
            s = D + d0
            c = b.curve(None if rows is None else rows[D])
            cols.append(_at(c, self.z_D * s) / s**2)
        return np.stack(cols, axis=-1)

    def _samples(self, d0):
        rng = np.random.default_rng(self.seed)
        n = {D: b.F.shape[0] for D, b in self.binned.items()}
        return np.array([self._values(d0, {D: rng.integers(k, size=k) for D, k in n.items()})
                         for _ in range(self.n_boot)])

    def _interval(self, samples):
        return percentile_interval(samples, self.ci)

    def _derived(self, y, samples):
        def parts(v):
            return _cv(v), v / v[..., -1:] - 1, v[..., 1:] / v[..., :-1] - 1

        self.spread, self.deviation, self.step = parts(y)
        boot = [parts(s) for s in samples]
        self.spread_ci, self.deviation_ci, self.step_ci = (
            self._interval(np.array([b[i] for b in boot])) for i in range(3))

    def fit_d0(self, bounds=None, n_grid=61) -> float:
        """The ``d0`` minimising the summed squared spread over the depths; sets ``d0``.

        A grid over ``bounds`` (default ``(0.5 - min(D), max(D))``), then a
        bounded search around the grid's best point: the cost is a large
        penalty where some ``q (D + d0)`` leaves a size's window. Recomputes every
        attribute at that ``d0``.
        """
        lo, hi = bounds or (0.5 - min(self.sizes), float(max(self.sizes)))

        def cost(d0):
            s = _cv(self._values(d0))
            # A finite penalty: the bounded search computes with the cost, inf breaks it.
            return _OUTSIDE if np.any(np.isnan(s)) else float(np.sum(s**2))

        grid = np.linspace(lo, hi, n_grid)
        costs = np.array([cost(d) for d in grid])
        if np.all(costs == _OUTSIDE):
            raise AnalysisError("no d0 in the bounds keeps every depth inside every size's window")
        i = int(np.argmin(costs))
        near = (grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)])
        best = optimize.minimize_scalar(cost, bounds=near, method="bounded")
        self.d0 = float(best.x) if best.fun <= costs[i] else float(grid[i])
        self._evaluate()
        return self.d0
