"""Figures of the scale study, drawn from its section (:mod:`tetrisdrag.analysis.scale`).

=====================  ==============================================================
:func:`fss_plot`       ``F/D^2`` vs ``z/D`` per size, both families; ``a`` of ``F ~ D^a``
:func:`history_plot`   ``<F>(z)`` per start; ``F/z^lambda`` vs ``z/z0``; ``lambda_eff``
:func:`column_plot`    the column's packing and heave vs depth; ``<F>`` vs heave
:func:`width_plot`     ``F(2W)/F(W) - 1`` at fixed depths per width check
=====================  ==============================================================

Each takes the section (a :class:`~tetrisdrag.analysis.scale.ScaleSection` in
the form :meth:`~tetrisdrag.analysis.AnalysisResults.read` gives, where NaN
is None) and optional axes, and raises
:class:`~.inputs.SkipFigure` where the finished runs hold none of it.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from .inputs import SkipFigure
from .style import STYLE, size_colors, styled


def _a(x):
    """An array of a section's values, null as NaN."""
    obj = np.asarray(x, dtype=object)
    return np.array([np.nan if v is None else v for v in obj.ravel()], float).reshape(obj.shape)


def _grid(axes, rows, cols, scale=1.0):
    if axes is not None:
        return np.asarray(axes).reshape(rows, cols)
    w, h = STYLE["figsize"]
    fig = Figure(figsize=(w * cols * 0.8 * scale, h * rows * 0.8 * scale), layout="constrained")
    return np.atleast_2d(fig.subplots(rows, cols)).reshape(rows, cols)


def _band(ax, x, y, ci, color, label=None, marker=None):
    x, y = _a(x), _a(y)
    lo, hi = _a(ci[0]), _a(ci[1])
    ax.plot(x, y, color=color, label=label, marker=marker, ms=STYLE["ms"])
    ax.fill_between(x, lo, hi, color=color, alpha=STYLE["band_alpha"], lw=0)


def _finished(part, missing: str) -> dict:
    """The entries of a part of the section that hold results; SkipFigure saying what is
    ``missing`` where none does."""
    out = {k: v for k, v in (part or {}).items() if v}
    if not out:
        raise SkipFigure(missing)
    return out


def _done(ax, legends: bool = False) -> list:
    """The axes drawn, their log axes labelled in plain numbers (and each given its legend
    where ``legends``)."""
    for a in np.ravel(ax) if legends else ():
        a.legend()
    _plain_ticks(ax)
    return list(np.ravel(ax))


def _describes(fit, level) -> bool:
    """Whether the one-omega fit fixes a limit worth drawing: omega inside its range and
    the fit not rejected at ``level`` (a fit stored without its p-value is not drawn)."""
    return bool(fit) and not fit["at_bound"] and (fit.get("p_value") or 0.0) >= 1 - level


@styled
def fss_plot(section, axes=None):
    """Per family: ``F/D^2`` against ``z/D`` with the fit's limit; ``a`` between sizes."""
    fams = _finished(section.fss, "no finite-size-scaling family has two finished sizes")
    ax = _grid(axes, 2, len(fams))
    for k, (c, f) in enumerate(fams.items()):
        colors = size_colors(f["sizes"])
        x = _a(f["z_D"])
        top, bottom = ax[0, k], ax[1, k]
        for i, D in enumerate(f["sizes"]):
            _band(top, x, f["F_D2"][i], [f["F_D2_ci"][0][i], f["F_D2_ci"][1][i]], colors[D],
                  f"D = {D}")
        if _describes(f["fit"], section.level):
            top.plot(x, _a(f["fit"]["y"]), color=STYLE["ref_color"], ls="--",
                     label=f"limit y, omega = {f['fit']['omega']:.2g}")
        top.set(xscale="log", yscale="log", xlabel="z / D", ylabel="F / D$^2$",
                title=f"H0 = {c} D")
        top.legend()
        for i, (D1, D2) in enumerate(zip(f["sizes"], f["sizes"][1:])):
            _band(bottom, x, f["a"][i], [f["a_ci"][0][i], f["a_ci"][1][i]], colors[D2],
                  f"{D1} -> {D2}")
        bottom.axhline(2.0, color=STYLE["ref_color"], lw=0.8, ls=":")
        bottom.set(xscale="log", xlabel="z / D", ylabel="a  (F ~ D$^a$)", ylim=(1.0, 3.0))
        bottom.legend()
    return _done(ax)


def _plain_ticks(axes):
    """Log axes labelled at 1, 2 and 5 times the powers of ten, in plain numbers."""
    for a in np.ravel(axes):
        for axis, scale in ((a.xaxis, a.get_xscale()), (a.yaxis, a.get_yscale())):
            if scale == "log":
                axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
                axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
                axis.set_minor_formatter(NullFormatter())


def _start_colors(starts):
    return dict(zip(starts, size_colors(range(len(starts))).values()))


@styled
def history_plot(section, axes=None):
    """Per size (rows): ``<F>(z)`` per start, ``F / z^lambda`` vs ``z/z0``, ``lambda_eff``."""
    hist = _finished(section.history, "no size of the start-depth design has two finished "
                                      "starts")
    ax = _grid(axes, len(hist), 3)
    for row, (D, h) in enumerate(hist.items()):
        colors = _start_colors(h["starts"])
        for k, H0 in enumerate(h["starts"]):
            c, col = h["curves"][str(H0)], colors[H0]
            ax[row, 0].plot(_a(c["z"]), _a(c["F"]), color=col, label=f"H0 = {H0}")
            ax[row, 1].plot(_a(c["u"]), _a(c["scaled"]), color=col, label=f"H0 = {H0}")
            ax[row, 2].errorbar(_a(h["u"]), _a(h["lambda_eff"][k]), fmt="o-", ms=STYLE["ms"],
                                yerr=np.abs(_a(h["lambda_eff_ci"]) [:, k]
                                            - _a(h["lambda_eff"][k])), color=col,
                                label=f"H0 = {H0}")
        _band(ax[row, 2], h["u"], h["lambda_u"], h["lambda_u_ci"], "k",
              "across starts", marker="s")
        lam = h["lambda_pooled"]
        ax[row, 0].set(xscale="log", yscale="log", xlabel="z", ylabel="<F>",
                       title=f"D = {D}")
        ax[row, 1].set(xscale="log", yscale="log", xlabel="z / z0",
                       ylabel=f"F / z$^{{{lam:.2f}}}$" if lam is not None else "F",
                       title="F / z$^\\lambda$, lambda pooled across starts")
        ax[row, 2].set(xlabel="z / z0", ylabel="lambda_eff", title="local exponent at z/z0")
    return _done(ax, legends=True)


@styled
def column_plot(section, axes=None):
    """Per size (rows): ``phi`` and heave against depth per start, beside the settled bed's
    ``phi`` above the object at the first step (dotted); ``<F>`` against heave."""
    cols = _finished(section.column, "no start with the column above the object recorded has "
                                     "finished")
    ax = _grid(axes, len(cols), 3)
    for row, (D, c) in enumerate(cols.items()):
        colors = _start_colors(c["starts"])
        z = _a(c["depths"])
        for k, H0 in enumerate(c["starts"]):
            col = colors[H0]
            _band(ax[row, 0], z, c["phi"][k], [c["phi_ci"][0][k], c["phi_ci"][1][k]], col,
                  f"H0 = {H0}", marker="o")
            _band(ax[row, 1], z, c["heave"][k], [c["heave_ci"][0][k], c["heave_ci"][1][k]],
                  col, f"H0 = {H0}", marker="o")
            ax[row, 2].errorbar(_a(c["heave"][k]), _a(c["F"][k]), fmt="o", ms=STYLE["ms"],
                                color=col, label=f"H0 = {H0}",
                                xerr=np.abs(_a(c["heave_ci"])[:, k] - _a(c["heave"][k])),
                                yerr=np.abs(_a(c["F_ci"])[:, k] - _a(c["F"][k])))
        if c.get("phi_start") is not None:
            ax[row, 0].axhline(np.nanmean(_a(c["phi_start"])), color=STYLE["ref_color"],
                               lw=0.8, ls=":", label="the settled bed (first step)")
        ax[row, 0].set(xscale="log", xlabel="z", ylabel="packing fraction above the object",
                       title=f"D = {D}")
        ax[row, 1].axhline(0.0, color=STYLE["ref_color"], lw=0.8, ls=":")
        ax[row, 1].set(xscale="log", xlabel="z", ylabel="heave (rows)")
        ax[row, 2].set(yscale="log", xlabel="heave (rows)", ylabel="<F> at the same depth")
    return _done(ax, legends=True)


@styled
def width_plot(section, axes=None):
    """``F(2W)/F(W) - 1`` against depth, one line per width-check design."""
    checks = _finished(section.width, "no width-check design and its partner have finished")
    ax = _grid(axes, 1, 1)[0, 0]
    colors = _start_colors(list(checks))
    for name, w in checks.items():
        z, r = _a(w["depths"]), _a(w["ratio"])
        ax.errorbar(z, r, yerr=np.abs(_a(w["ratio_ci"]) - r), fmt="o-", color=colors[name],
                    ms=STYLE["ms"], label=f"{name} (W = {w['W']})")
        bad = np.asarray(w["flagged"], bool)
        ax.plot(z[bad], r[bad], "x", color="red", ms=8)
    ax.axhline(0.0, color=STYLE["ref_color"], lw=0.8, ls=":")
    ax.set(xscale="log", xlabel="z", ylabel="F(2W) / F(W) - 1")
    ax.legend()
    return _done(ax)
