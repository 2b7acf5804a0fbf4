"""The scale study's claims: the registry's claims, deciding on sections built from its
designs; the claims table lists a decision of each."""

import dataclasses

import numpy as np

from tetrisdrag.analysis import Run
from tetrisdrag.analysis import claims as registered
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.designs import lattice_width
from tetrisdrag.analysis.registry import claims
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.scale import ScaleSection, design_runs
from tetrisdrag.analysis.sections.scale import SCALE, SCALE_CLAIMS, verdict_sections
from tetrisdrag.analysis.sections.study_results import SimilarSection

CFG = AnalysisConfig(n_boot=40)


def _run(rng, D, H0, seed, mean, extras=None):
    """A run of the scale design's width from ``H0`` with force ``mean(z)`` and 1 % noise."""
    h_s = H0 - rng.uniform(0, 1)
    z = h_s - 2 * D - 2.0 * np.arange(int(H0 // 2) - 2 * D)
    F = mean(z) * (1 + 0.01 * rng.normal(size=len(z)))
    return Run(z=z, F=F, D=D, h_s=h_s, H0=H0, W=lattice_width(H0, D), seed=seed,
               extras=extras(z) if extras else {})


def _family(c, amp, sizes=(2, 4, 8, 16), n=6, a=2.0):
    """The family ``H0 = c D`` with ``F/D^2 = 0.4 (z/D)^2 D^(a - 2) (1 + amp D^-1/2)``."""
    rng = np.random.default_rng(c)
    return [_run(rng, D, c * D, s,
                 lambda z, D=D: 0.4 * z**2 * D ** (a - 2) * (1 + amp * D**-0.5))
            for D in sizes for s in range(n)]


def _starts(D=4, starts=(200, 400, 800), n=6, forgets=True, lam=2.1):
    """Runs of the start-depth design (the column recorded) from each start:
    ``F = z^lam``, or ``z^lam (2 - z / z0)`` if the force remembers its start."""
    rng = np.random.default_rng(D)

    def column(z):
        return {"column_sites": np.full(len(z), 100), "column_covered": np.full(len(z), 90),
                "column_surface": np.zeros(len(z)), "column_surface0": np.zeros(len(z))}
    return [_run(rng, D, H0, s, (lambda z: z**lam) if forgets else
                 (lambda z: z**lam * (2 - z / z[0])), extras=column)
            for H0 in starts for s in range(n)]


def _results(runs, **sections):
    sec = ScaleSection(level=CFG.level, n_boot=CFG.n_boot, interval="percentile",
                       agree_rel=CFG.scale_agree_rel, inventory=[], missing=[], fss={},
                       history={}, width={}, column={},
                       verdicts=verdict_sections(design_runs(runs), CFG))
    return AnalysisResults(config=dataclasses.asdict(CFG), sections={"scale": sec, **sections})


def test_the_scale_claims_are_the_registry_claims_unchanged():
    assert SCALE.claims == SCALE_CLAIMS
    originals = {"collapse": registered.COLLAPSE, "history": registered.HISTORY,
                 "lambda": registered.LAMBDA}
    assert [c.key for c in SCALE_CLAIMS] == ["collapse", "collapse", "history", "lambda"]
    for c in SCALE_CLAIMS:
        o = originals[c.key]
        assert (c.statement, c.paper, c.template, c.thresholds, c.values) == \
            (o.statement, o.paper, o.template, o.thresholds, o.values)
        assert c.rule(CFG) == o.rule(CFG)


def test_a_collapse_at_scale_is_the_collapse_claim_on_the_family():
    exact, corrected = _family(50, 0.0), _family(25, 3.0)
    res = _results(exact + corrected)
    rows = claims(res, studies=(SCALE,))
    assert [r.study for r in rows] == ["scale"] * 4
    by_c = {r.measured.split(",")[0]: r for r in rows if r.key == "collapse"}
    assert by_c["H0 = 50 D"].verdict == "supported"             # F/D^2 independent of D
    assert by_c["H0 = 25 D"].verdict.startswith("partly supported")  # a -> 2 as D^-1/2
    other = claims(_results(_family(25, 0.0, a=2.3)), studies=(SCALE,))
    assert other[0].measured.startswith("H0 = 25 D")
    assert other[0].verdict == "not supported"                  # F ~ D^2.3 at fixed z/D
    # the same decision as the claim's own on the section the family gives
    sec = SimilarSection.from_plain(res.scale.verdicts["similar"]["50"])
    direct = registered.COLLAPSE.decide(registered.COLLAPSE.thresholds, sec,
                                        AnalysisResults(config=res.config), CFG)
    assert (direct.text, direct.measured, direct.interval) == \
        (by_c["H0 = 50 D"].verdict, by_c["H0 = 50 D"].measured, by_c["H0 = 50 D"].interval)


def test_the_start_dependence_at_scale_is_decided_on_the_start_depth_design():
    forgets = {r.key: r.verdict for r in claims(_results(_starts()), studies=(SCALE,))}
    remembers = {r.key: r.verdict
                 for r in claims(_results(_starts(forgets=False)), studies=(SCALE,))}
    assert forgets["history"] == "supported" and remembers["history"] == "not supported"
    # lambda_eff at fixed z/z0 is lambda whatever the start's memory
    assert forgets["lambda"] == remembers["lambda"] == "supported"
    low = {r.key: r.verdict for r in claims(_results(_starts(lam=1.5)), studies=(SCALE,))}
    assert low["lambda"] == "not supported"             # below 2, and not rising
    assert remembers["collapse"] == "inconclusive"      # no family: no decision, one row


def test_a_claim_two_studies_decide_has_a_row_for_each_decision():
    runs = _family(50, 0.0)
    mine = verdict_sections(design_runs(runs), CFG)["similar"]["50"]
    both = _results(runs, similar=mine)
    rows = [(r.key, r.study) for r in claims(both) if r.key == "collapse"]
    assert rows == [("collapse", "similar"), ("collapse", "scale")]
    # the scale study's second family has no runs: no row of its own, the others decided
    alone = [(r.key, r.study) for r in claims(AnalysisResults(config=both.config,
                                                              sections={"similar": mine}))]
    assert ("collapse", "scale") not in alone and alone.count(("collapse", "similar")) == 1
    none = [r.key for r in claims(AnalysisResults(config=both.config))]
    assert none.count("collapse") == 1 and none.count("history") == 1
