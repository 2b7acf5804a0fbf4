"""Publication figures from results files, in the style of the paper's Figs. 2-6.

Every plotting function takes the data and an optional ``ax`` and returns
the :class:`~matplotlib.axes.Axes` it drew on (a :class:`~matplotlib.figure.Figure`
for the multi-panel :func:`snapshot_panels`). ``runs`` is a results
:class:`xarray.Dataset` (from :func:`tetrisdrag.io.read_results`), a path to a
results file, an :class:`~tetrisdrag.analysis.Run`, or a list of them.
Without ``ax`` each function draws on a new bare :class:`~matplotlib.figure.Figure`
(no pyplot: nothing to close). :func:`make_figures` writes them all from a
directory of results files.

========================  =====================================================
:func:`snapshot_panels`   Fig. 2: lifted cluster, relaxation, next lift
:func:`force_vs_depth`    Fig. 3 left: ``<F>(z)`` per size, standard-error bands
:func:`collapse_plot`     Fig. 3 right: ``F/D^a`` vs ``z/D^b``, log-log
:func:`fluctuations_plot` Fig. 4: ``dF/F`` between consecutive steps of one run
:func:`stick_slip_plot`   Fig. 5: force and wake void around the largest slip
:func:`tracer_tracks_plot` Fig. 6: tracer tracks around the object's path
:func:`lambda_eff_plot`   local exponent ``dln<F>/dln z`` vs ``z/D``
:func:`interface_plot`    interface ``z_I(r)`` with poweroid fits
:func:`residual_acf_plot` autocorrelation of force residuals
:func:`displacement_field_plot` mean tracer displacement on a coarse grid
========================  =====================================================

Examples
--------
>>> from tetrisdrag.plot.figures import make_figures, collapse_plot
>>> paths = make_figures("results/", "figures/")          # doctest: +SKIP
>>> ax = collapse_plot([read_results(p) for p in files])  # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import functools
import logging
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib import ticker
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..analysis import (Collapse, DisplacementField, EffectiveSizeCollapse, InterfaceProfile,
                        LocalExponent, MeanForce, PoweroidFit, ResidualAutocorrelation, Run,
                        SlipEvents,
                        WindowedPowerLaw, by_size, fit_two_term, relative_changes, tracks)
from ..analysis.runs import FLOOR_D, Z_MIN_D
from ..model import Params, TetrisError
from .snapshot import COLORS, draw_bed

log = logging.getLogger(__name__)

#: The one style of every figure: colour per D from ``cmap`` (sampled in
#: ``cmap_range`` so that no curve is too pale), band opacity, sizes, rcParams.
STYLE = {
    "cmap": "viridis",
    "cmap_range": (0.0, 0.82),
    "band_alpha": 0.25,
    "lw": 1.4,
    "ms": 3.0,
    "figsize": (4.8, 3.6),
    "dpi": 200,
    "ref_color": "0.35",
    "rc": {
        "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 7.5,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "legend.frameon": False,
        "axes.grid": False, "lines.linewidth": 1.4, "savefig.dpi": 200,
        "pdf.fonttype": 42,
    },
}

#: File stems :func:`make_figures` writes (each as ``{stem}.{format}``).
FIGURES = ("fig2_snapshots", "fig3_force_collapse", "fig3_collapse_effective",
           "fig4_fluctuations", "fig5_stick_slip", "fig6_tracer_tracks", "lambda_eff",
           "interface", "residual_acf", "displacement_field")

RESULTS_SUFFIXES = (".nc", ".h5")

class NoResultsError(TetrisError, ValueError):
    """No readable results file where :func:`make_figures` was pointed."""


# -- style and helpers ---------------------------------------------------------

def _styled(fn):
    """Run ``fn`` under the figure rcParams (artists read them when created)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with mpl.rc_context(STYLE["rc"]):
            return fn(*args, **kwargs)
    return wrapper


def size_colors(sizes) -> dict:
    """Colour of each object size ``D``: evenly spaced along the sequential colormap."""
    sizes = sorted(set(int(D) for D in sizes))
    cmap = mpl.colormaps[STYLE["cmap"]]
    lo, hi = STYLE["cmap_range"]
    t = np.linspace(lo, hi, len(sizes)) if len(sizes) > 1 else [0.5 * (lo + hi)]
    return {D: cmap(v) for D, v in zip(sizes, t)}


def _axes(ax, figsize=None):
    if ax is not None:
        return ax
    fig = Figure(figsize=figsize or STYLE["figsize"], layout="constrained")
    return fig.add_subplot()


def _fmt(v) -> str:
    return f"{float(v):g}"


def _power(base: str, e) -> str:
    """``base^e`` in mathtext, plain ``base`` for ``e = 1``."""
    return base if float(e) == 1 else f"{base}^{{{_fmt(e)}}}"


def _plain_log_ticks(axis):
    """Label a log axis 1, 2, 5, 10, ... instead of ``2 x 10^0``."""
    def minor(v, _):
        if v <= 0:
            return ""
        m = v / 10 ** np.floor(np.log10(v) + 1e-9)
        return f"{v:g}" if min(abs(m - 2), abs(m - 5)) < 1e-6 else ""
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.FuncFormatter(minor))


def _to_run(data) -> Run:
    """A :class:`Run` from a Dataset, a path or a Run."""
    if isinstance(data, Run):
        return data
    if isinstance(data, (str, Path)):
        from ..io import read_results
        data = read_results(data)
    return Run.from_dataset(data)


def as_runs(data) -> list[Run]:
    """A run, Dataset, path, or a sequence of them, as a list of :class:`Run`."""
    if isinstance(data, (Run, str, Path)) or hasattr(data, "data_vars"):
        data = [data]
    return [_to_run(d) for d in data]


def _with(runs, *names) -> list[Run]:
    return [r for r in runs if all(n in r.extras for n in names)]


def _one_size(runs, D, names, missing):
    """``(D, runs)``: those of size ``D`` (default: the largest) recording every extra
    in ``names``; ``missing`` is the error when no run records them."""
    runs = _with(as_runs(runs), *names)
    if not runs:
        raise KeyError(missing)
    groups = by_size(runs)
    D = max(groups) if D is None else D
    if D not in groups:
        raise ValueError(f"no runs of size D = {D} with {names[0]} (sizes: {list(groups)})")
    return D, groups[D]


def _band(ax, x, y, lo, hi, color, label=None, marker=None, zorder=2):
    """A line with a shaded band ``lo..hi`` (NaN-safe)."""
    line, = ax.plot(x, y, color=color, lw=STYLE["lw"], label=label, marker=marker,
                    ms=STYLE["ms"], zorder=zorder)
    ok = np.isfinite(lo) & np.isfinite(hi)
    if ok.any():
        ax.fill_between(x, np.where(ok, lo, np.nan), np.where(ok, hi, np.nan), color=color,
                        alpha=STYLE["band_alpha"], lw=0, zorder=zorder - 1)
    return line


def _run_label(run) -> str:
    return f"D = {run.D}" + ("" if run.seed is None else f", seed {int(run.seed)}")


# -- Fig. 2 ----------------------------------------------------------------------

def _common_crop(states, margin=6):
    """One crop for all panels: centred on the object, holding every lifted cluster."""
    st = states[0]
    W, D, xc = st.W, st.D, st.xc
    half = max(4 * D, 24)
    for s in states:
        if len(s.last_cluster):
            dx = (s.x[s.last_cluster] - xc + W // 2) % W - W // 2
            half = max(half, int(np.abs(dx).max()) + margin)
    half = min(half, W // 2)
    top = 0
    for s in states:
        dx = (s.x - xc + W // 2) % W - W // 2
        inside = np.abs(dx) <= half
        top = max(top, int(s.y[inside].max()) + 2 if inside.any() else 0, s.yc + D + 1)
    return xc - half, xc - half + min(2 * half, W), 0, min(st.H, top + 3)


def lifted_state(before, after):
    """The bed right after the lift of a step, before its relaxation.

    MODEL.md section 7 moves the object and exactly the tagged cluster ``C``
    up by ``(0, 2)`` and changes nothing else before relaxing, so that bed
    is ``before`` (the state after the previous step, or the settled bed)
    with the dimers ``C = after.last_cluster`` and the object two rows up.

    Parameters
    ----------
    before, after : State
        ``sim.state`` just before and just after one step.

    Returns
    -------
    State
        With ``last_cluster = C`` and no ``last_moved``.
    """
    C = np.asarray(after.last_cluster, dtype=np.int64)
    y = np.array(before.y, copy=True)
    y[C] += 2
    return dataclasses.replace(before, y=y, yc=before.yc + 2, last_cluster=C,
                               last_moved=np.zeros(0, dtype=np.int64))


@_styled
def snapshot_panels(sim_or_params, at_step: int, *, engine: str = "fast", mode: str = "auto",
                    exact: bool = True, panel_width: float = 3.3) -> Figure:
    """The paper's Fig. 2: a lift, the relaxation after it, and the next lift.

    (a) The bed right after the lift of step ``k``, its lifted cluster
    green (the force ``F_k``), before the relaxation; (b) the bed after the
    relaxation of step ``k``, the dimers it moved orange; (c) the bed right
    after the lift of step ``k + 1``, its cluster green.

    The engine exposes beds after whole steps only; the lifted beds of (a)
    and (c) are rebuilt exactly from the bed before the step
    (:func:`lifted_state`). With ``exact=False`` they are the beds after the
    step instead, the lifted dimers shown where the relaxation left them.

    Parameters
    ----------
    sim_or_params : Simulation or Params
        A simulation at most ``at_step`` steps in (it is stepped on, to step
        ``at_step + 1``), or parameters to start one.
    at_step : int
        ``k``; the run must have a step ``k + 1``.
    engine : str
        For a new simulation.
    mode : {"auto", "vector", "raster"}
        Passed to :func:`~tetrisdrag.plot.draw_bed`.
    exact : bool
        Rebuild the beds between lift and relaxation (default) or show the
        beds after the steps.
    panel_width : float
        Inches per panel.

    Returns
    -------
    Figure
        With the attribute ``caption`` (str) saying what the panels show,
        and ``states``, the three :class:`~tetrisdrag.simulation.State` drawn.
    """
    from ..simulation import Simulation
    sim = Simulation(sim_or_params, engine=engine) if isinstance(sim_or_params, Params) \
        else sim_or_params
    sim.settle()
    if at_step < 0:
        raise ValueError(f"at_step must be >= 0, got {at_step}")
    if sim.k > at_step:
        raise ValueError(f"the simulation is already {sim.k} steps in, past the start of "
                         f"step {at_step}")
    while sim.k < at_step:
        if sim.finished:
            raise ValueError(f"the run ended after {sim.k} steps, before step {at_step + 1}")
        sim.step()
    if sim.finished:
        raise ValueError(f"the run ended after {sim.k} steps, before step {at_step + 1}")
    s0 = sim.state
    rec_a = sim.step()
    s1 = sim.state
    if sim.finished:
        raise ValueError(f"the run ends at step {at_step}; panel (c) needs step {at_step + 1}")
    rec_c = sim.step()
    s2 = sim.state
    k = at_step
    a, c = (lifted_state(s0, s1), lifted_state(s1, s2)) if exact else (s1, s2)
    b = s1
    crop = _common_crop([a, b, c])
    x0, x1, y0, y1 = crop
    fig = Figure(figsize=(3 * panel_width + 0.6, panel_width * (y1 - y0) / (x1 - x0) + 1.2),
                 layout="constrained")
    axes = fig.subplots(1, 3, sharex=True, sharey=True)
    when = "lifted" if exact else "after the step"
    draw_bed(a, axes[0], crop=crop, mode=mode, show_moved=False, legend=False,
             title=f"(a) step {k} (z = {rec_a.z:.0f}), {when}: F = {rec_a.F}")
    draw_bed(b, axes[1], crop=crop, mode=mode, show_lifted=False, legend=False,
             title=f"(b) step {k}, relaxed: {len(s1.last_moved)} moved")
    draw_bed(c, axes[2], crop=crop, mode=mode, show_moved=False, legend=False,
             title=f"(c) step {k + 1} (z = {rec_c.z:.0f}), {when}: F = {rec_c.F}")
    for ax in axes[1:]:
        ax.set_ylabel("")
    handles = [Patch(color=COLORS["object"], label="object"),
               Line2D([], [], color=COLORS["lifted"], lw=4, label="lifted"),
               Line2D([], [], color=COLORS["moved"], lw=4, label="moved in the relaxation"),
               Line2D([], [], color=COLORS["left"], lw=4, label="left-leaning"),
               Line2D([], [], color=COLORS["right"], lw=4, label="right-leaning")]
    fig.legend(handles=handles, loc="outside lower center", ncol=5, frameon=False)
    p = sim.params
    head = (f"Lifting an object (black diamond, D = {p.D}) through a bed of dimers (red: "
            f"left-leaning, blue: right-leaning; W = {p.W}, H0 = {p.H0}, seed {p.seed}); voids "
            f"show as gaps (grey dots in small pictures). ")
    if exact:
        body = (f"(a) Step {k}: the object has moved up one lattice spacing and pushed the "
                f"{rec_a.F} green dimers up with it (the force F = {rec_a.F}); bed before the "
                f"relaxation. (b) After the relaxation of step {k}: orange, the "
                f"{len(s1.last_moved)} dimers that moved. (c) Step {k + 1}: the cluster of "
                f"{rec_c.F} dimers lifted next (green), before its relaxation.")
    else:
        body = (f"(a) After step {k}: green, the {rec_a.F} dimers lifted in that step (the "
                f"force F), drawn at their positions after the step's relaxation (the bed "
                f"between the lift and the relaxation is not shown). (b) The same bed: orange, "
                f"the {len(s1.last_moved)} dimers moved in the relaxation of step {k}. (c) "
                f"After step {k + 1}: green, the {rec_c.F} dimers lifted in it, also after "
                f"its relaxation.")
    fig.caption = head + body
    fig.states = (a, b, c)
    return fig


# -- Fig. 3 ----------------------------------------------------------------------

@_styled
def force_vs_depth(runs, ax=None, *, bin_width: float = 2.0, z_min: float | None = 0.0,
                   colors=None):
    """Raw mean force ``<F>(z)`` per object size, with +-1 standard-error bands.

    Parameters
    ----------
    runs : Dataset, Run, path or a list of them
    ax : Axes, optional
    bin_width : float
        Depth bins (2 = one step).
    z_min : float or None
        Leave out the steps with ``z < z_min`` (by default those after the
        object's top has left the initial surface); None keeps all.
    colors : dict of int to colour, optional
        Default :func:`size_colors`.
    """
    runs = as_runs(runs)
    if z_min is not None:
        runs = [r.masked(r.z >= z_min) for r in runs]
    mf = MeanForce(bin_width).compute(runs)
    ax = _axes(ax)
    colors = colors or size_colors(mf.sizes)
    for D, c in mf.curves.items():
        _band(ax, c.z, c.mean, c.mean - c.se, c.mean + c.se, colors[D],
              label=f"D = {D} ({int(c.n.max())} runs)")
    ax.set_xlabel("depth $z$ of the object's top below the initial surface (lattice rows)")
    ax.set_ylabel(r"mean force $\langle F\rangle$ (dimers lifted)")
    ax.set_xlim(left=min(0.0, min(c.z.min() for c in mf.curves.values())))
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", title="band: $\\pm$1 SE over runs")
    return ax


@_styled
def collapse_plot(runs, ax=None, *, a: float = 2.0, b: float = 1.0, effective: bool = False,
                  n_boot: int = 100, colors=None, reference: float | None = 2.0, **kw):
    """Collapse ``F / D^a`` versus ``z / D^b`` (log-log), quality in the title.

    Only the default depth window of the analysis (``2D <= z <= h_s - 4D``)
    is shown, as in the quality. Bands are +-1 SE.

    Parameters
    ----------
    runs : Dataset, Run, path or a list of them
    ax : Axes, optional
    a, b : float
        Rescaling exponents.
    effective : bool
        Rescale with the effective size ``D + d0``, ``d0`` fitted
        (:class:`~tetrisdrag.analysis.EffectiveSizeCollapse`, ``n_boot``
        resamples for its interval).
    reference : float or None
        Slope of a dashed guide line (``None``: none).
    **kw
        Passed to the collapse (``bin_width``, ``z_min_D``, ``floor_D``).

    Returns
    -------
    Axes
        ``ax.collapse`` holds the computed collapse object.
    """
    runs = as_runs(runs)
    col = (EffectiveSizeCollapse(a=a, b=b, n_boot=n_boot, **kw) if effective
           else Collapse(a=a, b=b, **kw)).compute(runs)
    ax = _axes(ax)
    colors = colors or size_colors(col.sizes)
    s = "D" if not effective else "(D + d_0)"
    for D in col.sizes:
        x, y, se = col.x[D], col.y[D], col.se[D]
        ok = (x > 0) & (y > 0)
        lo = np.where(y - se > 0, y - se, np.nan)
        _band(ax, x[ok], y[ok], lo[ok], (y + se)[ok], colors[D],
              label=f"D = {D}" + (f"  ($D+d_0$ = {D + col.d0:.2f})" if effective else ""))
    ax.set_xscale("log")
    ax.set_yscale("log")
    if reference is not None and col.sizes:
        xs = np.concatenate([col.x[D][(col.x[D] > 0) & (col.y[D] > 0)] for D in col.sizes])
        ys = np.concatenate([col.y[D][(col.x[D] > 0) & (col.y[D] > 0)] for D in col.sizes])
        if len(xs):
            # Through the deepest fifth of the points, a factor 1.6 above them.
            deep = xs >= np.quantile(xs, 0.8)
            c0 = 1.6 * np.exp(np.median(np.log(ys[deep]) - reference * np.log(xs[deep])))
            xg = np.geomspace(max(xs.min(), xs.max() / 6), xs.max(), 20)
            ax.plot(xg, c0 * xg**reference, ls="--", color=STYLE["ref_color"], lw=1,
                    label=f"slope {_fmt(reference)}", zorder=3)
    for axis in (ax.xaxis, ax.yaxis):
        _plain_log_ticks(axis)
    ax.set_xlabel(f"rescaled depth $z/{_power(s, b)}$")
    ax.set_ylabel(f"rescaled force $\\langle F\\rangle/{_power(s, a)}$ (dimers)")
    title = f"collapse quality $\\chi^2$/point = {col.quality:.2f}"
    if effective:
        lo, hi = col.d0_ci
        title += f"\n$d_0$ = {col.d0:.2f} (95% CI {lo:.2f} to {hi:.2f})"
    ax.set_title(title)
    ax.legend(loc="upper left")
    ax.collapse = col
    return ax


# -- Fig. 4 ----------------------------------------------------------------------

@_styled
def fluctuations_plot(run, ax=None, *, ensemble=None, color=None, z_min_D: float = 1.0):
    """Relative force change ``dF/F`` between consecutive steps of one run.

    Parameters
    ----------
    run : Dataset, Run or path
        One run (the first if a list).
    ensemble : runs, optional
        Runs of the same size whose root-mean-square ``dF/F`` per depth bin
        is drawn as a grey band ``+-rms`` behind the run.
    z_min_D : float
        Leave out depths ``z < z_min_D * D``: near the surface ``F`` is a
        few dimers and ``dF/F`` is a ratio of small integers.
    """
    run = as_runs(run)[0]
    ax = _axes(ax)
    color = color or mpl.colormaps[STYLE["cmap"]](0.0)
    z, r = relative_changes(run.z, run.F)
    keep = (z >= z_min_D * run.D) & np.isfinite(r)
    if ensemble is not None:
        zs, rs = [], []
        same = [e for e in as_runs(ensemble) if e.D == run.D]
        for e in same:
            ze, re = relative_changes(e.z, e.F)
            ok = (ze >= z_min_D * e.D) & np.isfinite(re)
            zs.append(ze[ok])
            rs.append(re[ok])
        if zs:
            zs, rs = np.concatenate(zs), np.concatenate(rs)
            width = 4.0
            idx = np.floor(zs / width).astype(int)
            u = np.unique(idx)
            zc = np.array([zs[idx == i].mean() for i in u])
            rms = np.array([np.sqrt(np.mean(rs[idx == i] ** 2)) for i in u])
            ax.fill_between(zc, -rms, rms, color="0.85", lw=0, zorder=0,
                            label=f"$\\pm$rms over the {len(same)} runs of D = {run.D}")
    ax.plot(z[keep], r[keep], marker="o", ms=STYLE["ms"], lw=0.8, color=color,
            label=f"one run: {_run_label(run)}")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("depth $z$ of the object's top below the initial surface (lattice rows)")
    ax.set_ylabel(r"relative force change $\Delta F/F = (F_{k+1}-F_k)/F_k$")
    ax.legend(loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, borderaxespad=0.2)
    return ax


# -- Fig. 5 ----------------------------------------------------------------------

def _window_mask(run, z_min_D, floor_D):
    keep = run.z >= z_min_D * run.D
    if floor_D is not None:
        keep &= run.z <= run.h_s - (2 + floor_D) * run.D
    return keep


@_styled
def stick_slip_plot(runs, ax=None, *, span: int = 10, quantile: float = 0.9, window: int = 9,
                    by: str = "size", z_min_D: float = Z_MIN_D, floor_D: float | None = FLOOR_D):
    """Force and wake void around the largest slip event (Fig. 5).

    Events are :class:`~tetrisdrag.analysis.SlipEvents` in the analysis
    depth window (no floor, no surface layer) over all runs that record
    ``wake_void``; the largest (by ``size`` in dimers, or by
    ``relative_size``) is shown with ``span`` steps either side. The void
    drawn at step ``k`` is the one the relaxation of step ``k - 1`` left
    under the object (``wake_void`` is recorded after each step), i.e. the
    void present when step ``k`` lifts ``F_k``; a slip ``F_k -> F_{k+1}``
    and a collapse of the void between those lifts line up at ``k -> k+1``.

    Returns
    -------
    Axes
        The force axes; ``ax.void_ax`` is the void axes, ``ax.events`` the
        :class:`~tetrisdrag.analysis.SlipEvents`, ``ax.event`` the index of
        the one shown, ``ax.void_stats`` ``(fraction of slips whose void
        shrank, fraction of all steps whose void shrank)``.
    """
    if by not in ("size", "relative_size"):
        raise ValueError(f"by must be 'size' or 'relative_size', got {by!r}")
    runs = _with(as_runs(runs), "wake_void")
    if not runs:
        raise KeyError("stick_slip_plot needs runs with the extra 'wake_void' (record it "
                       "with RunSpec(wake=True) / tetrisdrag run --wake)")
    keeps = [_window_mask(r, z_min_D, floor_D) for r in runs]
    keeps = [k if k.sum() >= 3 else np.zeros_like(k) for k in keeps]
    pairs = [(r, k) for r, k in zip(runs, keeps) if k.any()]
    if not pairs:
        raise ValueError("no run has three steps inside the depth window")
    runs, keeps = [r for r, _ in pairs], [k for _, k in pairs]
    inside = [r.masked(k) for r, k in zip(runs, keeps)]
    # SlipEvents' local mean (np.convolve "same") breaks on runs shorter than its window.
    window = min(window, min(len(r.z) for r in inside))
    ev = SlipEvents(quantile=quantile, window=window).compute(inside)
    if len(ev.k) == 0:
        raise ValueError("no slip events in the runs")
    i = int(np.argmax(getattr(ev, by)))
    j = int(ev.run[i])
    run, k = runs[j], int(np.flatnonzero(keeps[j])[ev.k[i]])
    F = run.F.astype(float)
    void = np.asarray(run.extras["wake_void"], float)
    before = np.concatenate([[np.nan], void[:-1]])  # void present at the lift of step k

    # How often the void shrinks at a slip, and at any step (same alignment).
    at_slip, at_all = [], []
    for r, kp in zip(runs, keeps):
        v = np.asarray(r.extras["wake_void"], float)
        shrink = np.zeros(len(v), bool)
        shrink[1:] = v[1:] < v[:-1]  # between the lifts of steps k and k + 1
        at_all.append(shrink[np.flatnonzero(kp)[1:]])
    for jj, kk in zip(ev.run, ev.k):
        v = np.asarray(runs[jj].extras["wake_void"], float)
        kf = int(np.flatnonzero(keeps[jj])[kk])
        if kf >= 1:
            at_slip.append(v[kf] < v[kf - 1])
    f_slip = float(np.mean(at_slip)) if at_slip else np.nan
    f_all = float(np.mean(np.concatenate(at_all))) if at_all else np.nan

    steps = np.arange(max(0, k - span), min(len(F), k + span + 2))
    ax = _axes(ax, figsize=(5.6, 4.0))
    cF, cV = mpl.colormaps[STYLE["cmap"]](0.0), "#ff7f0e"
    ax.axvspan(k, k + 1, color="0.87", lw=0, zorder=0)
    lF, = ax.plot(steps, F[steps], marker="o", ms=STYLE["ms"] + 1, color=cF, lw=STYLE["lw"],
                  label="force $F_k$ (left axis)", zorder=3)
    ax2 = ax.twinx()
    lV, = ax2.plot(steps, before[steps], marker="s", ms=STYLE["ms"], color=cV, lw=1.0,
                   ls="--", label="void under the object at lift $k$ (right axis)")
    ax2.set_ylim(0, 1.15 * np.nanmax(before[steps]) + 1)
    ax2.yaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    drop = f"slip at $k$ = {k} $\\to$ {k + 1}: $\\Delta F$ = $-${int(F[k] - F[k + 1])}"
    if k >= 1:
        drop += f", void {before[k]:.0f} $\\to$ {before[k + 1]:.0f}"
    ax.set_xlabel("step $k$")
    ax.set_ylabel("force $F$ (dimers lifted)", color=cF)
    ax2.set_ylabel("void under the object (free sites)", color=cV)
    ax.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    z0 = run.z[0]
    top = ax.secondary_xaxis("top", functions=(lambda kk: z0 - 2 * kk, lambda zz: (z0 - zz) / 2))
    top.set_xlabel("depth $z$ of the object's top (lattice rows)")
    ax.set_title(f"{_run_label(run)}: largest of {len(ev.k)} slips (drop > "
                 f"{ev.threshold:.2f} x local mean)\n{drop}\nvoid shrank at "
                 f"{100 * f_slip:.0f}% of all slips, at {100 * f_all:.0f}% of all steps")
    ax.legend(handles=[lF, lV], loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    ax.void_ax, ax.events, ax.event, ax.void_stats = ax2, ev, i, (f_slip, f_all)
    return ax


# -- Fig. 6 ----------------------------------------------------------------------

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


@_styled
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
    ax = _axes(ax, figsize=(6.4, 4.4))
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
    ax.set_title(f"tracer tracks, {_run_label(run)}, object from z = {run.z[0]:.0f} to the "
                 f"surface")
    return ax


# -- exponents -------------------------------------------------------------------

def local_exponent_curves(runs, bin_width="auto", n_boot=200, trim_edges=True) -> dict:
    """``{D: (z/D, lambda_eff, lower, upper)}`` from :class:`~tetrisdrag.analysis.LocalExponent`.

    With ``bin_width="auto"`` the depth bins widen with depth, so that the
    noise of the finite differences (which grows as ``z / bin_width``)
    stays level: bins of 4 rows up to ``z = 80``, then of ``w = 8, 16, ...``
    rows for ``10 w <= z < 20 w``, each from its own LocalExponent.
    ``trim_edges`` drops each computed curve's first and last bin, where the
    differences are one-sided (first order, twice the error).
    """
    runs = as_runs(runs)
    if bin_width == "auto":
        zmax = max(r.z.max() for r in runs)
        widths = [4.0]
        while 20 * widths[-1] < zmax:
            widths.append(2 * widths[-1])
    else:
        widths = [float(bin_width)]
    pieces: dict = {}
    for j, w in enumerate(widths):
        le = LocalExponent(bin_width=w, n_boot=n_boot).compute(runs)
        lo = 0.0 if j == 0 else 10 * w
        hi = np.inf if j == len(widths) - 1 else 20 * w
        for D in le.x:
            arrays = [np.asarray(a[D], float) for a in (le.x, le.lambda_eff, le.lower, le.upper)]
            if trim_edges and len(arrays[0]) > 2:
                arrays = [a[1:-1] for a in arrays]
            z = arrays[0] * D
            keep = (z >= lo) & (z < hi)
            pieces.setdefault(D, []).append([a[keep] for a in arrays])
    out = {}
    for D in sorted(pieces):
        x, lam, lo, hi = (np.concatenate([p[i] for p in pieces[D]]) for i in range(4))
        order = np.argsort(x)
        out[D] = (x[order], lam[order], lo[order], hi[order])
    return out


@_styled
def lambda_eff_plot(runs, ax=None, *, bin_width="auto", n_boot: int = 200,
                    two_term: bool = True, windowed: bool = True, trim_edges: bool = True,
                    colors=None):
    """Local exponent ``lambda_eff = dln<F>/dln z`` versus ``z/D``, 68 % bootstrap bands.

    Parameters
    ----------
    runs : Dataset, Run, path or a list of them
    bin_width : float or "auto"
        Depth bins of ``<F>`` before the finite differences; "auto" widens
        them with depth (see :func:`local_exponent_curves`).
    n_boot : int
        Bootstrap resamples of runs (bands and the windowed fits).
    two_term : bool
        Overlay ``lambda_eff`` of the two-term fit ``<F> = c1 D z + c2 z^2``,
        ``(c1 + 2 c2 x) / (c1 + c2 x)`` with ``x = z/D``.
    windowed : bool
        Put each size's windowed power-law exponent (95 % CI) in the legend.
    trim_edges : bool
        Leave out each curve's first and last bin, where the finite
        differences are one-sided (twice the error, first order).

    Returns
    -------
    Axes
        ``ax.windowed`` holds the :class:`~tetrisdrag.analysis.WindowedPowerLaw`
        (or None), ``ax.two_term`` the :class:`~tetrisdrag.analysis.TwoTermResult`.
    """
    runs = as_runs(runs)
    curves = local_exponent_curves(runs, bin_width, n_boot, trim_edges)
    wpl = WindowedPowerLaw(n_boot=n_boot).compute(runs) if windowed else None
    ax = _axes(ax, figsize=(5.0, 5.0))
    colors = colors or size_colors(curves)
    for D, (x, lam, lo, hi) in curves.items():
        label = f"D = {D}"
        if wpl is not None:
            f = wpl.fits[D]
            label += f": $\\lambda$ = {f.lambda_:.2f} [{f.ci[0]:.2f}, {f.ci[1]:.2f}]"
        _band(ax, x, lam, lo, hi, colors[D], label=label, marker="o")
    ax.axhline(2, color="k", ls=":", lw=1, label="$\\lambda$ = 2 (triangular wedge)")
    ax.two_term = None
    if two_term:
        tt = fit_two_term(runs)
        xs = np.concatenate([c[0] for c in curves.values() if len(c[0])])
        xg = np.geomspace(xs.min(), xs.max(), 100)
        ax.plot(xg, (tt.c1 + 2 * tt.c2 * xg) / (tt.c1 + tt.c2 * xg), color=STYLE["ref_color"],
                ls="--", lw=1, label=f"two-term fit $c_1Dz + c_2z^2$ ($c_1$ = {tt.c1:.3f}, "
                                     f"$c_2$ = {tt.c2:.4f})")
        ax.two_term = tt
    ax.set_xscale("log")
    _plain_log_ticks(ax.xaxis)
    ax.set_xlabel("rescaled depth $z/D$")
    ax.set_ylabel(r"local exponent $\lambda_{\rm eff} = d\ln\langle F\rangle/d\ln z$")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13),
              title="bands: 68% bootstrap over runs; $\\lambda$: power law fitted in the "
                    "depth window (95% CI)")
    ax.windowed, ax.curves = wpl, curves
    return ax


# -- interface -------------------------------------------------------------------

def default_depths(runs, n: int = 3) -> np.ndarray:
    """``n`` object depths for interface profiles, inside every run's depth range.

    Spread over the fit window ``4D <= z <= h_s - 4D`` of the largest size
    (at 40, 70 and 100 % of it for ``n = 3``), or over its runs' whole
    depth range below ``2D`` when that window is empty.
    """
    runs = as_runs(runs)
    D = max(r.D for r in runs)
    group = [r for r in runs if r.D == D]
    zmax = min(r.z.max() for r in group) - 1
    lo, hi = 4.0 * D, min(min(r.h_s for r in group) - 4.0 * D, zmax)
    if hi <= lo:
        lo, hi = 2.0 * D, zmax
    return np.round(lo + (hi - lo) * np.linspace(0.4, 1.0, n))


@_styled
def interface_plot(runs, depths=None, ax=None, *, D: int | None = None, tolerance: float = 1.0,
                   min_fraction: float = 0.9, r_min: float | None = None):
    """Mean interface ``z_I(|r|)`` at fixed object depths, with poweroid fits.

    Points: mean over runs and both sides of the interface depth below the
    initial surface, +-1 SE, in the columns lifted in at least
    ``min_fraction`` of the steps; filled where fitted (``r >= r_min``).
    Lines: ``z_I = z0 - A r^alpha`` over the fitted range. Grey: the upper
    edges of the object after the step's move.

    ``interface_y`` is recorded after the step's relaxation, in which lifted
    dimers beside the object can slide around it into its wake: above the
    object (``r <= D``) the lowest lifted dimer is then often *below* it.

    Parameters
    ----------
    runs : Dataset, Run, path or a list of them
        Those of size ``D`` with ``interface_y`` are used.
    depths : sequence of float, optional
        Object depths ``z``; default :func:`default_depths`.
    D : int, optional
        Object size (default: the largest with ``interface_y``).

    Returns
    -------
    Axes
        ``ax.fits`` holds the :class:`~tetrisdrag.analysis.PoweroidFit` list.
    """
    D, group = _one_size(runs, D, ("interface_y",),
                         "interface_plot needs runs with the extra 'interface_y' "
                         "(RunSpec(interface=True))")
    depths = default_depths(group) if depths is None else np.asarray(depths, float)
    prof = InterfaceProfile(depths, tolerance).compute(group)
    r_min = D + 1 if r_min is None else r_min
    fits = []
    for d in depths:  # one at a time: a fit that does not converge raises for all
        try:
            fits += InterfaceProfile([d], tolerance).compute(group).fit(
                r_min=r_min, min_fraction=min_fraction)
        except RuntimeError as e:
            log.info("interface at z = %g: the poweroid fit failed (%s)", d, e)
            nan3 = np.full((3, 3), np.nan)
            fits.append(PoweroidFit(float(d), np.nan, np.nan, np.nan, np.nan,
                                    (np.nan, np.nan), nan3, (np.nan, np.nan)))
    ax = _axes(ax, figsize=(5.4, 3.8))
    cmap = mpl.colormaps["plasma"]
    for j, fit in enumerate(fits):
        c = cmap(0.1 + 0.7 * j / max(len(fits) - 1, 1))
        ok = np.isfinite(prof.z_I[j]) & (prof.fraction[j] >= min_fraction)
        r, zi, se = prof.r[ok], prof.z_I[j, ok], np.nan_to_num(prof.se[j, ok])
        ax.fill_between(r, zi - se, zi + se, color=c, alpha=STYLE["band_alpha"], lw=0)
        fitted = r >= r_min
        ax.errorbar(r[fitted], zi[fitted], yerr=se[fitted], fmt="o", ms=STYLE["ms"], color=c,
                    lw=0.8, zorder=3)
        ax.errorbar(r[~fitted], zi[~fitted], yerr=se[~fitted], fmt="o", ms=STYLE["ms"],
                    color=c, mfc="white", lw=0.8, zorder=3)
        zt = prof.z[j] - 2  # the object's top after the step's move
        ax.plot([0, D], [zt, zt + D], color="0.45", lw=2.5, zorder=2, solid_capstyle="butt")
        label = f"z = {prof.z[j]:.0f}"
        if np.isfinite(fit.alpha):
            rg = np.linspace(fit.r_range[0], fit.r_range[1], 100)
            label += f": $\\alpha$ = {fit.alpha:.2f} $\\pm$ {fit.alpha_se:.2f}"
            ax.plot(rg, fit.z0 - fit.A * rg**fit.alpha, color=c, lw=STYLE["lw"], zorder=4,
                    label=label)
        else:
            ax.plot([], [], color=c, label=label + ": no poweroid fit")
    ax.axvline(D, color="k", ls="--", lw=0.8, label=f"object's side vertex r = D = {D}")
    ax.plot([], [], color="0.45", lw=2.5, label="object's upper edges")
    ax.plot([], [], "o", color="0.3", mfc="white", ms=STYLE["ms"], label="not fitted")
    ax.invert_yaxis()
    ax.set_xlim(left=0)
    ax.set_xlabel("distance from the object's axis $|r|$ (lattice columns)")
    ax.set_ylabel("interface depth $z_I$ below the initial surface (lattice rows)")
    ax.set_title(f"D = {D}, {len(group)} runs: poweroid $z_I = z_0 - A r^\\alpha$, "
                 f"$\\lambda = 1 + 1/\\alpha$")
    ax.legend(loc="lower right", fontsize=7)
    ax.fits, ax.profile = fits, prof
    return ax


# -- residual autocorrelation -------------------------------------------------------

@_styled
def residual_acf_plot(runs, ax=None, *, max_lag: int = 20, per_size: bool = True,
                      min_pairs: int = 100, colors=None):
    """Autocorrelation of the standardised force residuals, with the 95 % white-noise band.

    Pooled over all sizes (black); with ``per_size`` also each size alone
    (thin coloured lines, at the lags with at least ``min_pairs`` pairs;
    their own bands are wider).

    Returns
    -------
    Axes
        ``ax.acf`` holds the pooled :class:`~tetrisdrag.analysis.ResidualAutocorrelation`.
    """
    runs = as_runs(runs)
    rac = ResidualAutocorrelation(max_lag=max_lag).compute(runs)
    ax = _axes(ax)
    ax.fill_between(rac.lags, -rac.band, rac.band, color="0.85", lw=0, step="mid",
                    label="95% white-noise band (pooled)")
    ax.axhline(0, color="k", lw=0.6)
    groups = by_size(runs)
    if per_size and len(groups) > 1:
        colors = colors or size_colors(groups)
        for D, g in groups.items():
            try:
                r = ResidualAutocorrelation(max_lag=max_lag).compute(g)
            except (ValueError, IndexError):
                continue
            enough = r.n_pairs >= min_pairs
            ax.plot(r.lags[enough], r.acf[enough], color=colors[D], lw=0.9, alpha=0.9,
                    label=f"D = {D}")
    unc, p = rac.verdict()
    ax.plot(rac.lags, rac.acf, "o-", color="k", ms=STYLE["ms"] + 0.5, lw=1.2,
            label=f"pooled: lag 1 = {rac.acf[0]:+.3f}", zorder=4)
    ax.set_xlabel("lag $\\ell$ (steps of 2 rows)")
    ax.set_ylabel("autocorrelation of the force residuals")
    ax.set_xlim(0.5, max_lag + 0.5)
    ax.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    ax.set_title(f"residuals $(F - \\langle F\\rangle(z))/s(z)$: "
                 f"{'uncorrelated' if unc else 'correlated'} (binomial p = {p:.2g})")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3)
    ax.acf = rac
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


@_styled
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
    D, group = _one_size(runs, D, ("tracer_x", "tracer_x0"),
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
    ax = _axes(ax, figsize=(6.2, 4.6))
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


# -- everything from a directory -----------------------------------------------------

def find_results(directory) -> list[Path]:
    """Candidate results files in ``directory``: ``*.nc`` and ``*.h5``, not hidden, sorted."""
    d = Path(directory)
    return sorted(p for p in d.iterdir()
                  if p.suffix in RESULTS_SUFFIXES and p.is_file() and not p.name.startswith("."))


def _load(results) -> list:
    """``[(name, Dataset)]`` of the readable, error-free results, each run once."""
    from ..io import ResultsFileError, read_results
    if isinstance(results, (str, Path)):
        d = Path(results)
        if not d.is_dir():
            raise NoResultsError(f"{d}: not a directory of results files")
        items = find_results(d)
    else:
        items = list(results)
    out = []
    for item in items:
        if hasattr(item, "data_vars"):
            out.append((f"dataset {len(out)}", item))
            continue
        try:
            out.append((Path(item).name, read_results(item)))
        except ResultsFileError as e:
            log.warning("ignored %s: %s", Path(item).name, e)
    good, seen = [], {}
    for name, ds in out:
        key = _family(ds) + tuple(np.asarray(ds.attrs.get(k, -1)).item()
                                  for k in ("D", "H", "seed"))
        if "error" in ds.attrs:
            log.warning("ignored %s: the run stopped early (%s)", name, ds.attrs["error"])
        elif key in seen:
            log.warning("ignored %s: the same run as %s", name, seen[key])
        else:
            seen[key] = name
            good.append((name, ds))
    return good


def _family(ds):
    a = ds.attrs
    return tuple(np.asarray(a.get(k, -1)).item() for k in ("W", "H0", "p_right", "max_sweeps",
                                                          "steps"))


def save_figure(fig, stem, formats=("png", "pdf"), dpi=None) -> list[Path]:
    """Write ``fig`` as ``{stem}.{fmt}`` for each format, each atomically."""
    from ..io import atomic_write
    stem = Path(stem)
    paths = []
    with mpl.rc_context(STYLE["rc"]):
        for fmt in formats:
            path = stem.with_name(f"{stem.name}.{fmt}")
            with atomic_write(path) as tmp:
                fig.savefig(tmp, format=fmt, dpi=dpi or STYLE["dpi"], bbox_inches="tight",
                            metadata={"Creator": "tetrisdrag"} if fmt in ("png", "pdf") else None)
            paths.append(path)
    return paths


def make_figures(results, out_dir, formats=("png", "pdf"), *, dpi: int | None = None,
                 snapshot: bool = True, effective: bool = True, n_boot: int = 200,
                 snapshot_step: int | None = None) -> list[Path]:
    """Every figure the results support, as ``{stem}.{fmt}`` files in ``out_dir``.

    Parameters
    ----------
    results : path or sequence
        A directory (its ``*.nc`` and ``*.h5`` files; files that are not
        tetrisdrag results, runs that stopped early and second copies of a
        run are ignored with a logged note), or a sequence of Datasets /
        results-file paths. If the runs mix parameter sets ``(W, H0,
        p_right, max_sweeps, steps)``, the one with the most runs is plotted.
    out_dir : path
        Created if needed.
    formats : sequence of str
        Matplotlib formats; 200 dpi (``dpi``) for the raster ones.
    snapshot : bool
        Draw Fig. 2: it reruns the smallest size present (the run of that
        size with the lowest seed, same parameters) to step ``snapshot_step``
        (default a third of its steps).
    effective : bool
        Also the effective-size collapse ``D + d0`` (needs 2 sizes).
    n_boot : int
        Bootstrap resamples for bands and intervals.

    Returns
    -------
    list of Path
        The files written, in :data:`FIGURES` order. Figures whose data are
        missing (extras not recorded, too few runs or sizes) are skipped with
        a logged warning. With Fig. 2, the caption goes to ``fig2_snapshots.txt``
        (not in the list).

    Raises
    ------
    NoResultsError
        If there is no readable results file.
    """
    from ..io import atomic_write, params_from_results
    data = _load(results)
    if not data:
        raise NoResultsError(f"{results}: no tetrisdrag results files (*.nc, *.h5) to plot"
                             if isinstance(results, (str, Path)) else
                             "no tetrisdrag results to plot")
    families = {}
    for name, ds in data:
        families.setdefault(_family(ds), []).append((name, ds))
    if len(families) > 1:
        key = max(families, key=lambda k: len(families[k]))
        log.warning("the results mix %d parameter sets (W, H0, p_right, max_sweeps, steps); "
                    "plotting the largest, %s (%d of %d runs)", len(families), key,
                    len(families[key]), len(data))
        data = families[key]
    datasets = [ds for _, ds in data]
    runs = as_runs(datasets)
    sizes = sorted({r.D for r in runs})
    groups = by_size(runs)
    colors = size_colors(sizes)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ensemble = [g for g in groups.values() if len(g) >= 2]

    def single(fn):
        def make():
            ax = fn()
            return ax.figure
        return make

    def fig2():
        D = sizes[0]
        pick = min((ds for ds in datasets if int(ds.attrs["D"]) == D),
                   key=lambda ds: int(ds.attrs["seed"]))
        params = params_from_results(pick)
        n = int(pick.attrs["n_steps"])
        k = n // 3 if snapshot_step is None else snapshot_step
        fig = snapshot_panels(params, k)
        with atomic_write(out / "fig2_snapshots.txt") as tmp:
            tmp.write_text(fig.caption + "\n")
        return fig

    @_styled
    def fig3():
        two = len(sizes) >= 2
        fig = Figure(figsize=(9.6 if two else 4.8, 3.8), layout="constrained")
        axes = fig.subplots(1, 2 if two else 1, squeeze=False)[0]
        force_vs_depth(runs, axes[0], colors=colors)
        axes[0].set_title("(a) raw data")
        if two:
            collapse_plot(runs, axes[1], colors=colors)
            axes[1].set_title("(b) " + axes[1].get_title())
        else:
            log.warning("fig3_force_collapse: one size only (D = %d), no collapse panel",
                        sizes[0])
        return fig

    def fig4():
        D = sizes[-1]
        run = min(groups[D], key=lambda r: r.seed if r.seed is not None else 0)
        return fluctuations_plot(run, ensemble=groups[D]).figure

    def fig6():
        with_tr = _with(runs, "tracer_x", "tracer_x0")
        D = max(r.D for r in with_tr)
        run = min((r for r in with_tr if r.D == D),
                  key=lambda r: r.seed if r.seed is not None else 0)
        return tracer_tracks_plot(run).figure

    has = {name: any(name in r.extras for r in runs)
           for name in ("wake_void", "tracer_x", "interface_y")}
    plan = [
        ("fig2_snapshots", snapshot, "not asked for (snapshot=False)", fig2),
        ("fig3_force_collapse", True, "", fig3),
        ("fig3_collapse_effective", effective and len(sizes) >= 2,
         "needs two or more sizes" if effective else "not asked for (effective=False)",
         single(lambda: collapse_plot(runs, effective=True, n_boot=n_boot, colors=colors))),
        ("fig4_fluctuations", True, "", fig4),
        ("fig5_stick_slip", has["wake_void"],
         "no results file records wake_void (record it with --wake / RunSpec(wake=True))",
         single(lambda: stick_slip_plot(runs))),
        ("fig6_tracer_tracks", has["tracer_x"],
         "no results file records tracers (--tracers NXxNY / RunSpec(tracers=(nx, ny)))", fig6),
        ("lambda_eff", bool(ensemble), "needs two or more runs of a size",
         single(lambda: lambda_eff_plot([r for g in ensemble for r in g], n_boot=n_boot,
                                        colors=colors))),
        ("interface", has["interface_y"],
         "no results file records interface_y (--interface / RunSpec(interface=True))",
         single(lambda: interface_plot(runs))),
        ("residual_acf", bool(ensemble), "needs two or more runs of a size",
         single(lambda: residual_acf_plot([r for g in ensemble for r in g], colors=colors))),
        ("displacement_field", has["tracer_x"],
         "no results file records tracers (--tracers NXxNY / RunSpec(tracers=(nx, ny)))",
         single(lambda: displacement_field_plot(runs))),
    ]
    paths = []
    for stem, ok, why, make in plan:
        if not ok:
            log.warning("skipped %s: %s", stem, why)
            continue
        try:
            with mpl.rc_context(STYLE["rc"]):
                fig = make()
        except (ValueError, KeyError, IndexError, RuntimeError, np.linalg.LinAlgError) as e:
            log.warning("skipped %s: the data do not support it (%s: %s)", stem,
                        type(e).__name__, e)
            continue
        written = save_figure(fig, out / stem, formats, dpi)
        log.info("wrote %s", ", ".join(p.name for p in written))
        paths += written
    return paths
