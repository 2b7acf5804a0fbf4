"""The stick-slip section: slips in the trusted windows and wake-void collapses."""

from __future__ import annotations

import numpy as np
from scipy import stats

from .. import claims
from ..stickslip import WakeSlips
from ..study import Figure, Study

ALIGNMENT = ("slip k (drop F_k -> F_{k+1}) coincides with a void collapse when the "
             "wake void shrinks in step k or k+1 (wake_void[k] < wake_void[k-1] or "
             "wake_void[k+1] < wake_void[k]); base rate: the same two-step window "
             "over all steps")


def wake_slips(ctx) -> WakeSlips:
    """The slips of the primary runs in their trusted windows."""
    return WakeSlips(ctx.cfg.slip_quantile, ctx.cfg.slip_window).compute(ctx.primary,
                                                                          ctx.trusted)


def _binomial_greater(k, n, p):
    return float(stats.binomtest(int(k), int(n), float(p), alternative="greater").pvalue)


def _summary(a) -> dict:
    return {"median": float(np.median(a)), "mean": float(a.mean()),
            "p90": float(np.percentile(a, 90)), "max": float(a.max())}


def stickslip(ctx) -> dict | None:
    """Slip counts and sizes, and their coincidence with wake-void collapses."""
    ws = wake_slips(ctx)
    if not ws.n_candidates:
        ctx.notes.append("stick-slip: no primary run records wake_void")
        return None
    if ws.n_short:
        ctx.notes.append(f"stick-slip: {ws.n_short} run(s) with fewer than {ws.window} "
                         f"steps in the window left out")
    if ws.events is None:
        return None
    ev, c = ws.events, ws.coincidence()
    n = len(ev.k)
    out = {"n_runs": len(ws.inside), "n_steps": int(sum(len(r.z) for r in ws.inside)),
           "quantile": ws.quantile, "threshold_relative": ev.threshold, "n_events": n,
           "events_per_run": n / len(ws.inside),
           "n_events_tested": c["tested"],
           "coincide_void_collapse": c["hits"],
           "fraction_coincide": c["fraction"],
           "base_rate_void_collapse": c["base_rate"],
           "p_value": _binomial_greater(c["hits"], c["tested"], c["base_rate"])
           if c["tested"] else np.nan,
           "coincide_same_step": c["hits_k"], "coincide_next_step": c["hits_next"],
           "module_void_collapse": int(np.sum(ev.void_collapse))
           if ev.void_collapse is not None else None,
           "alignment": ALIGNMENT,
           "mean_void": float(np.mean(np.concatenate([r.extras["wake_void"]
                                                      for r in ws.inside])))}
    if n:
        out["size"] = _summary(ev.size.astype(float))
        out["relative_size"] = _summary(ev.relative_size)
        if n >= 5:
            edges, dens = ev.size_distribution(n_bins=min(12, max(3, n // 5)), relative=True)
            out["relative_size_hist"] = {"edges": edges, "density": dens}
        out["events_z_D"] = ev.z / np.array([ws.inside[i].D for i in ev.run])
    return out


STICKSLIP = Study(
    "stickslip", "stick-slip", stickslip, claims=(claims.STICKSLIP,),
    figures=(Figure("fig5_stick_slip", "Fig. 5 analogue: force and wake void around the "
                    "largest slip", "tetrisdrag.plot.paper:stick_slip_figure", "inputs"),))
