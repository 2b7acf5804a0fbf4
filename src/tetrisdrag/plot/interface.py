"""The interface figure: ``z_I(r)`` with the poweroid fits of the analysis."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np

from ..analysis.config import AnalysisConfig
from .style import STYLE, arrays, needs, new_axes, per_size, styled


def _pick(sizes: dict, D):
    """The size to draw: ``D``, else the largest of the primary runs', else the largest."""
    if D is not None:
        if D not in sizes:
            raise ValueError(f"the analysis has no interface profile for D = {D} "
                             f"(it has D = {', '.join(map(str, sizes))})")
        return D
    primary = [d for d, e in sizes.items() if e.get("H0") is None]
    return max(primary or sizes)


@styled
def interface_plot(res, ax=None, *, D: int | None = None):
    """The mean interface ``z_I(|r|)`` at the analysis's depths, with its poweroid fits.

    Points: mean over runs and both sides of the interface depth below the
    initial surface, +-1 SE, in the columns lifted in at least the fits'
    fraction of the steps; filled where fitted. Lines: ``z_I = z0 - A r^alpha``
    over the fitted range, alpha with its bootstrap interval at the analysis's level. Grey: the
    upper edges of the object after the step's move.

    Parameters
    ----------
    res : AnalysisResults
        Its ``interface`` section.
    ax : Axes, optional
    D : int, optional
        Object size (default: the largest of the primary runs with a profile).
    """
    sizes = per_size(needs(res.interface, "interface (record it with --interface)").sizes)
    D = _pick(sizes, D)
    e = sizes[D]
    r, z_I, se, frac = arrays(e, "r", "z_I", "se", "fraction")
    cfg = AnalysisConfig.from_dict(res.config)
    min_fraction, level = cfg.interface_min_fraction, cfg.level
    ax = new_axes(ax, figsize=(5.4, 3.8))
    cmap = mpl.colormaps["plasma"]
    for j, fit in enumerate(e["fits"]):
        c = cmap(0.1 + 0.7 * j / max(len(e["fits"]) - 1, 1))
        ok = np.isfinite(z_I[j]) & (frac[j] >= min_fraction)
        rr, zi, s = r[ok], z_I[j, ok], np.nan_to_num(se[j, ok])
        ax.fill_between(rr, zi - s, zi + s, color=c, alpha=STYLE["band_alpha"], lw=0)
        lo, hi = arrays(fit, "r_range")[0]
        fitted = (rr >= lo) & (rr <= hi)
        for sel, face in ((fitted, c), (~fitted, "white")):
            ax.errorbar(rr[sel], zi[sel], yerr=s[sel], fmt="o", ms=STYLE["ms"], color=c,
                        mfc=face, lw=0.8, zorder=3)
        zt = fit["depth"] - 2  # the object's top after the step's move
        ax.plot([0, D], [zt, zt + D], color="0.45", lw=2.5, zorder=2, solid_capstyle="butt")
        label = f"z = {fit['depth']:.0f}"
        alpha, z0, A = (float(v) for v in arrays(fit, "alpha", "z0", "A"))
        ci_lo, ci_hi = arrays(fit, "alpha_ci")[0]
        if np.isfinite(alpha) and np.isfinite(lo):
            rg = np.linspace(lo, hi, 100)
            label += (f": $\\alpha$ = {alpha:.2f}"
                      + (f" [{ci_lo:.2f}, {ci_hi:.2f}]" if np.isfinite(ci_lo) else ""))
            ax.plot(rg, z0 - A * rg**alpha, color=c, lw=STYLE["lw"], zorder=4, label=label)
        else:
            ax.plot([], [], color=c, label=label + ": no poweroid fit")
    ax.axvline(D, color="k", ls="--", lw=0.8, label=f"object's side vertex r = D = {D}")
    ax.plot([], [], color="0.45", lw=2.5, label="object's upper edges")
    ax.plot([], [], "o", color="0.3", mfc="white", ms=STYLE["ms"], label="not fitted")
    ax.invert_yaxis()
    ax.set_xlim(left=0)
    ax.set_xlabel("distance from the object's axis $|r|$ (lattice columns)")
    ax.set_ylabel("interface depth $z_I$ below the initial surface (lattice rows)")
    runs = e["fits"][0]["n_runs"] if e["fits"] else 0
    h0 = f", H0 = {e['H0']}" if e.get("H0") is not None else ""
    ax.set_title(f"D = {D}{h0}, {runs} runs: poweroid $z_I = z_0 - A r^\\alpha$ "
                 f"({100 * level:g} % bootstrap interval), $\\lambda = 1 + 1/\\alpha$")
    ax.legend(loc="lower right", fontsize=7)
    return ax
