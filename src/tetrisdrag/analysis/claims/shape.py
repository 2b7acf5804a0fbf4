"""The object's shape at one width against the experiment's horizontal bar: a comparison."""

from __future__ import annotations

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict

RULE = """
diamond, disk and plate of one width 2D+1, at each fill height and size run with several shapes:
<F> = c z^lambda fitted over each shape's window, and each shape's <F> over the diamond's at
z/D = {at} (the prefactor ratio where the exponents agree; runs paired by their rank in seed),
{level_pct:g} % percentile bootstrap over runs; a shape is named nearest the experiment's
{cfg.experiment_lambda:g} (a horizontal bar) only if at every fill height and size the interval
of its |lambda - {cfg.experiment_lambda:g}| lies below every other shape's, and it is the same
shape at all of them; otherwise no shape is nearest within the intervals
"""


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.study_at_D), "level_pct": 100 * cfg.level}


def _group_text(name, g, at_D):
    cis = np.array(g["exponent_ci"], dtype=object).T
    ratio = np.array([[np.nan if v is None else v for v in row] for row in g["ratio"]], float)
    lo, hi = (np.array([[np.nan if v is None else v for v in row] for row in side], float)
              for side in g["ratio_ci"])
    parts = []
    for i, s in enumerate(g["shapes"]):
        text = f"{s} lambda {fmt(num(g['exponent'][i]), 2)} {fmt_ci(cis[i], 2)}"
        if s != g["reference"]:
            text += (f", F/F_{g['reference']} "
                     + ", ".join(f"{fmt(ratio[i, j], 2)} {fmt_ci([lo[i, j], hi[i, j]], 2)}"
                                 for j in range(len(at_D))))
        parts.append(text)
    return (f"{name}: " + "; ".join(parts)
            + f" (nearest {g['nearest']}, {'separated' if g['separated'] else 'not separated'})")


def decide(t, s, res, cfg):
    groups = s.groups or {}
    if not groups:
        return Decision(Verdict.COMPARISON, detail=": n/a (no runs of several shapes)")
    at_D = list(s.at_D)
    meas = " || ".join(_group_text(name, g, at_D) for name, g in groups.items())
    nearest = s.nearest
    detail = (f": {nearest} nearest {fmt(s.target, 1)} at every fill height and size"
              if nearest else f": no shape nearest {fmt(s.target, 1)} within the intervals")
    numbers = {"target": s.target, "at_z_D": at_D, "nearest": nearest,
               "groups": {name: {k: g[k] for k in ("shapes", "exponent", "exponent_ci",
                                                    "prefactor", "distance", "distance_ci",
                                                    "reference", "ratio", "ratio_ci",
                                                    "n_paired", "nearest", "separated")}
                          for name, g in groups.items()}}
    return Decision(Verdict.COMPARISON, meas,
                    f"{100 * cfg.level:g} % percentile bootstrap over runs", numbers, detail)


#: Exponents and prefactor ratios per shape (see the rule).
SHAPE = Claim("shape", statement="object shape (diamond, disk, plate) at equal width",
              paper="the experiment's horizontal bar: lambda ~ 1.6 (Hill, Yeung & Koehler 2005)",
              template=RULE, decide=decide, values=values,
              missing=Decision(Verdict.COMPARISON, detail=": n/a (no runs of several shapes)"))
