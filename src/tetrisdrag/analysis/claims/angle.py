"""The drive's angle (the paper's proposed extension): a comparison, with a symmetry check."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..cluster import MIN_FRACTION
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class AngleThresholds:
    """``mirror_tolerance``: how far mirrored drives' forces may differ and still agree;
    ``width_tolerance``: how far the force per row may change with the lattice's width
    before a drive counts as pushing rows around the periodic boundary."""

    mirror_tolerance: float = 0.05
    width_tolerance: float = 0.1


RULE = """
one size and fill height driven along a:b (angle atan2(b, a) above the horizontal): <F>(z), the
exponent lambda over the window, the force per row of vertical progress (sum F / sum dy)
relative to straight up, the depth z/D of the last step that lifts anything (where the object
comes out into the open), and the lifted cluster's reach ahead of and behind the object (columns
lifted in >= {pct:g} % of the steps, at z/D = {mid}), with 95 % bootstrap intervals over runs; a
comparison, with a symmetry
check: mirrored drives a:b and -a:b agree if the intervals of their force ratio at z/D = {at}
all reach into 1 +- {t.mirror_tolerance:g} (at the depths where both lift something); where runs at a second width W' exist, a drive whose
force per row at W over that at W' has its interval above 1 + {t.width_tolerance:g} scales with the
width: it pushes rows around the periodic boundary (a finite-size artefact, not drag)
"""


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.study_at_D), "pct": 100 * MIN_FRACTION,
            "mid": f"{cfg.study_at_D[len(cfg.study_at_D) // 2]:g}"}


def decide(t, a, res, cfg):
    tol = t.mirror_tolerance
    out = a.get("breakout") or [None] * len(a["drives"])
    parts = [f"{d} ({fmt(num(ang), 0)} deg): lambda {fmt(num(lam), 2)} {fmt_ci(ci, 2)}, "
             f"F per row {fmt(num(rel), 2)} x straight up"
             + (f", out in the open from z/D = {fmt(num(b), 1)}" if b is not None else "")
             for d, ang, lam, ci, rel, b in zip(a["drives"], a["angle"], a["exponent"],
                                                np.array(a["exponent_ci"], dtype=object).T,
                                                a["relative_per_row"], out)]
    cl = a.get("cluster")
    if cl:
        j = len(a["at_D"]) // 2
        reach = {d: (cl["lead_extent"][i][j], cl["trail_extent"][i][j])
                 for i, d in enumerate(cl["drives"])}
        parts = [p + (f", cluster reaches {fmt(num(reach[d][0]), 1)} D ahead and "
                      f"{fmt(num(reach[d][1]), 1)} D behind" if d in reach else "")
                 for p, d in zip(parts, a["drives"])]
    agree = []
    force = {d: np.array([np.nan if v is None else v for v in f], float)
             for d, f in zip(a["drives"], a["force"])}
    for d, m in a["mirror"].items():
        lo, hi = (np.array([np.nan if v is None else v for v in side], float)
                  for side in m["force_ratio_ci"])
        # only where both drives lift something: out in the open a ratio says nothing
        ok = np.isfinite(lo) & np.isfinite(hi) & (force[d] > 0) & (force[m["mirror"]] > 0)
        agree.append(bool(np.all((lo[ok] <= 1 + tol) & (hi[ok] >= 1 - tol))))
    detail = ("" if not agree else ": mirrored drives agree" if all(agree)
              else ": mirrored drives differ (a symmetry is broken)")
    wide = a.get("width")
    if wide:
        lo = np.array([np.nan if v is None else v for v in wide["ratio_ci"][0]], float)
        spans = [d for d, x in zip(wide["drives"], lo) if x > 1 + t.width_tolerance]
        parts.append(f"width check, F per row at W = {wide['W']} over W = {wide['other_W']}: "
                     + ", ".join(f"{d} {fmt(num(r), 2)} {fmt_ci(ci, 2)}" for d, r, ci in
                                 zip(wide["drives"], wide["ratio"],
                                     np.array(wide["ratio_ci"], dtype=object).T)))
        if spans:
            detail += (f"; {', '.join(spans)} scale with the width (rows pushed around the "
                       f"periodic boundary)")
    numbers = {k: a.get(k) for k in ("drives", "angle", "exponent", "exponent_ci", "per_row",
                                     "per_row_ci", "relative_per_row", "path_slope", "mirror",
                                     "breakout", "breakout_ci", "D", "H0")}
    numbers["mirror_agree"] = agree
    numbers["width"] = wide
    if cl:
        numbers["cluster"] = {k: cl[k] for k in ("drives", "lead_extent", "lead_extent_ci",
                                                 "trail_extent", "trail_extent_ci",
                                                 "lead_slope", "trail_slope")}
        numbers["cluster"]["at_z_D"] = a["at_D"]
    return Decision(Verdict.COMPARISON, f"D={a['D']}, H0={a['H0']}: " + "; ".join(parts),
                    "95 % bootstrap over runs", numbers, detail)


#: Drives at several angles compared (see the rule).
ANGLE = Claim("angle", statement="motion at an angle above the horizontal",
              paper="motion at any angle, but only above the horizontal (future work)",
              template=RULE, decide=decide, thresholds=AngleThresholds(), values=values,
              missing=Decision(Verdict.COMPARISON, detail=": n/a (no runs at several angles)"))
