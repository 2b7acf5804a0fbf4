"""The force figures: ``<F>(z)`` and its collapse (the paper's Fig. 3), the local exponent."""

from __future__ import annotations

import numpy as np

from ..analysis import (Collapse, EffectiveSizeCollapse, LocalExponent, MeanForce,
                        WindowedPowerLaw, fit_two_term)
from .style import (STYLE, as_runs, band, gfmt, new_axes, plain_log_ticks, power_label,
                    size_colors, styled)


@styled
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
    ax = new_axes(ax)
    colors = colors or size_colors(mf.sizes)
    for D, c in mf.curves.items():
        band(ax, c.z, c.mean, c.mean - c.se, c.mean + c.se, colors[D],
              label=f"D = {D} ({int(c.n.max())} runs)")
    ax.set_xlabel("depth $z$ of the object's top below the initial surface (lattice rows)")
    ax.set_ylabel(r"mean force $\langle F\rangle$ (dimers lifted)")
    ax.set_xlim(left=min(0.0, min(c.z.min() for c in mf.curves.values())))
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", title="band: $\\pm$1 SE over runs")
    return ax


@styled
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
    ax = new_axes(ax)
    colors = colors or size_colors(col.sizes)
    s = "D" if not effective else "(D + d_0)"
    for D in col.sizes:
        x, y, se = col.x[D], col.y[D], col.se[D]
        ok = (x > 0) & (y > 0)
        lo = np.where(y - se > 0, y - se, np.nan)
        band(ax, x[ok], y[ok], lo[ok], (y + se)[ok], colors[D],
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
                    label=f"slope {gfmt(reference)}", zorder=3)
    for axis in (ax.xaxis, ax.yaxis):
        plain_log_ticks(axis)
    ax.set_xlabel(f"rescaled depth $z/{power_label(s, b)}$")
    ax.set_ylabel(f"rescaled force $\\langle F\\rangle/{power_label(s, a)}$ (dimers)")
    title = f"collapse quality $\\chi^2$/point = {col.quality:.2f}"
    if effective:
        lo, hi = col.d0_ci
        title += f"\n$d_0$ = {col.d0:.2f} (95% CI {lo:.2f} to {hi:.2f})"
    ax.set_title(title)
    ax.legend(loc="upper left")
    ax.collapse = col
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


@styled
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
    ax = new_axes(ax, figsize=(5.0, 5.0))
    colors = colors or size_colors(curves)
    for D, (x, lam, lo, hi) in curves.items():
        label = f"D = {D}"
        if wpl is not None:
            f = wpl.fits[D]
            label += f": $\\lambda$ = {f.lambda_:.2f} [{f.ci[0]:.2f}, {f.ci[1]:.2f}]"
        band(ax, x, lam, lo, hi, colors[D], label=label, marker="o")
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
    plain_log_ticks(ax.xaxis)
    ax.set_xlabel("rescaled depth $z/D$")
    ax.set_ylabel(r"local exponent $\lambda_{\rm eff} = d\ln\langle F\rangle/d\ln z$")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13),
              title="bands: 68% bootstrap over runs; $\\lambda$: power law fitted in the "
                    "depth window (95% CI)")
    ax.windowed, ax.curves = wpl, curves
    return ax
