"""Claim: the wake jams and slips when the jam resolves (the paper's Fig. 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..stats import normal_quantile
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class StickSlipThresholds:
    """``min_slips``: fewest tested slips for a verdict; ``level`` of the binomial test."""

    min_slips: int = 20
    level: float = 0.05


def wilson(k, n, level=0.95):
    """The Wilson score interval of ``k`` successes in ``n`` at ``level``."""
    z = normal_quantile(level)
    if not n:
        return np.nan, np.nan
    p = min(max(k / n, 0.0), 1.0)
    den = 1 + z**2 / n
    c = (p + z**2 / (2 * n)) / den
    h = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / den
    return c - h, c + h


RULE = """
slips: drops F_k - F_(k+1) above the {quantile_pct:g} % quantile of |dF| / local mean; a slip k
coincides with a wake-void collapse if the void (measured after each relaxation) shrinks in step
k or k+1; supported if >= {t.min_slips} slips and the fraction coinciding exceeds the base rate
of that two-step window over all steps (one-sided binomial test, p < {t.level:g}); not supported
if >= {t.min_slips} slips and p >= {t.level:g}; inconclusive otherwise
"""


def values(cfg):
    return {"quantile_pct": 100 * cfg.slip_quantile}


def decide(t, st, res, cfg):
    n, p = st["n_events_tested"], num(st["p_value"])
    if n < t.min_slips:
        verdict = Verdict.INCONCLUSIVE
    else:
        verdict = Verdict.SUPPORTED if p < t.level else Verdict.NOT_SUPPORTED
    frac, base = num(st["fraction_coincide"]), num(st["base_rate_void_collapse"])
    meas = (f"{st['n_events']} slips in {st['n_runs']} runs ({n} away from the ends); "
            f"{st['coincide_void_collapse']} ({fmt(100 * frac, 1)} %) with a wake-void "
            f"collapse vs base rate {fmt(100 * base, 1)} %, p = {fmt(p, 2)}")
    rel = st.get("relative_size")
    if rel:
        meas += (f"; drop / local mean: median {fmt(num(rel['median']))}, "
                 f"max {fmt(num(rel['max']))}")
    lo, hi = wilson(st["coincide_void_collapse"], n, cfg.level)
    numbers = {"n_events": st["n_events"], "n_events_tested": n,
               "coincide": st["coincide_void_collapse"], "fraction": frac,
               "fraction_ci": [lo, hi], "base_rate": base, "p_value": p,
               "quantile": st["quantile"]}
    return Decision(verdict, meas, f"fraction {fmt_ci([lo, hi])} (95 % Wilson)", numbers)


#: Tested on whether slips coincide with wake-void collapses more than chance.
STICKSLIP = Claim("stickslip", statement="stick-slip in the wake",
                  paper="jams in the wake, slips when they resolve (Fig. 5)", template=RULE,
                  decide=decide, thresholds=StickSlipThresholds(), values=values)
