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
    over a factor of 2 in depth (or between consecutive starts) below this (upper bound
    of its interval) is "flat"."""

    band: tuple = (2.0, 2.25)
    flat_rise: float = 0.05


def _rise(ci, prev_ci, lam, prev_lam, level):
    """The ``level`` interval of ``lam - prev_lam`` (normal approximation from the two
    estimates' intervals at that level); None without the previous one."""
    if prev_ci is None or prev_lam is None or not np.all(np.isfinite(prev_ci)):
        return None
    z = normal_quantile(level)
    se = np.hypot((ci[1] - ci[0]) / (2 * z), (prev_ci[1] - prev_ci[0]) / (2 * z))
    d = lam - prev_lam
    return (d - z * se, d + z * se)


def _judge(t, ci, rise):
    """The verdict of one estimate's interval ``ci`` and its change ``rise``."""
    (lo, hi), flat = t.band, rise is not None and rise[1] <= t.flat_rise
    if lo < ci[0] and ci[1] <= hi:
        return Verdict.SUPPORTED
    if ci[0] > hi or (ci[1] <= lo and flat):
        return Verdict.NOT_SUPPORTED
    return Verdict.INCONCLUSIVE


def _crossover(lam):
    """The two-term fit's crossover depth over D, ``c1 / c2`` (None if c2 <= 0 or no fit)."""
    tt = lam.two_term
    if not tt or not num(tt["c2"]) > 0:
        return None
    return num(tt["c1"]) / num(tt["c2"])


def _inside(zc_D, window_z_D):
    return zc_D is not None and window_z_D[0] <= zc_D <= window_z_D[1]


def _window_estimate(t, asy, zc_D, level):
    """The deepest history-free window's estimate: verdict, text, numbers."""
    ci, prev = [num(v) for v in asy["ci"]], asy.get("previous")
    rise = _rise(ci, None if prev is None else [num(v) for v in prev["ci"]],
                 num(asy["lambda"]), None if prev is None else num(prev["lambda"]), level)
    crossing = _inside(zc_D, asy["window_z_D"])
    verdict = (Verdict.INCONCLUSIVE if not asy["history_checked"] or crossing
               else _judge(t, ci, rise))
    text = (f"window: lambda = {fmt(num(asy['lambda']))} {fmt_ci(asy['ci'])} at D = {asy['D']}"
            + (f", H0 = {asy['H0']}" if asy.get("H0") else "") + ", "
            f"z/D in [{fmt(asy['window_z_D'][0], 1)}, {fmt(asy['window_z_D'][1], 1)}]"
            + ("" if asy["history_checked"] else " (window not checked for history)")
            + (" (the two-term crossover lies inside it)" if crossing else ""))
    if prev is not None:
        text += (f"; {fmt(num(prev['lambda']))} {fmt_ci(prev['ci'])} one factor of 2 "
                 f"shallower, change {fmt_ci(rise)}"
                 + (" (still rising)" if rise[0] > 0 else ""))
    numbers = {"lambda": asy["lambda"], "ci": asy["ci"], "D": asy["D"], "H0": asy.get("H0"),
               "window_z_D": asy["window_z_D"], "history_checked": asy["history_checked"],
               "crossover_inside": crossing, "verdict": verdict.value,
               "lambda_previous": prev["lambda"] if prev else None,
               "ci_previous": prev["ci"] if prev else None, "change_ci": rise}
    return verdict, text, numbers


def _start_estimates(t, fixed, zc_D, level):
    """One estimate per size and fraction z/z0: the two deepest starts' exponent."""
    out = []
    for D, f in sorted((fixed or {}).items(), key=lambda kv: int(kv[0])):
        lam = np.array(f["lambda"], float)
        lo, hi = np.array(f["ci"][0], float), np.array(f["ci"][1], float)
        for i, q in enumerate(f["fractions"]):
            j = lam.shape[1] - 1
            if not np.isfinite(lam[i, j]):
                continue
            ci = [lo[i, j], hi[i, j]]
            rise = _rise(ci, [lo[i, j - 1], hi[i, j - 1]], lam[i, j], lam[i, j - 1], level) \
                if j >= 1 and np.isfinite(lam[i, j - 1]) else None
            window = [q * f["z0_D"][j], q * f["z0_D"][j + 1]]
            crossing = _inside(zc_D, window)
            verdict = Verdict.INCONCLUSIVE if crossing else _judge(t, ci, rise)
            out.append((verdict, {
                "D": int(D), "z_z0": q, "H0": f["H0"][j:j + 2], "window_z_D": window,
                "lambda": lam[i, j], "ci": ci, "change_ci": rise,
                "crossover_inside": crossing, "verdict": verdict.value}))
    return out


def _start_text(e):
    return (f"D = {e['D']}, z/z0 = {e['z_z0']:g}, H0 = {e['H0'][0]} -> {e['H0'][1]}: "
            f"{fmt(num(e['lambda']))} {fmt_ci(e['ci'])}"
            + ("" if e["change_ci"] is None else f" (change from the starts below "
               f"{fmt_ci(e['change_ci'])})")
            + (" (crossover inside)" if e["crossover_inside"] else ""))


def _combined(verdicts):
    if verdicts and all(v is Verdict.SUPPORTED for v in verdicts):
        return Verdict.SUPPORTED
    if Verdict.NOT_SUPPORTED in verdicts and Verdict.SUPPORTED not in verdicts:
        return Verdict.NOT_SUPPORTED
    return Verdict.INCONCLUSIVE


RULE = """
two estimates, each clear of the surface layer (z >= {cfg.z_min_D:g} D) and of the start
transient: (1) lambda fitted in the deepest history-free factor of 2 in z (where two fill
heights' <F>(z) agree) of the size (and fill height) reaching the largest z/D; (2) lambda_eff =
dln<F>/dln z0 at fixed z/z0 = {fractions} between the two deepest starts of each size of the
history family (F = z^lambda Phi(z/z0) gives z0^lambda there whatever Phi: every start is as far
into its transient); {pct:g} % bootstrap
intervals over runs; an estimate is supported if its interval lies in ({t.band[0]:g},
{t.band[1]:g}], not supported if it lies above {t.band[1]:g}, or below {t.band[0]:g} while the
exponent has stopped rising (the upper bound of its change from the factor of 2 below, or from
the starts below, is <= {t.flat_rise:g}), inconclusive otherwise, or if its window was not
checked for history, or if the two-term fit's crossover c1 D / c2 (F = c1 D z + c2 z^2) lies
inside its window; the row is supported if every estimate is, not supported if one is and none
is supported, inconclusive otherwise. <F>(z) that depends on its start is reported, not decided
"""


def _dependent_text(dep):
    parts = []
    for D, e in sorted(dep.items(), key=lambda t: int(t[0])):
        ws = "; ".join(f"z/D {fmt(w['window_z_D'][0], 0)}-{fmt(w['window_z_D'][1], 0)}: "
                       f"{fmt(num(w['lambda']), 2)} {fmt_ci(w['ci'], 2)}" for w in e["windowed"])
        parts.append(f"D = {D}: <F>(z) from H0 = {e['H0'][0]} and {e['H0'][1]} differ at "
                     f"every depth (within errors in "
                     f"{fmt(100 * num(e['fraction_agree']), 0)} % of the bins); lambda at "
                     f"H0 = {e['H0'][1]} by window: {ws}")
    return "; ".join(parts)


def decide(t, lam, res, cfg):
    zc_D = _crossover(lam)
    verdicts, texts, numbers = [], [], {"crossover_z_D": zc_D}
    asy = lam.asymptotic
    if asy:
        v, text, numbers["window"] = _window_estimate(t, asy, zc_D, cfg.level)
        verdicts.append(v)
        texts.append(text)
    starts = _start_estimates(t, lam.fixed_start, zc_D, cfg.level)
    verdicts += [v for v, _ in starts]
    numbers["fixed_start"] = [e for _, e in starts]
    if starts:
        texts.append("fixed z/z0: " + "; ".join(_start_text(e) for _, e in starts))
    tt = lam.two_term
    if tt:
        texts.append(f"two-term c1 D z + c2 z^2: c1 = {fmt(num(tt['c1']))}, "
                     f"c2 = {fmt(num(tt['c2']), 4)} (chi^2/dof {fmt(num(tt['chi2_red']), 1)})"
                     + ("" if zc_D is None else f", crossover z/D = {fmt(zc_D, 1)}"))
    dep = lam.history_dependent or {}
    if dep:
        texts.append(_dependent_text(dep))
        numbers["history_dependent_sizes"] = sorted(int(D) for D in dep)
    interval = "; ".join(fmt_ci(x["ci"]) for x in ([numbers["window"]] if asy else [])
                         + numbers["fixed_start"])
    return Decision(_combined(verdicts), "; ".join(texts) or "n/a",
                    (interval + f" ({100 * cfg.level:g} %)") if interval else "n/a", numbers)


def values(cfg):
    return {"fractions": ", ".join(f"{q:g}" for q in cfg.start_fractions),
            "pct": 100 * cfg.level}


#: Tested on the deepest history-free window and on lambda_eff at fixed z/z0 across starts.
LAMBDA = Claim("lambda", statement="lambda slightly above 2 (asymptotically)",
               paper="F ~ z^lambda, lambda ~ 2, minutely faster than quadratic", template=RULE,
               decide=decide, thresholds=LambdaThresholds(), values=values)
