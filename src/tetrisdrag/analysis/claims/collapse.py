"""Claim: F/D^2 collapses as a function of z/D (the paper's Fig. 3), in a similar design."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class CollapseThresholds:
    """``spread``: the relative spread across sizes within which F/D^2 counts as collapsed."""

    spread: float = 0.1


RULE = """
design H0 = c D (every size starts at the same z0/D); F/D^2 at z/D = {at} (those inside every
size's window) with 95 % bootstrap intervals over runs per size; relative spread = std/mean
across sizes; supported if every spread's interval lies below {t.spread:g}; partly supported if
not, but the two largest sizes differ by less than {t.spread:g} (intervals) at every z/D (the
collapse holds at large D: corrections to scaling), or the spread with an effective size D + d0
does; not supported otherwise; inconclusive without >= 3 sizes of one c. The chi^2 of the
fixed-H0 sweep (the experiment-like case) is reported, not decided: against standard errors of
0.1 % it rejects any collapse with corrections to scaling
"""


def _arr(x):
    return np.array(x, dtype=float) if x is not None else None


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.similar_z_D)}


def decide(t, s, res, cfg):
    fixed = res.get("collapse") or {}
    numbers = {"fixed_H0": {k: fixed.get(k) for k in ("quality", "spread", "onset_D")}}
    tol = t.spread
    spread_hi = _arr([np.nan if v is None else v for v in s["spread_ci"][1]])
    step_ci = np.array([[[np.nan if v is None else v for v in row] for row in side]
                        for side in s["step_ci"]], float)
    largest_ok = bool(np.all((step_ci[0][:, -1] > -tol) & (step_ci[1][:, -1] < tol)))
    eff = s.get("effective")
    eff_ok = bool(eff) and bool(np.all(_arr([np.nan if v is None else v
                                             for v in eff["spread_ci"][1]]) < tol))
    detail = ""
    if np.all(spread_hi < tol):
        verdict = Verdict.SUPPORTED
    elif largest_ok or eff_ok:
        verdict = Verdict.PARTLY
        detail = (f" (D = {s['sizes'][-2]} and {s['sizes'][-1]} agree)" if largest_ok
                  else f" (with D + d0, d0 = {fmt(num(eff['d0']), 2)})")
    else:
        verdict = Verdict.NOT_SUPPORTED
    spreads = ", ".join(f"{fmt(100 * num(v), 1)} %" for v in s["spread"])
    meas = (f"H0 = {s['H0_over_D']} D, D = {', '.join(map(str, s['sizes']))}: spread of "
            f"F/D^2 at z/D = {', '.join(f'{q:g}' for q in s['z_D'])}: {spreads}; largest two "
            f"sizes differ by {', '.join(fmt(100 * num(v[-1]), 1) + ' %' for v in s['step'])}")
    if eff:
        meas += (f"; with D + d0 (d0 = {fmt(num(eff['d0']), 2)}): "
                 + ", ".join(f"{fmt(100 * num(v), 1)} %" for v in eff["spread"]))
    if fixed:
        meas += (f"; fixed H0 (experiment-like): chi^2/pt {fmt(num(fixed.get('quality')), 1)}, "
                 f"rms spread {fmt(100 * num(fixed.get('spread')), 1)} %")
    numbers.update({"H0_over_D": s["H0_over_D"], "sizes": s["sizes"], "z_D": s["z_D"],
                    "spread": s["spread"], "spread_ci": s["spread_ci"],
                    "step_largest": [v[-1] for v in s["step"]],
                    "deviation_from_largest": s["deviation"],
                    "d0": eff["d0"] if eff else None,
                    "spread_effective": eff["spread"] if eff else None})
    interval = "spread " + ", ".join(fmt_ci([lo, hi], 3) for lo, hi in
                                     zip(s["spread_ci"][0], s["spread_ci"][1])) + " (95 %)"
    return Decision(verdict, meas, interval, numbers, detail)


#: Decided on the similar design's spread across sizes (see the rule).
COLLAPSE = Claim("collapse", statement="F/D^2 collapses as a function of z/D",
                 paper="data collapse, as in the experiment (Fig. 3)", template=RULE,
                 decide=decide, thresholds=CollapseThresholds(), values=values)
