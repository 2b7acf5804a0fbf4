"""Claim: the wake jams and slips when the jam resolves (the paper's Fig. 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..stats import normal_quantile
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class StickSlipThresholds:
    """``min_slips`` and ``min_runs``: fewest tested slips, and runs with slips, for a
    verdict; ``level``: the p-value below which the run-level test rejects chance."""

    min_slips: int = 20
    level: float = 0.05
    min_runs: int = 5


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
k or k+1; the test takes runs as the unit: p is the fraction of {cfg.n_surrogates} surrogates,
each run's collapse windows shifted circularly by its own random offset (every run keeps its
events and their spacing), whose coincidence fraction reaches the observed one, and the effect is
the coincidence fraction minus the base rate of that two-step window over all steps, with its
{level_pct:g} % {cfg.interval} bootstrap interval over runs; supported if >= {t.min_slips}
slips in >= {t.min_runs} runs, p < {t.level:g} and the effect's interval lies above 0; not
supported with as many slips if p >= {t.level:g} and the interval reaches 0; inconclusive
otherwise (fewer slips or runs, or the two disagree)
"""


def values(cfg):
    return {"quantile_pct": 100 * cfg.slip_quantile, "level_pct": 100 * cfg.level}


def _verdict(t, n, runs, p, lo):
    if n < t.min_slips or runs < t.min_runs or not np.isfinite(p):
        return Verdict.INCONCLUSIVE
    if p < t.level and lo > 0:
        return Verdict.SUPPORTED
    if p >= t.level and not lo > 0:
        return Verdict.NOT_SUPPORTED
    return Verdict.INCONCLUSIVE


def _sizes_text(st):
    per = st.per_size or {}
    parts = [f"D={D}: mean drop {fmt(num(e['mean_size']), 1)} {fmt_ci(e['mean_size_ci'], 1)} "
             f"dimers, {fmt(num(e['mean_relative']), 2)} {fmt_ci(e['mean_relative_ci'], 2)} of "
             f"the local mean, {fmt(num(100 * e['rate']), 1)} slips per 100 steps"
             for D, e in sorted(per.items(), key=lambda kv: int(kv[0])) if e["n_events"]]
    if st.size_exponent is not None:
        parts.append(f"mean drop ~ D^{fmt(num(st.size_exponent), 2)} "
                     f"{fmt_ci(st.size_exponent_ci, 2)}")
    return "; ".join(parts)


def decide(t, st, res, cfg):
    n = st.n_events_tested
    rl = st.run_level or {}
    p, (lo, hi) = num(rl.get("p_value")), [num(v) for v in rl.get("excess_ci", [None, None])]
    runs = rl.get("n_runs_with_slips", 0)
    verdict = _verdict(t, n, runs, p, lo)
    frac, base = num(st.fraction_coincide), num(st.base_rate_void_collapse)
    meas = (f"{st.n_events} slips in {st.n_runs} runs ({n} away from the ends, in "
            f"{runs} runs); {st.coincide_void_collapse} ({fmt(100 * frac, 1)} %) with a "
            f"wake-void collapse vs base rate {fmt(100 * base, 1)} %: excess "
            f"{fmt(100 * num(rl.get('excess')), 1)} points, run-level p = {fmt(p, 3)} "
            f"({rl.get('n_surrogates', 'n/a')} circular shifts; the pooled binomial p = "
            f"{fmt(num(st.p_value), 2)} treats slips as independent)")
    sizes = _sizes_text(st)
    if sizes:
        meas += "; " + sizes
    flo, fhi = wilson(st.coincide_void_collapse, n, cfg.level)
    numbers = {"n_events": st.n_events, "n_events_tested": n, "n_runs": st.n_runs,
               "n_runs_with_slips": runs, "coincide": st.coincide_void_collapse,
               "fraction": frac, "fraction_ci": [flo, fhi], "base_rate": base,
               "excess": rl.get("excess"), "excess_ci": [lo, hi], "p_value_runs": p,
               "p_value_pooled": num(st.p_value), "quantile": st.quantile,
               "per_size": st.per_size, "size_exponent": st.size_exponent,
               "size_exponent_ci": st.size_exponent_ci}
    pct = f"{100 * cfg.level:g} %"
    return Decision(verdict, meas, f"excess {fmt_ci([100 * lo, 100 * hi], 1)} points ({pct} "
                    f"{cfg.interval} bootstrap over runs); fraction {fmt_ci([flo, fhi])} "
                    f"({pct} Wilson, pooled)", numbers)


#: Tested run by run on whether slips coincide with wake-void collapses more than chance.
STICKSLIP = Claim("stickslip", statement="stick-slip in the wake",
                  paper="jams in the wake, slips when they resolve (Fig. 5)", template=RULE,
                  decide=decide, thresholds=StickSlipThresholds(), values=values)
