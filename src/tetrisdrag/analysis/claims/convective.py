"""Claim: a convective zone near the track, not penetrating far (the paper's Fig. 6)."""

from __future__ import annotations

from dataclasses import dataclass

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class ConvectiveThresholds:
    """``min_inside``: fewest tracers inside the lifted cluster's reach for a verdict."""

    min_inside: int = 50


RULE = """
circulation measured from each tracer's whole path (the object passed under it): the signed area
the path encloses with its chord, folded so that a roll up near the axis and down on the flank
is positive, averaged over the tracers starting inside the lifted cluster's measured half-width
R (the mean of its reach ahead and behind, columns lifted in half the steps or more, at the
tracers' mean depth), and the fraction of paths that rise and fall back by 2 rows or more,
inside R against beyond 2R; the zone's width (the |x0| where the mean final |displacement|
halves) per band of initial depth, against R measured at that depth; {level_pct:g} %
percentile bootstrap over runs; supported if >= {t.min_inside} tracers start inside R, the
folded area's and the turning-back excess's intervals lie above 0 (circulation, not only
displacement) and no band's zone width is above the reach (its interval's lower end above the
reach's upper end); not supported if the area's or the excess's interval lies below 0 or at 0
(no circulation), or the zone is wider than the reach in a band; inconclusive otherwise, or
without a measured reach; with several sizes, the verdict is theirs if they agree, else
inconclusive
"""


def values(cfg):
    return {"level_pct": 100 * cfg.level}


def _lo(ci):
    return num(ci[0]) if ci else float("nan")


def _hi(ci):
    return num(ci[1]) if ci else float("nan")


def _size(t, e):
    c = e.get("circulation")
    if not c or not e.get("reach_measured") or c["n_inside"] < t.min_inside:
        return Verdict.INCONCLUSIVE
    wider = [b for b in e.get("by_depth", []) if b["reach_ci"] is not None
             and _lo(b["half_width_ci"]) > _hi(b["reach_ci"])]
    rolls = _lo(c["area_inside_ci"]) > 0 and _lo(c["turned_excess_ci"]) > 0
    none = _hi(c["area_inside_ci"]) <= 0 or _hi(c["turned_excess_ci"]) <= 0
    if rolls and not wider:
        return Verdict.SUPPORTED
    if none or wider:
        return Verdict.NOT_SUPPORTED
    return Verdict.INCONCLUSIVE


def _size_text(D, e, verdict):
    c = e.get("circulation") or {}
    bands = "; ".join(f"z/D {fmt(num(b['z_D']), 0)}: zone {fmt(num(b['half_width_D']), 1)} "
                      f"{fmt_ci(b['half_width_ci'], 1)} D vs reach {fmt(num(b['reach_D']), 1)} "
                      f"{fmt_ci(b['reach_ci'], 1)} D" for b in e.get("by_depth", []))
    return (f"D={D} ({verdict.value}): folded enclosed area inside the reach "
            f"{fmt(num(c.get('area_inside')), 2)} {fmt_ci(c.get('area_inside_ci'), 2)} D^2 "
            f"({c.get('n_inside', 0)} tracers), paths turning back "
            f"{fmt(100 * num(c.get('turned_inside')), 0)} % inside vs "
            f"{fmt(100 * num(c.get('turned_far')), 0)} % beyond 2R (excess "
            f"{fmt_ci([100 * _lo(c.get('turned_excess_ci')), 100 * _hi(c.get('turned_excess_ci'))], 0)}"
            f" points); reach R {fmt(num(e.get('wedge_half_width_D')), 1)} "
            f"{fmt_ci(e.get('reach_ci'), 1)} D"
            + ("" if e.get("reach_measured") else " (formula D + z/3: no interface recorded)")
            + (f"; {bands}" if bands else "")
            + f"; |d| near/far {fmt(num(e['ratio_near_far']), 2)}")


def decide(t, tr, res, cfg):
    per = tr.sizes
    if not per:
        return Decision(Verdict.INCONCLUSIVE)
    verdicts, meas, numbers = [], [], {}
    for D, e in sorted(per.items(), key=lambda kv: int(kv[0])):
        v = _size(t, e)
        verdicts.append(v)
        meas.append(_size_text(D, e, v))
        numbers[D] = {"verdict": v.value, "circulation": e.get("circulation"),
                      "by_depth": e.get("by_depth"), "reach_D": e.get("wedge_half_width_D"),
                      "reach_ci": e.get("reach_ci"), "reach_measured": e.get("reach_measured"),
                      "ratio": e["ratio_near_far"], "ratio_ci": e["ratio_ci"],
                      "dy_near_ci": e["mean_dy_ci"]["near"],
                      "dy_flank_ci": e["mean_dy_ci"]["flank"],
                      "zone_half_width_D": e.get("zone_half_width_D")}
    verdict = verdicts[0] if len(set(verdicts)) == 1 else Verdict.INCONCLUSIVE
    return Decision(verdict, "; ".join(meas),
                    f"{100 * cfg.level:g} % percentile bootstrap over runs", {"sizes": numbers})


#: Tested per size on circulation measured from the tracers' paths and on the zone's width
#: against the lifted cluster's measured reach; the sizes must agree.
CONVECTIVE = Claim("convective", statement="convective zone near the track",
                   paper="convective zone, not penetrating far from the track (Fig. 6)",
                   template=RULE, decide=decide, thresholds=ConvectiveThresholds(),
                   values=values)
