"""The alpha claim's rule."""

import pytest


@pytest.mark.parametrize("cis, verdict", [
    ([(0.9, 1.1), (0.85, 1.15)], "supported"),
    ([(0.9, 1.1), (1.3, 1.6)], "not supported"),
    ([(0.9, 1.1), (0.7, 1.1)], "inconclusive"),     # resolving, and straddles 0.8
    ([(0.9, 1.1), (0.5, 1.7)], "supported"),        # too wide to resolve alpha: not counted
    ([(0.5, 1.7)], "inconclusive"),                 # no depth resolves alpha
])
def test_alpha_rule(row, cis, verdict):
    fits = [{"depth": 40.0 * (i + 1), "depth_D": 10.0 * (i + 1), "alpha": sum(c) / 2,
             "alpha_ci": list(c), "usable": True} for i, c in enumerate(cis)]
    # An unusable fit (too few columns) never counts, however far off.
    fits.append({"depth": 8.0, "depth_D": 2.0, "alpha": 5.0, "alpha_ci": [4.0, 6.0],
                 "usable": False})
    assert row("alpha", interface={"4": {"fits": fits}}).verdict == verdict


def test_a_failing_lambda_relation_is_reported_not_decided(row):
    fit = {"depth": 80.0, "depth_D": 20.0, "alpha": 1.0, "alpha_ci": [0.9, 1.1], "usable": True,
           "consistency": {"lambda_pred": 2.0, "lambda": 1.7, "consistent": False}}
    r = row("alpha", interface={"4": {"fits": [fit]}})
    assert r.verdict == "supported"
    assert "relation lambda = 1 + 1/alpha: 2.00 vs measured 1.70, fails" in r.measured
    assert "the verdict is on alpha alone" in r.measured
