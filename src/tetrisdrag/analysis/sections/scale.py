"""The scale study as a registered study: its design, its section, its claims, figures
and page.

The study decides again, at its own scale, the registry's claims its designs
test: the collapse on each finite-size family ``H0 = c D`` (the similar
study's section, computed from the family's runs), and the start dependence
and lambda at fixed ``z / z0`` on the start-depth design (the start-depth
study's section, the exponent section's ``fixed_start``). Each is the same
:class:`~..claims.base.Claim`, its rule, thresholds and words unchanged,
deciding on the section of its own study built from the scale study's runs
(kept in the scale section's ``verdicts``, so that ``analysis.json`` holds
what every verdict read).
"""

from __future__ import annotations

from dataclasses import replace

from .. import claims
from ..designs import scale_sweeps
from ..runs import by_size
from ..scale import (FAMILIES, HISTORY_SIZES, ScaleSection, family_runs, history_runs,
                     scale_study)
from ..scale_text import scale_summary
from ..study import Figure, Intervals, Study
from .exponents import LambdaSection, fixed_start
from .studies import similar_section, start_section
from .study_results import HistoryStudySection, SimilarSection


def verdict_sections(runs: dict, cfg) -> dict:
    """``{"similar": {str(c): section}, "history_study": section, "lambda_": section}``: the
    sections the scale study's claims decide on, from its designs' runs (``runs``:
    :func:`~..scale.design_runs`; None where a design has too few)."""
    similar = {}
    for c in FAMILIES:
        group = family_runs(runs, c)
        similar[str(c)] = similar_section(c, group, cfg) if len(by_size(group)) >= 2 else None
    series = {D: history_runs(runs, D) for D in HISTORY_SIZES}
    series = {D: g for D, g in series.items() if len({r.H0 for r in g}) >= 2}
    starts = {str(D): fs for D, g in series.items() if (fs := fixed_start(g, cfg)) is not None}
    return {"similar": similar, "history_study": start_section(series, cfg),
            "lambda_": {"fixed_start": starts} if starts else None}


def _at_scale(claim, result, *path):
    """``claim`` deciding on the section of type ``result`` at ``path`` in the scale
    section's ``verdicts``; no decision where that design has no section."""
    def decide(t, sec, res, cfg):
        part = sec.verdicts
        for key in path:
            part = (part or {}).get(key)
        if not part:
            return None
        alone = type(res)(config=res.config)    # no section but the scale runs' own
        return claim.decide(t, result.from_plain(part), alone, cfg)
    return replace(claim, decide=decide)


#: The claims the scale study decides again: their words, rules and thresholds are the
#: registry's.
SCALE_CLAIMS = tuple(_at_scale(claims.COLLAPSE, SimilarSection, "similar", str(c))
                     for c in FAMILIES) + (
    _at_scale(claims.HISTORY, HistoryStudySection, "history_study"),
    _at_scale(claims.LAMBDA, LambdaSection, "lambda_"))


def _figure(stem, caption, draw):
    return Figure(stem, caption + " Each ensemble resampled on its own",
                  f"tetrisdrag.plot.scale:{draw}",
                  intervals=(Intervals("bands and error bars", method="percentile"),))


#: Sizes to D = 128 at H0 = 25 D and 50 D, starts to H0 = 6400, the width check, and the
#: column above the object; analysed from whatever of it has finished.
SCALE = Study(
    "scale", "the scale study",
    lambda ctx: scale_study(ctx.selection.finished, ctx.cfg, verdict_sections),
    claims=SCALE_CLAIMS,
    design=lambda W: scale_sweeps(), summary=scale_summary, result=ScaleSection,
    figures=(
        _figure("scale_fss", "F/D^2 against z/D per size for H0 = 25 D and 50 D (bands: "
                "intervals of the mean; dotted: a = 2), with the one-omega fit's limit "
                "y(z/D) where the fit is not rejected; below, the exponent a of F ~ D^a "
                "between consecutive sizes (2 where F/D^2 collapses).", "fss_plot"),
        _figure("scale_history", "per size, <F>(z) from each start H0; F/z^lambda against "
                "z/z0 with lambda from the slope across starts; lambda_eff at fixed z/z0 "
                "per start.", "history_plot"),
        _figure("scale_column", "the column above the object per size and start: its "
                "packing fraction and surface heave against depth, and <F> against the "
                "heave at the tabulated depths.", "column_plot"),
        _figure("scale_width", "F at twice the width over F at the width, less 1, at "
                "fixed depths, per width-check design (flagged where it excludes 0 and "
                "exceeds the agreement tolerance).", "width_plot")))
