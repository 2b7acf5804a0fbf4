"""The depth windows, a stage of their own: ``<F>(z)`` from each fill height, and the
windows the comparison sets, computed once before any study.

:func:`depth_windows` returns an immutable :class:`DepthWindows`; every study
reads it from the :class:`~.context.Context` and none changes it, so the
order of the studies does not matter.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

from ..force import MeanForce
from ..section import BySize
from ..stats import value_at
from ..study import Figure, Study
from ..windows import agreement_window, deep_windows, default_window
from .curves import curve_dict, fit_window


@dataclass(frozen=True)
class DepthWindows:
    """Each size's depth window and how it was found.

    Attributes
    ----------
    default : mapping
        ``{D: (z_lo, z_hi)}``: the window without a history check.
    trusted : mapping
        ``{D: (z_lo, z_hi) or None}``: the fit window (the default where no
        taller fill height checks it; None where the curves agree nowhere).
    checked : mapping
        ``{D: bool}``: whether the window was checked for history.
    compared : mapping
        The deep windows of the two tallest fill heights
        (:func:`~tetrisdrag.analysis.windows.deep_windows`).
    history : dict or None
        The history section: per size with a second fill height, both curves,
        their comparison, its window.
    """

    default: MappingProxyType
    trusted: MappingProxyType
    checked: MappingProxyType
    compared: MappingProxyType
    history: dict | None

    def __reduce__(self):
        # A read-only view does not pickle: the windows go to the workers of
        # :mod:`..parallel` as dicts, and are read-only again there.
        return (_read_only, (dict(self.default), dict(self.trusted), dict(self.checked),
                             dict(self.compared), self.history))

    @property
    def deep(self) -> dict:
        """The deep windows that exist."""
        return {D: e for D, e in self.compared.items() if e["window"] is not None}

    def summary(self) -> dict:
        """The ensemble's record of each size's window and the deep windows."""
        return {"deep_window": {str(D): {"H0": e["H0"], "z": list(e["window"])}
                                for D, e in self.deep.items()},
                "window": {str(D): {"z": None if t is None else list(t),
                                    "history_checked": self.checked[D],
                                    "default_z": list(self.default[D])}
                           for D, t in self.trusted.items()}}


def _read_only(default, trusted, checked, compared, history) -> DepthWindows:
    return DepthWindows(*map(MappingProxyType, (default, trusted, checked, compared)), history)


def _other_fill_heights(selection) -> dict:
    """``{D: {H0: [Run]}}`` of the fill heights other than the primary."""
    out = {}
    for h, runs in selection.by_h0.items():
        if h == selection.primary_H0:
            continue
        for run in runs:
            out.setdefault(run.D, {}).setdefault(h, []).append(run)
    return out


def _compare(cfg, h0, D, h, base, runs_D, runs_h, ch, z_hi):
    """One fill height's curve against the primary's: z-scores, window, fits, points."""
    cmp, window = agreement_window(base, ch, D, z_hi, cfg)
    if window is not None:
        cmp["fits"] = {str(h0): fit_window(runs_D, window, cfg),
                       str(h): fit_window(runs_h, window, cfg)}
    cmp["points"] = {str(zq): {str(h0): list(value_at(zq, base.z, base.mean, base.se**2)),
                               str(h): list(value_at(zq, ch.z, ch.mean, ch.se**2))}
                     for zq in cfg.history_points}
    return cmp, window


def _size_entry(cfg, h0, D, runs_D, z_hi, per_h, runs_of):
    """The history entry of size D and the windows its taller neighbour sets (or None)."""
    bw = max(cfg.history_bin_width, cfg.bin_width)
    base = MeanForce(bw).compute(runs_D).curves[D]
    entry = {"H0": [h0] + sorted(per_h), "bin_width": bw,
             "curves": {str(h0): curve_dict(base)}, "comparisons": {}}
    # Each fill height is checked against the next taller one: the primary's
    # window comes from that comparison alone (a much taller start parts from
    # it near the surface, where its heave piles up, and would say little; a
    # shorter one parts from it where its own start at the floor is, which says
    # nothing about the primary's). Without a taller one the window stays the
    # default, not checked.
    neighbour = min((h for h in per_h if h > h0), default=None)
    windows = []
    for h in sorted(per_h):
        runs_h = per_h[h]
        ch = MeanForce(bw).compute(runs_h).curves[D]
        runs_of.setdefault(D, {})[h] = (runs_h, ch)
        entry["curves"][str(h)] = curve_dict(ch)
        if len(runs_h) < 2 or len(runs_D) < 2:
            continue
        cmp, window = _compare(cfg, h0, D, h, base, runs_D, runs_h, ch, z_hi)
        if h == neighbour:
            windows.append(window)
        entry["comparisons"][str(h)] = cmp
    return entry, windows


def _checked_window(windows):
    """The window every comparison allows, or None where one agrees nowhere."""
    if not all(w is not None for w in windows):
        return None
    lo, hi = max(w[0] for w in windows), min(w[1] for w in windows)
    return (lo, hi) if hi > lo else None


def depth_windows(selection, groups: dict, cfg, notes: list) -> DepthWindows:
    """The windows of the primary sizes ``groups`` (``{D: [Run]}``), from the
    other fill heights of ``selection``; what cannot be checked is added to ``notes``."""
    default = {D: default_window(g, D, cfg.z_min_D, cfg.floor_D) for D, g in groups.items()}
    trusted, checked = dict(default), {D: False for D in groups}
    history, runs_of, h0 = {}, {}, selection.primary_H0
    for D, per_h in sorted(_other_fill_heights(selection).items()):
        if D not in groups:
            continue
        entry, windows = _size_entry(cfg, h0, D, groups[D], default[D][1], per_h, runs_of)
        history[str(D)] = entry
        if windows:
            checked[D], trusted[D] = True, _checked_window(windows)
    compared = deep_windows(runs_of, h0, cfg, notes)
    for D, e in compared.items():
        history[str(D)]["deep"] = {k: v for k, v in e.items() if k != "runs"}
    if not history:
        notes.append("no size has runs from two fill heights: the start at the floor is cut "
                     f"only {cfg.floor_D:g} D above the floor (not checked for history)")
    for D in groups:
        if checked[D] and trusted[D] is None:
            notes.append(f"D={D}: the curves from different fill heights agree nowhere (no "
                         f"{cfg.history_min_bins} consecutive bins); no history-free window")
    return DepthWindows(MappingProxyType(default), MappingProxyType(trusted),
                        MappingProxyType(checked), MappingProxyType(compared), history or None)


@dataclass(frozen=True, kw_only=True)
class HistorySection(BySize):
    """Per size with a second fill height: each entry's curves from both fill heights
    (``curves``), their ``comparisons`` and the ``window`` they agree in."""


def history(ctx) -> HistorySection | None:
    """The history section, as the windows stage found it."""
    h = ctx.windows.history
    return None if h is None else HistorySection(sizes=h)


def history_design(W, H0, sizes, seeds, deep_H0=None, deep_sizes=(), deep_seeds=0):
    """The ``history`` sweep (a second fill height) and, where sized, the ``deep`` one: a
    third, taller fill height (interface recorded), checked against the second; where the
    two agree the force is history-free much deeper, at large ``z / D``."""
    out = [("history", {"W": W, "H0": H0}, {"D": list(sizes)}, f"0:{seeds}", {})]
    if deep_H0 and deep_sizes and deep_seeds:
        out.append(("deep", {"W": W, "H0": deep_H0}, {"D": list(deep_sizes)},
                    f"0:{deep_seeds}", {"interface": True}))
    return out


HISTORY = Study(
    "history", "history", history, design=history_design, result=HistorySection,
    figures=(Figure("history", "<F>(z) from two fill heights and their difference in standard "
                    "errors (dashed: the history window's threshold |t|)",
                    "tetrisdrag.plot.history:history_figure", "inputs",
                    intervals="bands: +-1 standard error of the mean over runs, no bootstrap"),))
