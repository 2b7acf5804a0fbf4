"""The analysis results as text for a terminal."""

from __future__ import annotations

import textwrap

from ._format import fmt, fmt_ci, num
from .config import AnalysisConfig
from .registry import claims
from .results import AnalysisResults


def _ensemble_lines(e) -> list[str]:
    lines = [f"ensemble: {e['n_runs']} runs, W={e['family']['W']}, "
             f"primary H0={e['primary_H0']}, sizes D={', '.join(map(str, e['sizes']))}"]
    lines += [f"  {k}: {n} runs" for k, n in e["runs"].items()]
    if e["extras"]:
        lines.append("  extras: " + "; ".join(
            f"{name} ({', '.join(f'D={D}: {n}' for D, n in c.items())})"
            for name, c in e["extras"].items()))
    lines.append("depth windows (z):")
    for D, w in e["window"].items():
        lines.append(f"  D={D}: " + ("none" if w["z"] is None else
                                     f"{fmt(w['z'][0], 1)} .. {fmt(w['z'][1], 1)}")
                     + (" (history-checked)" if w["history_checked"] else
                        " (default; history not checked)"))
    return lines


def _lambda_cell(a) -> str:
    if not a or a["lambda_eff"] is None:
        return f"{'':>16}"
    half = ((a["upper"] or 0) - (a["lower"] or 0)) / 2
    return f"{a['lambda_eff']:>9.3f} {'+-' + format(half, '.3f'):<6}" + \
        ("" if a["trusted"] else "*")


def _table_lines(r, depths) -> list[str]:
    lines = ["F/D^2 at z/D =   " + "".join(f"{q:>16g}" for q in depths)]
    for D, row in r["force"]["F_over_D2"].items():
        lines.append(f"  D={D:<4}         " + "".join(
            f"{fmt(num(v[0]), 2):>9} +-{fmt(num(v[1]), 2):<5}" if v[0] is not None
            else f"{'':>16}" for v in row.values()))
    lam = r.get("lambda_") or {}
    if lam.get("local"):
        lines.append("lambda_eff at z/D =" + "".join(f"{q:>16g}" for q in depths))
        for D, e in lam["local"].items():
            lines.append(f"  D={D:<4}           "
                         + "".join(_lambda_cell(e["at"].get(str(q))) for q in depths))
        lines.append("  (band: 68 % bootstrap; * outside the trusted window)")
    if lam.get("windowed"):
        lines.append("windowed power laws (95 % bootstrap):")
        for w in lam["windowed"]:
            lines.append(f"  D={w['D']:<3} z/D {w['window_z_D'][0]:6.1f}-"
                         f"{w['window_z_D'][1]:<6.1f} lambda = {w['lambda']:.3f} "
                         f"{fmt_ci(w['ci'])}"
                         + ("" if w["history_checked"] else "  (history not checked)"))
    if lam.get("two_term"):
        t = lam["two_term"]
        lines.append(f"two-term fit c1 D z + c2 z^2: c1 = {t['c1']:.4f} +- {t['c1_se']:.4f}, "
                     f"c2 = {t['c2']:.5f} +- {t['c2_se']:.5f}, chi^2/dof = {t['chi2_red']:.2f}")
    return lines


def _comparison_lines(D, ent, hh, cmp) -> list[str]:
    w = cmp["window"]
    lines = [f"  D={D}, H0 {ent['H0'][0]} vs {hh}: agree for z in "
             + ("none" if w is None else f"[{w[0]:.1f}, {w[1]:.1f}]")
             + f" ({fmt(100 * num(cmp['fraction_agree']), 0)} % of bins within 2 se)"]
    for zq, pts in cmp["points"].items():
        a, b = pts[str(ent["H0"][0])], pts[hh]
        if a[0] is not None and b[0] is not None:
            lines.append(f"    <F>(z={float(zq):g}) = {a[0]:.1f} +- {a[1]:.1f} vs "
                         f"{b[0]:.1f} +- {b[1]:.1f}")
    for hk, f in (cmp.get("fits") or {}).items():
        if f:
            lines.append(f"    H0={hk}: lambda = {f['lambda']:.3f} {fmt_ci(f['ci'])} "
                         f"in z {f['window_z'][0]:.1f}-{f['window_z'][1]:.1f}")
    return lines


def _claim_lines(res, width) -> list[str]:
    lines = ["claims:"]
    for c in claims(res):
        lines.append(f"* {c.claim}: {c.verdict.upper()}")
        for label, text in (("measured", c.measured), ("interval", c.interval)):
            lines += textwrap.wrap(f"{label}: {text}", width, initial_indent="    ",
                                   subsequent_indent="      ")
    return lines


def format_table(res: AnalysisResults, width: int = 100) -> str:
    """A readable summary of the results for a terminal."""
    r = res.to_dict() if isinstance(res, AnalysisResults) else res
    lines = _ensemble_lines(r["ensemble"]) + [""]
    lines += _table_lines(r, AnalysisConfig.from_dict(r.get("config")).table_depths_D)
    if r.get("history"):
        lines.append("history (curves from different H0):")
        for D, ent in r["history"].items():
            for hh, cmp in ent["comparisons"].items():
                lines += _comparison_lines(D, ent, hh, cmp)
    lines += [""] + _claim_lines(res, width)
    if r.get("notes"):
        lines += [""] + ["note: " + n for n in r["notes"]]
    return "\n".join(lines)
