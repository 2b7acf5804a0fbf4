"""The collapse claim's rule: finite-size scaling of synthetic runs of known answer."""

import numpy as np
import pytest

from tetrisdrag.analysis.claims.collapse import COLLAPSE, CollapseThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.runs import Run
from tetrisdrag.analysis.results import AnalysisResults, plain
from tetrisdrag.analysis.sections.studies import _size_spread
from tetrisdrag.analysis.sections.study_results import SimilarSection

CFG = AnalysisConfig(n_boot=100)


def _section(make_runs, sizes, mean_F, n_runs=20, seed=0):
    runs = [Run.from_dataset(ds) for ds in make_runs(sizes, n_runs, mean_F, seed=seed)]
    sec = _size_spread(runs, CFG, CFG.similar_z_D)
    return dict(sec, H0_over_D=40)


def _verdict(sec, claim=COLLAPSE):
    return claim.decide(claim.thresholds, SimilarSection.from_plain(plain(sec)),
                        AnalysisResults(), CFG)


def exact(z, D):
    return 0.5 * z**2


def corrected(z, D):
    return 0.5 * z**2 * (1 + 2.0 / D)


def power(z, D):
    return 0.5 * z**2 * D**-0.3


@pytest.mark.parametrize("mean_F, sizes, verdict", [
    (exact, (2, 4, 8), "supported"),
    (corrected, (2, 4, 8, 16), "partly supported"),
    (power, (2, 4, 8), "not supported"),
    (power, (4, 8), "inconclusive"),          # two sizes: no drift to measure
])
def test_collapse_rule_on_synthetic_runs(make_runs, mean_F, sizes, verdict):
    d = _verdict(_section(make_runs, sizes, mean_F))
    assert d.verdict.value == verdict
    assert len(d.numbers["a"]) == len(d.numbers["z_D"]) and "spread" in d.numbers


def test_the_fit_finds_the_correction_exponent(make_runs):
    d = _verdict(_section(make_runs, (2, 4, 8, 16), corrected))
    lo, hi = d.numbers["omega_ci"]
    assert lo < 1.0 < hi and "one-omega fit: omega" in d.measured
    assert np.all(np.array(d.numbers["a"])[:, -1] < 2)


def test_rule_and_decision_share_the_exponent(make_runs):
    sec = _section(make_runs, (2, 4, 8), power)
    other = COLLAPSE.with_thresholds(CollapseThresholds(exponent=1.7))
    assert _verdict(sec, other).verdict.value == "supported"
    assert "contains 1.7" in other.rule(CFG) and "fewer than 3 sizes" in other.rule(CFG)
    assert "z/D = 5, 10" in COLLAPSE.rule(AnalysisConfig(similar_z_D=(5.0, 10.0)))
    assert "10 %" not in COLLAPSE.rule(CFG)
