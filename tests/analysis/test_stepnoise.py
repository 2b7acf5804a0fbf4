import numpy as np
import pytest

from tetrisdrag.analysis import Run, relative_changes
from tetrisdrag.analysis.stepnoise import (ForceDecomposition, RelativeChangeACF,
                                           filtered_white_acf, moving_average,
                                           white_difference_acf)


def runs_of(seed, n_runs=40, n_steps=200, D=4, noise=0.1, slow=0.0, xi=20.0, walk=False):
    """``F = m(z) (1 + slow s_k + noise e_k)``, ``s`` AR(1) of length ``xi`` steps, ``e`` white.

    With ``walk``, ``F`` is instead ``m(z_0)`` times a random walk with
    white relative changes.
    """
    rng = np.random.default_rng(seed)
    phi = np.exp(-1.0 / xi)
    out = []
    for _ in range(n_runs):
        z = 2.0 * n_steps + 4 * D + rng.uniform(0, 2) - 2.0 * np.arange(n_steps)
        m = 5.0 * z**1.8
        if walk:
            F = m[0] * np.cumprod(1 + noise * rng.normal(size=n_steps))
        else:
            s = np.empty(n_steps)
            s[0] = rng.normal()
            for k in range(1, n_steps):
                s[k] = phi * s[k - 1] + np.sqrt(1 - phi**2) * rng.normal()
            F = m * (1 + slow * s + noise * rng.normal(size=n_steps))
        out.append(Run(z=z, F=np.round(F).astype(np.int64), D=D))
    return out


def test_pooled_acf_matches_direct_computation():
    runs = runs_of(0, n_runs=3, n_steps=60)
    acf = RelativeChangeACF(max_lag=5, n_boot=10).compute(runs)
    from tetrisdrag.analysis import select
    ds = [relative_changes(r.z, r.F)[1] for r in select(runs, 2.0, 2.0)]
    mu = np.mean(np.concatenate(ds))
    c0 = np.mean((np.concatenate(ds) - mu) ** 2)
    for i, lag in enumerate(range(1, 6)):
        prods = np.concatenate([(d[:-lag] - mu) * (d[lag:] - mu) for d in ds])
        assert acf.acf[i] == pytest.approx(prods.mean() / c0, rel=1e-10)
        assert acf.n_pairs[i] == len(prods)


def test_white_step_noise_on_a_trend_gives_minus_half_then_zero():
    acf = RelativeChangeACF(max_lag=6, n_boot=50, detrend=True).compute(runs_of(1))
    np.testing.assert_allclose(acf.acf, white_difference_acf(6), atol=0.05)
    assert np.all(acf.ci_low <= acf.acf) and np.all(acf.acf <= acf.ci_high)
    assert np.all(acf.ci_high - acf.ci_low < 0.1)


def test_a_random_walk_has_uncorrelated_changes():
    acf = RelativeChangeACF(max_lag=5, n_boot=20).compute(runs_of(2, walk=True))
    assert np.all(np.abs(acf.acf) < 4 * acf.band)


def test_detrending_removes_the_depth_dependent_mean():
    # Shallow runs: dF/F's mean -1.8 * 2 / z varies strongly over the window.
    runs = runs_of(3, n_steps=40, noise=0.02, D=2)
    plain = RelativeChangeACF(max_lag=4, n_boot=10).compute(runs)
    detr = RelativeChangeACF(max_lag=4, n_boot=10, detrend=True).compute(runs)
    assert plain.acf[2] > 0.2
    np.testing.assert_allclose(detr.acf, white_difference_acf(4), atol=0.1)


def test_moving_average_and_its_white_noise_acf():
    x = np.arange(10.0) ** 2
    ma = moving_average(x, 3)
    np.testing.assert_allclose(ma[1:-1], np.convolve(x, np.ones(3) / 3, "valid"))
    assert ma[0] == pytest.approx((0 + 1) / 2)
    with pytest.raises(ValueError, match="odd"):
        moving_average(x, 4)
    e = np.random.default_rng(4).normal(size=100_000)
    r = e - moving_average(e, 7)
    r -= r.mean()
    got = [np.mean(r[:-k] * r[k:]) / np.mean(r * r) for k in range(1, 9)]
    np.testing.assert_allclose(got, filtered_white_acf(7, 8), atol=0.015)


def test_decomposition_recovers_slow_part_and_white_noise():
    xi = 15.0
    fd = ForceDecomposition(max_lag=40, noise_lags=8, smooth=5).compute(
        runs_of(5, n_runs=60, n_steps=300, noise=0.05, slow=0.05, xi=xi))
    d = fd.sizes[4]
    assert d.slow_fraction == pytest.approx(0.5, abs=0.1)
    assert d.xi_steps == pytest.approx(xi, rel=0.3)
    assert d.xi_z_D == pytest.approx(2 * d.xi_steps / 4)
    # The running mean of 5 steps also takes some of the slow part away, hence the tolerance.
    assert np.all(d.noise_excess < 0.06)


def test_decomposition_without_a_slow_part():
    d = ForceDecomposition(max_lag=20, noise_lags=6).compute(runs_of(6, noise=0.05)).sizes[4]
    assert d.slow_fraction < 0.05
    assert np.all(d.noise_excess < 3 * d.noise_band)


def test_decomposition_leaves_out_sizes_with_short_runs():
    fd = ForceDecomposition(smooth=9).compute(runs_of(7, n_runs=5, n_steps=12, D=2)
                                              + runs_of(8, n_runs=5, n_steps=80, D=4))
    assert list(fd.sizes) == [4] and fd.skipped == [2]


def test_the_acfs_of_all_resamples_are_each_resamples_own():
    from tetrisdrag.analysis.stats import resample_runs
    from tetrisdrag.analysis.stepnoise import _Pool
    rng = np.random.default_rng(2)
    series = [rng.standard_normal(rng.integers(5, 40)) for _ in range(9)]
    series[3][[1, 4]] = np.nan
    pool = _Pool.of(series, 8)
    idx = resample_runs(len(series), 30, 1)
    acf, n = pool.acf(idx)
    naive = [pool.acf(rows) for rows in idx]
    assert acf.shape == (30, 8)
    assert np.array_equal(acf, np.array([a for a, _ in naive]), equal_nan=True)
    assert np.array_equal(n, np.array([c for _, c in naive]))
