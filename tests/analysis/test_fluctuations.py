import numpy as np
import pytest

from tetrisdrag.analysis import ResidualAutocorrelation, Run, relative_changes


def test_relative_changes():
    z, r = relative_changes([8.0, 6.0, 4.0, 2.0], [10, 15, 0, 3])
    np.testing.assert_array_equal(z, [8, 6, 4])
    np.testing.assert_allclose(r[:2], [0.5, -1.0])
    assert np.isnan(r[2])


def runs_with_noise(seed, phi, n_runs=30, n_steps=150, D=4):
    """F = <F>(z) + s(z) e_k with e an AR(1) process of coefficient phi along each run."""
    rng = np.random.default_rng(seed)
    runs = []
    for _ in range(n_runs):
        z = 2.0 * n_steps + rng.uniform(0, 2) - 2.0 * np.arange(n_steps)
        e = np.empty(n_steps)
        e[0] = rng.normal()
        for k in range(1, n_steps):
            e[k] = phi * e[k - 1] + np.sqrt(1 - phi**2) * rng.normal()
        mean = 0.05 * z**2 + D * z
        runs.append(Run(z=z, F=np.round(mean + 0.3 * mean * e).astype(np.int64), D=D))
    return runs


def test_white_noise_is_uncorrelated():
    ac = ResidualAutocorrelation(max_lag=20).compute(runs_with_noise(0, 0.0))
    uncorrelated, p = ac.verdict()
    assert uncorrelated and p > 0.05
    assert np.sum(np.abs(ac.acf) > ac.band) <= 3
    np.testing.assert_allclose(ac.band, 1.959964 / np.sqrt(ac.n_pairs), rtol=1e-6)
    np.testing.assert_array_equal(ac.lags, np.arange(1, 21))
    at90 = ResidualAutocorrelation(max_lag=20, level=0.9).compute(runs_with_noise(0, 0.0))
    np.testing.assert_allclose(at90.band, 1.644854 / np.sqrt(ac.n_pairs), rtol=1e-6)


def test_ar1_is_correlated():
    ac = ResidualAutocorrelation(max_lag=20).compute(runs_with_noise(1, 0.6))
    uncorrelated, p = ac.verdict()
    assert not uncorrelated and p < 1e-3
    assert ac.acf[0] == pytest.approx(0.6, abs=0.05)
    assert ac.acf[2] == pytest.approx(0.6**3, abs=0.05)


@pytest.mark.parametrize("outside, uncorrelated", [(3, True), (4, False)])
def test_verdict_is_a_binomial_test_on_exceedances(outside, uncorrelated):
    # P(>= 3 of 20 | 5 %) = 0.075, P(>= 4 of 20) = 0.016.
    ac = ResidualAutocorrelation(max_lag=20)
    ac.lags, ac.band = np.arange(1, 21), np.full(20, 0.1)
    ac.acf = np.where(np.arange(20) < outside, 0.2, 0.0)
    verdict, p = ac.verdict()
    assert verdict is uncorrelated
    assert p == pytest.approx(0.0755 if uncorrelated else 0.0159, abs=1e-3)


def test_pairs_stay_within_runs():
    runs = [Run(z=10.0 - 2.0 * np.arange(5) + dz, F=np.arange(5) * 0 + k, D=1)
            for k, dz in enumerate((0.0, 0.5, 1.0))]
    ac = ResidualAutocorrelation(max_lag=3, z_min_D=0.0, floor_D=None).compute(runs)
    # Residuals are defined on the steps inside the ensemble's depth range only.
    inside = [np.sum(~np.isnan(r)) for r in ac.residuals]
    expected = [sum(max(n - lag, 0) for n in inside) for lag in (1, 2, 3)]
    np.testing.assert_array_equal(ac.n_pairs, expected)
