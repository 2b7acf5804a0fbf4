"""The stick-slip section and its rule on runs of known answer."""

from types import SimpleNamespace

import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.claims.stickslip import STICKSLIP
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import plain
from tetrisdrag.analysis.sections.stickslip import stickslip

CFG = AnalysisConfig(n_boot=100, n_surrogates=199)


def _run(rng, D, coupled, n=300):
    """Force ~ 100 D with one-step drops at random slips; the void shrinks at random steps
    (30 %) and, where ``coupled``, in every slip's step."""
    F = rng.poisson(100 * D, n).astype(float)
    slips = rng.choice(np.arange(5, n - 5), 15, replace=False)
    F[slips + 1] *= 0.4
    shrink = rng.random(n) < 0.3
    if coupled:
        shrink[slips] = True
        shrink[slips + 1] = False
    void = 50 + np.cumsum(np.where(shrink, -3, 1))
    return Run(z=4.0 * D + 2.0 * np.arange(n)[::-1], F=F.astype(np.int64), D=D,
               extras={"wake_void": void - void.min()})


def _row(runs):
    ctx = SimpleNamespace(cfg=CFG, primary=runs, notes=[],
                          trusted={D: (0.0, 1e9) for D in {r.D for r in runs}})
    sec = stickslip(ctx)
    res = AnalysisResults(config=plain(CFG.__dict__), sections={"stickslip": sec})
    return sec, STICKSLIP.row(res, "stickslip")


@pytest.mark.parametrize("coupled, n_runs, verdict", [
    (True, 8, "supported"),
    (False, 8, "not supported"),
    (True, 3, "inconclusive"),           # fewer runs than the rule needs
])
def test_the_rule_on_runs_of_known_answer(coupled, n_runs, verdict):
    rng = np.random.default_rng(1)
    runs = [_run(rng, D, coupled) for D in (2, 4) for _ in range(n_runs // 2 or 1)][:n_runs]
    sec, row = _row(runs)
    assert row.verdict == verdict
    lo, hi = row.numbers["excess_ci"]
    assert (lo > 0) == coupled
    assert 0 < row.numbers["p_value_runs"] <= 1


def test_triggered_averages_and_sizes():
    rng = np.random.default_rng(2)
    sec, row = _row([_run(rng, D, True) for D in (2, 4) for _ in range(5)])
    tr = sec.triggered
    lag0 = list(tr["lags"]).index(0)
    # the force drops after the slip's step; the void present at lift k+1 has shrunk
    assert tr["force"]["mean"][lag0 + 1] < 0.7 < tr["force"]["mean"][lag0]
    assert tr["void"]["mean"][lag0 + 1] < tr["void"]["mean"][lag0]
    lo, hi = np.asarray(tr["force"]["ci"])[:, lag0 + 1]
    assert lo <= tr["force"]["mean"][lag0 + 1] <= hi
    # drops scale with the force, ~ D: the mean drop doubles from D = 2 to 4
    per = sec.per_size
    assert per["4"]["mean_size"] > 1.5 * per["2"]["mean_size"]
    lo, hi = sec.size_exponent_ci
    assert lo < sec.size_exponent < hi and abs(sec.size_exponent - 1) < 0.3
    assert "mean drop ~ D^" in row.measured
