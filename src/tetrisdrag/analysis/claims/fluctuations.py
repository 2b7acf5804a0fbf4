"""Claim: the changes between consecutive moves are uncorrelated (the paper's Fig. 4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from ..autocorrelation import SOKAL_C
from ..stats import normal_quantile
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class FluctuationsThresholds:
    """``negligible``: the largest |ACF| of ``dF/F`` at lags >= 2 that is "essentially
    trivial" (a correlation explaining at most its square of the variance)."""

    negligible: float = 0.05


RULE = """
(a) between consecutive moves: dF/F = (F_(k+1) - F_k) / F_k less the relative change of the
size's ensemble mean, in each run's steps with {cfg.z_min_D:g} D <= z <= h_s - {top:g} D and
F_k > 0, each run standardised on its own and pooled over the primary force sweep's runs; a
Box-Pierce portmanteau test of the pooled ACF at lags 2-{L}, each lag weighed by its own
resolution sqrt(pairs)/points (white step noise on a smooth trend gives -1/2 at lag 1, so lag 1
is not tested); holds if the test does not reject (p >= {p:g}) and could have seen an effect of
{t.negligible:g} ({z:.2f} times its coarsest resolution is at most {t.negligible:g}), or if it
rejects but the effect (the largest |ACF| at lags 2-{L}) is at most {t.negligible:g}; fails if
it rejects with an effect above {t.negligible:g}; inconclusive otherwise. (b) without long-term
memory: the integrated autocorrelation time tau of each size's standardised residual
(F - <F>(z)) / s(z), with Sokal's self-consistent window M >= {c:g} tau, in the primary
runs and in the runs of a taller fill height (same size, longer runs), both at the primary
runs' window, {pct:g} % bootstrap intervals over runs; fails if at some size the longer runs'
tau exceeds the shorter's (the interval of their ratio lies above 1); holds if at every size
with longer runs both windows settle and the ratio's interval does not lie above 1;
inconclusive otherwise (no taller fill height, or a window that does not settle). Supported if
(a) and (b) hold, not supported if both fail, partly supported if one holds and the other
fails, inconclusive otherwise. The ACF with its intervals, the white-noise band and the
decomposition F = <F>(z) + slow part + step noise are reported beside it
"""


def _vec(x):
    return np.array([np.nan if v is None else v for v in x], float)


def values(cfg):
    return {"top": 2 + cfg.floor_D, "L": cfg.dff_max_lag, "p": round(1 - cfg.level, 6),
            "z": normal_quantile(cfg.level), "pct": 100 * cfg.level, "c": SOKAL_C}


HOLDS, FAILS, OPEN = "holds", "fails", "inconclusive"


def _changes(t, c, cfg):
    """(a) on the portmanteau section ``c``."""
    if c is None:
        return OPEN
    rejects = num(c["p_value"]) < 1 - cfg.level
    if rejects:
        return FAILS if num(c["effect"]) > t.negligible else HOLDS
    return HOLDS if num(c["detectable"]) <= t.negligible else OPEN


def _memory(mem):
    """(b) on the integrated times ``mem`` (``{D: ...}``)."""
    compared = {D: m for D, m in (mem or {}).items() if m.get("ratio_ci") is not None}
    if any(num(m["ratio_ci"][0]) > 1 for m in compared.values()):
        return FAILS
    if compared and all(all(m["converged"]) for m in compared.values()):
        return HOLDS
    return OPEN


def _combined(a, b):
    parts = {a, b}
    if parts == {HOLDS}:
        return Verdict.SUPPORTED
    if parts == {FAILS}:
        return Verdict.NOT_SUPPORTED
    if parts == {HOLDS, FAILS}:
        return Verdict.PARTLY
    return Verdict.INCONCLUSIVE


def _memory_text(mem):
    out = []
    for D, m in sorted((mem or {}).items(), key=lambda kv: int(kv[0])):
        taus = ", ".join(
            f"H0 = {h}: tau {fmt(num(tau), 1)}{'' if ok else ' (window did not settle)'}"
            f" ({fmt(num(n), 0)} steps)"
            for h, tau, ok, n in zip(m["H0"], m["tau"], m["converged"], m["n_steps"]))
        txt = f"D={D}: {taus}"
        if m.get("ratio") is not None:
            txt += (f"; at window {m['common_window']}: "
                    + " vs ".join(f"{fmt(num(v), 1)} {fmt_ci(ci, 1)}"
                                  for v, ci in zip(m["tau_common"], m["tau_common_ci"]))
                    + f", ratio {fmt(num(m['ratio']), 2)} {fmt_ci(m['ratio_ci'], 2)}")
        out.append(txt)
    return "; ".join(out) or "no size measured"


def decide(t, s, res, cfg):
    acf, lo, hi = _vec(s.acf), _vec(s.ci[0]), _vec(s.ci[1])
    c, mem = s.correlation, s.memory
    a, b = _changes(t, c, cfg), _memory(mem)
    verdict = _combined(a, b)
    dec = s.decomposition or {}
    slow = "; ".join(f"D={D}: slow {fmt(100 * num(d['slow_fraction']), 0)} % of the residual "
                     f"variance, xi {fmt(num(d['xi_steps']), 0)} steps "
                     f"({fmt(num(d['xi_z_D']), 1)} D)" for D, d in dec.items())
    meas = f"(a) {a}: "
    if c is not None:
        meas += (f"portmanteau Q = {fmt(num(c['statistic']), 1)} on {c['dof']} lags "
                 f"(p {fmt(num(c['p_value']), 3)}), effect max|ACF| "
                 f"{fmt(num(c['effect']), 3)}, resolution {fmt(num(c['detectable']), 3)}; ")
    meas += (f"ACF of dF/F: lag 1 {fmt(acf[0], 3)}, lags 2-{len(acf)} in "
             f"[{fmt(np.nanmin(acf[1:]), 3)}, {fmt(np.nanmax(acf[1:]), 3)}] "
             f"({s.n_runs} runs); (b) {b}: integrated time of the residual: "
             f"{_memory_text(mem)}; decomposition: {slow}")
    numbers = {"changes": a, "memory_verdict": b, "portmanteau": c, "memory": mem,
               "dFF_acf": s.acf, "dFF_acf_ci": s.ci, "dFF_band": s.band,
               "lags": s.lags, "n_runs": s.n_runs,
               "dFF_acf_detrended": s.detrended["acf"],
               "dFF_acf_detrended_ci": s.detrended.get("ci"),
               "white_reference": s.reference,
               "decomposition": {D: {k: d[k] for k in ("slow_fraction", "xi_steps", "xi_z_D",
                                                      "noise_excess_max")}
                                 for D, d in dec.items()}}
    return Decision(verdict, meas,
                    f"lag 1 {fmt_ci([lo[0], hi[0]], 3)}; white-noise band "
                    f"+-{fmt(num(s.band[0]), 4)}; tau as above ({100 * cfg.level:g} %)",
                    numbers, "" if verdict is Verdict.INCONCLUSIVE and a == b
                    else f" ((a) {a}, (b) {b})")


#: Two statements, two tests: no correlation between consecutive changes, no long memory.
FLUCTUATIONS = Claim("fluctuations",
                     statement="uncorrelated changes dF/F between consecutive moves",
                     paper="correlation functions of dF/F essentially trivial: no memory between moves (Fig. 4)",
                     template=RULE, decide=decide, thresholds=FluctuationsThresholds(),
                     values=values)
