"""Claim: F/D^2 collapses as a function of z/D (the paper's Fig. 3)."""

from __future__ import annotations

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


RULE = """
supported if F/D^2 vs z/D collapses within the errors (pooled chi^2 per point <=
{cfg.collapse_chi2:g}) for all sizes, or from some D on with >= 2 sizes left (the D it holds
from is given); not supported if it holds for no such set, neither in D nor in the fitted
effective size D + d0; inconclusive with fewer than 2 sizes
"""


class CollapseClaim(Claim):
    """Supported if the collapse holds for all sizes, or from some D on, in D or D + d0.

    The chi^2 bound is the analysis config's ``collapse_chi2``: the analysis
    finds the size the collapse holds from with it.
    """

    key = "collapse"
    statement = "F/D^2 collapses as a function of z/D"
    paper = "data collapse, as in the experiment (Fig. 3)"
    section, template = "collapse", RULE

    def decide(self, c, res, cfg):
        q, on, eff, fit = num(c["quality"]), c["onset_D"], c["effective"], c["fit"]
        hf = c.get("history_free")
        numbers = {"quality": q, "spread": c["spread"], "onset_D": on, "d0": eff["d0"],
                   "d0_ci": eff["d0_ci"], "quality_effective": eff["quality"],
                   "onset_D_effective": eff["onset_D"], "a": fit["a"], "b": fit["b"],
                   "a_ci": fit["a_ci"], "b_ci": fit["b_ci"],
                   "quality_history_free": hf["quality"] if hf else None}
        meas = (f"chi^2/pt = {fmt(q, 1)} (all D; rms spread {fmt(100 * num(c['spread']), 1)} %); "
                f"holds from D = {on if on is not None else 'none'}; with D + d0, "
                f"d0 = {fmt(num(eff['d0']), 2)}: chi^2/pt = {fmt(num(eff['quality']), 1)}, "
                f"holds from D = {eff['onset_D'] if eff['onset_D'] is not None else 'none'}; "
                f"best (a, b) = ({fmt(num(fit['a']), 2)}, {fmt(num(fit['b']), 2)})")
        if hf:
            meas += (f"; history-free windows (D = {', '.join(map(str, hf['sizes']))}): "
                     f"chi^2/pt = {fmt(num(hf['quality']), 1)}")
        interval = (f"a {fmt_ci(fit['a_ci'], 2)}, b {fmt_ci(fit['b_ci'], 2)}, "
                    f"d0 {fmt_ci(eff['d0_ci'], 2)} (95 %)")
        verdict, detail = Verdict.SUPPORTED, ""
        if q <= cfg.collapse_chi2:
            pass
        elif on is not None:
            detail = f" (from D = {on})"
        elif eff["onset_D"] is not None:
            detail = f" with D + d0 (from D = {eff['onset_D']})"
        else:
            verdict = Verdict.NOT_SUPPORTED
        return Decision(verdict, meas, interval, numbers, detail)
