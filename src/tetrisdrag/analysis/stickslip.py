"""Stick-slip: large force drops, their coincidence with wake-void collapses, sizes.

A slip at step ``k`` is a drop ``F_k - F_{k+1}`` that is large relative
to the local force level: ``(F_k - F_{k+1}) / m_k`` above the
``quantile`` of ``|F_k - F_{k+1}| / m_k`` over all steps of all runs,
with ``m_k`` the mean force in a centred window of steps. The relative
measure keeps deep steps (large forces, large drops) from taking all the
events.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run, SlipEvents
>>> F = np.array([10, 11, 10, 12, 3, 11, 10, 11, 12, 10])
>>> ev = SlipEvents(quantile=0.9, window=5).compute(Run(z=20.0 - 2 * np.arange(10), F=F, D=1))
>>> ev.k, ev.size
(array([3]), array([9]))
"""

from __future__ import annotations

import numpy as np

from .errors import AnalysisError
from .runs import as_runs


def local_mean(F, window: int) -> np.ndarray:
    """The mean of ``F`` in a centred window of ``window`` steps (shorter at the ends)."""
    F = np.asarray(F, float)
    kernel = np.ones(min(window, len(F)))  # "same" needs it no longer than F
    return np.convolve(F, kernel, "same") / np.convolve(np.ones(len(F)), kernel, "same")


class SlipEvents:
    """Detect slip events in runs.

    Parameters
    ----------
    quantile : float, default 0.9
        Quantile of the relative absolute changes that a drop must exceed.
    window : int, default 9
        Steps in the centred window of the local mean (shorter at the ends).
    require_void_collapse : bool, default False
        Keep only drops at which the wake void shrinks: the per-step extra
        ``wake_void`` (void size after each step's relaxation) is smaller
        after step ``k`` than after step ``k - 1``, i.e. the relaxation
        between the lifts ``k`` and ``k + 1`` collapsed it; runs without
        ``wake_void`` then raise ``KeyError``.

    Attributes
    ----------
    threshold : float
        The relative-drop threshold.
    run, k : ndarray of int
        Run index and step of each event (the drop is from ``k`` to ``k + 1``).
    z : ndarray
        Depth ``z_k``.
    size : ndarray of int
        Drop ``F_k - F_{k+1}``, in dimers.
    relative_size : ndarray
        Drop over the local mean.
    void_collapse : ndarray of bool or None
        Whether the wake void shrank at each event, ``None`` unless every
        run has ``wake_void``.
    """

    def __init__(self, quantile=0.9, window=9, require_void_collapse=False):
        self.quantile, self.window = quantile, window
        self.require_void_collapse = require_void_collapse

    def _local_mean(self, F):
        return local_mean(F, self.window)

    def compute(self, runs) -> "SlipEvents":
        """Find the events of the runs; returns self."""
        runs = as_runs(runs)
        per_run = []
        for run in runs:
            F = run.F.astype(float)
            drop, m = F[:-1] - F[1:], self._local_mean(F)[:-1]
            with np.errstate(invalid="ignore", divide="ignore"):
                per_run.append((drop, np.where(m > 0, drop / m, np.nan)))
        allrel = np.concatenate([np.abs(rel) for _, rel in per_run])
        self.threshold = float(np.nanquantile(allrel, self.quantile))
        have_void = all("wake_void" in r.extras for r in runs)
        if self.require_void_collapse and not have_void:
            raise KeyError("require_void_collapse needs the extra 'wake_void' in every run")
        cols = {n: [] for n in ("run", "k", "z", "size", "relative_size", "void_collapse")}
        for i, (run, (drop, rel)) in enumerate(zip(runs, per_run)):
            hit = (drop > 0) & (rel > self.threshold)
            if have_void:
                # wake_void[k] is measured after step k's relaxation, so the
                # relaxation between lifts k and k+1 shrinks it iff
                # void[k] < void[k-1] (unknown for k = 0).
                void = np.asarray(run.extras["wake_void"], float)
                collapse = np.concatenate([[False], void[1:-1] < void[:-2]])
                if self.require_void_collapse:
                    hit &= collapse
                cols["void_collapse"].append(collapse[hit])
            k = np.flatnonzero(hit)
            cols["run"].append(np.full(len(k), i))
            cols["k"].append(k)
            cols["z"].append(run.z[k])
            cols["size"].append(drop[k].astype(np.int64))
            cols["relative_size"].append(rel[k])
        for name, parts in cols.items():
            setattr(self, name, np.concatenate(parts) if parts else None)
        return self

    def size_distribution(self, n_bins=12, relative=False):
        """Histogram of event sizes in logarithmic bins.

        Parameters
        ----------
        n_bins : int, default 12
        relative : bool, default False
            Histogram ``relative_size`` instead of ``size``.

        Returns
        -------
        edges : ndarray, shape (n_bins + 1,)
            Log-spaced from the smallest to the largest size.
        density : ndarray, shape (n_bins,)
            Counts over (number of events * bin width): integrates to 1.
        """
        s = self.relative_size if relative else self.size
        if len(s) == 0:
            raise AnalysisError("no slip events to histogram")
        edges = np.geomspace(s.min(), s.max() * (1 + 1e-9), n_bins + 1)
        density, _ = np.histogram(s, edges, density=True)
        return edges, density


class WakeSlips:
    """The slips of runs that record ``wake_void``, each run cut to its size's window.

    The one event set of the stick-slip claim and of Fig. 5.

    Parameters
    ----------
    quantile, window : float, int
        As in :class:`SlipEvents`.

    Attributes
    ----------
    runs : list of Run
        The whole runs used (with ``wake_void``, a window, and at least
        ``window`` steps in it).
    keeps : list of ndarray of bool
        Each run's steps inside its window.
    inside : list of Run
        The runs cut to their windows.
    events : SlipEvents or None
        The slips of ``inside`` (``events.k`` indexes the cut runs); None
        if no run is left.
    n_candidates : int
        Runs with ``wake_void`` and a window.
    n_short : int
        Of those, the runs left out for having fewer than ``window`` steps in
        the window.
    """

    def __init__(self, quantile=0.9, window=9):
        self.quantile, self.window = quantile, window

    def compute(self, runs, windows) -> "WakeSlips":
        """Slips of ``runs`` inside ``windows[D]`` (``(z_lo, z_hi)`` or None); returns self.

        ``events`` is None when no run is left.
        """
        runs = [r for r in as_runs(runs) if "wake_void" in r.extras and windows[r.D] is not None]
        self.n_candidates = len(runs)
        keeps = [(r.z >= windows[r.D][0]) & (r.z <= windows[r.D][1]) for r in runs]
        # SlipEvents' local mean (np.convolve "same") is longer than a run shorter than its
        # window, which breaks it: only runs of at least `window` steps go in.
        long = [k.sum() >= self.window for k in keeps]
        self.n_short = len(runs) - sum(long)
        self.runs = [r for r, ok in zip(runs, long) if ok]
        self.keeps = [k for k, ok in zip(keeps, long) if ok]
        self.inside = [r.masked(k) for r, k in zip(self.runs, self.keeps)]
        self.events = SlipEvents(quantile=self.quantile, window=self.window).compute(
            self.inside) if self.inside else None
        return self

    def collapse_windows(self) -> list:
        """Per run, whether the wake void shrinks in step ``k`` or ``k + 1``, for ``k = 1 ..
        n - 2`` (index ``k - 1``): the window a slip ``k`` is tested in."""
        out = []
        for r in self.inside:
            v = np.asarray(r.extras["wake_void"], float)
            shrink = np.concatenate([[False], v[1:] < v[:-1], [False]])  # shrink[k]: in step k
            out.append((shrink[:-1] | shrink[1:])[1:len(v) - 1])
        return out

    def tested_slips(self) -> list:
        """Per run, the slips ``k`` with both neighbours (``1 <= k <= n - 2``)."""
        out = []
        for i, r in enumerate(self.inside):
            ks = self.events.k[self.events.run == i]
            out.append(ks[(ks >= 1) & (ks <= len(r.z) - 2)])
        return out

    def coincidence(self) -> dict:
        """How often a slip coincides with a collapse of the wake void, against chance.

        Alignment: F_k is tagged on the configuration left by step k-1, F_{k+1} on
        the one left by step k; the wake void is recorded after each step. A slip
        k (drop F_k -> F_{k+1}) coincides with a void collapse if the void shrinks
        in step k or in step k+1 (void[k] < void[k-1] or void[k+1] < void[k]); the
        base rate is the fraction of all steps k with the same two-step window.
        Slips at either end of a run (no neighbour) are not tested.
        """
        ev = self.events
        n = dict.fromkeys(("hits", "base_hits", "base_n", "hits_k", "hits_next", "tested"), 0)
        for i, r in enumerate(self.inside):
            v = np.asarray(r.extras["wake_void"], float)
            shrink = np.concatenate([[False], v[1:] < v[:-1], [False]])  # shrink[k]: in step k
            either = (shrink[:-1] | shrink[1:])[1:len(v) - 1]  # k = 1 .. n - 2
            n["base_hits"] += int(either.sum())
            n["base_n"] += len(either)
            ks = ev.k[ev.run == i]
            ks = ks[(ks >= 1) & (ks <= len(v) - 2)]
            n["tested"] += len(ks)
            n["hits"] += int(either[ks - 1].sum())
            n["hits_k"] += int(shrink[ks].sum())
            n["hits_next"] += int(shrink[ks + 1].sum())
        n["base_rate"] = n["base_hits"] / n["base_n"] if n["base_n"] else np.nan
        n["fraction"] = n["hits"] / n["tested"] if n["tested"] else np.nan
        return n
