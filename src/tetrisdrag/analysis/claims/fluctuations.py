"""Claim: the force fluctuations are uncorrelated (the paper's Fig. 4)."""

from __future__ import annotations

from .._format import fmt, num
from .base import Claim, Decision, Verdict


RULE = """
autocorrelation of the standardised residuals F - <F>(z) over lags 1-{cfg.max_lag} (fewer for
short runs) against 95 % white-noise bands; one-sided binomial test of the number of lags
outside (level 0.05); supported if the test passes and lag 1 is inside its band; not supported
if the test fails; inconclusive if it passes with lag 1 outside
"""


class FluctuationsClaim(Claim):
    """Tested on the autocorrelation of the residuals ``F - <F>(z)``."""

    key = "fluctuations"
    statement = "uncorrelated force fluctuations"
    paper = "fluctuations seem entirely uncorrelated (Fig. 4)"
    section, template = "fluctuations", RULE

    def decide(self, fl, res, cfg):
        a1, b1 = num(fl["acf"][0]), num(fl["band"][0])
        if not fl["uncorrelated"]:
            verdict = Verdict.NOT_SUPPORTED
        elif abs(a1) <= b1:
            verdict = Verdict.SUPPORTED
        else:
            verdict = Verdict.INCONCLUSIVE
        rc = fl.get("relative_change_acf") or {}
        meas = (f"residual ACF lag 1 = {fmt(a1)} (band +-{fmt(b1, 4)}), "
                f"{fl['lags_outside']}/{len(fl['lags'])} lags outside, p = "
                f"{fmt(num(fl['p_value']), 2)}")
        if rc.get("acf"):
            meas += f"; ACF of dF/F at lag 1 = {fmt(num(rc['acf'][0]))}"
        numbers = {"acf_lag1": a1, "band_lag1": b1, "lags": len(fl["lags"]),
                   "lags_outside": fl["lags_outside"], "p_value": fl["p_value"],
                   "relative_change_acf_lag1": rc["acf"][0] if rc.get("acf") else None}
        return Decision(verdict, meas, f"band +-{fmt(b1, 4)} (95 %, lag 1)", numbers)
