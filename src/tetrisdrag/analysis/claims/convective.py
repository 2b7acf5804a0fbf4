"""Claim: a convective zone near the track, not penetrating far (the paper's Fig. 6)."""

from __future__ import annotations

from dataclasses import dataclass

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class ConvectiveThresholds:
    """``ratio``: how many times more the tracers near the track must move than far."""

    ratio: float = 2.0


def _size_text(D, e, verdict):
    z = e["zones"]
    return (f"D={D} ({verdict.value}): |d| near/far = {fmt(num(e['ratio_near_far']), 2)} "
            f"({fmt(num(z['near']['mean_abs']), 2)} vs {fmt(num(z['far']['mean_abs']), 2)}); "
            f"mean dy near {fmt(num(z['near']['mean_dy']), 2)}, flank "
            f"{fmt(num(z['flank']['mean_dy']), 2)}; zone half-width "
            f"{fmt(num(e.get('zone_half_width_D')), 1)} D vs wedge "
            f"{fmt(num(e.get('wedge_half_width_D')), 1)} D")


RULE = """
final displacement of tracers vs initial distance |x0| from the axis, in zones that scale with
the lifted wedge's half-width w = D + z/3 at the tracers' mean depth: near |x0| < max(2D, w/3),
flanks up to max(6D, w), far beyond max(6D, 2w); supported if mean |d| near exceeds that far by
more than {t.ratio:g}x (lower bound of the 95 % bootstrap interval over runs) and the mean dy
near the axis is > 0 while that at the flanks is < 0, both intervals excluding 0, and the zone
stays inside the lifted wedge (the |x0| where mean |d| halves is below the wedge half-width D +
z/3 at the tracers' mean depth); not supported if the ratio's upper bound is below {t.ratio:g};
inconclusive otherwise; with several sizes, the verdict is theirs if they agree, else
inconclusive
"""


def _size(t, e):
    rci = [num(v) for v in e["ratio_ci"]]
    near_ci = [num(v) for v in e["mean_dy_ci"]["near"]]
    flank_ci = [num(v) for v in e["mean_dy_ci"]["flank"]]
    pattern = near_ci[0] > 0 and flank_ci[1] < 0
    confined = num(e.get("zone_half_width_D")) < num(e.get("wedge_half_width_D"))
    if rci[0] > t.ratio and pattern and confined:
        return Verdict.SUPPORTED, near_ci, flank_ci
    if rci[1] < t.ratio:
        return Verdict.NOT_SUPPORTED, near_ci, flank_ci
    return Verdict.INCONCLUSIVE, near_ci, flank_ci


def decide(t, tr, res, cfg):
    per = {D: e for D, e in tr.items() if D != "definition"}
    if not per:
        return Decision(Verdict.INCONCLUSIVE)
    verdicts, meas, ints, numbers = [], [], [], {}
    for D, e in sorted(per.items(), key=lambda t: int(t[0])):
        v, near_ci, flank_ci = _size(t, e)
        verdicts.append(v)
        meas.append(_size_text(D, e, v))
        ints.append(f"D={D}: ratio {fmt_ci(e['ratio_ci'], 2)}, dy near "
                    f"{fmt_ci(near_ci, 2)}, flank {fmt_ci(flank_ci, 2)}")
        numbers[D] = {"verdict": v.value, "ratio": e["ratio_near_far"],
                      "ratio_ci": e["ratio_ci"], "dy_near_ci": near_ci,
                      "dy_flank_ci": flank_ci,
                      "zone_half_width_D": e.get("zone_half_width_D"),
                      "wedge_half_width_D": e.get("wedge_half_width_D")}
    verdict = verdicts[0] if len(set(verdicts)) == 1 else Verdict.INCONCLUSIVE
    return Decision(verdict, "; ".join(meas), "; ".join(ints) + " (95 %)",
                    {"sizes": numbers})


#: Tested per size on the tracers' displacement by zone (near against far, up near
#: the axis and down at the flanks, inside the wedge); the sizes must agree.
CONVECTIVE = Claim("convective", statement="convective zone near the track",
                   paper="convective zone, not penetrating far from the track (Fig. 6)",
                   template=RULE, decide=decide, thresholds=ConvectiveThresholds())
