"""History: how ``<F>`` at a depth depends on where the run started.

The paper treats the force as a function of the depth ``z`` alone. Runs
started from different fill heights ``H0`` (start depths ``z0``, the first
step's depth) test that. :class:`StartDependence` compares, per size, the
curves of the start depths present, in one of three depth variables:

- ``"z"``: depth below the initial surface (the paper's);
- ``"travelled"``: ``z0 - z``, the distance the object has come;
- ``"immersion"``: depth below the current, heaved surface above the
  object, ``z + surface_y - h_s`` (needs the ``surface_y`` extra).

A variable that removes the history makes the curves of all starts agree.
At fixed depth it measures the force at each start, the ratio between
consecutive starts (a steady state shows as ratios that approach 1 as
``z0`` grows) and the history exponent ``d log <F> / d log z0``.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.history import StartDependence
>>> rng = np.random.default_rng(seed=0)
>>> def run(H0):                    # F = z^2 (z0 / 100)^-0.3: history exponent -0.3
...     z = H0 - 4.0 - 2.0 * np.arange(H0 // 2 - 2)
...     return Run(z=z, F=rng.poisson(z**2 * (z[0] / 100) ** -0.3), D=2, H0=H0)
>>> sd = StartDependence(at_D=(20,), n_boot=20).compute([run(H) for H in (200, 400) for _ in range(20)])
>>> round(float(sd.slope[2][0]), 1)
-0.3
"""

from __future__ import annotations

import numpy as np

from .errors import AnalysisError
from .force import BinnedRuns
from .grouping import GroupSettings
from .runs import FLOOR_D, Z_MIN_D, Run, as_runs, by_size, select
from ._kernels import start_measures
from .stats import percentile_interval, resample_runs

VARIABLES = ("z", "travelled", "immersion")


def depth_variable(run: Run, variable: str, z0: float) -> np.ndarray:
    """The run's depths in ``variable`` (see the module docstring); ``z0`` its start depth."""
    if variable == "z":
        return run.z
    if variable == "travelled":
        return z0 - run.z
    if variable == "immersion":
        if "surface_y" not in run.extras:
            raise KeyError("the immersion depth needs the per-step extra 'surface_y' "
                           "(record runs with --surface)")
        return run.z + np.asarray(run.extras["surface_y"], float) - run.h_s
    raise AnalysisError(f"variable must be one of {VARIABLES}, got {variable!r}")


def by_start(runs: list[Run]) -> dict[int, list[Run]]:
    """Group one size's runs by fill height ``H0``, ascending."""
    groups: dict[int, list[Run]] = {}
    for r in runs:
        if r.H0 is None:
            raise AnalysisError("a run without H0 cannot be grouped by start depth")
        groups.setdefault(int(r.H0), []).append(r)
    return dict(sorted(groups.items()))


def _curve_at(b: BinnedRuns, rows, v):
    """The mean force of the runs ``rows`` of ``b`` at the depths ``v`` (NaN outside)."""
    return _value_at(b.curve(rows), v)


def _value_at(c, v):
    ok = np.isfinite(c.mean)
    if ok.sum() < 2:
        return np.full(np.shape(v), np.nan)
    return np.interp(v, c.z[ok], c.mean[ok], left=np.nan, right=np.nan)


def _mismatch(c1, c2):
    """RMS of ``2 (F1 - F2) / (F1 + F2)`` over two curves' common range of depth."""
    lo, hi = max(c1.z.min(), c2.z.min()), min(c1.z.max(), c2.z.max())
    v = np.union1d(c1.z, c2.z)
    v = v[(v >= lo) & (v <= hi)]
    if len(v) < 3:
        return np.nan
    f1, f2 = np.interp(v, c1.z, c1.mean), np.interp(v, c2.z, c2.mean)
    ok = (f1 + f2) > 0
    return float(np.sqrt(np.mean((2 * (f1 - f2)[ok] / (f1 + f2)[ok]) ** 2)))


class StartDependence(GroupSettings):
    """``<F>`` from several start depths, per size, in one depth variable.

    Parameters
    ----------
    variable : {"z", "travelled", "immersion"}, default "z"
    at_D : sequence of float, default (10, 20, 40)
        Depths (in ``variable``, units of ``D``) at which the starts are compared.
    n_boot : int, default 200
        Resamples of runs, per start.
    ci : float, default 0.95
    seed : int, default 0
    z_min_D, floor_D : float, default 2.0, 2.0
        Each run's window: ``z >= z_min_D D`` and at least ``floor_D D``
        travelled, as in :func:`~tetrisdrag.analysis.runs.select`.
    bin_width : float, default 2.0

    Attributes
    ----------
    starts : dict of int to ndarray
        Per size, the mean start depth ``z0 / D`` of each fill height.
    fill_heights : dict of int to list of int
    value, value_ci : dict of int to ndarray, shape (n_at, n_starts) and (2, ...)
        ``<F>`` at each depth and start.
    ratio, ratio_ci : dict of int to ndarray, shape (n_at, n_starts - 1)
        ``<F>(next start) / <F>(start)`` at each depth.
    slope, slope_ci : dict of int to ndarray, shape (n_at,)
        Least-squares ``d log <F> / d log z0`` over the starts that reach the depth.
    mismatch, mismatch_ci : dict of int to ndarray, shape (n_starts - 1,)
        RMS relative difference between consecutive starts' curves over
        their common range: 0 when ``variable`` removes the history.
    """

    def __init__(self, variable="z", at_D=(10, 20, 40), n_boot=200, ci=0.95, seed=0,
                 z_min_D=Z_MIN_D, floor_D=FLOOR_D, bin_width=2.0, interval="percentile"):
        if variable not in VARIABLES:
            raise AnalysisError(f"variable must be one of {VARIABLES}, got {variable!r}")
        super().__init__(at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width, interval)
        self.variable = variable

    def compute(self, runs) -> "StartDependence":
        """Compare the starts of every size with at least two; returns self."""
        names = ("value", "ratio", "slope", "mismatch")
        for name in names + ("starts", "fill_heights"):
            setattr(self, name, {})
        for name in names:
            setattr(self, name + "_ci", {})
        for D, group in by_size(as_runs(runs)).items():
            starts = by_start(group)
            if len(starts) >= 2:
                self._size(D, starts)
        return self

    def _size(self, D, starts):
        z0 = {H: float(np.mean([r.z[0] for r in g])) for H, g in starts.items()}
        binned = []
        for H, g in starts.items():
            kept = [r for r in select(g, self.z_min_D, self.floor_D) if len(r.z)]
            binned.append(BinnedRuns([depth_variable(r, self.variable, r.z[0]) for r in kept],
                                     [r.F for r in kept], self.bin_width))
        self.fill_heights[D] = list(starts)
        self.starts[D] = np.array(list(z0.values())) / D
        v = self.at_D * D
        log_z0 = np.log(np.array(list(z0.values())))

        def measure(rows):
            curves = [b.curve(r) for b, r in zip(binned, rows)]
            val = np.stack([_value_at(c, v) for c in curves], axis=-1)
            mis = np.array([_mismatch(c1, c2) for c1, c2 in zip(curves, curves[1:])])
            return val, val[:, 1:] / val[:, :-1], _slopes(log_z0, val), mis

        full = measure([None] * len(binned))
        val, mis = _resampled(binned, v, self.n_boot, self.seed)
        boot = (val, val[..., 1:] / val[..., :-1], _slopes(log_z0, val), mis)
        for i, name in enumerate(("value", "ratio", "slope", "mismatch")):
            getattr(self, name)[D] = full[i]
            getattr(self, name + "_ci")[D] = percentile_interval(boot[i], self.ci)


def _resampled(binned, v, n_boot, seed):
    """Each start's mean force at the depths ``v`` and each consecutive pair's mismatch,
    ``(n_boot, len(v), n_starts)`` and ``(n_boot, n_starts - 1)``, over resamples that
    draw each start's runs independently from one generator (start by start within a
    resample), all in one kernel (:func:`~._kernels.start_measures`)."""
    rng = np.random.default_rng(seed)
    n_runs = np.array([b.F.shape[0] for b in binned])
    n_bins = np.array([b.F.shape[1] for b in binned])
    idx = np.zeros((n_boot, len(binned), n_runs.max()), np.int64)
    for k in range(n_boot):
        for s, n in enumerate(n_runs):
            idx[k, s, :n] = resample_runs(n, 1, rng)[0]
    F = np.full((len(binned), n_runs.max(), n_bins.max()), np.nan)
    z = np.full((len(binned), n_bins.max()), np.nan)
    for s, b in enumerate(binned):
        F[s, :n_runs[s], :n_bins[s]], z[s, :n_bins[s]] = b.F, b.z
    val = np.empty((n_boot, len(v), len(binned)))
    mis = np.empty((n_boot, len(binned) - 1))
    start_measures(F, z, n_runs, n_bins, idx, np.asarray(v, float), val, mis)
    return val, mis


def _slopes(log_z0, val):
    """Per depth (each row of ``val``, ``(..., n_at, n_starts)``), the least-squares slope of
    ``log val`` on ``log z0`` over the finite starts (NaN with fewer than two)."""
    ok = np.isfinite(val) & (val > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        y = np.log(np.where(ok, val, 1.0))
        x = np.broadcast_to(log_z0, val.shape)
        n = ok.sum(axis=-1, keepdims=True)
        dx = np.where(ok, x - np.where(ok, x, 0.0).sum(axis=-1, keepdims=True) / n, 0.0)
        dy = np.where(ok, y - np.where(ok, y, 0.0).sum(axis=-1, keepdims=True) / n, 0.0)
        out = (dx * dy).sum(axis=-1) / (dx * dx).sum(axis=-1)
    return np.where(n[..., 0] >= 2, out, np.nan)


def by_start_depth_D(runs) -> dict[int, list[Run]]:
    """Group runs by fill height in units of their size, ``round(H0 / D)``, ascending.

    Within a group every size starts at about the same ``z0 / D``; a
    :class:`~tetrisdrag.analysis.similarity.SizeSpread` of each group tests
    ``F / D^2 = f(z / D, z0 / D)``.
    """
    groups: dict[int, list[Run]] = {}
    for r in as_runs(runs):
        if r.H0 is None:
            raise AnalysisError("a run without H0 cannot be grouped by start depth")
        groups.setdefault(round(r.H0 / r.D), []).append(r)
    return dict(sorted(groups.items()))
