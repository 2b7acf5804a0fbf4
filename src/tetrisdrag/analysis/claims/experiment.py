"""The experiment's withdrawal exponent, beside the model's: a comparison, not a test."""

from __future__ import annotations

from dataclasses import dataclass

from .._format import fmt, fmt_ci, num
from ..config import EXPERIMENT_LAMBDA
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class ExperimentThresholds:
    """The experiment's exponent as the paper quotes it, and where from."""

    lambda_: float = EXPERIMENT_LAMBDA
    reference: str = "Hill, Yeung & Koehler, EPL 72, 137 (2005)"


RULE = """
lambda fitted over each size's whole trusted window, compared with {t.lambda_:g}:
steeper/shallower if the interval excludes {t.lambda_:g}
"""


def paper(t):
    return f"lambda ~ {t.lambda_:g} ({t.reference})"


def decide(t, lam, res, cfg):
    x = t.lambda_
    whole = lam.whole_window or {}
    ordered = sorted(whole.items(), key=lambda kv: int(kv[0]))
    parts = [f"D={D}: {fmt(num(w['lambda']))} {fmt_ci(w['ci'])} (z/D "
             f"{fmt(w['window_z_D'][0], 1)}-{fmt(w['window_z_D'][1], 1)}"
             f"{'' if w['history_checked'] else ', history not checked'})"
             for D, w in ordered]
    above = [num(w["ci"][0]) > x for w in whole.values()]
    below = [num(w["ci"][1]) < x for w in whole.values()]
    comp = ("n/a" if not whole else "model steeper than the experiment" if all(above)
            else "model shallower than the experiment" if all(below)
            else f"mixed: some sizes consistent with {x:g} or on either side")
    numbers = {"lambda_experiment": x,
               "sizes": {D: {"lambda": w["lambda"], "ci": w["ci"]} for D, w in ordered}}
    return Decision(Verdict.COMPARISON, "; ".join(parts) or "n/a",
                    f"{100 * cfg.level:g} % percentile bootstrap over runs",
                    numbers, f": {comp}")


#: lambda over each size's whole trusted window against the experiment's.
EXPERIMENT = Claim("experiment", statement="experiment's withdrawal exponent (for comparison)",
                   paper=paper, template=RULE, decide=decide, thresholds=ExperimentThresholds(),
                   missing=Decision(Verdict.COMPARISON, detail=": n/a"))
