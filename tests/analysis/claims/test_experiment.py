"""The experiment's row: the model's exponent beside 1.6, a comparison decided by the
intervals."""

import pytest

from tetrisdrag.analysis.claims.experiment import EXPERIMENT
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import AnalysisResults


def _row(cis, level=0.95):
    whole = {str(D): {"lambda": sum(ci) / 2, "ci": list(ci), "window_z_D": [2.0, 50.0],
                      "history_checked": True} for D, ci in zip((2, 4, 8), cis)}
    return EXPERIMENT.row(AnalysisResults.from_dict(
        {"config": {"level": level}, "lambda_": {"whole_window": whole}}), "experiment")


@pytest.mark.parametrize("cis, said", [
    ([(1.7, 1.9), (1.65, 1.8)], "model steeper than the experiment"),
    ([(1.2, 1.4), (1.0, 1.5)], "model shallower than the experiment"),
    ([(1.5, 1.7), (1.2, 1.4)], "mixed: some sizes consistent with 1.6 or on either side")])
def test_the_comparison_follows_the_intervals(cis, said):
    r = _row(cis)
    assert r.verdict == f"comparison: {said}"
    assert r.numbers["sizes"]["2"]["ci"] == list(cis[0])


def test_the_interval_names_the_configs_level():
    assert _row([(1.7, 1.9)], level=0.9).interval == "90 % percentile bootstrap over runs"
    assert "excludes 1.6" in EXPERIMENT.rule(AnalysisConfig())
