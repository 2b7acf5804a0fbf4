"""Finite-size scaling of ensembles at ``H0 = c D``: ``F / D^2`` against ``z / D`` per size.

Every size of a geometrically similar design starts at the same ``z0 / D``,
so the paper's collapse says their curves ``F / D^2 (z / D)`` coincide.
:class:`FiniteSizeScaling` bins each run on a common ``z / D`` grid, fits
the one-correction form ``y(x) (1 + b(x) D^-omega)``
(:func:`~.scaling.fit_corrections`), takes the local exponent of
``F ~ D^a`` between consecutive sizes (:func:`~.scaling.size_exponents`),
and tests whether consecutive sizes converge: the mean relative
difference ``d`` of their curves over the depths both reach. Every
interval resamples the runs of each size (:func:`~.stats.group_means`).

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> def run(D, i):
...     z = 25 * D - 2.0 * np.arange(12 * D) - 0.3 * i
...     return Run(z=z, F=np.round(0.5 * z**2 * (1 + 0.5 * D**-1.0)).astype(int), D=D)
>>> fss = FiniteSizeScaling(n_boot=20).compute([run(D, i) for D in (4, 8, 16) for i in range(3)])
>>> fss.sizes, round(fss.fit.omega, 1)
([4, 8, 16], 1.0)
"""

from __future__ import annotations

import warnings

import numpy as np

from .depths import binned
from .errors import AnalysisError
from .runs import FLOOR_D, Z_MIN_D, as_runs, by_size, select
from .scaling import fit_corrections, size_exponents
from .stats import group_means, percentile_interval


def _se(M):
    n = np.sum(np.isfinite(M), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        sd = np.nanstd(M, axis=0, ddof=1) if M.shape[0] > 1 else np.full(M.shape[1], np.nan)
        return np.where(n > 1, sd / np.sqrt(n), np.nan)


def mean_relative_difference(Y) -> np.ndarray:
    """Per consecutive pair of rows, the mean over the columns both have of
    ``Y[i + 1] / Y[i] - 1``; works on ``(..., n, m)`` stacks.

    >>> mean_relative_difference(np.array([[1.0, 2.0], [1.1, 2.2], [1.1, np.nan]])).round(3)
    array([0.1, 0. ])
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        r = Y[..., 1:, :] / Y[..., :-1, :] - 1.0
        n = np.sum(np.isfinite(r), axis=-1)
        return np.where(n > 0, np.nansum(r, axis=-1) / np.maximum(n, 1), np.nan)


def fit_p_value(fit) -> float:
    """The chi-square p-value of a :class:`~.scaling.CorrectionFit` (NaN without a degree
    of freedom): below ``1 - level``, the one-omega form does not describe the sizes."""
    from scipy import stats
    return float(stats.chi2.sf(fit.chi2, fit.dof)) if fit.dof > 0 else float("nan")


class FiniteSizeScaling:
    """``F / D^2`` against ``z / D`` per size, its one-omega fit and the convergence in ``D``.

    Parameters
    ----------
    bin_D : float
        Bin width in ``z / D``.
    z_D : tuple of float
        Depths ``z / D`` at which the exponents ``a`` are tabulated.
    z_min_D, floor_D : float
        The depth window (:func:`~.runs.select`).
    n_boot, level, seed
        Resamples of runs per size, interval level, seed.
    agree_rel : float
        ``|d|`` below which two consecutive sizes agree even where the interval
        of ``d`` excludes zero.

    Attributes
    ----------
    sizes : list of int
    n_runs : dict of int to int
    x : ndarray
        Bin centres ``z / D`` reached by two sizes or more.
    F_D2, F_D2_ci : ndarray, ``(n_sizes, m)`` and ``(2, n_sizes, m)``
        Mean ``F / D^2`` per size and bin (NaN where a size does not reach).
    fit : CorrectionFit or None
        None with fewer than three sizes at every bin.
    omega_ci : (float, float)
    y_ci : ndarray ``(2, m)``
    a, a_ci : ndarray ``(n_sizes - 1, m)``, ``(2, n_sizes - 1, m)``
        ``F ~ D^a`` between sizes ``i`` and ``i + 1``.
    d, d_ci : ndarray ``(n_sizes - 1,)``, ``(2, n_sizes - 1)``
        Mean relative difference of consecutive sizes' curves.
    agree : ndarray of bool
        Per pair: ``d``'s interval holds zero or ``|d| <= agree_rel``.
    converging : bool or None
        ``|d|`` of the last pair below the first's (None with one pair).
    converged_from : int or None
        The smallest size from which every later pair agrees.
    """

    def __init__(self, bin_D=1.0, z_D=(4.0, 8.0, 16.0, 32.0), z_min_D=Z_MIN_D,
                 floor_D=FLOOR_D, n_boot=200, level=0.95, seed=0, agree_rel=0.02):
        self.bin_D, self.z_D = bin_D, tuple(z_D)
        self.z_min_D, self.floor_D = z_min_D, floor_D
        self.n_boot, self.level, self.seed, self.agree_rel = n_boot, level, seed, agree_rel

    def compute(self, runs) -> "FiniteSizeScaling":
        """Bin, fit and resample ``runs`` (two runs or more per size, two sizes or more)."""
        groups = {D: g for D, g in by_size(select(as_runs(runs), self.z_min_D,
                                                  self.floor_D)).items()
                  if sum(len(r.z) > 0 for r in g) >= 2}
        if len(groups) < 2:
            raise AnalysisError("finite-size scaling needs two sizes with two runs or more")
        self.sizes, self.n_runs = list(groups), {D: len(g) for D, g in groups.items()}
        top = max(float(r.z.max()) / D for D, g in groups.items() for r in g if len(r.z))
        n_bins = int(np.floor(top / self.bin_D)) + 1
        mats = [binned([r.z / D for r in g], [r.F / D**2 for r in g], self.bin_D, n_bins)[1]
                for D, g in groups.items()]
        centres = (np.arange(n_bins) + 0.5) * self.bin_D
        with warnings.catch_warnings():      # bins a size does not reach: NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            Y = np.array([np.nanmean(M, axis=0) for M in mats])
            se = np.array([_se(M) for M in mats])
        Y = np.where(np.array([np.sum(np.isfinite(M), 0) >= 2 for M in mats]), Y, np.nan)
        cols = np.sum(np.isfinite(Y), axis=0) >= 2
        self.x, Y = centres[cols], Y[:, cols]
        se = se[:, cols]
        boot = np.stack(group_means([M[:, cols] for M in mats], self.n_boot, self.seed), axis=1)
        boot = np.where(np.isfinite(Y)[None], boot, np.nan)
        self.F_D2, self.F_D2_ci = Y, percentile_interval(boot, self.level)
        self._fit(Y, se, boot)
        self._exponents(Y, boot)
        self._convergence(Y, boot)
        return self

    def _fit(self, Y, se, boot):
        D = np.array(self.sizes, float)
        try:
            self.fit = fit_corrections(D, Y, se)
        except ValueError:
            self.fit, self.omega_ci = None, (np.nan, np.nan)
            self.y_ci = np.full((2, len(self.x)), np.nan)
            return
        fits = [fit_corrections(D, b, se) for b in boot]
        lo, hi = percentile_interval(np.array([f.omega for f in fits]), self.level)
        self.omega_ci = (float(lo), float(hi))
        self.y_ci = percentile_interval(np.array([f.y for f in fits]), self.level)

    def _exponents(self, Y, boot):
        D = np.array(self.sizes, float)
        D2 = D[:, None] ** 2
        with np.errstate(invalid="ignore", divide="ignore"):
            self.a = size_exponents(D, Y * D2)
            self.a_ci = percentile_interval(
                np.array([size_exponents(D, b * D2) for b in boot]), self.level)

    def _convergence(self, Y, boot):
        self.d = mean_relative_difference(Y)
        self.d_ci = percentile_interval(mean_relative_difference(boot), self.level)
        self.agree = ((self.d_ci[0] <= 0) & (self.d_ci[1] >= 0)) | (np.abs(self.d)
                                                                     <= self.agree_rel)
        self.converging = (bool(abs(self.d[-1]) < abs(self.d[0])) if len(self.d) >= 2
                           else None)
        later = [i for i in range(len(self.d)) if self.agree[i:].all()]
        self.converged_from = self.sizes[later[0]] if later else None

    def tabulated(self) -> dict:
        """``a`` and its interval at each of ``z_D`` the curves reach (the nearest bin):
        ``{"z_D": [...], "a": (pairs, k), "a_ci": (2, pairs, k)}``."""
        keep = [x for x in self.z_D if len(self.x) and self.x[0] <= x <= self.x[-1]]
        j = [int(np.argmin(np.abs(self.x - x))) for x in keep]
        return {"z_D": keep, "a": self.a[:, j], "a_ci": self.a_ci[:, :, j]}
