"""The force figures: ``<F>(z)`` and its collapse (the paper's Fig. 3), the local exponent.

Each draws what :func:`~tetrisdrag.analysis.report.analyze` computed (an
:class:`~tetrisdrag.analysis.AnalysisResults`), so a figure shows the numbers
the claims are decided on.
"""

from __future__ import annotations

import numpy as np

from ..analysis.config import AnalysisConfig
from .style import (STYLE, arrays, band, gfmt, needs, new_axes, per_size, plain_log_ticks,
                    power_label, size_colors, styled)


@styled
def force_vs_depth(res, ax=None, *, colors=None):
    """Raw mean force ``<F>(z)`` per object size, with +-1 standard-error bands.

    Parameters
    ----------
    res : AnalysisResults
        Its ``force`` section (the primary runs' curves); the bins with
        ``z < 0`` (the object's top above the initial surface) are left out.
    ax : Axes, optional
    colors : dict of int to colour, optional
        Default :func:`size_colors`.
    """
    curves = per_size(needs(res.force, "mean force").curves)
    ax = new_axes(ax)
    colors = colors or size_colors(curves)
    for D, c in curves.items():
        z, mean, se, n = arrays(c, "z", "mean", "se", "n")
        keep = z >= 0
        band(ax, z[keep], mean[keep], (mean - se)[keep], (mean + se)[keep], colors[D],
             label=f"D = {D} ({int(n.max())} runs)")
    ax.set_xlabel("depth $z$ of the object's top below the initial surface (lattice rows)")
    ax.set_ylabel(r"mean force $\langle F\rangle$ (dimers lifted)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", title="band: $\\pm$1 SE over runs")
    return ax


def _reference_line(ax, curves, slope):
    """A dashed guide of ``slope``, a factor 1.6 above the deepest fifth of the points."""
    pts = [arrays(c, "x", "y") for c in curves.values()]
    xs = np.concatenate([x[(x > 0) & (y > 0)] for x, y in pts])
    ys = np.concatenate([y[(x > 0) & (y > 0)] for x, y in pts])
    if not len(xs):
        return
    deep = xs >= np.quantile(xs, 0.8)
    c0 = 1.6 * np.exp(np.median(np.log(ys[deep]) - slope * np.log(xs[deep])))
    xg = np.geomspace(max(xs.min(), xs.max() / 6), xs.max(), 20)
    ax.plot(xg, c0 * xg**slope, ls="--", color=STYLE["ref_color"], lw=1,
            label=f"slope {gfmt(slope)}", zorder=3)


@styled
def collapse_plot(res, ax=None, *, effective: bool = False, colors=None,
                  reference: float | None = 2.0):
    """The collapse the analysis measured, ``F / D^a`` versus ``z / D^b`` (log-log),
    its quality in the title.

    Only the analysis's collapse window (``2D <= z <= h_s - 4D`` by default)
    is shown, as in the quality. Bands are +-1 SE.

    Parameters
    ----------
    res : AnalysisResults
        Its ``collapse`` section.
    ax : Axes, optional
    effective : bool
        The collapse in the effective size ``D + d0`` (``d0`` and its
        interval in the title).
    reference : float or None
        Slope of a dashed guide line (``None``: none).
    """
    col = needs(res.collapse, "collapse (it needs two sizes with two or more runs each)")
    a, b = col.a, col.b
    shown = col.effective if effective else {"curves": col.curves, "quality": col.quality}
    curves = per_size(shown["curves"])
    d0 = shown["d0"] if effective else 0.0
    ax = new_axes(ax)
    colors = colors or size_colors(curves)
    for D, c in curves.items():
        x, y, se = arrays(c, "x", "y", "se")
        ok = (x > 0) & (y > 0)
        lo = np.where(y - se > 0, y - se, np.nan)
        band(ax, x[ok], y[ok], lo[ok], (y + se)[ok], colors[D],
             label=f"D = {D}" + (f"  ($D+d_0$ = {D + d0:.2f})" if effective else ""))
    ax.set_xscale("log")
    ax.set_yscale("log")
    if reference is not None and curves:
        _reference_line(ax, curves, reference)
    for axis in (ax.xaxis, ax.yaxis):
        plain_log_ticks(axis)
    s = "(D + d_0)" if effective else "D"
    ax.set_xlabel(f"rescaled depth $z/{power_label(s, b)}$")
    ax.set_ylabel(f"rescaled force $\\langle F\\rangle/{power_label(s, a)}$ (dimers)")
    title = f"collapse quality $\\chi^2$/point = {shown['quality']:.2f}"
    if effective:
        lo, hi = shown["d0_ci"]
        level = AnalysisConfig.from_dict(res.config).level
        title += f"\n$d_0$ = {d0:.2f} ({100 * level:g} % interval {lo:.2f} to {hi:.2f})"
    ax.set_title(title)
    ax.legend(loc="upper left")
    return ax


def _two_term_line(ax, tt, curves):
    """``lambda_eff`` of the two-term fit ``c1 D z + c2 z^2``: ``(c1 + 2 c2 x) / (c1 + c2 x)``."""
    xs = np.concatenate([arrays(c, "z_D")[0] for c in curves.values()])
    xs = xs[np.isfinite(xs) & (xs > 0)]
    if not len(xs):
        return
    c1, c2 = tt["c1"], tt["c2"]
    xg = np.geomspace(xs.min(), xs.max(), 100)
    ax.plot(xg, (c1 + 2 * c2 * xg) / (c1 + c2 * xg), color=STYLE["ref_color"], ls="--", lw=1,
            label=f"two-term fit $c_1Dz + c_2z^2$ ($c_1$ = {c1:.3f}, $c_2$ = {c2:.4f})")


@styled
def lambda_eff_plot(res, ax=None, *, colors=None):
    """Local exponent ``lambda_eff = dln<F>/dln z`` versus ``z/D``, bootstrap bands at the
    analysis's ``band_level``.

    Drawn from the analysis's ``lambda_`` section: the local exponent per
    size (faded outside the size's trusted depth window, which every fit
    uses), each size's power law fitted in its trusted window (interval at ``level``, in
    the legend) and the two-term fit ``<F> = c1 D z + c2 z^2``.

    Parameters
    ----------
    res : AnalysisResults
    ax : Axes, optional
    colors : dict of int to colour, optional
    """
    lam = needs(res.lambda_, "exponent section")
    curves = per_size(needs(lam.local, "local exponent (it needs two or more runs of a size)"))
    whole = lam.whole_window or {}
    ax = new_axes(ax, figsize=(5.0, 5.0))
    colors = colors or size_colors(curves)
    for D, c in curves.items():
        x, le, lo, hi = arrays(c, "z_D", "lambda_eff", "lower", "upper")
        trusted = np.asarray(c["trusted"], bool)
        label = f"D = {D}"
        if str(D) in whole:
            f = whole[str(D)]
            label += f": $\\lambda$ = {f['lambda']:.2f} [{f['ci'][0]:.2f}, {f['ci'][1]:.2f}]"
        inside = [np.where(trusted, v, np.nan) for v in (le, lo, hi)]
        band(ax, x, *inside, colors[D], label=label, marker="o")
        ax.plot(x[~trusted], le[~trusted], "o", ms=STYLE["ms"], color=colors[D], alpha=0.3,
                zorder=2)
    ax.axhline(2, color="k", ls=":", lw=1, label="$\\lambda$ = 2 (triangular wedge)")
    if lam.two_term:
        _two_term_line(ax, lam.two_term, curves)
    ax.set_xscale("log")
    plain_log_ticks(ax.xaxis)
    ax.set_xlabel("rescaled depth $z/D$")
    ax.set_ylabel(r"local exponent $\lambda_{\rm eff} = d\ln\langle F\rangle/d\ln z$")
    ax.plot([], [], "o", color="0.3", alpha=0.3, label="outside the depth window (not fitted)")
    cfg = AnalysisConfig.from_dict(res.config)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13),
              title=f"bands: {100 * cfg.band_level:g} % bootstrap over runs; $\\lambda$: power "
                    f"law fitted in the depth window ({100 * cfg.level:g} % interval)")
    return ax
