"""Claim: stopping the relaxation early tunes the drive speed (the paper's proposed extension)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class SpeedThresholds:
    """``tolerance``: relative change of ``<F>`` against the uncapped drive that counts as none."""

    tolerance: float = 0.05


RULE = """
<F> at z/D = {at} for each cap max_sweeps on the sweeps of a step's relaxation, over the uncapped
<F> at the same (W, H0, D), with 95 % bootstrap intervals; a sweep moves each movable dimer once,
so a cap c is a drive speed 1/c lattice steps per sweep; supported if the smallest cap's ratio
lies outside 1 +- {t.tolerance:g} at some depth (the cap changes the force) and the largest
finite cap's intervals all reach into 1 +- {t.tolerance:g} (slow drives approach the quasi-static
force); partly supported if the force changes but the largest cap's does not approach it; not
supported if no cap moves the force outside 1 +- {t.tolerance:g}; inconclusive without capped and
uncapped runs of one size
"""


def _matrix(x):
    return np.array([[np.nan if v is None else v for v in row] for row in x], float)


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.study_at_D)}


def decide(t, s, res, cfg):
    if -1 not in s["caps"] or len(s["caps"]) < 2:
        return Decision(Verdict.INCONCLUSIVE)
    tol = t.tolerance
    rel = _matrix(s["relative_force"])
    lo, hi = (_matrix(side) for side in s["relative_force_ci"])
    out = (lo > 1 + tol) | (hi < 1 - tol)
    finite = [i for i, c in enumerate(s["caps"]) if c != -1]
    smallest, largest = finite[0], finite[-1]
    changes, converges = bool(out[smallest].any()), not bool(out[largest].any())
    verdict = (Verdict.NOT_SUPPORTED if not out[finite].any() else
               Verdict.SUPPORTED if changes and converges else Verdict.PARTLY)
    meas = "; ".join(
        f"cap {c if c != -1 else 'none'}: <F>/uncapped {', '.join(fmt(num(v), 2) for v in rel[i])}"
        f", lambda {fmt(num(s['exponent'][i]), 2)}, wake void {fmt(num(s['wake_void'][i]), 1)}"
        f", heave {fmt(num(s['heave'][i]), 1)}, {fmt(100 * num(s['capped_fraction'][i]), 0)} % "
        f"of steps cut" for i, c in enumerate(s["caps"]))
    numbers = {k: s[k] for k in ("caps", "speed", "relative_force", "relative_force_ci",
                                 "exponent", "exponent_ci", "wake_void", "heave",
                                 "capped_fraction", "sweeps_median", "sweeps_p90", "D",
                                 "H0")}
    numbers["at_z_D"] = s["at_D"]
    return Decision(verdict, f"D={s['D']}, H0={s['H0']}, z/D = "
                    f"{', '.join(f'{q:g}' for q in s['at_D'])}: " + meas,
                    "95 % bootstrap over runs", numbers)


#: The force's response to a cap on the relaxation (see the rule).
SPEED = Claim("speed", statement="a cap on the relaxation is a finite drive speed",
              paper="velocity tuned by prematurely stopping the relaxation (future work)",
              template=RULE, decide=decide, thresholds=SpeedThresholds(), values=values)
