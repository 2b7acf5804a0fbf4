"""The statistics module against naive loops (the oracle: one resample at a time)."""

import warnings

import numpy as np
import pytest

from tetrisdrag.analysis import stats
from tetrisdrag.analysis.errors import AnalysisError


def _naive_draws(n, n_boot, seed):
    rng = np.random.default_rng(seed)
    return np.array([rng.integers(n, size=n) for _ in range(n_boot)])


@pytest.mark.parametrize("n", [1, 3, 17, 40])
def test_one_draw_is_the_successive_draws(n):
    assert np.array_equal(stats.resample_runs(n, 30, 5), _naive_draws(n, 30, 5))


def test_resampled_means_are_the_mean_of_each_resample():
    rng = np.random.default_rng(0)
    F = rng.normal(size=(7, 5))
    F[rng.random(F.shape) < 0.3] = np.nan
    F[:, 4] = np.nan                                # a depth no run reaches
    idx = stats.resample_runs(7, 50, 1)
    with np.errstate(invalid="ignore"), pytest.warns(RuntimeWarning):
        naive = np.array([np.nanmean(F[rows], axis=0) for rows in idx])
    got = stats.resampled_means(F, idx)
    assert np.allclose(got, naive, equal_nan=True, rtol=1e-12, atol=1e-12)
    assert np.isnan(got[:, 4]).all()


def test_percentile_bootstrap_is_the_hand_loop():
    rng = np.random.default_rng(2)
    F = rng.poisson(5.0, size=(12, 3)).astype(float)
    lo, hi = stats.bootstrap(lambda idx: F[idx].mean(axis=1), 12, n_boot=200, seed=4)
    boot = np.array([F[rows].mean(axis=0) for rows in _naive_draws(12, 200, 4)])
    assert np.allclose([lo, hi], np.nanpercentile(boot, [2.5, 97.5], axis=0))
    lo90, hi90 = stats.bootstrap(lambda idx: F[idx].mean(axis=1), 12, n_boot=200, seed=4,
                                 level=0.9)
    assert np.all(lo90 >= lo) and np.all(hi90 <= hi) and np.any(hi90 < hi)


def test_bca_interval_holds_the_mean_of_skewed_runs():
    x = np.random.default_rng(3).exponential(size=40)
    lo, hi = stats.bootstrap(lambda idx: x[idx].mean(axis=1, keepdims=True), 40, n_boot=400,
                             seed=0, method="BCa")
    plo, phi = stats.bootstrap(lambda idx: x[idx].mean(axis=1, keepdims=True), 40,
                               n_boot=400, seed=0)
    assert lo[0] < x.mean() < hi[0] and (lo[0], hi[0]) != (plo[0], phi[0])
    with pytest.raises(AnalysisError, match="one of percentile, BCa"):
        stats.bootstrap(lambda idx: x[idx].mean(axis=1), 40, n_boot=10, seed=0, method="bca")


def test_normal_quantile_and_value_at():
    assert stats.normal_quantile(0.95) == pytest.approx(1.959964, abs=1e-6)
    assert stats.normal_quantile(0.68) == pytest.approx(0.994458, abs=1e-6)
    m, se = stats.value_at(1.5, [0, 1, 2, np.nan], [0, 10, 20, 5], [0, 4, 4, 1])
    assert m == pytest.approx(15.0) and se == pytest.approx(np.sqrt(0.25 * 4 + 0.25 * 4))
    assert np.isnan(stats.value_at(3.0, [0, 1, 2], [0, 1, 2])[0])


@pytest.mark.parametrize("level, method, text", [
    (0.95, "percentile", "bands: 95 % percentile bootstrap over runs"),
    (0.9, "BCa", "bands: 90 % BCa bootstrap over runs"),
    (0.683, "percentile", "bands: 68.3 % percentile bootstrap over runs")])
def test_interval_phrase_names_the_level_and_the_method(level, method, text):
    assert stats.interval_phrase(level, method, what="bands") == text


def test_interval_phrase_refuses_an_unknown_method():
    with pytest.raises(AnalysisError, match="percentile, BCa"):
        stats.interval_phrase(0.95, "basic")


def test_slope_is_polyfits_to_rounding():
    from tetrisdrag.analysis.stats import slope
    rng = np.random.default_rng(3)
    for n in (2, 3, 10, 200):
        x = rng.normal(size=n) * 10 + 5
        y = 1.7 * x + rng.normal(size=n)
        assert slope(x, y) == pytest.approx(np.polyfit(x, y, 1)[0], rel=1e-12)
    assert slope([1, 2, 3], [3, 1, -1]) == -2.0


def test_row_slopes_are_each_rows_polyfit():
    rng = np.random.default_rng(4)
    for _ in range(50):
        m = int(rng.integers(1, 30))
        lz = np.sort(rng.uniform(0, 5, m))
        lm = 1.5 * lz + rng.standard_normal((40, m))
        lm[rng.random(lm.shape) < rng.uniform(0, 0.5)] = np.nan
        want = [np.polyfit(lz[np.isfinite(r)], r[np.isfinite(r)], 1)[0]
                if np.isfinite(r).sum() >= 2 else np.nan for r in lm]
        np.testing.assert_allclose(stats.row_slopes(lz, lm), want, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("shape, axis", [((200,), 0), ((200, 3, 4), 0), ((5, 200), 1)])
def test_percentile_interval_is_nanpercentiles(shape, axis):
    """Equal to the last bit to numpy's nanpercentile (the naive oracle), NaN samples and
    all-NaN columns included."""
    rng = np.random.default_rng(4)
    samples = rng.lognormal(size=shape)
    if len(shape) > 1:
        samples[rng.random(shape) < 0.1] = np.nan
        np.moveaxis(samples, axis, 0)[:, 0] = np.nan
    lo, hi = stats.percentile_interval(samples, 0.9, axis=axis)
    q = 50 * (1 - 0.9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for ours, q in ((lo, q), (hi, 100 - q)):
            np.testing.assert_array_equal(ours, np.nanpercentile(samples, q, axis=axis))
        qs = [50 * (1 - 0.9), 50, 50 * (1 + 0.9)]
        np.testing.assert_array_equal(stats.nan_percentiles(samples, qs, axis),
                                      np.nanpercentile(samples, qs, axis=axis))
