"""Figures of the studies beyond the paper's, drawn from their analysis sections.

Each function takes its study's section (:mod:`tetrisdrag.analysis.sections.study_results`,
in the form :meth:`~tetrisdrag.analysis.AnalysisResults.read` gives) and an optional ``ax``
(a sequence of axes for the multi-panel ones), and returns what it drew on.

==========================  ==========================================================
:func:`step_changes_plot`   ACF of ``dF/F`` (paper's Fig. 4 quantity) and the decomposition
:func:`similar_collapse_plot` ``F/D^2`` across sizes at fixed ``z/D``, ``H0 = c D``
:func:`history_study_plot`  ``<F>`` at fixed depth against the start depth, a panel per depth
:func:`history_mismatch_plot` mismatch of consecutive starts' curves per size and fill heights
:func:`history_scaling_plot` ``F/D^2`` at each shared start depth ``z0/D``
:func:`speed_plot`          force, exponent, wake void and heave against the cap
:func:`angle_plot`          work and force per row risen, exponent, against the drive's angle
:func:`angle_detail_plot`   force per row risen against depth, and the lifted cluster's shape
:func:`shape_plot`          exponent and prefactor per shape, against the experiment's
:func:`stick_slip_triggered_plot` force and wake void averaged around the slips; drop per size
==========================  ==========================================================

Each is registered as a figure of its study (:mod:`tetrisdrag.analysis.registry`);
:func:`~tetrisdrag.plot.figures.make_figures` draws them.
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from ..analysis.sections.stickslip import StickSlipSection
from ..analysis.sections.study_results import (AngleSection, HistoryStudySection, ShapeSection,
                                               SimilarSection, SpeedSection, StepChangesSection)
from .inputs import SkipFigure
from .style import (STYLE, axes_row, errorbar_ci, nan_array, plain_log_ticks, size_colors,
                    styled)


def _depth_colors(n):
    cmap = mpl.colormaps[STYLE["cmap"]]
    lo, hi = STYLE["cmap_range"]
    return [cmap(t) for t in np.linspace(lo, hi, max(n, 1))]


@styled
def step_changes_plot(sec: StepChangesSection, axes=None, *, tolerance: float | None = None):
    """Left: ACF of ``dF/F`` with intervals, the white-noise-on-a-trend reference and the
    effect the claim calls negligible (default: the registered fluctuations claim's);
    right: each size's residual ACF (slow part) and noise ACF."""
    if tolerance is None:
        from ..analysis.registry import owner
        claim = next(c for c in owner("fluctuations").claims if c.key == "fluctuations")
        tolerance = claim.thresholds.negligible
    ax1, ax2 = axes_row(axes, 2)
    lags = np.asarray(sec.lags)
    ref = np.asarray(sec.reference)
    ax1.axhspan(-tolerance, tolerance, color="0.9", lw=0, label=f"$\\pm${tolerance:g}")
    ax1.plot(lags, ref, "k--", lw=0.8, label="white step noise on a smooth trend")
    errorbar_ci(ax1, lags, sec.acf, sec.ci, fmt="o-", color="k",
              label=f"$\\Delta F/F$, pooled ({sec.n_runs} runs)")
    det = sec.detrended
    errorbar_ci(ax1, lags + 0.15, det["acf"], det["ci"], fmt="s:", color="0.45",
              label=r"minus the mean's own change")
    band = nan_array(sec.band)
    ax1.fill_between(lags, -band, band, color="tab:blue", alpha=0.3, lw=0,
                     label="white-noise band")
    ax1.axhline(0, color="k", lw=0.5)
    ax1.set_xlabel("lag (steps)")
    ax1.set_ylabel(r"autocorrelation of $\Delta F/F$")
    ax1.legend(loc="lower right")
    dec = sec.decomposition
    colors = size_colors([int(D) for D in dec])
    for D, d in dec.items():
        r = nan_array(d["residual_acf"])
        c = colors[int(D)]
        xi = d["xi_steps"]
        xi = None if xi is None or not np.isfinite(xi) else xi
        slow = (f"slow {100 * d['slow_fraction']:.0f} %, $\\xi$ = {xi:.0f} steps "
                f"({d['xi_z_D']:.1f} D)" if xi is not None else "no slow part")
        ax2.plot(np.arange(1, len(r) + 1), r, color=c, label=f"D={D}: {slow}")
        if xi is not None:
            ll = np.arange(1, len(r) + 1)
            ax2.plot(ll, d["slow_fraction"] * np.exp(-ll / xi), color=c, lw=0.6,
                     ls="--")
        n = nan_array(d["noise_acf"])
        ax2.plot(np.arange(1, len(n) + 1), n, color=c, marker=".", lw=0.6)
    first = next(iter(dec.values()), None)
    if first is not None:
        w = nan_array(first["noise_white"])
        ax2.plot(np.arange(1, len(w) + 1), w, "k:", lw=1, label="white noise after the filter")
    ax2.axhline(0, color="k", lw=0.5)
    ax2.set_xlabel("lag (steps)")
    ax2.set_ylabel("ACF: residual F - <F>(z) (lines), noise (dots)")
    ax2.legend(loc="upper right", fontsize=6)
    return [ax1, ax2]


@styled
def similar_collapse_plot(sec: SimilarSection, axes=None):
    """Left: ``F/D^2`` at each compared ``z/D`` against ``D``; middle: the exponent ``a`` of
    ``F ~ D^a`` between consecutive sizes at each ``z/D``, beside the ``a = 2`` the collapse
    rule tests; right: the relative spread."""
    ax1, ax_a, ax2 = axes_row(axes, 3)
    sizes = np.asarray(sec.sizes)
    value, ci = nan_array(sec.value), nan_array(sec.value_ci)
    colors = _depth_colors(len(sec.z_D))
    for i, q in enumerate(sec.z_D):
        errorbar_ci(ax1, sizes, value[i], ci[:, i], fmt="o-", color=colors[i],
                    label=f"z/D = {q:g}")
    ax1.set_xscale("log", base=2)
    ax1.set_yscale("log")
    ax1.set_xlabel("object size D")
    ax1.set_ylabel(r"$\langle F\rangle / D^2$ at fixed $z/D$")
    ax1.set_title(f"H0 = {sec.H0_over_D} D (same start depth in units of D)")
    ax1.legend()
    _exponent_panel(ax_a, sec, colors)
    q = np.asarray(sec.z_D)
    errorbar_ci(ax2, q, sec.spread, sec.spread_ci, fmt="o-", color="k", label="D")
    eff = sec.effective
    if eff:
        errorbar_ci(ax2, q * 1.03, eff["spread"], eff["spread_ci"], fmt="s--", color="0.5",
                  label=f"D + d0, d0 = {eff['d0']:.2f}")
    ax2.set_xscale("log")
    ax2.set_xticks(q, [f"{v:g}" for v in q])
    ax2.minorticks_off()
    ax2.set_xlabel("z/D")
    ax2.set_ylabel("relative spread across sizes (std / mean)")
    ax2.set_ylim(bottom=0)
    ax2.legend()
    return [ax1, ax_a, ax2]


def _exponent_panel(ax, sec: SimilarSection, colors):
    """``a`` between consecutive sizes (at their geometric mean) per ``z/D``, and ``a = 2``."""
    fss = sec.fss or {}
    if fss.get("a") is not None:
        sizes = np.asarray(fss["sizes"], float)
        mid = np.sqrt(sizes[1:] * sizes[:-1])
        a, ci = nan_array(fss["a"]), nan_array(fss["a_ci"])
        for i, q in enumerate(sec.z_D):
            errorbar_ci(ax, mid * (1 + 0.03 * i), a[i], ci[:, i], fmt="o-", color=colors[i],
                      label=f"z/D = {q:g}")
        ax.legend(fontsize=7)
    ax.axhline(2, color=STYLE["ref_color"], ls=":", lw=1, label="a = 2")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("pair of consecutive sizes (geometric mean D)")
    ax.set_ylabel("exponent $a$ of $F \\sim D^a$ at fixed $z/D$ (dotted: 2)")


@styled
def history_study_plot(sec: HistoryStudySection, axes=None):
    """``<F>(z = qD)`` against the start depth ``z0/D``: one panel per depth ``q`` of
    ``at_D``, one colour per size (the few sizes stay distinguishable)."""
    z = sec.variables["z"] or {}
    panels = axes_row(axes, len(sec.at_D))
    colors = size_colors([int(D) for D in z])
    for i, (ax, q) in enumerate(zip(panels, sec.at_D)):
        for D, e in z.items():
            value, ci = nan_array(e["value"]), nan_array(e["value_ci"])
            ok = np.isfinite(value[i])
            if ok.sum() >= 1:
                errorbar_ci(ax, np.asarray(e["z0_D"])[ok], value[i][ok], ci[:, i][:, ok],
                          fmt="o-", color=colors[int(D)], label=f"D={D}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        plain_log_ticks(ax.xaxis)
        ax.set_xlabel("start depth $z_0/D$")
        ax.set_title(f"at $z/D$ = {q:g}")
    panels[0].set_ylabel(r"$\langle F\rangle$ at fixed depth $z$")
    panels[0].legend(fontsize=6)
    return panels


@styled
def history_mismatch_plot(sec: HistoryStudySection, ax=None):
    """The mismatch between consecutive starts' curves, one row per size and pair of fill
    heights (labels read horizontally), one marker per depth variable."""
    names = [v for v in sec.variables if sec.variables[v]]
    pairs = sorted({(int(D), e["H0"][k], e["H0"][k + 1]) for v in names
                    for D, e in sec.variables[v].items() for k in range(len(e["mismatch"]))})
    if ax is None:
        w, h = STYLE["figsize"]
        ax = Figure(figsize=(w, max(h * 0.6, 0.9 + 0.28 * len(pairs))),
                    layout="constrained").subplots()
    slot = {p: i for i, p in enumerate(pairs)}
    height = 0.8 / max(len(names), 1)
    for j, (var, marker) in enumerate(zip(names, "osd^")):
        pos, xs, cis = [], [], []
        for D, e in sec.variables[var].items():
            for k, m in enumerate(e["mismatch"]):
                pos.append(slot[(int(D), e["H0"][k], e["H0"][k + 1])])
                xs.append(m)
                cis.append(np.asarray(e["mismatch_ci"])[:, k])
        if pos:
            x, ci = nan_array(xs), nan_array(np.array(cis, dtype=object).T.tolist())
            ax.errorbar(x, np.asarray(pos) + (j - (len(names) - 1) / 2) * height,
                        xerr=np.abs(np.stack([x - ci[0], ci[1] - x])), fmt=marker,
                        capsize=2, ms=STYLE["ms"] + 1, label=var)
    ax.set_yticks(np.arange(len(pairs)), [f"D={D}, H0 {a} vs {b}" for D, a, b in pairs])
    ax.invert_yaxis()
    ax.set_xlabel("rms relative difference of consecutive starts' curves")
    ax.set_xlim(left=0)
    ax.legend(title="depth variable", fontsize=6)
    return ax


@styled
def history_scaling_plot(sec: HistoryStudySection, ax=None):
    """``F/D^2`` against ``z/D`` at each start depth ``z0/D`` shared by two sizes or more,
    one marker per size: the test of ``F/D^2 = f(z/D, z0/D)``."""
    scaling = sec.scaling or {}
    if not scaling:
        raise SkipFigure("no start depth z0/D is shared by two sizes")
    ax = axes_row(None if ax is None else [ax], 1)[0]
    _scaling_panel(ax, scaling)
    return ax


def _scaling_panel(ax, scaling: dict):
    colors = _depth_colors(len(scaling))
    sizes = sorted({int(D) for sc in scaling.values() for D in sc["sizes"]})
    marker = dict(zip(sizes, "osd^v<>ph"))
    shown = set()
    for (c, sc), color in zip(sorted(scaling.items(), key=lambda kv: float(kv[0])), colors):
        value, q = nan_array(sc["value"]), np.asarray(sc["z_D"], float)
        for i, D in enumerate(sc["sizes"]):
            ax.plot(q, value[:, i], marker[int(D)], color=color, ms=STYLE["ms"] + 1,
                    mfc="none", label=None if D in shown else f"D={D}")
            shown.add(D)
        ax.plot(q, np.nanmean(value, axis=1), "-", color=color, label=f"z0/D = {c}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("depth $z/D$")
    ax.set_ylabel(r"$\langle F\rangle / D^2$")
    ax.set_title("per start depth $z_0/D$ (markers: sizes)")
    ax.legend(fontsize=6, ncol=2)


def _speed_axis(ax):
    ax.set_xscale("log", base=2)
    ax.set_xlabel("drive speed $v$ = 1 / cap (lattice steps per sweep)")


@styled
def speed_plot(sec: SpeedSection, axes=None):
    """Per size, the force's paired ratio to the uncapped force against ``v = 1/cap`` (log
    axis) with the fitted law ``1 + A v^beta``; the exponent and the bed's response.

    The uncapped drive (``v = 0``) has no place on a log axis: it is the reference
    line at 1.
    """
    sizes = sorted(sec.sizes, key=int)
    n = len(sizes) + 2
    if axes is None:
        w, h = STYLE["figsize"]
        fig = Figure(figsize=(2 * w, h * ((n + 1) // 2)), layout="constrained")
        grid = list(fig.subplots((n + 1) // 2, 2).ravel())
        for extra in grid[n:]:
            extra.remove()
        axes = grid[:n]
    axes = list(axes)
    colors = _depth_colors(len(sec.at_D))
    sc = size_colors([int(D) for D in sizes])
    for ax, D in zip(axes, sizes):
        e, p = sec.sizes[D], sec.sizes[D].get("paired")
        ax.axhline(1, color=STYLE["ref_color"], lw=0.8, ls="--", label="uncapped ($v$ = 0)")
        ax.set_title(f"D = {D}, H0 = {sec.H0}"
                     + (f", {p['n_seeds']} seeds at every cap" if p else ""))
        _speed_axis(ax)
        ax.set_ylabel(r"$\langle F\rangle_v / \langle F\rangle_0$ (same seeds)")
        if not p:
            continue
        v = np.asarray(p["speed"][:-1], float)
        ratio, ci = nan_array(p["ratio"]), nan_array(p["ratio_ci"])
        fine = np.geomspace(v.min(), v.max(), 100)
        for j, q in enumerate(sec.at_D):
            errorbar_ci(ax, v * (1 + 0.04 * (j - 1)), ratio[:-1, j], ci[:, :-1, j], fmt="o",
                      color=colors[j], label=f"z/D = {q:g}")
            A, beta = nan_array(p["law"])[j]
            if np.isfinite(A) and np.isfinite(beta):
                ax.plot(fine, 1 + A * fine**beta, "-", color=colors[j], lw=0.8)
        ax.legend(fontsize=6)
    ax_l, ax_b = axes[len(sizes)], axes[len(sizes) + 1]
    for D in sizes:
        e = sec.sizes[D]
        v = np.array([1.0 / c for c in e["caps"] if c != -1])
        k = len(v)
        lam, lci = nan_array(e["exponent"]), nan_array(e["exponent_ci"])
        errorbar_ci(ax_l, v, lam[:k], lci[:, :k], fmt="o-", color=sc[int(D)], label=f"D = {D}")
        ax_l.axhline(lam[-1], color=sc[int(D)], ls="--", lw=0.8)
        void = nan_array(e["wake_void"])
        ax_b.plot(v, void[:k], "o-", color=sc[int(D)], label=f"wake void, D = {D}")
        ax_b.plot(v, nan_array(e["heave"])[:k], "s:", color=sc[int(D)], label=f"heave, D = {D}")
    for ax in (ax_l, ax_b):
        _speed_axis(ax)
        ax.legend(fontsize=6)
    ax_l.set_ylabel(r"exponent $\lambda$ of $\langle F\rangle \sim z^\lambda$ (dashed: uncapped)")
    ax_b.set_ylabel("mean wake void (sites), highest heave (rows)")
    return axes


@styled
def angle_plot(sec: AngleSection, axes=None):
    """Work against gravity and force per row of vertical progress (log axes) and the
    exponent before the breakout, against the drive's angle; the drives with sideways
    pushes ``(2g, 0)``, outside the model's applicability, in open red markers."""
    has_work = sec.work is not None
    panels = axes_row(axes, 3 if has_work else 2)
    ang = np.asarray(sec.angle, float)
    out = _sideways(sec, len(ang))
    series = ([("work", "work_ci", "work against gravity per row of vertical progress")]
              if has_work else [])
    series += [("per_row", "per_row_ci", "force per row of vertical progress"),
               ("exponent", "exponent_ci", r"exponent $\lambda$ before the breakout")]
    for ax, (key, ci_key, label) in zip(panels, series):
        y, ci = nan_array(getattr(sec, key)), nan_array(getattr(sec, ci_key))
        for mask, style in ((~out, dict(fmt="o", color="k", label="within the model")),
                            (out, dict(fmt="o", color="tab:red", mfc="none",
                                       label="pushes (2g, 0): outside the model"))):
            if mask.any():
                errorbar_ci(ax, ang[mask], y[mask], ci[:, mask], **style)
        for a, d, v in zip(ang, sec.drives, y):
            ax.annotate(d, (a, v), textcoords="offset points", xytext=(3, 3), fontsize=6)
        if key != "exponent":
            ax.set_yscale("log")
        ax.set_xlabel("drive angle above the horizontal (degrees)")
        ax.set_ylabel(label)
    panels[0].set_title(f"D = {sec.D}, H0 = {sec.H0}")
    panels[0].legend(fontsize=6)
    return panels


def _sideways(sec, n):
    """The drives flagged for sideways pushes (none flagged where the section predates
    the flags)."""
    flags = sec.sideways
    return np.zeros(n, bool) if flags is None else np.asarray(flags, bool)


def _drive_colors(drives):
    """One colour per angle; a mirrored drive (``-a:b``) dashed in its partner's colour."""
    angles = sorted({abs(int(d.split(":")[0])) / int(d.split(":")[1]) for d in drives})
    cols = dict(zip(angles, _depth_colors(len(angles))))
    return {d: (cols[abs(int(d.split(":")[0])) / int(d.split(":")[1])],
                "--" if d.startswith("-") else "-") for d in drives}


@styled
def angle_detail_plot(sec: AngleSection, axes=None):
    """Force per row risen against ``z / D`` per drive, and the cluster's lower boundary.

    The second panel (drawn when the runs recorded the interface) shows the
    height of the cluster's lower boundary above the object's top, ``u / D``,
    against the column offset ``r / D`` at the middle depth of ``at_D``, the
    leading side (the way the drive moves) to the right. The drives with
    sideways pushes ``(2g, 0)`` (``sideways``), outside the model's
    applicability, are red and say so in the legend.
    """
    cl = sec.cluster
    panels = axes_row(axes, 2 if cl else 1)
    ax1, D = panels[0], sec.D
    style = _drive_colors(sec.drives)
    outside = dict(zip(sec.drives, _sideways(sec, len(sec.drives))))
    for d in outside:
        if outside[d]:
            style[d] = ("tab:red", style[d][1])
    label = {d: f"{d} (outside the model)" if outside[d] else d for d in outside}
    for d in sec.drives:
        c = sec.curves[d]
        z, f = nan_array(c["z"]), nan_array(c["per_row"])
        ok = (z > 0) & (f > 0)
        ax1.loglog(z[ok] / D, f[ok], ls=style[d][1], color=style[d][0], label=label[d])
    plain_log_ticks(ax1.xaxis)
    ax1.set_xlabel("depth $z/D$")
    ax1.set_ylabel("force per row of vertical progress")
    ax1.set_title(f"D = {D}, H0 = {sec.H0}")
    ax1.legend(ncol=2, fontsize=6)
    if not cl:
        return panels
    ax2 = panels[1]
    j = len(sec.at_D) // 2
    r = nan_array(cl["r_D"])
    for i, d in enumerate(cl["drives"]):
        u = nan_array(cl["profile"])[i, j]
        inside = nan_array(cl["fraction"])[i, j] >= 0.5
        ax2.plot(r, np.where(inside, u, np.nan), ls=style[d][1], color=style[d][0],
                 label=label.get(d, d))
    ax2.set_xlabel("column offset $r/D$ (leading side $> 0$)")
    ax2.set_ylabel("lower boundary of the lifted cluster above the object's top, $u/D$")
    ax2.set_title(f"at $z/D$ = {sec.at_D[j]:g} (columns lifted in half the steps or more)")
    return panels


SHAPE_MARKERS = {"diamond": "D", "disk": "o", "plate": "s"}


@styled
def shape_plot(sec: ShapeSection, axes=None):
    """Per fill height and size: each shape's exponent beside the experiment's, and its
    force over the diamond's at the middle comparison depth."""
    ax1, ax2 = axes_row(axes, 2, width=2 * STYLE["figsize"][0])
    names = list(sec.groups)
    shapes = sorted({s for g in sec.groups.values() for s in g["shapes"]})
    colors = dict(zip(shapes, _depth_colors(len(shapes))))
    j = len(sec.at_D) // 2
    for gi, name in enumerate(names):
        g = sec.groups[name]
        for si, s in enumerate(g["shapes"]):
            x = gi + 0.2 * (si - (len(g["shapes"]) - 1) / 2)
            kw = dict(fmt=SHAPE_MARKERS.get(s, "o"), color=colors[s],
                      label=s if gi == 0 else None)
            errorbar_ci(ax1, [x], [g["exponent"][si]], [[g["exponent_ci"][0][si]],
                                                     [g["exponent_ci"][1][si]]], **kw)
            if s != g["reference"]:
                errorbar_ci(ax2, [x], [g["ratio"][si][j]], [[g["ratio_ci"][0][si][j]],
                                                         [g["ratio_ci"][1][si][j]]], **kw)
    ax1.axhline(sec.target, color=STYLE["ref_color"], ls="--",
                label=f"experiment, {sec.target:g}")
    ax2.axhline(1, color=STYLE["ref_color"], ls="--", label="the diamond's")
    for ax in (ax1, ax2):
        ax.set_xticks(range(len(names)), [n.replace(", ", "\n") for n in names])
        ax.set_xlim(-0.5, len(names) - 0.5)
        ax.legend(fontsize=6)
    ax1.set_ylabel(r"exponent $\lambda$ of $\langle F\rangle = c z^\lambda$")
    ax1.set_title(f"width 2D+1, W = {sec.W}")
    ax2.set_ylabel(rf"$\langle F\rangle / \langle F\rangle_{{diamond}}$ at z/D = "
                   f"{sec.at_D[j]:g}")
    return [ax1, ax2]


def _band(ax, x, mean, ci, color, label, **kw):
    mean, ci = nan_array(mean), nan_array(ci)
    ax.fill_between(x, ci[0], ci[1], color=color, alpha=STYLE["band_alpha"], lw=0)
    return ax.plot(x, mean, "o-", color=color, ms=STYLE["ms"], label=label, **kw)


@styled
def stick_slip_triggered_plot(sec: StickSlipSection, axes=None):
    """Force over its local mean and the wake void averaged around the slips (lag 0 is the
    step before the drop), and the mean drop per size."""
    tr = sec.triggered
    per = sec.per_size or {}
    ax1, ax2, ax3 = axes_row(axes, 3)
    lags = np.asarray(tr["lags"])
    for ax, key, color, ylabel in (
            (ax1, "force", "tab:blue", r"$F_{k+j}$ / local mean"),
            (ax2, "void", "tab:orange", "wake void under the object at lift $k+j$ (sites)")):
        _band(ax, lags, tr[key]["mean"], tr[key]["ci"], color, "mean over slips")
        ax.axhline(tr[key]["baseline"], color=STYLE["ref_color"], ls=":",
                   label="mean over all steps")
        ax.axvspan(0, 1, color="0.88", lw=0, zorder=0)
        ax.set_xlabel("steps $j$ from the slip (drop from $j$ = 0 to 1)")
        ax.set_ylabel(ylabel)
        ax.legend()
    ax1.set_title(f"{sec.n_events} slips in {sec.n_runs} runs")
    sizes = sorted(per, key=int)
    if sizes:
        D = np.array([int(s) for s in sizes], float)
        errorbar_ci(ax3, D, [per[s]["mean_size"] for s in sizes],
                  np.array([per[s]["mean_size_ci"] for s in sizes], float).T, fmt="o",
                  color="k", label="mean drop")
        ax3.set_xscale("log", base=2)
        ax3.set_yscale("log")
        ax3.set_xticks(D, [f"{d:g}" for d in D])
        if sec.size_exponent is not None:
            ax3.set_title(f"mean drop $\\sim D^{{{sec.size_exponent:.2f}}}$")
    ax3.set_xlabel("object size $D$")
    ax3.set_ylabel("mean slip drop $F_k - F_{k+1}$ (dimers)")
    return [ax1, ax2, ax3]
