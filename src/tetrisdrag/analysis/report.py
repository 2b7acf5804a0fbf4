"""Everything the analysis layer says about an ensemble, as one JSON-able result.

:func:`analyze` takes the results of an ensemble (Datasets from
:func:`tetrisdrag.sweep.load_sweep`, results files, or a directory of them),
selects the runs (:mod:`.selection`), sets each size's depth window
(:mod:`.windows`, in the history section) and runs every section the data
support (:mod:`.sections`), with the settings of one
:class:`~.config.AnalysisConfig`; :class:`~.results.AnalysisResults` holds
the numbers. :func:`~.claims.claims` turns them into verdicts on the paper's
claims; :func:`~.text.format_table` prints them for a terminal.

Examples
--------
>>> from tetrisdrag.sweep import load_sweep                 # doctest: +SKIP
>>> res = analyze(load_sweep("results"))                   # doctest: +SKIP
>>> print(format_table(res))                               # doctest: +SKIP
>>> json.dumps(res.to_dict())                              # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
from collections import Counter

import numpy as np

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
from .sections.studies import studies
from .sections.tracers import tracers
from .selection import attr, select_runs
from .text import format_table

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
    study_sections = studies(ctx, say)
    return AnalysisResults(
        ensemble=ensemble, force=force_, collapse=sections["collapse"], history=history_,
        immersion=sections["immersion depth"], lambda_=sections["exponents"],
        interface=sections["interface"], fluctuations=sections["fluctuations"],
        stickslip=sections["stick-slip"], heave=sections["heave"], tracers=sections["tracers"],
        checks=_checks(ctx, force_, history_), notes=ctx.notes,
        config=dataclasses.asdict(cfg), **study_sections)
