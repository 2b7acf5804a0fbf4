"""Claim: the interface is near-linear, alpha near 1 (the paper's Fig. 2)."""

from __future__ import annotations

from dataclasses import dataclass

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class AlphaThresholds:
    """``band``: "alpha near 1"; an interval no wider than it resolves alpha."""

    band: tuple = (0.8, 1.2)


def _fit_text(f):
    c = f.get("consistency")
    D = int(round(f["depth"] / f["depth_D"]))
    return (f"D={D}"
            + (f" H0={f['H0']}" if f.get("H0") else "")
            + (" (history-dependent)" if f.get("history_free") is False else "")
            + f" z/D={fmt(f['depth_D'], 0)}: alpha = {fmt(num(f['alpha']), 2)}"
            + (f" [{fmt(num(f['alpha_alt_r_min']), 2)} from r > D + "
               f"{f['alt_r_min'] - D - 1:g}]" if f.get("alpha_alt_r_min") is not None else "")
            + (f" (relation lambda = 1 + 1/alpha: {fmt(num(c['lambda_pred']), 2)} vs measured "
               f"{fmt(num(c['lambda']), 2)}, {'holds' if c['consistent'] else 'fails'})"
               if c else ""))


RULE = """
poweroid z_I(r) = z0 - A r^alpha fitted to the mean interface at each depth (in the primary
runs' history windows, and in the runs of a size's tallest fill height, flagged where no window
is history-free there) (columns r > D lifted in >= {pct:g} % of the steps; depths with fewer than
{cfg.min_interface_columns} such columns are shown but not used); 95 % bootstrap interval over
runs; a depth resolves alpha if its interval is no wider than [{t.band[0]:g}, {t.band[1]:g}];
supported if every resolving depth's interval lies in [{t.band[0]:g}, {t.band[1]:g}]; not
supported if some resolving depth's interval lies outside it; inconclusive otherwise (or if no
depth resolves alpha)
"""


def decide(t, itf, res, cfg):
    fits = [f for e in itf.values() for f in e["fits"] if f.get("usable")]
    if not fits:
        return Decision(Verdict.INCONCLUSIVE)
    lo, hi = t.band
    resolving = [f for f in fits if f["alpha_ci"][1] - f["alpha_ci"][0] <= hi - lo + 1e-9]
    inside = [lo <= f["alpha_ci"][0] and f["alpha_ci"][1] <= hi for f in resolving]
    outside = [f["alpha_ci"][1] < lo or f["alpha_ci"][0] > hi for f in resolving]
    verdict = (Verdict.INCONCLUSIVE if not resolving else Verdict.NOT_SUPPORTED
               if any(outside) else Verdict.SUPPORTED if all(inside)
               else Verdict.INCONCLUSIVE)
    Ds = sorted({int(D) for D in itf})
    meas = "; ".join(_fit_text(f) for f in fits) + f" (D = {', '.join(map(str, Ds))})"
    if any(f.get("consistency") for f in fits):
        meas += ("; the verdict is on alpha alone, the relation lambda = 1 + 1/alpha is "
                 "reported beside it")
    interval = "; ".join(f"{fmt_ci(f['alpha_ci'], 2)}" for f in fits) + " (95 %)"
    numbers = {"fits": [{"D": int(round(f["depth"] / f["depth_D"])), "H0": f.get("H0"),
                         "depth_D": f["depth_D"], "alpha": f["alpha"],
                         "alpha_ci": f["alpha_ci"],
                         "resolves": f["alpha_ci"][1] - f["alpha_ci"][0] <= hi - lo + 1e-9}
                        for f in fits]}
    return Decision(verdict, meas, interval, numbers)


def values(cfg):
    return {"pct": 100 * cfg.interface_min_fraction}


#: Tested on the poweroid fits that have enough columns; a fit whose interval is
#: wider than the band cannot resolve alpha and does not count.
ALPHA = Claim("alpha", statement="near-linear interface (alpha near 1)",
              paper="interface almost linear, alpha ~ 1; lambda = 1 + 1/alpha", template=RULE,
              decide=decide, thresholds=AlphaThresholds(), values=values)
