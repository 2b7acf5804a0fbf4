"""The tracer figures: tracks around the path (the paper's Fig. 6), the displacement field,
the convective zone against the lifted cluster's reach."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from ..analysis import tracks
from ..analysis.sections.tracers import TracersSection
from .style import (STYLE, arrays, as_runs, axes_row, errorbar_ci, nan_array, needs, new_axes,
                    per_size, run_label, size_colors, styled)


def _thin(x, y, n_max):
    """Indices of at most ``n_max`` points, evenly spread (greedy minimum distance)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    order = np.lexsort((x, y))
    if len(order) <= n_max:
        return order
    d = np.sqrt((np.ptp(x) + 1) * (np.ptp(y) + 1) / n_max) * 0.8
    while True:
        chosen = []
        for i in order:
            if all((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 >= d * d for j in chosen):
                chosen.append(i)
        if len(chosen) <= n_max:
            return np.array(chosen, dtype=np.int64)
        d *= 1.15


@styled
def tracer_tracks_plot(run, ax=None, *, min_move: float = 2.0, max_tracers: int = 150,
                       half_width: float | None = None):
    """Tracer tracks relative to the object's axis (Fig. 6).

    Circles: initial positions (grey if the tracer moved less than
    ``min_move`` lattice units along its track, else in its track's colour);
    lines: tracks; dots: final positions. The object's path lies between
    the dashed lines ``x - xc = +-D``. Positions are the dimers' lower sites.

    Parameters
    ----------
    run : Dataset, Run or path
        One run with ``tracer_x, tracer_y, tracer_x0, tracer_y0``.
    max_tracers : int
        Draw at most this many tracers, evenly spread over the bed.
    half_width : float, optional
        Columns shown either side of the axis (default: the moved tracers'
        reach and a margin).
    """
    run = as_runs(run)[0]
    if "tracer_x" not in run.extras:
        raise KeyError("tracer_tracks_plot needs the tracer extras (RunSpec(tracers=(nx, ny)))")
    t = tracks(run)
    pick = _thin(t.x0, t.y0, max_tracers)
    X = (t.x0[None, :] + np.vstack([np.zeros(len(t.x0)), t.dx]))[:, pick]
    Y = (t.y0[None, :] + np.vstack([np.zeros(len(t.y0)), t.dy]))[:, pick]
    path = (np.abs(np.diff(X, axis=0)) + np.abs(np.diff(Y, axis=0))).sum(0)
    moved = path >= min_move
    ax = new_axes(ax, figsize=(6.4, 4.4))
    D = run.D
    ax.axvspan(-D, D, color="0.93", lw=0, zorder=0)
    for v in (-D, D):
        ax.axvline(v, color="k", ls="--", lw=0.8, zorder=1)
    cmap = mpl.colormaps["tab10"]
    idx = np.flatnonzero(moved)
    cols = [cmap(j % 10) for j in range(len(idx))]
    ax.add_collection(LineCollection([np.column_stack([X[:, j], Y[:, j]]) for j in idx],
                                     colors=cols, lw=1.1, zorder=3))
    ax.scatter(X[0, ~moved], Y[0, ~moved], s=12, facecolors="none", edgecolors="0.6", lw=0.6,
               zorder=2)
    ax.scatter(X[0, moved], Y[0, moved], s=22, facecolors="none", edgecolors=cols, lw=1.0,
               zorder=4)
    ax.scatter(X[-1, moved], Y[-1, moved], s=6, c=cols, zorder=5)
    ax.set_aspect("equal")
    reach = np.abs(X[:, moved]).max() if moved.any() else 2 * D
    hw = half_width if half_width is not None else max(1.3 * reach, 3 * D)
    if run.W is not None:
        hw = min(hw, run.W / 2)
    ax.set_xlim(-hw, hw)
    ax.set_ylim(min(0, Y.min()) - 1, max(Y.max(), run.h_s) + 2)
    ax.set_xlabel("column offset from the object's axis $x - x_c$ (lattice columns)")
    ax.set_ylabel("row $y$ (lattice rows)")
    handles = [Line2D([], [], color="k", ls="--", lw=0.8, label="object's path"),
               Line2D([], [], marker="o", mfc="none", mec="0.3", ls="", label="initial position"),
               Line2D([], [], color=cmap(0), lw=1.1, marker="o", ms=2.5, markevery=[-1],
                      label=f"track, dot at the end ({int(moved.sum())} of {len(pick)} moved)")]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3,
              handlelength=1.6, columnspacing=1.0)
    ax.set_title(f"tracer tracks, {run_label(run)}, object from z = {run.z[0]:.0f} to the "
                 f"surface")
    return ax


# -- displacement field -------------------------------------------------------------

@styled
def displacement_field_plot(res, ax=None, *, D: int | None = None):
    """Quiver of the mean tracer displacement over initial positions, one size, from
    the analysis's binned field (sides folded: ``dx > 0`` is outward).

    Each arrow starts at the mean initial position of the tracers of a
    cell and is their mean displacement by the end of the run, scaled so
    that the 90th percentile of the moving cells spans 1.2 cells (the key
    gives the scale); colour is its length in lattice units.

    Parameters
    ----------
    res : AnalysisResults
        Its ``tracers`` section.
    ax : Axes, optional
    D : int, optional
        Default: the largest size with tracers.
    """
    sizes = per_size(needs(res.tracers,
                           "tracer section (record tracers with --tracers NXxNY)").sizes)
    D = max(sizes) if D is None else D
    if D not in sizes:
        raise ValueError(f"the analysis has no tracer field for D = {D}")
    f = sizes[D]["field"]
    mx, my, dx, dy, count = arrays(f, "x_mean", "y_mean", "dx", "dy", "count")
    x_edges, y_edges, cell = arrays(f, "x_edges", "y_edges", "cell")
    ok = count > 0
    mag = np.hypot(dx, dy)
    ax = new_axes(ax, figsize=(6.2, 4.6))
    ax.axvspan(0, D, color="0.93", lw=0, zorder=0)
    ax.axvline(D, color="k", ls="--", lw=0.8, zorder=1)
    moving = ok & (mag > 0.5)
    # The typical (90th percentile) moving cell's arrow spans 1.2 cells; the few
    # longest, on the axis, are longer; colour gives every length.
    big = float(np.quantile(mag[moving], 0.9)) if moving.any() else 1.0
    scale = big / (1.2 * min(cell))  # displacement per lattice unit of arrow
    q = ax.quiver(mx[ok], my[ok], dx[ok], dy[ok], mag[ok], angles="xy", scale_units="xy",
                  scale=scale, cmap=STYLE["cmap"], width=0.005, headwidth=3.5, headlength=4,
                  zorder=3)
    ax.scatter(mx[ok], my[ok], s=1.5, color="0.45", zorder=2)
    ref = float(f"{big:.1g}")
    ax.quiverkey(q, 0.80, 0.06, ref, f"{ref:g} lattice units", labelpos="E",
                 coordinates="axes", fontproperties={"size": 7.5}, color="k")
    cb = ax.figure.colorbar(q, ax=ax, shrink=0.8, pad=0.02)
    cb.set_label("mean displacement (lattice units)")
    ax.set_aspect("equal")
    x_hi = x_edges[-1]
    if moving.any():
        x_hi = min(x_hi, max(1.4 * np.nanmax(mx[moving]) + cell[0], 3 * D))
    ax.set_xlim(0, x_hi)
    ax.set_ylim(y_edges[0], y_edges[-1])
    ax.set_xlabel("initial distance from the object's axis $|x_0 - x_c|$ (lattice columns)")
    ax.set_ylabel("initial row $y_0$ (lattice rows)")
    ax.set_title(f"mean tracer displacement by the end of the run, D = {D}, "
                 f"{sizes[D]['n_runs']} runs\nsides folded: $\\Delta x > 0$ is outward; "
                 f"cells {cell[0]:.1f} x {cell[1]:.1f}")
    return ax


@styled
def convective_plot(sec: TracersSection, axes=None):
    """Left: the zone's half-width against the lifted cluster's half-width at the same
    depth, one point per band of initial depth and size, beside the line the rule tests
    (not wider than the reach); right: per size, the folded enclosed area inside the reach
    and the fraction of paths turning back inside it and beyond twice it."""
    ax1, ax2 = axes_row(axes, 2)
    per = sec.sizes
    sizes = sorted(per, key=int)
    colors = size_colors([int(D) for D in sizes])
    top = 1.0
    for D in sizes:
        bands = [b for b in per[D].get("by_depth") or [] if b.get("reach_D") is not None]
        if not bands:
            continue
        x = nan_array([b["reach_D"] for b in bands])
        y = nan_array([b["half_width_D"] for b in bands])
        xci = nan_array(np.array([b["reach_ci"] for b in bands], float).T)
        yci = nan_array(np.array([b["half_width_ci"] for b in bands], float).T)
        ax1.errorbar(x, y, xerr=np.abs(np.stack([x - xci[0], xci[1] - x])),
                     yerr=np.abs(np.stack([y - yci[0], yci[1] - y])), fmt="o", capsize=2,
                     color=colors[int(D)], label=f"D = {D}")
        for b, xi, yi in zip(bands, x, y):
            ax1.annotate(f"z/D {b['z_D']:.0f}", (xi, yi), textcoords="offset points",
                         xytext=(3, 3), fontsize=6)
        top = max(top, np.nanmax(np.concatenate([xci[1], yci[1]])))
    ax1.plot([0, 1.1 * top], [0, 1.1 * top], color=STYLE["ref_color"], ls="--",
             label="zone = reach")
    ax1.set_xlabel("lifted cluster's half-width at the tracers' depth ($D$)")
    ax1.set_ylabel("zone half-width ($D$)")
    ax1.legend(fontsize=6)
    pos = np.arange(len(sizes))
    for k, (key, label, marker) in enumerate((
            ("turned_inside", "turning back inside the reach", "o"),
            ("turned_far", "turning back beyond twice the reach", "s"))):
        v = [per[D]["circulation"][key] for D in sizes]
        ci = np.array([per[D]["circulation"][key + "_ci"] for D in sizes], float).T
        errorbar_ci(ax2, pos + 0.1 * (k - 0.5), v, ci, fmt=marker, color=f"C{k}", label=label)
    ax2.set_xticks(pos, [f"D = {D}" for D in sizes])
    ax2.set_ylabel("fraction of tracer paths")
    ax2.set_ylim(-0.02, 1.02)
    ax2.set_title("folded enclosed area inside the reach: " + ", ".join(
        f"{per[D]['circulation']['area_inside']:.2g} $D^2$" for D in sizes))
    ax2.legend(fontsize=6)
    return [ax1, ax2]
