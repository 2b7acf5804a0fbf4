"""The speed section and its comparison on runs of known response to the cap."""

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis.claims.speed import SPEED
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import plain
from tetrisdrag.analysis.sections.studies import speed_study

CFG = AnalysisConfig(n_boot=60)
CAPS = (1, 2, 3, 4, 8, -1)


def _ds(rng, D, cap, seed, response, n=96):
    """A run whose force is ``response(cap, D)`` times the uncapped one, in a bed of its
    seed (a force level shared by every cap of the seed)."""
    z = 196.0 - 2.0 * np.arange(n)
    bed = np.random.default_rng(seed).normal(1, 0.1)
    F = rng.poisson(response(cap, D) * bed * np.maximum(z, 0) ** 2 / 10)
    return xr.Dataset({"z": ("step", z), "F": ("step", F), "sweeps": ("step", np.full(n, 3)),
                       "wake_void": ("step", np.full(n, 5.0))},
                      attrs={"W": 512, "H0": 200, "D": D, "seed": seed, "p_right": 0.5,
                             "max_sweeps": cap, "shape": "diamond", "drive": "0:1"})


def _row(response, seeds=10):
    rng = np.random.default_rng(0)
    dss = [_ds(rng, D, c, s, response) for D in (2, 4) for c in CAPS for s in range(seeds)]
    sec = speed_study(dss, CFG)
    res = AnalysisResults(config=plain(CFG.__dict__), sections={"speed": sec})
    return sec, SPEED.row(res, "speed")


def law(cap, D):
    return 1.0 if cap == -1 else 1 + 1.0 / cap


def inverted(cap, D):
    """Cap 4 lifts more than cap 2, at every size."""
    return {1: 2.0, 2: 1.3, 3: 1.3, 4: 1.9, 8: 1.1, -1: 1.0}[cap]


def inverted_once(cap, D):
    """Cap 4 above cap 2 at D = 4 only."""
    return inverted(cap, D) if D == 4 else law(cap, D)


def test_a_law_that_holds_fits_and_the_ratios_are_paired():
    sec, row = _row(law)
    assert row.verdict.startswith("comparison: 1 + A v^beta fits at every depth at D=2, D=4")
    for D in ("2", "4"):
        p = sec.sizes[D]["paired"]
        A, beta = np.array(p["law"]).T
        np.testing.assert_allclose(A, 1, atol=0.15)
        np.testing.assert_allclose(beta, 1, atol=0.2)
        assert p["n_seeds"] == 10
        # paired: the bed's spread (10 % between seeds) cancels in the ratio
        lo, hi = np.array(p["ratio_ci"])[:, 0, -1]
        assert hi - lo < 0.1
    assert "cap 4 never above cap 2" in row.verdict and "monotonic in the cap" in row.measured


@pytest.mark.parametrize("response, robust", [(inverted, True), (inverted_once, False)])
def test_a_non_monotonic_response_robust_or_not(response, robust):
    sec, row = _row(response)
    # the law fits where the response is smooth (D = 2 of inverted_once), nowhere else
    assert ("no law 1 + A v^beta fits" in row.verdict) is robust
    assert ("fits at every depth at D=2;" in row.verdict) is (not robust)
    assert row.numbers["robust_slow_over_fast"] is robust
    assert ("(robust)" in row.verdict) is robust
    assert ("not robust" in row.verdict) is (not robust)
    assert "cap 4 > cap 3" in row.measured
