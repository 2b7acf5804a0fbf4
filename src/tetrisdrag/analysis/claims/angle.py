"""The drive's angle (the paper's proposed extension): a comparison within the model's reach."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..cluster import MIN_FRACTION
from ..drives import pushes_sideways
from ..geometry import parse_drive
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class AngleThresholds:
    """``width_tolerance``: how far the force per row may change with the lattice's width
    before a drive counts as pushing rows around the periodic boundary."""

    width_tolerance: float = 0.1


RULE = """
one size and fill height driven along a:b (angle atan2(b, a) above the horizontal): the work
against gravity per row of vertical progress (sum F_k dy_k / sum dy_k: the lifted mass times its
rise) beside the force per row (sum F / sum dy), both relative to straight up, the exponent
lambda of the force per row fitted only before the breakout (from the deeper of the surface
layer and the upper end of the breakout's interval; the breakout is the depth z/D of the last
step that lifts anything), and the lifted cluster's reach ahead of and behind the object
(columns lifted in >= {pct:g} % of the steps, at z/D = {mid}), with {level_pct:g} %
{cfg.interval} bootstrap intervals over runs; a comparison; drives whose steps include (2g, 0)
push rows through the settled bed around the periodic width, where the model (stress relieved
at the open surface) does not apply: they are flagged and left out of the conclusions; where
runs at a second width W' exist, a drive whose force per row at W over that at W' has its
interval above 1 + {t.width_tolerance:g} scales with the width (rows pushed around the periodic
boundary)
"""


def values(cfg):
    return {"pct": 100 * MIN_FRACTION, "level_pct": 100 * cfg.level,
            "mid": f"{cfg.study_at_D[len(cfg.study_at_D) // 2]:g}"}


def _cols(a, key):
    v = getattr(a, key)
    return np.array(v, dtype=object).T if v is not None else [None] * len(a.drives)


def _parts(a, flagged, up):
    out = []
    for i, d in enumerate(a.drives):
        work, wci = num((a.work or [None] * (i + 1))[i]), _cols(a, "work_ci")[i]
        rel = work / up if up and np.isfinite(work) else np.nan
        b = (a.breakout or [None] * (i + 1))[i]
        text = (f"{d} ({fmt(num(a.angle[i]), 0)} deg"
                + (", outside the model: pushes (2g, 0)" if flagged[i] else "") + "): "
                f"work per row {fmt(work, 1)} {fmt_ci(wci, 1)} = {fmt(rel, 2)} x straight up, "
                f"F per row {fmt(num(a.relative_per_row[i]), 2)} x straight up, lambda "
                f"{fmt(num(a.exponent[i]), 2)} {fmt_ci(_cols(a, 'exponent_ci')[i], 2)}"
                + (f" (fitted from z/D = {fmt(num(a.fit_from[i]) / a.D, 1)})"
                   if a.fit_from else "")
                + (f", out in the open from z/D = {fmt(num(b), 1)}" if b is not None else ""))
        out.append(text)
    return out


def _cluster(a, parts):
    cl = a.cluster
    if not cl:
        return parts
    j = len(a.at_D) // 2
    reach = {d: (cl["lead_extent"][i][j], cl["trail_extent"][i][j])
             for i, d in enumerate(cl["drives"])}
    return [p + (f", cluster reaches {fmt(num(reach[d][0]), 1)} D ahead and "
                 f"{fmt(num(reach[d][1]), 1)} D behind" if d in reach else "")
            for p, d in zip(parts, a.drives)]


def _width(t, a, parts):
    wide = a.width
    if not wide:
        return []
    lo = np.array([np.nan if v is None else v for v in wide["ratio_ci"][0]], float)
    parts.append(f"width check, F per row at W = {wide['W']} over W = {wide['other_W']}: "
                 + ", ".join(f"{d} {fmt(num(r), 2)} {fmt_ci(ci, 2)}" for d, r, ci in
                             zip(wide["drives"], wide["ratio"],
                                 np.array(wide["ratio_ci"], dtype=object).T)))
    return [d for d, x in zip(wide["drives"], lo) if x > 1 + t.width_tolerance]


def decide(t, a, res, cfg):
    flagged = a.sideways or [pushes_sideways(*parse_drive(d)) for d in a.drives]
    ups = [i for i, d in enumerate(a.drives) if parse_drive(d)[0] == 0]
    up = num(a.work[ups[0]]) if ups and a.work else None
    parts = _cluster(a, _parts(a, flagged, up))
    spans = _width(t, a, parts)
    inside = [d for d, f in zip(a.drives, flagged) if not f]
    outside = [d for d, f in zip(a.drives, flagged) if f]
    detail = ""
    if outside:
        detail = f": {', '.join(outside)} outside the model's applicability (sideways pushes)"
    wide = [d for d in spans if d in inside]
    if wide:
        detail += f"; {', '.join(wide)} scale with the width"
    if inside and up:
        work = {d: num(a.work[a.drives.index(d)]) / up for d in inside}
        detail += (("; " if detail else ": ") + "work per row within the model "
                   + ", ".join(f"{d} {fmt(w, 2)}x" for d, w in work.items()))
    numbers = {k: getattr(a, k) for k in ("drives", "angle", "exponent", "exponent_ci", "per_row",
                                     "per_row_ci", "relative_per_row", "work", "work_ci",
                                     "path_slope", "breakout", "breakout_ci", "fit_from", "D",
                                     "H0")}
    numbers.update(outside_model=outside, within_model=inside, width=a.width,
                   width_scaling=spans)
    cl = a.cluster
    if cl:
        numbers["cluster"] = {k: cl[k] for k in ("drives", "lead_extent", "lead_extent_ci",
                                                 "trail_extent", "trail_extent_ci",
                                                 "lead_slope", "trail_slope")}
        numbers["cluster"]["at_z_D"] = a.at_D
    return Decision(Verdict.COMPARISON, f"D={a.D}, H0={a.H0}: " + "; ".join(parts),
                    f"{100 * cfg.level:g} % {cfg.interval} bootstrap over runs", numbers,
                    detail)


#: Drives at several angles compared (see the rule).
ANGLE = Claim("angle", statement="motion at an angle above the horizontal",
              paper="motion at any angle, but only above the horizontal (future work)",
              template=RULE, decide=decide, thresholds=AngleThresholds(), values=values,
              missing=Decision(Verdict.COMPARISON, detail=": n/a (no runs at several angles)"))
