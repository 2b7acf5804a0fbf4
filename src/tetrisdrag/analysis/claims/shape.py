"""The object's shape at one width against the experiment's horizontal bar: a comparison."""

from __future__ import annotations

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict

RULE = """
diamond, disk and plate of one width 2D+1 at one fill height: <F> = c z^lambda fitted over each
shape's window, 95 % bootstrap over runs; the shape whose lambda is nearest the experiment's
{cfg.experiment_lambda:g} (a horizontal bar) is named, "within the noise" when another shape's lambda lies inside
its interval
"""


def decide(t, s, res, cfg):
    cis = np.array(s["exponent_ci"], dtype=object).T
    parts = [f"{name}: lambda {fmt(num(lam), 2)} {fmt_ci(ci, 2)}, c {fmt(num(c), 3)}"
             for name, lam, ci, c in zip(s["shapes"], s["exponent"], cis, s["prefactor"])]
    detail = (f": {s['nearest']} nearest {fmt(s['target'], 1)}"
              + ("" if s["separated"] else " (within the noise)"))
    numbers = {k: s[k] for k in ("shapes", "exponent", "exponent_ci", "prefactor", "distance",
                                 "nearest", "separated", "target", "D", "H0")}
    return Decision(Verdict.COMPARISON, f"D={s['D']}, H0={s['H0']}: " + "; ".join(parts),
                    "95 % bootstrap over runs", numbers, detail)


#: Prefactor and exponent per shape (see the rule).
SHAPE = Claim("shape", statement="object shape (diamond, disk, plate) at equal width",
              paper="the experiment's horizontal bar: lambda ~ 1.6 (Hill, Yeung & Koehler 2005)",
              template=RULE, decide=decide,
              missing=Decision(Verdict.COMPARISON, detail=": n/a (no runs of several shapes)"))
