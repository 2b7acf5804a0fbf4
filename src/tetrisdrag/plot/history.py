"""Figures drawn from the analysis results alone: the history windows, the force
against the immersion depth and the heave.

Each takes the :class:`~.inputs.FigureInputs` and returns a
:class:`~matplotlib.figure.Figure`, or raises
:class:`~.inputs.SkipFigure` where the results lack its sections.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .inputs import SkipFigure


def history_figure(inputs):
    """``<F>(z)`` from each fill height, and their z-scores, per size with a second H0."""
    res = inputs.res
    hist = res.history
    if not hist:
        raise SkipFigure("needs runs of a size from two fill heights")
    n = len(hist.sizes)
    fig = Figure(figsize=(4.6 * n, 5.4), layout="constrained")
    axes = fig.subplots(2, n, squeeze=False, sharex="col", height_ratios=[3, 1.3])
    windows = (res.ensemble or {}).get("window", {})
    threshold = inputs.cfg.history_threshold
    for j, (D, entry) in enumerate(sorted(hist.sizes.items(), key=lambda t: int(t[0]))):
        ax, ax2 = axes[0, j], axes[1, j]
        lowest = np.inf
        for h, c in entry.get("curves", {}).items():
            z, m, se = (np.array(c[k], dtype=float) for k in ("z", "mean", "se"))
            ax.plot(z, m, lw=1.2, label=f"H0 = {h}")
            ax.fill_between(z, np.maximum(m - se, m / 2), m + se, alpha=0.3)
            lowest = min(lowest, np.nanmin(np.where((m > 0) & (z >= 2 * int(D)), m, np.inf)))
        for h, cmp in entry.get("comparisons", {}).items():
            ax2.plot(np.array(cmp["z"], float), np.array(cmp["t"], float), lw=1.0,
                     label=f"{entry['H0'][0]} vs {h}")
        deep = entry.get("deep")
        if deep:
            ax2.plot(np.array(deep["comparison"]["z"], float),
                     np.array(deep["comparison"]["t"], float), lw=1.0,
                     label=f"{deep['H0'][0]} vs {deep['H0'][1]}")
        trusted = (windows.get(D) or {}).get("z")
        for w, color in ((trusted, "0.85"), (deep and deep["window"], "#cfe8cf")):
            if w:
                for a in (ax, ax2):
                    a.axvspan(*w, color=color, zorder=0)
        for t in (threshold, -threshold):
            ax2.axhline(t, color="0.4", lw=0.8, ls="--")
        ax.set_yscale("log")
        ax.set_xscale("log")
        if np.isfinite(lowest):
            ax.set_ylim(bottom=lowest / 2)
        ax2.legend(frameon=False, fontsize=7)
        ax.set_title(f"D = {D}: <F>(z) by fill height\n(grey: history window; green: deep "
                     f"window)", fontsize=9)
        ax.set_ylabel("<F>")
        ax.legend(frameon=False, fontsize=8)
        ax2.set_xlabel("z")
        ax2.set_ylabel("t = diff / se")
    return fig


def depth_figure(inputs):
    """``<F>`` against the immersion depth and ``z``, and the heave, per size with surface data."""
    im, hv = inputs.res.immersion, inputs.res.heave
    if not im or not hv:
        raise SkipFigure("no primary run records the surface (--surface)")
    fig = Figure(figsize=(9.6, 3.8), layout="constrained")
    ax, ax2 = fig.subplots(1, 2)
    for D, c in sorted(im.curves.items(), key=lambda t: int(t[0])):
        cz = im.curves_z[D]
        line, = ax.plot(np.array(cz["z"], float), np.array(cz["mean"], float), lw=1.2,
                        label=f"D={D}, vs z")
        ax.plot(np.array(c["z"], float), np.array(c["mean"], float), lw=1.2, ls="--",
                color=line.get_color(), label=f"D={D}, vs immersion depth")
        h = hv.sizes[D]
        ax2.plot(np.array(h["z"], float), np.array(h["max_heave"], float), lw=1.2,
                 color=line.get_color(), label=f"D={D}: max(surface_y) - h_s")
        ax2.plot(np.array(h["z"], float), np.array(h["heave_above_object"], float), lw=1.0,
                 ls=":", color=line.get_color(), label=f"D={D}: above the object")
        ax2.axhline(h["baseline"], lw=0.6, color=line.get_color(), alpha=0.5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("depth")
    ax.set_ylabel("<F>")
    ax.set_title("force vs z and vs immersion depth")
    ax.legend(frameon=False, fontsize=7)
    ax2.set_xlabel("depth of the object's top after the step")
    ax2.set_ylabel("heave (rows)")
    ax2.set_title("surface heave (thin: roughness of the settled bed)")
    ax2.legend(frameon=False, fontsize=7)
    return fig
