"""The interface figure: ``z_I(r)`` with poweroid fits."""

from __future__ import annotations

import logging

import matplotlib as mpl
import numpy as np

from ..analysis import InterfaceProfile, PoweroidFit
from .style import STYLE, as_runs, new_axes, one_size, styled

log = logging.getLogger(__name__)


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


@styled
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
    D, group = one_size(runs, D, ("interface_y",),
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
    ax = new_axes(ax, figsize=(5.4, 3.8))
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
