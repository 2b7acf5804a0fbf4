"""Claim: the changes between consecutive moves are uncorrelated (the paper's Fig. 4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class FluctuationsThresholds:
    """``tolerance``: the largest |ACF| that is "essentially trivial"; ``min_lags``: fewest lags."""

    tolerance: float = 0.1
    min_lags: int = 5


RULE = """
pooled autocorrelation of dF/F = (F_(k+1) - F_k) / F_k over the primary force sweep's runs (the primary
ensemble's runs that recorded no extras; each run's
steps with {cfg.z_min_D:g} D <= z <= h_s - {top:g} D and F_k > 0, the pool's mean removed), lags 1-{L},
95 % bootstrap intervals over runs; uncorrelated step-to-step noise on a smooth trend gives -1/2
at lag 1 and 0 beyond, so lag 1 is expected negative; supported if |ACF| <= {t.tolerance:g} at
lags 2-{L} and ACF(1) <= {t.tolerance:g}; not supported if a lag 2-{L} has its whole interval
outside +-{t.tolerance:g}, or lag 1 above +{t.tolerance:g}; inconclusive otherwise or with fewer
than {t.min_lags} lags. The decomposition F = <F>(z) + slow per-run deviation + step noise is
reported beside it, not decided: differences do not see the slow part
"""


def _vec(x):
    return np.array([np.nan if v is None else v for v in x], float)


def values(cfg):
    return {"top": 2 + cfg.floor_D, "L": cfg.dff_max_lag}


def decide(t, s, res, cfg):
    t = t
    acf, lo, hi = _vec(s["acf"]), _vec(s["ci"][0]), _vec(s["ci"][1])
    beyond = slice(1, None)
    if len(acf) < t.min_lags or not np.isfinite(acf).all():
        verdict = Verdict.INCONCLUSIVE
    elif (np.any((lo[beyond] > t.tolerance) | (hi[beyond] < -t.tolerance))
          or lo[0] > t.tolerance):
        verdict = Verdict.NOT_SUPPORTED
    elif np.all(np.abs(acf[beyond]) <= t.tolerance) and acf[0] <= t.tolerance:
        verdict = Verdict.SUPPORTED
    else:
        verdict = Verdict.INCONCLUSIVE
    dec = s.get("decomposition") or {}
    slow = "; ".join(f"D={D}: slow {fmt(100 * num(d['slow_fraction']), 0)} % of the residual "
                     f"variance, xi {fmt(num(d['xi_steps']), 0)} steps "
                     f"({fmt(num(d['xi_z_D']), 1)} D), noise ACF beyond white "
                     f"<= {fmt(num(d['noise_excess_max']), 2)}" for D, d in dec.items())
    meas = (f"ACF of dF/F: lag 1 {fmt(acf[0], 3)}, lags 2-{len(acf)} in "
            f"[{fmt(np.nanmin(acf[beyond]), 3)}, {fmt(np.nanmax(acf[beyond]), 3)}] "
            f"({s['n_runs']} runs); the mean's own change removed: lag 1 "
            f"{fmt(num(s['detrended']['acf'][0]), 3)}; decomposition: {slow}")
    numbers = {"dFF_acf": s["acf"], "dFF_acf_ci": s["ci"], "dFF_band": s["band"],
               "lags": s["lags"], "n_runs": s["n_runs"],
               "dFF_acf_detrended": s["detrended"]["acf"],
               "white_reference": s["reference"],
               "decomposition": {D: {k: d[k] for k in ("slow_fraction", "xi_steps", "xi_z_D",
                                                      "noise_excess_max")}
                                 for D, d in dec.items()},
               "residual_acf_lag1": {D: d["residual_acf"][0] for D, d in dec.items()}}
    return Decision(verdict, meas,
                    f"lag 1 {fmt_ci([lo[0], hi[0]], 3)}; white-noise band "
                    f"+-{fmt(num(s['band'][0]), 4)} (95 %)", numbers)


#: Decided on the paper's quantity dF/F (see the rule).
FLUCTUATIONS = Claim("fluctuations",
                     statement="uncorrelated changes dF/F between consecutive moves",
                     paper="correlation functions of dF/F essentially trivial: no memory between moves (Fig. 4)",
                     template=RULE, decide=decide, thresholds=FluctuationsThresholds(),
                     values=values)
