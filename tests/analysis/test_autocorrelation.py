"""Pooled ACF, portmanteau test and integrated time on series of known correlation."""

import numpy as np
import pytest

from tetrisdrag.analysis.autocorrelation import integrated_time, pooled_acf, portmanteau


def ar1(phi, n, runs, seed):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(runs):
        e = rng.normal(size=n + 200)
        x = np.empty_like(e)
        x[0] = e[0]
        for k in range(1, len(e)):
            x[k] = phi * x[k - 1] + e[k]
        out.append(x[200:])
    return out


def test_pooled_acf_is_the_naive_sum_over_pairs_within_runs():
    rng = np.random.default_rng(3)
    series = [rng.normal(size=n) for n in (5, 9, 14)]
    rho, pairs = pooled_acf(series, 6)
    xs = [(s - s.mean()) / s.std() for s in series]
    for lag in range(7):
        num = sum(x[k] * x[k + lag] for x in xs for k in range(len(x) - lag))
        assert rho[lag] == pytest.approx(num / sum(float(x @ x) for x in xs))
        assert pairs[lag] == sum(max(len(x) - lag, 0) for x in xs)


def test_non_finite_entries_and_constant_series_are_dropped():
    rho, pairs = pooled_acf([np.array([1.0, np.nan, -1.0, 1.0]), np.ones(5)], 1)
    assert pairs[0] == 3 and np.isfinite(rho).all()


def test_white_noise_is_accepted_at_the_stated_rate():
    def p_value(seed):
        rng = np.random.default_rng(seed)
        return portmanteau([rng.normal(size=300) for _ in range(8)], lags=range(2, 9)).p_value

    p = np.array([p_value(seed) for seed in range(300)])
    assert 0.02 < np.mean(p < 0.05) < 0.09
    assert 0.4 < np.median(p) < 0.6


def test_the_changes_of_white_noise_pass_at_lags_from_two():
    """Differencing correlates lag 1 only (-1/2): the statement about changes tests lags >= 2."""
    rng = np.random.default_rng(1)
    changes = [np.diff(rng.normal(size=600)) for _ in range(10)]
    assert portmanteau(changes, lags=[1]).p_value < 1e-10
    assert portmanteau(changes, lags=range(2, 11)).p_value > 0.001


def test_weak_correlation_is_detected_and_sized():
    test = portmanteau(ar1(0.3, 400, 10, 2), lags=range(2, 11))
    assert test.p_value < 1e-6
    assert test.effect == pytest.approx(0.09, abs=0.04)  # rho_2 = 0.3^2
    assert test.dof == 9 and test.resolution[0] == pytest.approx(np.sqrt(3980) / 4000)


@pytest.mark.parametrize("phi", [0.0, 0.5, 0.8])
def test_integrated_time_of_ar1(phi):
    tau = integrated_time(ar1(phi, 4000, 20, 4))
    assert tau.converged
    assert tau.tau == pytest.approx((1 + phi) / (1 - phi), rel=0.1)
    assert tau.window >= 5 * tau.tau


def test_a_random_walk_has_no_window_and_a_lower_bound():
    rng = np.random.default_rng(5)
    walks = [np.cumsum(rng.normal(size=400)) for _ in range(5)]
    tau = integrated_time(walks, max_lag=20)
    assert not tau.converged and tau.window == 20 and tau.tau > 10


def test_bad_arguments():
    with pytest.raises(ValueError, match="lags"):
        portmanteau([np.zeros(4)], lags=[0, 1])
    with pytest.raises(ValueError, match="max_lag"):
        pooled_acf([np.zeros(4)], -1)
    with pytest.raises(ValueError, match="c must"):
        integrated_time([np.zeros(4)], c=0)


def test_uncentred_residuals_keep_a_runs_offset_as_memory():
    rng = np.random.default_rng(3)
    runs = [rng.normal(size=200) + rng.normal(0, 2) for _ in range(30)]
    assert integrated_time(runs).converged
    assert not integrated_time(runs, center=False).converged
