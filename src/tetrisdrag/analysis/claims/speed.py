"""The relaxation cap as a finite drive speed (the paper's proposed extension): a comparison."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class SpeedThresholds:
    """``fit_p``: the least p-value of the law's chi^2 for it to fit; ``slow``, ``fast``:
    the caps whose paired ratios are compared for a non-monotonic response (the slower
    drive, the larger cap, lifting more than the faster)."""

    fit_p: float = 0.05
    slow: int = 4
    fast: int = 2


RULE = """
<F> at z/D = {at} for each cap c on the sweeps of a step's relaxation (a sweep moves each movable
dimer once, so a cap c is a drive speed v = 1/c lattice steps per sweep), over the uncapped <F>
of the same seeds (the bed is settled without a cap, so the ratio is paired: resamples draw
seeds, {level_pct:g} % percentile bootstrap over seeds), per size; a comparison: the law <F>_v /
<F>_0 = 1 + A v^beta is fitted over the finite caps at each depth with the resamples' standard
errors and fits where its chi^2 has p >= {t.fit_p:g}; the response is not monotonic where a
larger cap's paired ratio exceeds a smaller one's (interval of the difference above 0), and cap
{t.slow} above cap {t.fast} counts as robust where it holds at every size and depth measured
"""


def values(cfg):
    return {"at": ", ".join(f"{q:g}" for q in cfg.study_at_D), "level_pct": 100 * cfg.level}


def _a(x):
    return np.array([[np.nan if v is None else v for v in np.ravel(row)] for row in x], float) \
        if np.ndim(x) > 1 else np.array([np.nan if v is None else v for v in x], float)


def _size(t, D, e, at_D):
    """The size's text, its law per depth, and its cap slow-over-fast difference per depth."""
    p = e.get("paired")
    if not p:
        return f"D={D}: no seeds run at every cap", [], []
    caps, ratio = p["caps"], _a(p["ratio"])
    lo, hi = _a(p["ratio_ci"][0]), _a(p["ratio_ci"][1])
    cols = [f"cap {'none' if c == -1 else c}: "
            + ", ".join(f"{fmt(num(ratio[i, j]), 2)} {fmt_ci([lo[i, j], hi[i, j]], 2)}"
                        for j in range(len(at_D))) for i, c in enumerate(caps[:-1])]
    law = _a(p["law"]), _a(p["law_ci"][0]), _a(p["law_ci"][1])
    fits = [bool(num(pf) >= t.fit_p) for pf in p["p_fit"]]
    laws = [f"z/D = {q:g}: A {fmt(num(law[0][j, 0]), 2)} {fmt_ci([law[1][j, 0], law[2][j, 0]], 2)}, "
            f"beta {fmt(num(law[0][j, 1]), 2)} {fmt_ci([law[1][j, 1], law[2][j, 1]], 2)}, "
            f"chi^2 {fmt(num(p['chi2'][j]), 1)} / {p['dof'][j]} "
            f"({'fits' if fits[j] else 'does not fit'})" for j, q in enumerate(at_D)]
    finite = [c for c in caps if c != -1]
    step = _a(p["step_ci"][0])
    inv = [f"cap {finite[i + 1]} > cap {finite[i]} at z/D = {at_D[j]:g}"
           for i in range(len(finite) - 1) for j in range(len(at_D)) if step[i, j] > 0]
    slow_fast = []
    if t.slow in finite and t.fast in finite and p.get("difference_ci") is not None:
        i, k = caps.index(t.slow), caps.index(t.fast)
        slow_fast = [bool(x > 0) for x in _a(p["difference_ci"][0][i][k])]
    text = (f"D={D} ({p['n_seeds']} seeds): ratio at z/D = {', '.join(f'{q:g}' for q in at_D)}: "
            + "; ".join(cols) + "; law 1 + A v^beta: " + "; ".join(laws)
            + (f"; not monotonic: {', '.join(inv)}" if inv else "; monotonic in the cap"))
    return text, fits, slow_fast


def decide(t, s, res, cfg):
    sizes = s.sizes or {}
    if not sizes:
        return Decision(Verdict.COMPARISON, detail=": n/a (no capped and uncapped runs)")
    at_D = list(s.at_D)
    parts, fits, slow_fast, numbers = [], {}, {}, {"at_z_D": at_D, "H0": s.H0,
                                                     "caps": s.caps, "sizes": {}}
    for D, e in sorted(sizes.items(), key=lambda kv: int(kv[0])):
        text, fits[D], slow_fast[D] = _size(t, D, e, at_D)
        parts.append(text + f"; lambda {', '.join(fmt(num(x), 2) for x in e['exponent'])}, "
                     f"steps cut {', '.join(fmt(100 * num(x), 0) for x in e['capped_fraction'])} %")
        numbers["sizes"][D] = {**{k: e[k] for k in ("caps", "exponent", "exponent_ci",
                                                   "wake_void", "heave", "capped_fraction",
                                                   "sweeps_median")},
                               "paired": e.get("paired"), "law_fits": fits[D],
                               "slow_over_fast": slow_fast[D]}
    fitted = [f"D={D}" for D, f in fits.items() if f and all(f)]
    detail = (f": 1 + A v^beta fits at every depth at {', '.join(fitted)}" if fitted
              else ": no law 1 + A v^beta fits at every depth of a size")
    flags = [x for v in slow_fast.values() for x in v]
    if flags:
        detail += (f"; cap {t.slow} lifts more than cap {t.fast} at every size and depth "
                   "(robust)" if all(flags) else
                   f"; cap {t.slow} above cap {t.fast} at {sum(flags)} of {len(flags)} "
                   "sizes x depths (not robust)" if any(flags) else
                   f"; cap {t.slow} never above cap {t.fast}")
    numbers["robust_slow_over_fast"] = bool(flags) and all(flags)
    return Decision(Verdict.COMPARISON, f"H0={s.H0}: " + " || ".join(parts),
                    f"{100 * cfg.level:g} % percentile bootstrap over seeds, paired across "
                    "caps", numbers, detail)


#: The force's response to a cap on the relaxation (see the rule).
SPEED = Claim("speed", statement="a cap on the relaxation is a finite drive speed",
              paper="velocity tuned by prematurely stopping the relaxation (future work)",
              template=RULE, decide=decide, thresholds=SpeedThresholds(), values=values,
              missing=Decision(Verdict.COMPARISON, detail=": n/a (no capped and uncapped runs)"))
