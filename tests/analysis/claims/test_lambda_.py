"""The lambda claim's rule."""

import pytest


def _lambda_section(res, ci, checked=True, prev_ci=None, lam=None):
    lam_ = dict(res.to_dict()["lambda_"])
    mid = lam if lam is not None else (ci[0] + ci[1]) / 2
    prev = None if prev_ci is None else {"lambda": (prev_ci[0] + prev_ci[1]) / 2, "ci": prev_ci,
                                         "window_z": [10, 20], "n_points": 5, "n_runs": 10}
    lam_["asymptotic"] = {"D": 2, "history_checked": checked, "window_z": [100, 200],
                          "window_z_D": [50, 100], "lambda": mid, "ci": list(ci), "n_runs": 40,
                          "previous": prev}
    return lam_


@pytest.mark.parametrize("ci, checked, prev, verdict", [
    ((2.05, 2.15), True, None, "supported"),
    ((2.05, 2.15), False, None, "inconclusive"),
    ((1.95, 2.10), True, None, "inconclusive"),
    ((2.30, 2.40), True, None, "not supported"),
    ((1.50, 1.60), True, (1.53, 1.61), "not supported"),   # below 2 and flat
    ((1.50, 1.60), True, (1.20, 1.30), "inconclusive"),    # below 2 but still rising
])
def test_lambda_rule(result, row, ci, checked, prev, verdict):
    res, _ = result
    assert row("lambda", lambda_=_lambda_section(res, ci, checked, prev)).verdict == verdict


@pytest.mark.parametrize("deep, verdict", [(False, "not supported"), (True, "supported")])
def test_lambda_rule_when_the_tallest_fill_heights_disagree(result, row, deep, verdict):
    """If the two tallest starts of a size agree at no depth, <F> is no function of z
    alone: not supported, unless the exponent comes from a deep window that agrees."""
    res, _ = result
    lam = _lambda_section(res, (2.05, 2.15))
    lam["asymptotic"]["deep"] = deep
    lam["history_dependent"] = {"2": {"H0": [800, 1600], "fraction_agree": 0.1, "windowed": [
        {"window_z_D": [100, 200], "lambda": 2.0, "ci": [1.9, 2.1]}]}}
    r = row("lambda", lambda_=lam)
    assert r.verdict == verdict
    assert ("H0 = 800 and 1600 differ at every depth" in r.measured) == (not deep)
    lam["asymptotic"] = None
    r = row("lambda", lambda_=lam)
    assert r.verdict == "not supported" and "z/D 100-200: 2.00 [1.90, 2.10]" in r.measured
