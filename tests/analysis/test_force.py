import numpy as np
import pytest

from tetrisdrag.analysis import MeanForce, Run


def test_mean_se_and_n_by_hand():
    a = Run(z=[5.0, 3.0, 1.0], F=[10, 6, 2], D=1)
    b = Run(z=[5.0, 3.0, 1.0], F=[14, 8, 2], D=1)
    c = Run(z=[3.0], F=[7], D=1, h_s=10.0)
    curve = MeanForce(bin_width=2.0).compute([a, b, c]).curves[1]
    np.testing.assert_array_equal(curve.n, [2, 3, 2])
    np.testing.assert_allclose(curve.z, [1, 3, 5])
    np.testing.assert_allclose(curve.mean, [2, 7, 12])
    np.testing.assert_allclose(curve.se, [0, np.std([6, 8, 7], ddof=1) / np.sqrt(3),
                                          np.std([10, 14], ddof=1) / np.sqrt(2)])


def test_offset_grids_do_not_count_as_fluctuations():
    # Noise-free F = 3 z on grids shifted by h_s: the spread is the slope's, not noise.
    runs = [Run(z=20.0 + dz - 2.0 * np.arange(10), F=3 * (20.0 + dz - 2.0 * np.arange(10)), D=1)
            for dz in (0.1, 0.7, 1.2, 1.9)]
    curve = MeanForce().compute(runs).curves[1]
    full = curve.n == 4
    np.testing.assert_allclose(curve.mean[full], 3 * curve.z[full])
    np.testing.assert_allclose(curve.se[full], 0, atol=1e-12)
    np.testing.assert_allclose(curve.z[full] % 2, np.mean([0.1, 0.7, 1.2, 1.9]))


def test_single_run_bins_have_no_error():
    curve = MeanForce().compute(Run(z=[3.0, 1.0], F=[2, 1], D=1)).curves[1]
    assert np.isnan(curve.se).all()


def test_standard_errors_are_calibrated(make_runs):
    truth = lambda z, D: 0.2 * z**2 + 5
    mf = MeanForce().compute(make_runs([4], 25, truth, seed=3))
    c = mf.curves[4]
    ok = c.n >= 20
    # Truth at the bin's mean z is off by the curvature only, tiny against the error.
    chi2 = np.mean((c.mean[ok] - truth(c.z[ok], 4)) ** 2 / c.se[ok] ** 2)
    assert 0.6 < chi2 < 1.5


def test_groups_by_size(make_runs):
    mf = MeanForce().compute(make_runs([2, 5], 3, lambda z, D: D * z))
    assert mf.sizes == [2, 5] and set(mf.curves) == {2, 5}
    assert mf.curves[5].z.max() > mf.curves[2].z.max()


def test_immersion_depth():
    run = Run(z=[9.0, 7.0, 5.0], F=[3, 2, 1], D=1, extras={"surface_y": [11.0, 12.0, 13.0]})
    c = MeanForce(depth="immersion").compute([run, run]).curves[1]
    # z + surface_y - h_s with h_s = 11: 9, 8, 7 -> bins [6,8) and [8,10)
    np.testing.assert_allclose(c.z, [7.0, 8.5])
    np.testing.assert_allclose(c.mean, [1.0, 2.5])
    with pytest.raises(KeyError):
        MeanForce(depth="immersion").compute(Run(z=[1.0], F=[0], D=1))
    with pytest.raises(ValueError):
        MeanForce(depth="surface")


def test_curve_is_the_numpy_column_statistics_to_the_last_bit():
    """The compiled curve sums each bin over the resampled runs in NumPy's order."""
    from tetrisdrag.analysis.force import BinnedRuns, _column_stats
    rng = np.random.default_rng(1)
    for t in range(300):
        runs, nb = int(rng.integers(1, 40)), int(rng.integers(1, 6))
        zs = [np.sort(rng.uniform(0, nb * 20, int(rng.integers(1, 100))))[::-1]
              for _ in range(runs)]
        b = BinnedRuns(zs, [rng.poisson(z + 1).astype(float) for z in zs],
                       float(rng.choice([1.0, 2.0, 20.0])))
        rows = None if t % 2 else rng.integers(0, runs, runs)
        c = b.curve(rows)
        n, mean, se = _column_stats(b.F if rows is None else b.F[rows])
        for got, want in ((c.n, n), (c.mean, mean), (c.se, se)):
            assert np.array_equal(got, want[n > 0], equal_nan=True)
