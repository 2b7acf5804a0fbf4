"""The collapse section: ``F/D^2`` against ``z/D``, in D and in an effective size."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..collapse import Collapse, EffectiveSizeCollapse, collapse_quality
from ..section import Section, optional
from ..study import Intervals, Study, paper_figure
from ..windows import trim_curve


def _spread(col) -> float:
    """RMS over pairs and common points of the relative difference of the rescaled curves."""
    rel = []
    for i, D1 in enumerate(col.sizes):
        for D2 in col.sizes[i + 1:]:
            x1, y1, x2, y2 = col.x[D1], col.y[D1], col.x[D2], col.y[D2]
            if len(x1) < 2 or len(x2) < 2:
                continue
            lo, hi = max(x1[0], x2[0]), min(x1[-1], x2[-1])
            x = x2[(x2 >= lo) & (x2 <= hi)]
            if len(x) == 0:
                continue
            f1, f2 = np.interp(x, x1, y1), np.interp(x, x2, y2)
            rel.append((f1 - f2) / (0.5 * (f1 + f2)))
    return float(np.sqrt(np.mean(np.concatenate(rel) ** 2))) if rel else np.nan


def rescaled_curves(col) -> dict:
    """``{str(D): {x, y, se}}``: the rescaled curves a collapse compared."""
    return {str(D): {"x": col.x[D], "y": col.y[D], "se": col.se[D]} for D in col.sizes}


def _pairs(pq) -> dict:
    return {f"{p[0]}-{p[1]}": q for p, q in pq.items()}


def _history_free(ctx):
    """The same collapse inside the history-free windows, where there are two or more."""
    free = [D for D in ctx.sizes if ctx.checked[D] and ctx.trusted[D] is not None]
    if len(free) < 2:
        return None
    q, pairs = collapse_quality({D: trim_curve(ctx.curves[D], ctx.trusted[D]) for D in free},
                                2.0, 1.0, 0.0)
    return {"sizes": free, "quality": q, "pair_quality": _pairs(pairs)}


@dataclass(frozen=True, kw_only=True)
class CollapseSection(Section):
    """``F/D^a`` against ``z/D^b`` across the primary sizes.

    Attributes
    ----------
    window : str
        The depths compared, in words.
    a, b : float
        The exponents of the collapse tested (2 and 1).
    quality : float
        Its chi^2 per point; ``pair_quality`` the same per pair ``"D1-D2"``.
    pair_quality : dict
    spread : float
        RMS relative difference of the rescaled curves over common points.
    curves : dict
        ``{str(D): {x, y, se}}``: the rescaled curves.
    onset_D : int or None
        The least size from which the collapse holds; ``onset_quality`` the
        quality from each size.
    onset_quality : dict
    fit : dict
        The fitted exponents: ``a, b, a_ci, b_ci, quality, lambda_ratio, n_boot``.
    effective : dict
        The collapse in ``D + d0``: ``d0, d0_ci, quality, onset_D, curves,
        onset_quality``.
    history_free : dict, optional
        The same inside the history-free windows (``sizes, quality,
        pair_quality``), where two or more sizes have one.
    """

    window: str
    a: float
    b: float
    quality: float
    pair_quality: dict
    spread: float
    curves: dict
    onset_D: int | None
    onset_quality: dict
    fit: dict
    effective: dict
    history_free: dict | None = optional()


def collapse(ctx) -> CollapseSection | None:
    """Quality of the collapse and its rescaled curves, the fitted exponents, the
    effective size ``D + d0``."""
    cfg = ctx.cfg
    if len(ctx.sizes) < 2 or not all(len(g) >= 2 for g in ctx.groups.values()):
        ctx.notes.append("collapse: needs two sizes with two or more runs each")
        return None
    kw = dict(bin_width=cfg.bin_width, z_min_D=cfg.z_min_D, floor_D=cfg.floor_D,
              n_boot=cfg.n_boot_exponents, seed=cfg.seed)
    col = Collapse(**kw).compute(ctx.primary)
    onset, qualities = col.onset(cfg.collapse_chi2)
    fit = col.fit_exponents()
    eff = EffectiveSizeCollapse(**kw).compute(ctx.primary)
    eff_onset, eff_q = eff.onset(cfg.collapse_chi2)
    return CollapseSection(
        window=f"z >= {cfg.z_min_D:g} D and z <= h_s - {2 + cfg.floor_D:g} D",
        a=2.0, b=1.0, quality=col.quality, pair_quality=_pairs(col.pair_quality),
        spread=_spread(col), curves=rescaled_curves(col),
        onset_D=onset, onset_quality={str(k): v for k, v in qualities.items()},
        fit={"a": fit.a, "b": fit.b, "a_ci": list(fit.a_ci), "b_ci": list(fit.b_ci),
             "quality": fit.quality, "lambda_ratio": fit.a / fit.b,
             "n_boot": cfg.n_boot_exponents},
        effective={"d0": eff.d0, "d0_ci": list(eff.d0_ci), "quality": eff.quality,
                   "onset_D": eff_onset, "curves": rescaled_curves(eff),
                   "onset_quality": {str(k): v for k, v in eff_q.items()}},
        history_free=_history_free(ctx))


COLLAPSE = Study(
    "collapse", "collapse", collapse, result=CollapseSection,
    figures=(paper_figure(
        "fig3_collapse_effective", "collapse in the effective size D + d0 (dashed: slope 2)",
        "effective_collapse_figure", ("bands: +-1 standard error of the mean over runs",
                                      Intervals("d0's interval (title)", method="percentile"))),))
