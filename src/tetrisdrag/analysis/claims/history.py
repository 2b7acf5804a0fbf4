"""Claim: the force depends on the depth alone (the paper's F(z)); tested against the start depth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class HistoryThresholds:
    """``tolerance``: relative difference of ``<F>`` between two starts that counts as none."""

    tolerance: float = 0.05


RULE = """
<F> at z/D = {at} from runs started at different depths z0 (fill heights H0; per size, each start
against the next deeper one), ratio <F>(deeper start) / <F>(start) with 95 % bootstrap intervals
over runs, in each run's window z >= {cfg.z_min_D:g} D, at least {cfg.floor_D:g} D travelled; supported if every
ratio's interval reaches into 1 +- {t.tolerance:g}; partly supported (a steady state: F(z) is
reached from deep enough starts) if only the deepest pair's intervals all do; not supported if an
interval of the deepest pair lies outside 1 +- {t.tolerance:g}; inconclusive without a size with
two starts
"""


def _outside(ci, tol):
    lo, hi = np.asarray(ci, float)
    return (lo > 1 + tol) | (hi < 1 - tol)


def _mean_mismatch(per_size) -> float:
    """Mean over sizes and pairs of the consecutive starts' rms curve mismatch."""
    vals = [v for e in per_size.values() for v in e["mismatch"] if v is not None]
    return float(np.mean(vals)) if vals else float("nan")


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.study_at_D)}


def decide(t, sec, res, cfg):
    st = sec.variables or {}
    z = st.get("z") or {}
    tol = t.tolerance
    deepest, earlier, parts, numbers = [], [], [], {}
    for D, e in z.items():
        ratio = np.array(e["ratio"], dtype=float)
        ci = np.array([[[np.nan if v is None else v for v in row] for row in side]
                       for side in e["ratio_ci"]], float)
        ok = np.isfinite(ratio)
        if not ok.any():
            continue
        out = _outside(ci, tol) & ok
        last = [c for c in range(ratio.shape[1]) if ok[:, c].any()][-1]
        deepest.append(bool(out[:, last].any()))
        earlier.append(bool(out[:, :last].any()))
        parts.append(f"D={D} (z0/D {', '.join(fmt(num(v), 0) for v in e['z0_D'])}): "
                     f"deepest pair's ratios {', '.join(fmt(num(v), 2) for v in ratio[:, last])}"
                     f", dln<F>/dln z0 {', '.join(fmt(num(v), 2) for v in e['slope'])}")
        numbers[D] = {"H0": e["H0"], "z0_D": e["z0_D"], "ratio": e["ratio"],
                      "ratio_ci": e["ratio_ci"], "slope_log_z0": e["slope"],
                      "mismatch": {v: (st.get(v) or {}).get(D, {}).get("mismatch")
                                   for v in st}}
    if not deepest:
        return Decision(Verdict.INCONCLUSIVE)
    if any(deepest):
        verdict = Verdict.NOT_SUPPORTED
    elif any(earlier):
        verdict = Verdict.PARTLY
    else:
        verdict = Verdict.SUPPORTED
    mismatch = {v: _mean_mismatch(e) for v, e in st.items() if e}
    parts.append("rms mismatch of consecutive starts in " + ", ".join(
        f"{v} {fmt(m, 2)}" for v, m in sorted(mismatch.items(), key=lambda t: t[1])))
    for c, sc in (sec.scaling or {}).items():
        parts.append(f"F/D^2 across D = {', '.join(map(str, sc['sizes']))} at z0/D ~ {c}: "
                     f"spread {', '.join(fmt(100 * num(v), 0) + ' %' for v in sc['spread'])} "
                     f"at z/D = {', '.join(f'{q:g}' for q in sc['z_D'])}")
    numbers = {"sizes": numbers, "at_z_D": cfg.study_at_D, "mismatch_mean": mismatch,
               "scaling": sec.scaling}
    return Decision(verdict, f"at z/D = {', '.join(f'{q:g}' for q in cfg.study_at_D)}: "
                    + "; ".join(parts), "95 % bootstrap over runs", numbers)


#: Per size, consecutive starts' ratios at fixed depth (see the rule).
HISTORY = Claim("history", statement="F depends on the depth z alone",
                paper="F(z): the force as a function of depth (assumed throughout, Fig. 3)",
                template=RULE, decide=decide, thresholds=HistoryThresholds(), values=values)
