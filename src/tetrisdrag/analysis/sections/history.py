"""The history section: ``<F>(z)`` from each fill height, and the trusted windows it sets."""

from __future__ import annotations

from ..force import MeanForce
from ..runs import Run
from ..selection import attr
from ..windows import agreement_window, deep_windows
from .context import curve_dict, fit_window, value_at


def _other_fill_heights(ctx) -> dict:
    """``{D: {H0: [Dataset]}}`` of the fill heights other than the primary."""
    out = {}
    for h, dss in ctx.selection.by_h0.items():
        if h == ctx.selection.primary_H0:
            continue
        for ds in dss:
            out.setdefault(int(attr(ds, "D")), {}).setdefault(h, []).append(ds)
    return out


def _compare(ctx, D, h, base, runs_h, ch):
    """One fill height's curve against the primary's: z-scores, window, fits, points."""
    cfg, h0 = ctx.cfg, ctx.selection.primary_H0
    cmp, window = agreement_window(base, ch, D, ctx.default[D][1], cfg)
    if window is not None:
        cmp["fits"] = {str(h0): fit_window(ctx.groups[D], window, cfg.n_boot, cfg.seed),
                       str(h): fit_window(runs_h, window, cfg.n_boot, cfg.seed)}
    cmp["points"] = {str(zq): {str(h0): list(value_at(zq, base.z, base.mean, base.se**2)),
                               str(h): list(value_at(zq, ch.z, ch.mean, ch.se**2))}
                     for zq in cfg.history_points}
    return cmp, window


def _size_entry(ctx, D, per_h, runs_of):
    h0 = ctx.selection.primary_H0
    bw = max(ctx.cfg.history_bin_width, ctx.cfg.bin_width)
    base = MeanForce(bw).compute(ctx.groups[D]).curves[D]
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
        runs_h = [Run.from_dataset(ds) for ds in per_h[h]]
        ch = MeanForce(bw).compute(runs_h).curves[D]
        runs_of.setdefault(D, {})[h] = (runs_h, ch)
        entry["curves"][str(h)] = curve_dict(ch)
        if len(runs_h) < 2 or len(ctx.groups[D]) < 2:
            continue
        cmp, window = _compare(ctx, D, h, base, runs_h, ch)
        if h == neighbour:
            windows.append(window)
        entry["comparisons"][str(h)] = cmp
    if windows:
        ctx.checked[D] = True
        ok = windows and all(w is not None for w in windows)
        lo = max(w[0] for w in windows) if ok else None
        hi = min(w[1] for w in windows) if ok else None
        ctx.trusted[D] = (lo, hi) if ok and hi > lo else None
    return entry


def history(ctx) -> dict | None:
    """Per size with a second fill height: both curves, their comparison, its window.

    Sets ``ctx.trusted``, ``ctx.checked`` and ``ctx.compared`` (the deep
    windows of the two tallest fill heights).
    """
    out, runs_of = {}, {}
    for D, per_h in sorted(_other_fill_heights(ctx).items()):
        if D in ctx.groups:
            out[str(D)] = _size_entry(ctx, D, per_h, runs_of)
    ctx.compared = deep_windows(runs_of, ctx.selection.primary_H0, ctx.cfg, ctx.notes)
    for D, e in ctx.compared.items():
        out[str(D)]["deep"] = {k: v for k, v in e.items() if k != "runs"}
    if not out:
        ctx.notes.append("no size has runs from two fill heights: the start at the floor is "
                         f"cut only {ctx.cfg.floor_D:g} D above the floor (not checked for "
                         f"history)")
        return None
    for D in ctx.sizes:
        if ctx.checked[D] and ctx.trusted[D] is None:
            ctx.notes.append(f"D={D}: the curves from different fill heights agree nowhere "
                             f"(no {ctx.cfg.history_min_bins} consecutive bins); no "
                             f"history-free window")
    return out


def windows_summary(ctx) -> dict:
    """The ensemble's record of each size's window and the deep windows."""
    return {"deep_window": {str(D): {"H0": e["H0"], "z": list(e["window"])}
                            for D, e in ctx.deep.items()},
            "window": {str(D): {"z": None if ctx.trusted[D] is None else list(ctx.trusted[D]),
                                "history_checked": ctx.checked[D],
                                "default_z": list(ctx.default[D])} for D in ctx.sizes}}
