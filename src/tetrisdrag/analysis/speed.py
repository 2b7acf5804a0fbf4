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

import numpy as np

from .grouping import ForceByGroup, GroupSettings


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
