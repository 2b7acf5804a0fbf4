"""Claim: lambda is slightly above 2 asymptotically (F ~ z^lambda)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..stats import normal_quantile
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class LambdaThresholds:
    """``band``: "slightly above 2", ``(lo, hi]``; ``flat_rise``: a change of lambda
    over a factor of 2 in depth below this (95 % upper bound) is "flat"."""

    band: tuple = (2.0, 2.25)
    flat_rise: float = 0.05


def _rise(asy, prev, level):
    """The ``level`` interval of the change of lambda over the last factor of 2 in depth
    (normal approximation from the two fits' intervals at that level); None without the
    shallower fit."""
    if prev is None:
        return None
    z = normal_quantile(level)
    ci = [num(v) for v in asy["ci"]]
    se = np.hypot((ci[1] - ci[0]) / (2 * z), (num(prev["ci"][1]) - num(prev["ci"][0])) / (2 * z))
    d = num(asy["lambda"]) - num(prev["lambda"])
    return (d - z * se, d + z * se)


def _dependent_text(dep, asy, meas):
    parts = []
    for D, e in sorted(dep.items(), key=lambda t: int(t[0])):
        ws = "; ".join(f"z/D {fmt(w['window_z_D'][0], 0)}-{fmt(w['window_z_D'][1], 0)}: "
                       f"{fmt(num(w['lambda']), 2)} {fmt_ci(w['ci'], 2)}" for w in e["windowed"])
        parts.append(f"D = {D}: <F>(z) from H0 = {e['H0'][0]} and {e['H0'][1]} differ at "
                     f"every depth (within errors in "
                     f"{fmt(100 * num(e['fraction_agree']), 0)} % of the bins, never in 3 "
                     f"consecutive ones); lambda at H0 = {e['H0'][1]} by window: {ws}")
    return "; ".join(parts) + ("" if not asy else f". History-free window: {meas}")


RULE = """
lambda fitted in the deepest history-free factor of 2 in z of the size (and fill height)
reaching the largest z/D (95 % bootstrap interval); supported if the interval lies in
({t.band[0]:g}, {t.band[1]:g}]; not supported if it lies above {t.band[1]:g}, or below
{t.band[0]:g} while the exponent has stopped rising (the 95 % upper bound of its change from the
factor of 2 below is <= {t.flat_rise:g}); inconclusive otherwise (interval straddles a bound, or
below 2 and possibly still rising), or if no window was checked for history; not supported,
whatever the above, if the two tallest fill heights of a size agree at no depth (then <F> is not
a function of z alone at that scale, and has no asymptotic exponent in z)
"""


def _asymptotic(t, asy, lam, level):
    (lo, hi), flat_rise = t.band, t.flat_rise
    ci, prev = [num(v) for v in asy["ci"]], asy.get("previous")
    rise = _rise(asy, prev, level)
    flat = rise is not None and rise[1] <= flat_rise
    if not asy["history_checked"]:
        verdict = Verdict.INCONCLUSIVE
    elif lo < ci[0] and ci[1] <= hi:
        verdict = Verdict.SUPPORTED
    elif ci[0] > hi or (ci[1] <= lo and flat):
        verdict = Verdict.NOT_SUPPORTED
    else:
        verdict = Verdict.INCONCLUSIVE
    meas = (f"lambda = {fmt(num(asy['lambda']))} at D = {asy['D']}"
            + (f", H0 = {asy['H0']}" if asy.get("H0") else "") + ", "
            f"z/D in [{fmt(asy['window_z_D'][0], 1)}, {fmt(asy['window_z_D'][1], 1)}]"
            + ("" if asy["history_checked"] else " (window not checked for history)"))
    if prev is not None:
        meas += (f"; {fmt(num(prev['lambda']))} {fmt_ci(prev['ci'])} one factor of 2 "
                 f"shallower, change {fmt_ci(rise)}"
                 + (" (still rising)" if rise[0] > 0 else ""))
    tt = lam.get("two_term")
    if tt:
        meas += (f"; two-term c1 D z + c2 z^2: c1 = {fmt(num(tt['c1']))}, "
                 f"c2 = {fmt(num(tt['c2']), 4)} (chi^2/dof {fmt(num(tt['chi2_red']), 1)})")
    numbers = {"lambda": asy["lambda"], "ci": asy["ci"], "D": asy["D"], "H0": asy.get("H0"),
               "window_z_D": asy["window_z_D"], "history_checked": asy["history_checked"],
               "lambda_previous": prev["lambda"] if prev else None,
               "change_ci": rise}
    return verdict, meas, fmt_ci(asy["ci"]) + " (95 %)", numbers


def decide(t, lam, res, cfg):
    asy = lam.get("asymptotic")
    verdict, meas, interval, numbers = Verdict.INCONCLUSIVE, "n/a", "n/a", {}
    if asy:
        verdict, meas, interval, numbers = _asymptotic(t, asy, lam, cfg.level)
    dep = lam.get("history_dependent") or {}
    if dep and not (asy and asy.get("deep")):
        verdict = Verdict.NOT_SUPPORTED
        meas = _dependent_text(dep, asy, meas)
        interval = "per window above (95 %)" if not asy else interval + "; per window above"
        numbers["history_dependent_sizes"] = sorted(int(D) for D in dep)
    return Decision(verdict, meas, interval, numbers)


#: Tested on the exponent in the deepest history-free factor of 2 in z; a size whose
#: two tallest fill heights agree nowhere makes it not supported (no exponent in z alone).
LAMBDA = Claim("lambda", statement="lambda slightly above 2 (asymptotically)",
               paper="F ~ z^lambda, lambda ~ 2, minutely faster than quadratic", template=RULE,
               decide=decide, thresholds=LambdaThresholds())
