"""Claim: the interface is near-linear, alpha near 1 (the paper's Fig. 2).

alpha is fitted with the poweroid's apex tied to the object (a free apex
trades against alpha); a depth resolves alpha only where its interval is
narrow and the fit does not move with its lower cut ``r_min``. The
interface's self-similarity (``z_I / z`` a function of ``r / z`` alone,
which by itself gives ``lambda = 2`` whatever alpha) is tested beside it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._format import fmt, fmt_ci, num
from .base import Claim, Decision, Verdict


@dataclass(frozen=True)
class AlphaThresholds:
    """``band``: "alpha near 1"; an interval no wider than it resolves alpha."""

    band: tuple = (0.8, 1.2)


def _D(f):
    return int(round(f["depth"] / f["depth_D"]))


def _resolves(t, f):
    ti = f["tied"]
    lo, hi = t.band
    return bool(ti["alpha_ci"][1] - ti["alpha_ci"][0] <= hi - lo + 1e-9
                and not ti["moves_with_r_min"])


def _fit_text(t, f):
    ti = f["tied"]
    D = _D(f)
    by = ", ".join(f"{fmt(num(a), 2)}" for a in ti["alpha_by_r_min"].values())
    return (f"D={D}" + (f" H0={f['H0']}" if f.get("H0") else "")
            + (" (history-dependent)" if f.get("history_free") is False else "")
            + f" z/D={fmt(f['depth_D'], 0)}: alpha = {fmt(num(ti['alpha']), 2)} "
            f"{fmt_ci(ti['alpha_ci'], 2)}, from r_min = D + "
            f"{', '.join(f'{float(r) - D:g}' for r in ti['alpha_by_r_min'])}: {by}"
            + (" (moves with r_min beyond its interval)" if ti["moves_with_r_min"] else "")
            + ("" if _resolves(t, f) else " (does not resolve alpha)")
            + f"; free apex {fmt(num(f['alpha']), 2)}")


def _similarity_text(itf):
    parts = []
    for D, e in sorted(itf.sizes.items(), key=lambda kv: int(kv[0])):
        for p in e.get("self_similarity") or []:
            ci = p["offset_ci"]
            lo, hi = num(ci[0]), num(ci[1])      # no interval (None) reads as NaN
            same = lo <= 0 <= hi if lo == lo and hi == hi else None
            parts.append(f"D={D} z/D {fmt(p['z_D'][0], 0)} vs {fmt(p['z_D'][1], 0)}: "
                         f"{fmt(num(p['offset']), 3)} {fmt_ci(ci, 3)}"
                         + ("" if same is None else " (collapse)" if same else " (no collapse)"))
    return "; ".join(parts)


RULE = """
the paper's poweroid z_I(r) = z - A r^alpha with its apex tied to the object's depth z (no free
offset to trade against alpha), fitted to the mean interface at each depth (in the primary runs'
history windows, and in the runs of a size's tallest fill height, flagged where no window is
history-free there) from r = D + {r0:g} (columns lifted in >= {pct:g} % of the steps; depths
with fewer than {cfg.min_interface_columns} such columns are shown but not used); {lvl:g} %
bootstrap interval over runs; a depth resolves alpha if its interval is no wider than
[{t.band[0]:g}, {t.band[1]:g}] and alpha fitted from each r_min = D + {r_mins} stays inside
it; supported if every resolving depth's interval lies in [{t.band[0]:g}, {t.band[1]:g}]; not
supported if some resolving depth's interval lies outside it; inconclusive otherwise (or if no
depth resolves alpha). Reported, not decided: the self-similarity test (the mean difference of
z_I/z between consecutive depths at common r/z, with its interval; 0 where the wedge keeps its
shape, which alone gives lambda = 2 whatever alpha), the free-apex fit, and the relation
lambda = 1 + 1/alpha
"""


def decide(t, itf, res, cfg):
    fits = [f for e in itf.sizes.values() for f in e["fits"] if f.get("tied", {}).get("usable")]
    sim = _similarity_text(itf)
    if not fits:
        return Decision(Verdict.INCONCLUSIVE, ("self-similarity: " + sim) if sim else "n/a")
    lo, hi = t.band
    resolving = [f["tied"] for f in fits if _resolves(t, f)]
    inside = [lo <= f["alpha_ci"][0] and f["alpha_ci"][1] <= hi for f in resolving]
    outside = [f["alpha_ci"][1] < lo or f["alpha_ci"][0] > hi for f in resolving]
    verdict = (Verdict.INCONCLUSIVE if not resolving else Verdict.NOT_SUPPORTED
               if any(outside) else Verdict.SUPPORTED if all(inside)
               else Verdict.INCONCLUSIVE)
    meas = "; ".join(_fit_text(t, f) for f in fits)
    if sim:
        meas += f"; self-similarity, z_I/z deeper less shallower at common r/z: {sim}"
    cons = [f for f in fits if f.get("consistency")]
    if cons:
        meas += "; lambda = 1 + 1/alpha (free apex): " + ", ".join(
            f"{fmt(num(f['consistency']['lambda_pred']), 2)} vs measured "
            f"{fmt(num(f['consistency']['lambda']), 2)}" for f in cons)
    interval = "; ".join(fmt_ci(f["tied"]["alpha_ci"], 2) for f in fits) \
        + f" ({100 * cfg.level:g} %)"
    numbers = {"fits": [{"D": _D(f), "H0": f.get("H0"), "depth_D": f["depth_D"],
                         "alpha": f["tied"]["alpha"], "alpha_ci": f["tied"]["alpha_ci"],
                         "alpha_by_r_min": f["tied"]["alpha_by_r_min"],
                         "moves_with_r_min": f["tied"]["moves_with_r_min"],
                         "resolves": _resolves(t, f), "alpha_free": f["alpha"],
                         "alpha_free_ci": f["alpha_ci"]} for f in fits],
               "self_similarity": {D: e.get("self_similarity") for D, e in itf.sizes.items()}}
    return Decision(verdict, meas, interval, numbers)


def values(cfg):
    return {"pct": 100 * cfg.interface_min_fraction,
            "r0": cfg.interface_r_mins[0], "lvl": 100 * cfg.level,
            "r_mins": ", ".join(f"{x:g}" for x in cfg.interface_r_mins)}


#: Tested on the tied poweroid at the depths that resolve alpha.
ALPHA = Claim("alpha", statement="near-linear interface (alpha near 1)",
              paper="interface almost linear, alpha ~ 1; lambda = 1 + 1/alpha", template=RULE,
              decide=decide, thresholds=AlphaThresholds(), values=values)
