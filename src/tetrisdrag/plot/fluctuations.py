"""The fluctuation figures: dF/F (the paper's Fig. 4), residual autocorrelation, Fig. 5."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
from matplotlib import ticker

from ..analysis import by_size, relative_changes
from ..analysis.config import AnalysisConfig
from ..analysis.stickslip import WakeSlips
from ..analysis.windows import default_window
from ..analysis.runs import FLOOR_D, Z_MIN_D
from .style import (STYLE, arrays, as_runs, needs, new_axes, per_size, run_label, size_colors,
                    styled, with_extras)


@styled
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
    ax = new_axes(ax)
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
            label=f"one run: {run_label(run)}")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("depth $z$ of the object's top below the initial surface (lattice rows)")
    ax.set_ylabel(r"relative force change $\Delta F/F = (F_{k+1}-F_k)/F_k$")
    ax.legend(loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2, borderaxespad=0.2)
    return ax


# -- residual autocorrelation -------------------------------------------------------

@styled
def residual_acf_plot(res, ax=None, *, min_pairs: int = 100, colors=None):
    """The autocorrelation of the standardised force residuals the analysis measured,
    with the white-noise band at the analysis's level.

    Pooled over all sizes (black), in each size's trusted depth window; each
    size alone in thin coloured lines, at the lags with at least
    ``min_pairs`` pairs (their own bands are wider).

    Parameters
    ----------
    res : AnalysisResults
        Its ``fluctuations`` section.
    """
    fl = needs(res.fluctuations, "residual autocorrelation (it needs two or more runs of a "
                                 "size in a trusted window)")
    lags, acf, bnd = (np.asarray(v, dtype=float) for v in (fl.lags, fl.acf, fl.band))
    ax = new_axes(ax)
    level = AnalysisConfig.from_dict(res.config).level
    ax.fill_between(lags, -bnd, bnd, color="0.85", lw=0, step="mid",
                    label=f"{100 * level:g} % white-noise band (pooled)")
    ax.axhline(0, color="k", lw=0.6)
    sizes = per_size(fl.per_size)
    if len(sizes) > 1:
        colors = colors or size_colors(sizes)
        for D, e in sizes.items():
            a, n = arrays(e, "acf", "n_pairs")
            enough = n >= min_pairs
            ax.plot(lags[enough], a[enough], color=colors[D], lw=0.9, alpha=0.9,
                    label=f"D = {D}")
    ax.plot(lags, acf, "o-", color="k", ms=STYLE["ms"] + 0.5, lw=1.2,
            label=f"pooled: lag 1 = {acf[0]:+.3f}", zorder=4)
    ax.set_xlabel("lag $\\ell$ (steps of 2 rows)")
    ax.set_ylabel("autocorrelation of the force residuals")
    ax.set_xlim(0.5, lags[-1] + 0.5)
    ax.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    ax.set_title(f"residuals $(F - \\langle F\\rangle(z))/s(z)$: "
                 f"{'uncorrelated' if fl.uncorrelated else 'correlated'} "
                 f"(binomial p = {fl.p_value:.2g})")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3)
    return ax


# -- Fig. 5 ----------------------------------------------------------------------

def slip_windows(runs, z_min_D: float = Z_MIN_D, floor_D: float = FLOOR_D) -> dict:
    """Each size's default depth window (:func:`~tetrisdrag.analysis.windows.default_window`),
    for slips of runs analysed without a history check."""
    return {D: default_window(g, D, z_min_D, floor_D) for D, g in by_size(runs).items()}


@styled
def stick_slip_plot(runs, ax=None, *, windows=None, span: int = 10, quantile: float = 0.9,
                    window: int = 9, by: str = "size"):
    """Force and wake void around the largest slip event (Fig. 5).

    The events are those of the stick-slip claim:
    :class:`~tetrisdrag.analysis.stickslip.WakeSlips` of the runs that record
    ``wake_void``, each cut to its size's depth window. The largest (by
    ``size`` in dimers, or by ``relative_size``) is shown with ``span``
    steps either side. The void drawn at step ``k`` is the one the
    relaxation of step ``k - 1`` left under the object (``wake_void`` is
    recorded after each step), i.e. the void present when step ``k`` lifts
    ``F_k``; a slip ``F_k -> F_{k+1}`` and a collapse of the void between
    those lifts line up at ``k -> k+1``.

    Parameters
    ----------
    windows : dict, optional
        ``{D: (z_lo, z_hi)}``, the analysis's windows
        (``AnalysisResults.ensemble["window"]``); default :func:`slip_windows`.

    Returns
    -------
    Axes
        The force axes; ``ax.void_ax`` is the void axes, ``ax.slips`` the
        :class:`~tetrisdrag.analysis.stickslip.WakeSlips`, ``ax.event`` the
        index of the one shown, ``ax.coincidence`` its
        :meth:`~tetrisdrag.analysis.stickslip.WakeSlips.coincidence`.
    """
    if by not in ("size", "relative_size"):
        raise ValueError(f"by must be 'size' or 'relative_size', got {by!r}")
    runs = with_extras(as_runs(runs), "wake_void")
    if not runs:
        raise KeyError("stick_slip_plot needs runs with the extra 'wake_void' (record it "
                       "with RunSpec(wake=True) / tetrisdrag run --wake)")
    ws = WakeSlips(quantile, window).compute(runs, windows or slip_windows(runs))
    if ws.events is None or len(ws.events.k) == 0:
        raise ValueError("no slip events in the runs' depth windows")
    ev, c = ws.events, ws.coincidence()
    i = int(np.argmax(getattr(ev, by)))
    j = int(ev.run[i])
    run, k = ws.runs[j], int(np.flatnonzero(ws.keeps[j])[ev.k[i]])
    F = run.F.astype(float)
    void = np.asarray(run.extras["wake_void"], float)
    before = np.concatenate([[np.nan], void[:-1]])  # void present at the lift of step k

    steps = np.arange(max(0, k - span), min(len(F), k + span + 2))
    ax = new_axes(ax, figsize=(5.6, 4.0))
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
    ax.set_title(f"{run_label(run)}: largest of {len(ev.k)} slips (drop > "
                 f"{ev.threshold:.2f} x local mean)\n{drop}\nvoid collapse in step k or k+1 "
                 f"at {100 * c['fraction']:.0f}% of the slips, {100 * c['base_rate']:.0f}% of "
                 f"all steps")
    ax.legend(handles=[lF, lV], loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    ax.void_ax, ax.slips, ax.event, ax.coincidence = ax2, ws, i, c
    return ax
