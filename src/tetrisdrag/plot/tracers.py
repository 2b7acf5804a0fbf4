"""The tracer figures: tracks around the path (the paper's Fig. 6), the displacement field."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from ..analysis import DisplacementField, tracks
from .style import STYLE, as_runs, new_axes, one_size, run_label, styled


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

def _spacing(v, jitter: float = 2.0) -> float:
    """Spacing of the grid the values ``v`` cluster on (tracers sit near grid points).

    Values closer than ``jitter`` are one cluster; the spacing is the median
    gap between cluster means (4 if there are fewer than two clusters).
    """
    u = np.sort(np.asarray(v, float))
    if len(u) < 2:
        return 4.0
    cut = np.flatnonzero(np.diff(u) > jitter) + 1
    means = np.array([c.mean() for c in np.split(u, cut)])
    return float(np.median(np.diff(means))) if len(means) > 1 else 4.0


@styled
def displacement_field_plot(runs, ax=None, *, D: int | None = None, cell=None, step: int = -1,
                            fold: bool = True):
    """Quiver of the mean tracer displacement over initial positions, one size.

    Each arrow starts at the mean initial position of the tracers of a
    cell and is their mean displacement, scaled so that the 90th percentile
    of the moving cells spans 1.2 cells (the key gives the scale); colour is
    its length in lattice units.

    Parameters
    ----------
    runs : Dataset, Run, path or a list of them
        Those of size ``D`` with the tracer extras are used.
    D : int, optional
        Default: the largest size with tracers.
    cell : (float, float), optional
        Cell size in initial offset and row; default: the tracer grid's
        spacing (every run picks its tracers on the same grid).
    step : int
        Displacement after this step (-1: end of the run).
    fold : bool
        Fold the two sides together (``|x0|``, ``dx > 0`` outward).

    Returns
    -------
    Axes
        ``ax.field`` holds the :class:`~tetrisdrag.analysis.DisplacementField`.
    """
    D, group = one_size(runs, D, ("tracer_x", "tracer_x0"),
                         "displacement_field_plot needs the tracer extras "
                         "(RunSpec(tracers=(nx, ny)))")
    parts = [tracks(r) for r in group]
    x0 = np.concatenate([t.x0 for t in parts]).astype(float)
    y0 = np.concatenate([t.y0 for t in parts]).astype(float)
    if fold:
        x0 = np.abs(x0)
    if cell is None:
        cell = (_spacing(x0), _spacing(y0))
    f = DisplacementField(cell=cell, fold=fold, step=step).compute(group)
    bins = (f.x_edges, f.y_edges)
    with np.errstate(invalid="ignore", divide="ignore"):
        mx = np.histogram2d(x0, y0, bins, weights=x0)[0] / f.count
        my = np.histogram2d(x0, y0, bins, weights=y0)[0] / f.count
    ok = f.count > 0
    mag = np.hypot(f.dx, f.dy)
    ax = new_axes(ax, figsize=(6.2, 4.6))
    ax.axvspan(0 if fold else -D, D, color="0.93", lw=0, zorder=0)
    ax.axvline(D, color="k", ls="--", lw=0.8, zorder=1)
    if not fold:
        ax.axvline(-D, color="k", ls="--", lw=0.8, zorder=1)
    moving = ok & (mag > 0.5)
    # The typical (90th percentile) moving cell's arrow spans 1.2 cells; the few
    # longest, on the axis, are longer; colour gives every length.
    big = float(np.quantile(mag[moving], 0.9)) if moving.any() else 1.0
    scale = big / (1.2 * min(cell))  # displacement per lattice unit of arrow
    q = ax.quiver(mx[ok], my[ok], f.dx[ok], f.dy[ok], mag[ok], angles="xy", scale_units="xy",
                  scale=scale, cmap=STYLE["cmap"], width=0.005, headwidth=3.5, headlength=4,
                  zorder=3)
    ax.scatter(mx[ok], my[ok], s=1.5, color="0.45", zorder=2)
    ref = float(f"{big:.1g}")
    ax.quiverkey(q, 0.80, 0.06, ref, f"{ref:g} lattice units", labelpos="E",
                 coordinates="axes", fontproperties={"size": 7.5}, color="k")
    cb = ax.figure.colorbar(q, ax=ax, shrink=0.8, pad=0.02)
    cb.set_label("mean displacement (lattice units)")
    ax.set_aspect("equal")
    x_hi = f.x_edges[-1]
    if moving.any():
        x_hi = min(x_hi, max(1.4 * np.nanmax(mx[moving]) + cell[0], 3 * D))
    ax.set_xlim(f.x_edges[0] if not fold else 0, x_hi)
    ax.set_ylim(f.y_edges[0], f.y_edges[-1])
    ax.set_xlabel("initial distance from the object's axis $|x_0 - x_c|$ (lattice columns)"
                  if fold else "initial offset $x_0 - x_c$ (lattice columns)")
    ax.set_ylabel("initial row $y_0$ (lattice rows)")
    when = "by the end of the run" if step == -1 else f"after step {step}"
    ax.set_title(f"mean tracer displacement {when}, D = {D}, {len(group)} runs\n"
                 + ("sides folded: $\\Delta x > 0$ is outward; " if fold else "")
                 + f"cells {cell[0]:.1f} x {cell[1]:.1f}")
    ax.field = f
    return ax
