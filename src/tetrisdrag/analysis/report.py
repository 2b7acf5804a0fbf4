"""Everything the analysis layer says about an ensemble, as one JSON-able result.

:func:`analyze` takes the results of an ensemble (Datasets from
:func:`tetrisdrag.sweep.load_sweep`, results files, or a directory of them),
selects the runs (:mod:`.selection`), sets each size's depth window once
(the windows stage, :mod:`.sections.history`) and computes every study of
the registry (:data:`.registry.STUDIES`), with the settings of one
:class:`~.config.AnalysisConfig`; :class:`~.results.AnalysisResults` holds
the numbers. :func:`~.registry.claims` turns them into verdicts on the
paper's claims; :func:`~.text.format_table` prints them for a terminal.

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

from .config import AnalysisConfig
from .parallel import can_share, compute_shared
from .registry import STUDIES, claims
from .results import AnalysisResults, plain
from .sections.context import Context
from .selection import select_runs
from .text import format_table

__all__ = ["AnalysisConfig", "AnalysisResults", "analyze", "claims", "format_table", "plain"]

#: The extras the ensemble summary counts: (name, the variable that records it).
EXTRAS = (("interface", "interface_y"), ("tracers", "tracer_x"), ("surface", "surface_y"),
          ("wake", "wake_void"))


def _per_size_and_h0(sel, value):
    return {f"D={D} H0={h}": value([r for r in sel.by_h0[h] if r.D == D])
            for h in sorted(sel.by_h0) for D in sel.sizes(h)}


def _ensemble(ctx) -> dict:
    sel = ctx.selection
    extras_of = {}
    for run in sel.primary:
        for name, var in EXTRAS:
            if run.has(var):
                extras_of.setdefault(name, Counter())[run.D] += 1
    return {
        "family": sel.family, "primary_H0": sel.primary_H0, "sizes": ctx.sizes,
        "runs": _per_size_and_h0(sel, len),
        "seeds": _per_size_and_h0(sel, lambda runs: sorted(r.seed for r in runs)),
        "h_s_mean": {str(D): float(np.mean([r.h_s for r in g])) for D, g in ctx.groups.items()},
        "extras": {name: {str(D): n for D, n in sorted(c.items())}
                   for name, c in extras_of.items()},
        "n_runs": sel.n_runs, "ignored": sel.ignored,
    }


def _checks(ctx, sections) -> dict:
    force_, history_ = sections.get("force"), sections.get("history")
    out = {"F_over_D2_at_z_D_10": {str(D): force_.F_over_D2[str(D)]["10.0"]
                                   for D in ctx.sizes}} if force_ else {}
    if history_:
        out["history_points"] = {D: {h: c["points"] for h, c in e["comparisons"].items()}
                                 for D, e in history_.sizes.items()}
    return out


def _compute(ctx, studies, say, workers=1) -> dict:
    """``{key: section}`` of every study, in order; a missing ensemble is noted."""
    studies = [s for s in studies if s.compute is not None]
    shared = compute_shared(ctx, studies, workers, say) if can_share(studies, workers) else {}
    out = {}
    for s in studies:
        if s.key in shared:
            out[s.key], notes = shared[s.key]
            ctx.notes.extend(notes)
        else:
            say(s.label)
            out[s.key] = s.compute(ctx)
        if out[s.key] is None and s.empty_note:
            ctx.notes.append(f"{s.label}: no such ensemble among the runs; the {s.key} "
                             f"section is empty")
    return out


def analyze(datasets, config: AnalysisConfig | None = None, *, progress=None,
            studies=STUDIES, workers: int = 1, **settings) -> AnalysisResults:
    """Every analysis the ensemble supports.

    Parameters
    ----------
    datasets : sequence of Dataset or paths, or a directory
        Results of the runs (see :func:`~.selection.load_results`).
    config : AnalysisConfig, optional
        The settings; default :class:`~.config.AnalysisConfig()`.
    progress : callable, optional
        Called with a short string as each study starts.
    studies : sequence of Study
        What to compute (default: the registry).
    workers : int, default 1
        Processes computing the studies side by side (the sections are the
        same for any number: :mod:`.parallel`).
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
    say("depth windows")
    ctx = Context.of(select_runs(datasets), cfg)
    ensemble = {**_ensemble(ctx), **ctx.windows.summary()}
    sections = _compute(ctx, studies, say, workers)
    return AnalysisResults(ensemble=ensemble, checks=_checks(ctx, sections), notes=ctx.notes,
                           config=dataclasses.asdict(cfg), sections=sections)
