"""Finite drive speed: the force and the bed's response against a cap on the relaxation.

The paper proposes to tune the object's speed "by prematurely stopping the
updates in the relaxation". A sweep lets every movable dimer fall one
move, so it is the model's unit of time for the grains: a dimer falls at
most about one lattice spacing per sweep. A cap of ``c`` sweeps per step
therefore moves the object one lattice step per ``c`` grain-time units, a
speed ``1 / c`` in units of the grains' fall speed; without a cap the
object waits for the bed to come to rest (quasi-static, speed 0). The
cap only bites at steps whose relaxation needs more sweeps, so
:class:`CapResponse` also reports the uncapped runs' sweeps per step and
the fraction of steps each cap cuts short.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.speed import CapResponse
>>> rng, z = np.random.default_rng(0), 200.5 - 2.0 * np.arange(100)
>>> def run(c):                      # a faster drive (smaller cap) lifts more
...     k = 1.0 if c is None else 1.0 + 1.0 / c
...     return Run(z=z, F=rng.poisson(k * np.maximum(z, 0) ** 2 / 10), D=4,
...                extras={"sweeps": np.full(100, 3 if c is None else min(3, c))})
>>> cr = CapResponse(at_D=(20,), n_boot=20).compute({c: [run(c) for _ in range(10)]
...                                                  for c in (1, 2, None)})
>>> cr.relative_force[:, 0].round(1).tolist()
[2.0, 1.5, 1.0]
>>> cr.capped_fraction.tolist()
[1.0, 1.0, 0.0]
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import stats
from scipy.optimize import curve_fit

from .grouping import ForceByGroup, GroupSettings
from .runs import select
from .stats import bootstrap, nan_percentiles, resampled_means


def _run_means(runs, key, reduce):
    """``reduce`` of extra ``key`` per run (NaN for runs without it)."""
    return np.array([reduce(np.asarray(r.extras[key], float)) if key in r.extras else np.nan
                     for r in runs])


def _heave(run):
    """Highest rise of the surface above ``h_s`` during the run (NaN without --surface)."""
    cols = run.extras.get("surface_columns")
    return np.nan if cols is None else float(np.max(cols) - run.h_s)


class CapResponse(GroupSettings):
    """``<F>``, the exponent, the wake void and the heave for each ``max_sweeps`` cap.

    Parameters
    ----------
    at_D : sequence of float, default (10, 20, 40)
        Depths ``z / D`` at which the force is compared.
    n_boot : int, default 200
    ci : float, default 0.95
    seed : int, default 0
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window, see :func:`~tetrisdrag.analysis.runs.select`.
    bin_width : float, default 2.0

    Attributes
    ----------
    caps : list
        The caps, ascending, ``None`` (no cap) last.
    speed : ndarray
        ``1 / cap`` (0 without a cap): lattice steps per sweep.
    force, force_ci : ndarray, shape (n_caps, n_at), (2, ...)
        ``<F>`` at each depth.
    relative_force, relative_force_ci : ndarray
        ``force`` over the uncapped one (NaN without an uncapped group).
    exponent, exponent_ci : ndarray, shape (n_caps,), (2, n_caps)
        ``lambda`` of ``<F> ~ z^lambda`` in the depth window.
    wake_void, wake_void_ci : ndarray
        Mean wake void per step in the window (NaN without ``wake_void``).
    heave, heave_ci : ndarray
        Highest surface rise above ``h_s`` during a run, mean over runs.
    capped_fraction : ndarray
        Fraction of the window's steps whose relaxation hit the cap.
    sweeps_median, sweeps_p90 : ndarray
        Sweeps per step in the window: what the uncapped relaxation needs.
    """


    def compute(self, groups: dict) -> "CapResponse":
        """``groups``: ``{cap: runs}`` of one size (``None`` for no cap); returns self."""
        ordered = {c: groups[c] for c in sorted(groups, key=lambda c: np.inf if c is None else c)}
        fg = ForceByGroup(**self.settings()).compute(ordered)
        self.D, self.caps = fg.D, fg.labels
        self.force, self.force_ci = fg.force, fg.force_ci
        self.exponent, self.exponent_ci = fg.exponent, fg.exponent_ci
        rows = [self._bed(runs, cap, i) for i, (cap, runs) in enumerate(zip(fg.labels, fg.runs))]
        for name in rows[0]:
            setattr(self, name, np.array([row[name] for row in rows]))
        for name in ("wake_void_ci", "heave_ci"):
            setattr(self, name, np.moveaxis(getattr(self, name), 0, 1))
        self.speed = np.array([0.0 if c is None else 1.0 / c for c in self.caps])
        if None in self.caps:
            base = self.force[self.caps.index(None)]
            self.relative_force, self.relative_force_ci = self.force / base, self.force_ci / base
        else:
            self.relative_force = np.full_like(self.force, np.nan)
            self.relative_force_ci = np.full_like(self.force_ci, np.nan)
        return self

    def _bed(self, runs, cap, i):
        """The wake, heave and relaxation lengths of one cap's runs (inside the window)."""
        void = _run_means(runs, "wake_void", np.mean)
        heave = np.array([_heave(r) for r in runs])
        sweeps = np.concatenate([np.asarray(r.extras.get("sweeps", []), float) for r in runs])
        have = len(sweeps) > 0
        return {
            "wake_void": np.mean(void),
            "wake_void_ci": self.interval_of(lambda idx: void[idx].mean(axis=1), len(runs), i),
            "heave": np.mean(heave),
            "heave_ci": self.interval_of(lambda idx: heave[idx].mean(axis=1), len(runs), i),
            "capped_fraction": (np.nan if not have else
                                0.0 if cap is None else float(np.mean(sweeps >= cap))),
            "sweeps_median": float(np.median(sweeps)) if have else np.nan,
            "sweeps_p90": float(np.percentile(sweeps, 90)) if have else np.nan,
        }


#: Resamples the law is refitted on for its parameters' intervals (each a least-squares fit
#: per depth).
REFITS = 50


def band_means(runs, at: np.ndarray, half_width: float = 0.1) -> np.ndarray:
    """``(n_runs, n_at)``: each run's mean ``F`` over its steps with ``|z / at - 1| <=
    half_width`` (NaN where it has none)."""
    out = np.full((len(runs), len(at)), np.nan)
    for i, r in enumerate(runs):
        for j, q in enumerate(at):
            m = np.abs(r.z / q - 1) <= half_width
            if m.any():
                out[i, j] = r.F[m].mean()
    return out


def speed_law(v, ratio):
    """``1 + A v^beta`` at speeds ``v`` (the form fitted to the force's ratios)."""
    A, beta = ratio
    return 1 + A * np.asarray(v, float) ** beta


def fit_law(v, y, se):
    """Least-squares ``(A, beta)`` of ``y = 1 + A v^beta`` weighted by ``1 / se``, and its
    chi^2 (NaNs where it cannot be fitted)."""
    ok = np.isfinite(y) & np.isfinite(se) & (se > 0)
    if ok.sum() < 3:
        return np.array([np.nan, np.nan]), np.nan
    v, y, se = v[ok], y[ok], se[ok]
    start = [max(y.max() - 1, 1e-3), 1.0]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # an inestimable covariance: the fit stands
            p, _ = curve_fit(lambda x, A, b: speed_law(x, (A, b)), v, y, p0=start, sigma=se,
                             absolute_sigma=True, maxfev=2000)
    except (RuntimeError, ValueError):
        return np.array([np.nan, np.nan]), np.nan
    return p, float(np.sum(((y - speed_law(v, p)) / se) ** 2))


class PairedCaps(GroupSettings):
    """The force at each cap over the uncapped force, paired by seed, and a law ``F(v)``.

    The bed is settled without a cap, so the runs of one seed share their bed at
    every cap: each resample draws seeds, and every cap's mean and the uncapped
    one are taken over the same seeds (a paired ratio). At each depth ``q D`` of
    ``at_D`` a run's force is its mean over the steps within 10 % of that depth.

    The law is ``<F>_v / <F>_0 = 1 + A v^beta`` with ``v = 1 / cap``, fitted over
    the finite caps with the resamples' standard errors; it fits where its chi^2
    has a p-value of at least ``1 - ci``.

    Attributes
    ----------
    caps : list
        Finite caps ascending, then ``None``.
    speed : ndarray
        ``1 / cap`` (0 without a cap).
    ratio, ratio_ci : ndarray, shape (n_caps, n_at), (2, n_caps, n_at)
    step, step_ci : ndarray, shape (n_caps - 2, n_at), (2, ...)
        The paired difference of the ratios of consecutive finite caps, the
        larger cap's minus the smaller's: an interval above 0 is a slower drive
        lifting more (the response is not monotonic there).
    difference_ci : ndarray, shape (2, n_caps, n_caps, n_at)
        The interval of the paired difference ``ratio[i] - ratio[k]`` of every
        two caps.
    law, law_ci : ndarray, shape (n_at, 2), (2, n_at, 2)
        ``(A, beta)`` per depth and their intervals (refitted on each resample).
    chi2, dof, p_fit : ndarray, shape (n_at,)
    n_seeds : int
        Seeds run at every cap.
    """

    def compute(self, groups: dict) -> "PairedCaps":
        """``groups``: ``{cap: runs}`` of one size, ``None`` for no cap; returns self."""
        caps = sorted(groups, key=lambda c: np.inf if c is None else c)
        if None not in caps or len(caps) < 2:
            raise ValueError("paired cap ratios need the uncapped runs and a capped group")
        by_seed = [{r.seed: r for r in select(groups[c], self.z_min_D, self.floor_D)}
                   for c in caps]
        seeds = sorted(set.intersection(*(set(b) for b in by_seed)))
        if len(seeds) < 2:
            raise ValueError("paired cap ratios need two or more seeds run at every cap")
        self.D = next(iter(by_seed[0].values())).D
        self.caps, self.n_seeds = caps, len(seeds)
        self.speed = np.array([0.0 if c is None else 1.0 / c for c in caps])
        at = self.at_D * self.D
        F = np.stack([band_means([b[s] for s in seeds], at) for b in by_seed])  # cap, seed, at

        def ratios(idx):
            m = np.stack([resampled_means(f, idx) for f in F])     # cap, boot, at
            return np.moveaxis(m / m[-1], 0, 1)                     # boot, cap, at

        full = ratios(np.arange(len(seeds))[None, :])[0]
        lo, hi, boot = self._interval(ratios, len(seeds))
        self.ratio, self.ratio_ci = full, np.stack([lo, hi])
        steps = lambda r: r[..., 1:-1, :] - r[..., :-2, :]          # noqa: E731
        self.step = steps(full)
        self.step_ci = self._percentiles(steps(boot))
        self.difference_ci = self._percentiles(boot[:, :, None] - boot[:, None, :])
        v = self.speed[:-1]
        se = np.nanstd(boot[:, :-1], axis=0)
        fits = [fit_law(v, full[:-1, j], se[:, j]) for j in range(len(at))]
        self.law = np.array([f[0] for f in fits])
        self.chi2 = np.array([f[1] for f in fits])
        n_fit = np.isfinite(full[:-1]).sum(axis=0)
        self.dof = n_fit - 2
        with np.errstate(invalid="ignore"):
            self.p_fit = np.where(self.dof > 0, stats.chi2.sf(self.chi2, np.maximum(self.dof, 1)),
                                  np.nan)
        refits = np.array([[fit_law(v, b[:-1, j], se[:, j])[0] for j in range(len(at))]
                           for b in boot[:REFITS]])
        self.law_ci = self._percentiles(refits)
        return self

    def _percentiles(self, samples):
        return nan_percentiles(samples, [50 * (1 - self.ci), 50 * (1 + self.ci)])

    def _interval(self, statistic, n):
        return bootstrap(statistic, n, n_boot=self.n_boot, seed=self.seed, level=self.ci,
                         method="percentile", samples=True)
