"""Runs grouped by a parameter that the depth window does not see: cap, shape, drive.

:class:`ForceByGroup` compares the groups' ``<F>`` at depths and exponents.

:class:`~tetrisdrag.analysis.runs.Run` holds each results file's
parameters as fields; the ensembles of the paper's proposed extensions
differ in one of them (``max_sweeps``, ``shape``, ``drive``), by which
:func:`runs_by_attr` groups. Each run also hands out its per-step ``sweeps``
record as an extra (the relaxation's length, which a cap cuts short).

Examples
--------
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.grouping import runs_by_attr
>>> def run(cap):
...     return Run(z=[5.0, 3.0], F=[4, 2], D=1, max_sweeps=cap, extras={"sweeps": [3, 1]})
>>> groups = runs_by_attr([run(None), run(4), run(1)], "max_sweeps")
>>> list(groups)
[1, 4, None]
>>> groups[None][0].extras["sweeps"]
[3, 1]
"""

from __future__ import annotations

import numpy as np

from .errors import AnalysisError
from .exponents import windowed_power_law
from .force import BinnedRuns
from .runs import FLOOR_D, Z_MIN_D, as_runs, select
from .stats import bootstrap

#: Attribute values that mean "none" (no cap), as the results files write it.
NONE_VALUES = (-1,)


def _label(value):
    if hasattr(value, "item"):
        value = value.item()
    return None if value in NONE_VALUES else value


def _order(label):
    """Numbers ascending, then strings, then ``None`` (no cap) last."""
    if label is None:
        return (2, 0, "")
    if isinstance(label, str):
        return (1, 0, label)
    return (0, label, "")


def one_size(groups: dict, what: str = "groups") -> int:
    """The one size of the runs of ``groups`` (``{label: runs}``); an AnalysisError naming
    the sizes where they are several (``what`` is compared only at one size)."""
    sizes = {r.D for runs in groups.values() for r in runs}
    if len(sizes) != 1:
        raise AnalysisError(f"compare {what} at one size, got D = {sorted(sizes)}")
    return sizes.pop()


def runs_by_attr(runs, attr: str) -> dict:
    """``{value: [Run, ...]}`` of the runs by their parameter ``attr``.

    Parameters
    ----------
    runs : sequence of Run (or of results Datasets, each read as one)
    attr : str
        A parameter of the runs, e.g. ``"max_sweeps"``, ``"shape"`` or
        ``"drive"`` (no cap reads ``None``).

    Returns
    -------
    dict
        Ordered: numbers ascending, then strings, then ``None``.
    """
    groups: dict = {}
    for run in as_runs(runs):
        groups.setdefault(_label(getattr(run, attr)), []).append(run)
    return dict(sorted(groups.items(), key=lambda kv: _order(kv[0])))


class GroupSettings:
    """The settings every group study shares: the depths ``at_D`` (in ``z/D``)
    it reports, the bootstrap (``n_boot``, ``ci`` the level, ``seed``, ``interval``
    the method of :func:`~.stats.bootstrap`), the depth window (``z_min_D``,
    ``floor_D``) and the bin width in rows."""

    def __init__(self, at_D=(10, 20, 40), n_boot=200, ci=0.95, seed=0, z_min_D=Z_MIN_D,
                 floor_D=FLOOR_D, bin_width=2.0, interval="percentile"):
        self.at_D = np.asarray(at_D, float)
        self.n_boot, self.ci, self.seed, self.interval = n_boot, ci, seed, interval
        self.z_min_D, self.floor_D, self.bin_width = z_min_D, floor_D, bin_width

    def settings(self) -> dict:
        """These settings as keywords, to hand to another study."""
        return dict(at_D=self.at_D, n_boot=self.n_boot, ci=self.ci, seed=self.seed,
                    z_min_D=self.z_min_D, floor_D=self.floor_D, bin_width=self.bin_width,
                    interval=self.interval)

    def interval_of(self, statistic, n_runs: int, i: int = 0):
        """The ``(2, ...)`` interval of ``statistic(idx)`` over resamples of ``n_runs``
        runs, the bootstrap seeded ``seed + i`` (one seed per group)."""
        return np.stack(bootstrap(statistic, n_runs, n_boot=self.n_boot, seed=self.seed + i,
                                  level=self.ci, method=self.interval))


class ForceByGroup(GroupSettings):
    """``<F>`` at depths and the exponent ``lambda`` of each group of one size.

    Parameters
    ----------
    at_D : sequence of float, default (10, 20, 40)
        Depths ``z / D`` at which ``<F>`` is read.
    n_boot : int, default 200
        Resamples of runs, per group.
    ci : float, default 0.95
    seed : int, default 0
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window of each run (:func:`~tetrisdrag.analysis.runs.select`);
        the exponent is fitted over all of it.
    bin_width : float, default 2.0

    Attributes
    ----------
    labels : list
    D : int
    force, force_ci : ndarray, shape (n_groups, n_at), (2, n_groups, n_at)
    exponent, exponent_ci, prefactor : ndarray, shape (n_groups,), (2, n_groups), (n_groups,)
        ``<F> = prefactor z^exponent`` fitted in log-log.
    windows : list of tuple
        The fitted depth window of each group.
    runs : list of list of Run
        Each group's runs inside the window.
    """


    def compute(self, groups: dict) -> "ForceByGroup":
        """``groups``: ``{label: runs}`` (e.g. :func:`runs_by_attr`), one size; returns self."""
        self.D = one_size(groups)
        self.labels = list(groups)
        self.runs = [[r for r in select(groups[g], self.z_min_D, self.floor_D) if len(r.z)]
                     for g in self.labels]
        parts = [self._one(runs, i) for i, runs in enumerate(self.runs)]
        self.force = np.array([p[0] for p in parts])
        self.force_ci = np.stack([p[1] for p in parts], axis=1)
        fits = [p[2] for p in parts]
        self.exponent = np.array([f.lambda_ for f in fits])
        self.exponent_ci = np.array([f.ci for f in fits]).T
        self.prefactor = np.array([f.prefactor for f in fits])
        self.windows = [f.window for f in fits]
        return self

    def _one(self, runs, i):
        if not runs:
            raise AnalysisError(f"group {self.labels[i]!r} has no step in the depth window")
        b = BinnedRuns([r.z for r in runs], [r.F for r in runs], self.bin_width)
        v = self.at_D * self.D

        def at(rows):
            c = b.curve(rows)
            ok = np.isfinite(c.mean)
            return np.interp(v, c.z[ok], c.mean[ok], left=np.nan, right=np.nan)

        ci = self.interval_of(lambda idx: np.array([at(r) for r in idx]), len(runs), i)
        window = (self.z_min_D * self.D, max(r.z.max() for r in runs))
        fit = windowed_power_law([r.z for r in runs], [r.F for r in runs], window,
                                 self.bin_width, self.n_boot, self.ci, self.seed)
        return at(None), ci, fit
