"""Claim: F/D^2 collapses as a function of z/D (the paper's Fig. 3), by finite-size scaling.

At fixed ``z/D`` a collapse means ``F ~ D^a`` with ``a = 2``. The exponent
between consecutive sizes (with its interval over runs) says whether it
holds at the largest sizes measured; where it does not, corrections to
scaling ``F/D^2 = y(z/D) (1 + b(z/D) D^-omega)`` make ``|a - 2|`` shrink
as ``D`` grows, and the one-omega fit must describe the sizes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class CollapseThresholds:
    """``exponent``: the ``a`` of ``F ~ D^a`` a collapse of ``F/D^2`` means; ``min_sizes``:
    the fewest sizes (two pairs: a drift of ``a`` needs three)."""

    exponent: float = 2.0
    min_sizes: int = 3


RULE = """
design H0 = c D (every size starts at the same z0/D); F/D^2 at z/D = {at} (those inside every
size's window), {pct:g} % bootstrap intervals over runs (each size resampled on its own);
a = dln F/dln D between consecutive sizes at each z/D; inconclusive with fewer than
{t.min_sizes} sizes; supported if at every z/D the largest two sizes' interval of a contains
{t.exponent:g}; partly supported (corrections to scaling) if, at every z/D where it does not,
|a - {t.exponent:g}| shrinks from the pair below to the largest pair (the interval of the change
lies below 0) and the one-omega fit F/D^2 = y(z/D) (1 + b(z/D) D^-omega) is not rejected
(chi^2 p-value >= {p:g}, omega inside its search range); not supported otherwise. The relative
spread std/mean across sizes, the effective size D + d0 and the fixed-H0 chi^2 are reported,
not decided
"""


def _arr(x):
    """``x`` as floats, None (a missing value in JSON) as NaN."""
    return np.array(x, dtype=float)


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.similar_z_D), "pct": 100 * cfg.level,
            "p": round(1 - cfg.level, 6)}


def _fss_verdict(t, f, cfg):
    """The verdict on the finite-size scaling section ``f`` and what it rests on."""
    a = _arr(f["a"])
    lo, hi = _arr(f["a_ci"][0]), _arr(f["a_ci"][1])
    if len(f["sizes"]) < t.min_sizes or a.ndim < 2 or a.shape[1] == 0:
        return Verdict.INCONCLUSIVE, f" (fewer than {t.min_sizes} sizes)"
    holds = (lo[:, -1] <= t.exponent) & (t.exponent <= hi[:, -1])
    if np.all(holds):
        return Verdict.SUPPORTED, ""
    shrink = _arr(f["drift_change_ci"][1]) < 0
    fit_ok = (f.get("omega") is not None and not f["at_bound"]
              and num(f["p_value"]) >= 1 - cfg.level)
    if np.all(shrink[~holds]) and fit_ok:
        return Verdict.PARTLY, " (a drifts towards 2 as D grows: corrections to scaling)"
    return Verdict.NOT_SUPPORTED, ""


def _fss_text(f, z_D):
    a, lo, hi = _arr(f["a"]), _arr(f["a_ci"][0]), _arr(f["a_ci"][1])
    sizes = [int(D) for D in f["sizes"]]
    parts = []
    for i, q in enumerate(z_D):
        pairs = ", ".join(f"{sizes[j]}-{sizes[j + 1]}: {fmt(a[i, j], 3)} "
                          f"{fmt_ci([lo[i, j], hi[i, j]], 3)}" for j in range(a.shape[1]))
        parts.append(f"z/D {q:g}: a {pairs}")
    text = "F ~ D^a at fixed z/D, " + "; ".join(parts)
    if f.get("omega") is not None:
        text += (f"; one-omega fit: omega = {fmt(num(f['omega']), 2)} "
                 f"{fmt_ci(f['omega_ci'], 2)}{' (at its bound)' if f['at_bound'] else ''}, "
                 f"chi^2 {fmt(num(f['chi2']), 1)} / {f['dof']} dof "
                 f"(p {fmt(num(f['p_value']), 3)})")
    return text


def decide(t, s, res, cfg):
    fixed = res.collapse
    f = s.fss
    if f is None:
        verdict, detail = Verdict.INCONCLUSIVE, " (no finite-size scaling measured)"
    else:
        verdict, detail = _fss_verdict(t, f, cfg)
    spreads = ", ".join(f"{fmt(100 * num(v), 1)} %" for v in s.spread)
    meas = (f"H0 = {s.H0_over_D} D, D = {', '.join(map(str, s.sizes))}"
            + (f"; {_fss_text(f, s.z_D)}" if f else "")
            + f"; spread of F/D^2 at z/D = {', '.join(f'{q:g}' for q in s.z_D)}: {spreads}")
    eff = s.effective
    if eff:
        meas += (f"; with D + d0 (d0 = {fmt(num(eff['d0']), 2)}): "
                 + ", ".join(f"{fmt(100 * num(v), 1)} %" for v in eff["spread"]))
    if fixed:
        meas += (f"; fixed H0 (experiment-like): chi^2/pt {fmt(num(fixed.quality), 1)}, "
                 f"rms spread {fmt(100 * num(fixed.spread), 1)} %")
    numbers = {"fixed_H0": {k: getattr(fixed, k, None) for k in ("quality", "spread", "onset_D")},
               "H0_over_D": s.H0_over_D, "sizes": s.sizes, "z_D": s.z_D,
               "value": s.value, "value_ci": s.value_ci,
               "spread": s.spread, "spread_ci": s.spread_ci,
               "deviation_from_largest": s.deviation,
               "d0": eff["d0"] if eff else None,
               "spread_effective": eff["spread"] if eff else None}
    if f:
        numbers.update({k: f.get(k) for k in ("a", "a_ci", "drift_change", "drift_change_ci",
                                              "omega", "omega_ci", "chi2", "dof", "p_value",
                                              "at_bound", "y_inf", "b")})
    interval = "a per pair above; spread " + ", ".join(
        fmt_ci([lo, hi], 3) for lo, hi in zip(s.spread_ci[0], s.spread_ci[1])) \
        + f" ({100 * cfg.level:g} %)"
    return Decision(verdict, meas, interval, numbers, detail)


#: Decided by finite-size scaling of the similar design (see the rule).
COLLAPSE = Claim("collapse", statement="F/D^2 collapses as a function of z/D",
                 paper="data collapse, as in the experiment (Fig. 3)", template=RULE,
                 decide=decide, thresholds=CollapseThresholds(), values=values)
