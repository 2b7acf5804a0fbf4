"""Everything the analysis layer says about an ensemble, as one JSON-able result.

:func:`analyze` takes the results of an ensemble (Datasets from
:func:`tetrisdrag.sweep.load_sweep`, results files, or a directory of them),
selects the runs (:mod:`.selection`), sets each size's depth window
(:mod:`.windows`, in the history section) and runs every section the data
support (:mod:`.sections`), with the settings of one
:class:`~.config.AnalysisConfig`; :class:`~.results.AnalysisResults` holds
the numbers. :func:`~.claims.claims` turns them into verdicts on the paper's
claims; :func:`format_table` prints them for a terminal.

Examples
--------
>>> from tetrisdrag.sweep import load_sweep                 # doctest: +SKIP
>>> res = analyze(load_sweep("results"))                   # doctest: +SKIP
>>> print(format_table(res))                               # doctest: +SKIP
>>> json.dumps(res.to_dict())                              # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import textwrap
from collections import Counter

import numpy as np

from ._format import fmt as _fmt
from ._format import fmt_ci as _ci
from ._format import num as _f
from .claims import claims
from .config import AnalysisConfig
from .results import AnalysisResults, plain
from .sections.collapse import collapse
from .sections.context import Context
from .sections.exponents import lambda_
from .sections.fluctuations import fluctuations
from .sections.force import force, heave, immersion
from .sections.history import history, windows_summary
from .sections.interface import interface
from .sections.stickslip import stickslip
from .sections.tracers import tracers
from .selection import attr, select_runs

__all__ = ["AnalysisConfig", "AnalysisResults", "analyze", "claims", "format_table", "plain"]

#: The extras the ensemble summary counts: (name, the variable that records it).
EXTRAS = (("interface", "interface_y"), ("tracers", "tracer_x"), ("surface", "surface_y"),
          ("wake", "wake_void"))


def _per_size_and_h0(sel, value):
    return {f"D={D} H0={h}": value([d for d in sel.by_h0[h] if int(attr(d, "D")) == D])
            for h in sorted(sel.by_h0) for D in sel.sizes(h)}


def _ensemble(ctx) -> dict:
    sel = ctx.selection
    extras_of = {}
    for ds in sel.primary:
        for name, var in EXTRAS:
            if var in ds.variables:
                extras_of.setdefault(name, Counter())[int(attr(ds, "D"))] += 1
    return {
        "family": sel.family, "primary_H0": sel.primary_H0, "sizes": ctx.sizes,
        "runs": _per_size_and_h0(sel, len),
        "seeds": _per_size_and_h0(sel, lambda dss: sorted(int(attr(d, "seed")) for d in dss)),
        "h_s_mean": {str(D): float(np.mean([r.h_s for r in g])) for D, g in ctx.groups.items()},
        "extras": {name: {str(D): n for D, n in sorted(c.items())}
                   for name, c in extras_of.items()},
        "n_runs": sel.n_runs, "ignored": sel.ignored,
    }


def _checks(ctx, force_, history_) -> dict:
    out = {"F_over_D2_at_z_D_10": {str(D): force_["F_over_D2"][str(D)]["10.0"]
                                   for D in ctx.sizes}}
    if history_:
        out["history_points"] = {D: {h: c["points"] for h, c in e["comparisons"].items()}
                                 for D, e in history_.items()}
    return out


def analyze(datasets, config: AnalysisConfig | None = None, *, progress=None,
            **settings) -> AnalysisResults:
    """Every analysis the ensemble supports.

    Parameters
    ----------
    datasets : sequence of Dataset or paths, or a directory
        Results of the runs (see :func:`~.selection.load_results`).
    config : AnalysisConfig, optional
        The settings; default :class:`~.config.AnalysisConfig()`.
    progress : callable, optional
        Called with a short string as each section starts.
    **settings
        Fields of :class:`~.config.AnalysisConfig` that replace the
        config's (``n_boot=50``, ...).

    Returns
    -------
    AnalysisResults

    Raises
    ------
    ValueError
        If there are no results, or none that finished.
    """
    cfg = dataclasses.replace(config or AnalysisConfig(), **settings)
    say = progress or (lambda s: None)
    ctx = Context.of(select_runs(datasets), cfg)
    ensemble = _ensemble(ctx)
    say("mean force")
    force_ = force(ctx)
    say("history")
    history_ = history(ctx)
    ensemble.update(windows_summary(ctx))
    sections = {}
    for name, fn in (("collapse", collapse), ("exponents", lambda_),
                     ("immersion depth", immersion), ("interface", interface),
                     ("fluctuations", fluctuations), ("stick-slip", stickslip),
                     ("heave", heave), ("tracers", tracers)):
        say(name)
        sections[name] = fn(ctx)
    return AnalysisResults(
        ensemble=ensemble, force=force_, collapse=sections["collapse"], history=history_,
        immersion=sections["immersion depth"], lambda_=sections["exponents"],
        interface=sections["interface"], fluctuations=sections["fluctuations"],
        stickslip=sections["stick-slip"], heave=sections["heave"], tracers=sections["tracers"],
        checks=_checks(ctx, force_, history_), notes=ctx.notes,
        config=dataclasses.asdict(cfg))


# -- text ------------------------------------------------------------------------------

def format_table(res: AnalysisResults, width: int = 100) -> str:
    """A readable summary of the results for a terminal."""
    r = res.to_dict() if isinstance(res, AnalysisResults) else res
    e = r["ensemble"]
    depths = AnalysisConfig.from_dict(r.get("config")).table_depths_D
    lines = [f"ensemble: {e['n_runs']} runs, W={e['family']['W']}, primary H0={e['primary_H0']}, "
             f"sizes D={', '.join(map(str, e['sizes']))}"]
    for k, n in e["runs"].items():
        lines.append(f"  {k}: {n} runs")
    if e["extras"]:
        lines.append("  extras: " + "; ".join(
            f"{name} ({', '.join(f'D={D}: {n}' for D, n in c.items())})"
            for name, c in e["extras"].items()))
    lines.append("depth windows (z):")
    for D, w in e["window"].items():
        lines.append(f"  D={D}: " + ("none" if w["z"] is None else
                                     f"{_fmt(w['z'][0], 1)} .. {_fmt(w['z'][1], 1)}")
                     + (" (history-checked)" if w["history_checked"] else
                        " (default; history not checked)"))
    lines.append("")
    lines.append("F/D^2 at z/D =   " + "".join(f"{q:>16g}" for q in depths))
    for D, row in r["force"]["F_over_D2"].items():
        lines.append(f"  D={D:<4}         " + "".join(
            f"{_fmt(_f(v[0]), 2):>9} +-{_fmt(_f(v[1]), 2):<5}" if v[0] is not None
            else f"{'':>16}" for v in row.values()))
    lam = r.get("lambda_") or {}
    if lam.get("local"):
        lines.append("lambda_eff at z/D =" + "".join(f"{q:>16g}" for q in depths))
        for D, e2 in lam["local"].items():
            cells = []
            for q in depths:
                a = e2["at"].get(str(q))
                cells.append(f"{'':>16}" if not a or a["lambda_eff"] is None else
                             f"{a['lambda_eff']:>9.3f} {'+-' + format(((a['upper'] or 0) - (a['lower'] or 0)) / 2, '.3f'):<6}"
                             + ("" if a["trusted"] else "*"))
            lines.append(f"  D={D:<4}           " + "".join(cells))
        lines.append("  (band: 68 % bootstrap; * outside the trusted window)")
    if lam.get("windowed"):
        lines.append("windowed power laws (95 % bootstrap):")
        for w in lam["windowed"]:
            lines.append(f"  D={w['D']:<3} z/D {w['window_z_D'][0]:6.1f}-{w['window_z_D'][1]:<6.1f} "
                         f"lambda = {w['lambda']:.3f} {_ci(w['ci'])}"
                         + ("" if w["history_checked"] else "  (history not checked)"))
    if lam.get("two_term"):
        t = lam["two_term"]
        lines.append(f"two-term fit c1 D z + c2 z^2: c1 = {t['c1']:.4f} +- {t['c1_se']:.4f}, "
                     f"c2 = {t['c2']:.5f} +- {t['c2_se']:.5f}, chi^2/dof = {t['chi2_red']:.2f}")
    h = r.get("history")
    if h:
        lines.append("history (curves from different H0):")
        for D, ent in h.items():
            for hh, cmp in ent["comparisons"].items():
                w = cmp["window"]
                lines.append(f"  D={D}, H0 {ent['H0'][0]} vs {hh}: agree for z in "
                             + ("none" if w is None else f"[{w[0]:.1f}, {w[1]:.1f}]")
                             + f" ({_fmt(100 * _f(cmp['fraction_agree']), 0)} % of bins within 2 se)")
                for zq, pts in cmp["points"].items():
                    a, b = pts[str(ent["H0"][0])], pts[hh]
                    if a[0] is not None and b[0] is not None:
                        lines.append(f"    <F>(z={float(zq):g}) = {a[0]:.1f} +- {a[1]:.1f} vs "
                                     f"{b[0]:.1f} +- {b[1]:.1f}")
                for hk, f in (cmp.get("fits") or {}).items():
                    if f:
                        lines.append(f"    H0={hk}: lambda = {f['lambda']:.3f} {_ci(f['ci'])} "
                                     f"in z {f['window_z'][0]:.1f}-{f['window_z'][1]:.1f}")
    lines.append("")
    lines.append("claims:")
    for c in claims(res):
        lines.append(f"* {c.claim}: {c.verdict.upper()}")
        lines += textwrap.wrap(f"measured: {c.measured}", width, initial_indent="    ",
                               subsequent_indent="      ")
        lines += textwrap.wrap(f"interval: {c.interval}", width, initial_indent="    ",
                               subsequent_indent="      ")
    if r.get("notes"):
        lines.append("")
        lines += ["note: " + n for n in r["notes"]]
    return "\n".join(lines)
