"""The force's memory of its start: ``F(z; z0)`` of one size from several fill heights.

The object starts at ``z0`` (its top's depth at step 0, ``~ H0``). If the
force forgets the start, ``F(z; z0)`` converges as ``z0`` grows; if it
scales with it, ``F = z^lambda g(z / z0)``. :class:`StartConvergence`
measures, for one size,

- the relative difference of consecutive starts' ``<F>`` at fixed depths
  (``scale_depths``), and its mean ``d`` over the depths every start
  reaches: converging where ``|d|`` falls as ``z0`` grows;
- ``lambda`` at fixed ``u = z / z0``: the slope of ``ln <F>(u z0)``
  against ``ln z0`` across starts (exact where ``F = z^lambda g(u)``), per
  ``u`` and pooled, and the curves ``F / z^lambda`` against ``u``;
- ``lambda_eff`` at fixed ``u`` along each start's curve (the power law
  fitted in ``u z0 / f .. u z0 f``, :func:`~.exponents.windowed_power_law`).

Every interval resamples each start's runs (:func:`~.stats.group_means`).

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> def run(z0, i):
...     z = z0 - 2.0 * np.arange(int(z0 // 2) - 2) - 0.5 * i
...     return Run(z=z, F=np.round(z**1.5 * (2 - z / z0) * 10).astype(int), D=2, H0=int(z0))
>>> sc = StartConvergence(n_boot=20).compute([run(z0, i) for z0 in (200, 400, 800)
...                                           for i in range(3)])
>>> sc.starts, round(sc.lambda_pooled, 1)
([200, 400, 800], 1.5)
"""

from __future__ import annotations

import warnings

import numpy as np

from .depths import at_depths, binned
from .errors import AnalysisError
from .exponents import windowed_power_law
from .finite_size import mean_relative_difference
from .runs import FLOOR_D, Z_MIN_D, as_runs, select
from .stats import group_means, percentile_interval

#: The half-width factor of the window of ``lambda_eff`` at ``u z0``: ``u z0 / f .. u z0 f``.
WINDOW_FACTOR = 2 ** 0.25
#: Points of each start's curves as stored (in z and in u).
CURVE_POINTS = 200


def _pooled_slope(lnF, lnz0):
    """Slope of ``lnF[..., s, u]`` on ``lnz0[s]`` across starts, per ``u`` and pooled over
    the ``u`` every start has: ``(per_u, pooled)``."""
    c = lnz0 - lnz0.mean()
    with warnings.catch_warnings():      # a u no start reaches: NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        dev = lnF - np.nanmean(lnF, axis=-2, keepdims=True)
    per_u = np.sum(dev * c[:, None], axis=-2) / np.sum(c**2)
    full = np.all(np.isfinite(lnF), axis=-2)
    with np.errstate(invalid="ignore", divide="ignore"):
        pooled = np.nanmean(np.where(full, per_u, np.nan), axis=-1)
    return per_u, pooled


class StartConvergence:
    """``F(z; z0)`` of one size from several starts: convergence, ``lambda`` at fixed ``z/z0``.

    Parameters
    ----------
    depths : tuple of float
        Depths (rows) of the comparison of consecutive starts.
    u : tuple of float
        ``z / z0`` of the exponents.
    tol : float
        Relative half-width of the band averaged at a depth.
    z_min_D, floor_D : float
        The depth window.
    n_boot, level, seed
    agree_rel : float
        ``|d|`` below which consecutive starts agree even where ``d``'s interval excludes 0.

    Attributes
    ----------
    D : int
    starts : list of int
        The fill heights ``H0``, ascending; ``z0`` the mean start depth of each.
    n_runs : dict of int to int
    depths : list of float
        The depths reached by two starts or more.
    F, F_ci : ndarray ``(n_starts, n_depths)``, ``(2, ...)``
    ratio, ratio_ci : ndarray ``(n_starts - 1, n_depths)``
        ``F(z; z0_{k+1}) / F(z; z0_k) - 1``.
    d, d_ci : ndarray ``(n_starts - 1,)``
        ``ratio``'s mean over the depths every start reaches.
    agree, converging, converged_from
        As for :class:`~.finite_size.FiniteSizeScaling`, over starts.
    lambda_u, lambda_u_ci : ndarray ``(n_u,)``
        The slope across starts at each ``u`` (NaN where a start does not reach it).
    lambda_pooled, lambda_pooled_ci : float, (float, float)
    lambda_eff, lambda_eff_ci : ndarray ``(n_starts, n_u)``
    curves : dict
        Per start: ``z`` and ``F`` binned in depth, ``u`` and ``F / z^lambda_pooled``.
    """

    def __init__(self, depths=(50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0),
                 u=(0.1, 0.2, 0.3, 0.5, 0.7), tol=0.05, z_min_D=Z_MIN_D, floor_D=FLOOR_D,
                 n_boot=200, level=0.95, seed=0, agree_rel=0.02):
        self.depths, self.u, self.tol = tuple(depths), tuple(u), tol
        self.z_min_D, self.floor_D = z_min_D, floor_D
        self.n_boot, self.level, self.seed, self.agree_rel = n_boot, level, seed, agree_rel

    def compute(self, runs) -> "StartConvergence":
        """``runs``: one size, two fill heights or more, two runs or more each."""
        runs = as_runs(runs)
        by_h0: dict = {}
        for r in runs:
            by_h0.setdefault(int(r.H0), []).append(r)
        by_h0 = {h: g for h, g in sorted(by_h0.items()) if len(g) >= 2}
        if len({r.D for r in runs}) != 1 or len(by_h0) < 2:
            raise AnalysisError("a start-depth comparison needs one size and two fill heights "
                                "with two runs or more")
        self.D, self.starts = runs[0].D, list(by_h0)
        self.n_runs = {h: len(g) for h, g in by_h0.items()}
        self.z0 = np.array([np.mean([r.z[0] for r in g]) for g in by_h0.values()])
        groups = [select(g, self.z_min_D, self.floor_D) for g in by_h0.values()]
        self._compare(groups)
        self._exponents(groups)
        return self

    def _compare(self, groups):
        mats = [at_depths([r.z for r in g], [r.F for r in g], self.depths, self.tol)
                for g in groups]
        F = np.array([_mean(M) for M in mats])
        cols = np.sum(np.isfinite(F), axis=0) >= 2
        self.depths_used = [d for d, c in zip(self.depths, cols) if c]
        F, mats = F[:, cols], [M[:, cols] for M in mats]
        boot = np.stack(group_means(mats, self.n_boot, self.seed), axis=1)
        boot = np.where(np.isfinite(F)[None], boot, np.nan)
        self.F, self.F_ci = F, percentile_interval(boot, self.level)
        with np.errstate(invalid="ignore", divide="ignore"):
            self.ratio = F[1:] / F[:-1] - 1
            self.ratio_ci = percentile_interval(boot[:, 1:] / boot[:, :-1] - 1, self.level)
        every = np.all(np.isfinite(F), axis=0)
        self.common_depths = [d for d, c in zip(self.depths_used, every) if c]
        self.d = mean_relative_difference(F[:, every])
        self.d_ci = percentile_interval(mean_relative_difference(boot[:, :, every]), self.level)
        self.agree = (((self.d_ci[0] <= 0) & (self.d_ci[1] >= 0))
                      | (np.abs(self.d) <= self.agree_rel))
        self.converging = bool(abs(self.d[-1]) < abs(self.d[0])) if len(self.d) >= 2 else None
        later = [k for k in range(len(self.d)) if self.agree[k:].all()]
        self.converged_from = self.starts[later[0]] if later else None

    def _exponents(self, groups):
        mats = [at_depths([r.z for r in g], [r.F for r in g], [u * z0 for u in self.u],
                          self.tol) for g, z0 in zip(groups, self.z0)]
        lnz0 = np.log(self.z0)
        with np.errstate(invalid="ignore", divide="ignore"):
            lnF = np.log(np.array([_mean(M) for M in mats]))
            boot = np.log(np.stack(group_means(mats, self.n_boot, self.seed + 1), axis=1))
        self.lambda_u, self.lambda_pooled = _pooled_slope(lnF, lnz0)
        per_u, pooled = _pooled_slope(boot, lnz0)
        self.lambda_u_ci = percentile_interval(per_u, self.level)
        lo, hi = percentile_interval(pooled, self.level)
        self.lambda_pooled, self.lambda_pooled_ci = float(self.lambda_pooled), (float(lo),
                                                                                 float(hi))
        self.lambda_eff = np.full((len(groups), len(self.u)), np.nan)
        self.lambda_eff_ci = np.full((2, len(groups), len(self.u)), np.nan)
        for k, (g, z0) in enumerate(zip(groups, self.z0)):
            for j, u in enumerate(self.u):
                try:
                    fit = windowed_power_law([r.z for r in g], [r.F for r in g],
                                             (u * z0 / WINDOW_FACTOR, u * z0 * WINDOW_FACTOR),
                                             n_boot=self.n_boot, ci=self.level, seed=self.seed)
                except ValueError:
                    continue
                self.lambda_eff[k, j], self.lambda_eff_ci[:, k, j] = fit.lambda_, fit.ci
        self.curves = {h: self._curve(g, z0) for h, g, z0 in zip(self.starts, groups, self.z0)}

    def _curve(self, g, z0) -> dict:
        """One start's mean ``F(z)``, and ``F / z^lambda`` against ``u``, binned."""
        lam = self.lambda_pooled if np.isfinite(self.lambda_pooled) else 0.0
        z, F = binned([r.z for r in g], [r.F for r in g], max(2.0, z0 / CURVE_POINTS))
        u, S = binned([r.z / z0 for r in g], [r.F / r.z**lam for r in g], 1.0 / CURVE_POINTS)
        F, S = _mean(F), _mean(S)
        return {"z": z[np.isfinite(F)], "F": F[np.isfinite(F)], "u": u[np.isfinite(S)],
                "scaled": S[np.isfinite(S)]}


def _mean(M):
    """Column means of a runs-by-depths matrix; NaN where fewer than two runs have a value."""
    n = np.sum(np.isfinite(M), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n >= 2, np.nansum(M, axis=0) / np.maximum(n, 1), np.nan)
