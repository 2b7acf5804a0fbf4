import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.history import (StartDependence, by_start, by_start_depth_D,
                                         depth_variable)


def runs_of(law, fill_heights=(200, 400, 800), D=4, n_runs=20, seed=0, heave=0.0):
    """Runs whose mean force is ``law(z, z0, immersion)``; the surface rises ``heave`` a row travelled."""
    rng = np.random.default_rng(seed)
    out = []
    for H0 in fill_heights:
        for _ in range(n_runs):
            h_s = H0 - rng.uniform(0, 2)
            z = h_s - 2 * D - 2.0 * np.arange(int(h_s // 2) - D)
            surface = h_s + heave * (z[0] - z)
            imm = z + surface - h_s
            out.append(Run(z=z, F=rng.poisson(law(np.maximum(z, 0), z[0], imm)), D=D, H0=H0,
                           h_s=h_s, extras={"surface_y": surface}))
    return out


def test_grouping_and_variables():
    runs = runs_of(lambda z, z0, i: z, fill_heights=(200, 400), n_runs=2, heave=0.1)
    assert list(by_start(runs)) == [200, 400]
    r = runs[0]
    np.testing.assert_allclose(depth_variable(r, "travelled", r.z[0]), r.z[0] - r.z)
    np.testing.assert_allclose(depth_variable(r, "immersion", r.z[0]),
                               r.z + 0.1 * (r.z[0] - r.z))
    assert list(by_start_depth_D(runs + [Run(z=r.z, F=r.F, D=8, H0=400)])) == [50, 100]
    with pytest.raises(KeyError, match="--surface"):
        depth_variable(Run(z=r.z, F=r.F, D=4), "immersion", 0.0)


def test_no_history_in_z():
    sd = StartDependence("z", at_D=(10, 30), n_boot=50).compute(runs_of(lambda z, z0, i: z**2))
    np.testing.assert_allclose(sd.ratio[4], 1.0, atol=0.03)
    assert np.all(sd.ratio_ci[4][0] < 1) and np.all(sd.ratio_ci[4][1] > 1)
    np.testing.assert_allclose(sd.slope[4], 0.0, atol=0.03)
    assert np.all(sd.mismatch[4] < 0.05)
    np.testing.assert_allclose(sd.starts[4], [47, 97, 197], atol=1)


def test_a_law_of_travelled_distance_collapses_in_it_only():
    runs = runs_of(lambda z, z0, i: (z0 - z) ** 2 + 1)
    in_t = StartDependence("travelled", at_D=(10,), n_boot=20).compute(runs)
    in_z = StartDependence("z", at_D=(10,), n_boot=20).compute(runs)
    assert np.all(in_t.mismatch[4] < 0.05) and np.all(in_z.mismatch[4] > 0.5)


def test_a_law_of_immersion_depth_collapses_in_it():
    runs = runs_of(lambda z, z0, i: i**2, heave=0.05)
    in_i = StartDependence("immersion", at_D=(10, 30), n_boot=20).compute(runs)
    in_z = StartDependence("z", at_D=(10, 30), n_boot=20).compute(runs)
    assert np.all(in_i.mismatch[4] < 0.05) and np.all(in_z.mismatch[4] > 0.1)
    assert np.all(in_z.slope[4] > 0.05)


def test_a_single_start_is_not_compared():
    sd = StartDependence(n_boot=5).compute(runs_of(lambda z, z0, i: z, fill_heights=(200,)))
    assert sd.value == {}


@pytest.mark.parametrize("n_x", [5, 80])       # fewer points than the curve's, and more
def test_the_interp_kernel_is_numpys_interp(n_x):
    """To the last bit, both ways numpy computes the slopes, at the curve's own points,
    outside it and at NaN."""
    from tetrisdrag.analysis._kernels import interp
    rng = np.random.default_rng(n_x)
    xp = np.sort(rng.uniform(0, 100, 30))
    fp = rng.standard_normal(30) * 10.0 ** rng.uniform(-3, 3, 30)
    x = np.concatenate([rng.uniform(-10, 110, n_x - 3), xp[[0, 7]], [np.nan]])
    for left, right in ((np.nan, np.nan), (fp[0], fp[-1])):
        out = np.empty(len(x))
        interp(x, xp, fp, left, right, out)
        assert np.array_equal(out, np.interp(x, xp, fp, left=left, right=right), equal_nan=True)


def test_the_resamples_measures_are_each_resamples_own():
    """The kernel's values and mismatches of every resample, against each resample's curves
    made and compared one at a time with NumPy (the naive oracle), to the last bit."""
    from tetrisdrag.analysis.force import BinnedRuns
    from tetrisdrag.analysis.history import _mismatch, _resampled, _value_at
    from tetrisdrag.analysis.stats import resample_runs
    runs = runs_of(lambda z, z0, i: z * (z0 / 100) ** -0.2, fill_heights=(100, 200, 300),
                   n_runs=6, seed=3)
    binned = [BinnedRuns([r.z for r in g], [r.F for r in g], 2.0)
              for g in by_start(runs).values()]
    v = np.array([20.0, 40.0, 150.0])
    val, mis = _resampled(binned, v, 25, 7)
    rng = np.random.default_rng(7)
    for k in range(25):
        curves = [b.curve(resample_runs(b.F.shape[0], 1, rng)[0]) for b in binned]
        assert np.array_equal(val[k], np.stack([_value_at(c, v) for c in curves], -1),
                              equal_nan=True)
        assert np.array_equal(mis[k], [_mismatch(a, b) for a, b in zip(curves, curves[1:])])
    assert np.isnan(val[:, 2, 0]).all() and np.isfinite(val[:, :2]).all()


def test_the_slopes_over_starts_are_each_rows_least_squares():
    from tetrisdrag.analysis.history import _slopes
    from tetrisdrag.analysis.stats import slope
    rng = np.random.default_rng(5)
    log_z0 = np.log([50.0, 100.0, 200.0, 400.0])
    val = rng.lognormal(size=(30, 3, 4))
    val[rng.random(val.shape) < 0.3] = np.nan
    val[0, 0] = [1.0, -1.0, np.nan, np.nan]                  # one usable start: no slope
    out = _slopes(log_z0, val)
    for k in np.ndindex(val.shape[:2]):
        ok = np.isfinite(val[k]) & (val[k] > 0)
        want = slope(log_z0[ok], np.log(val[k][ok])) if ok.sum() >= 2 else np.nan
        np.testing.assert_allclose(out[k], want, rtol=1e-12)
    assert np.isnan(out[0, 0])
