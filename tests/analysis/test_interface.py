import numpy as np
import pytest

from tetrisdrag.analysis import InterfaceProfile, Run, lambda_alpha_consistency

D, A, ALPHA, R = 3, 0.5, 1.3, 30


def poweroid_run(rng, alpha=ALPHA, noise=2.0):
    """Interface rows of a poweroid wedge around a diamond, rounded to lattice rows."""
    h_s = 120.0 - rng.uniform(0, 2)
    z = h_s - 2 * D - 2.0 * np.arange(55)
    r = np.arange(-R, R + 1)
    zi = np.where(np.abs(r) <= D, z[:, None] + np.abs(r) - 2,
                  z[:, None] - A * np.abs(r) ** alpha + rng.normal(0, noise, (len(z), len(r))))
    y = np.where(zi > 0, np.round(h_s - zi), -1).astype(np.int64)
    return Run(z=z, F=np.zeros(len(z), np.int64), D=D, h_s=h_s,
               extras={"interface_y": y, "r": r})


@pytest.fixture(scope="module")
def runs():
    rng = np.random.default_rng(0)
    return [poweroid_run(rng) for _ in range(20)]


def test_profile_folds_sides_and_counts(runs):
    prof = InterfaceProfile(depths=[40.0, 60.0]).compute(runs)
    np.testing.assert_array_equal(prof.r, np.arange(R + 1))
    assert prof.z_I.shape == prof.se.shape == prof.fraction.shape == (2, R + 1)
    np.testing.assert_allclose(prof.z, [40, 60], atol=0.5)
    np.testing.assert_array_equal(prof.n[:, 0], [20, 20])
    # Above the object the interface is its top edge; far out nothing is lifted at z = 40.
    np.testing.assert_allclose(prof.z_I[:, 0], prof.z - 2, atol=0.6)
    assert prof.fraction[0, 0] == 1 and prof.fraction[1, -1] == 1
    edge = (prof.z[0] / A) ** (1 / ALPHA)                  # ~29 at z = 40
    assert prof.fraction[0, int(edge) - 4] > 0.9 and prof.fraction[0, -1] < 0.5


def test_poweroid_alpha_recovered(runs):
    fits = InterfaceProfile(depths=[40.0, 60.0]).compute(runs).fit()
    for fit, depth in zip(fits, (40, 60)):
        assert fit.alpha_ci[0] < ALPHA < fit.alpha_ci[1]
        assert fit.alpha_ci[1] - fit.alpha_ci[0] < 0.15
        assert fit.z0 == pytest.approx(depth, abs=1.5) and fit.A == pytest.approx(A, rel=0.3)
        assert fit.r_range[0] == D + 1


def test_poweroid_tells_alpha_apart():
    rng = np.random.default_rng(1)
    fits = InterfaceProfile(depths=[60.0]).compute([poweroid_run(rng, alpha=1.0)
                                                    for _ in range(20)]).fit()
    assert not fits[0].alpha_ci[0] < ALPHA < fits[0].alpha_ci[1]
    assert fits[0].alpha_ci[0] < 1.0 < fits[0].alpha_ci[1]


def test_too_few_columns_give_nan(runs):
    (fit,) = InterfaceProfile(depths=[40.0]).compute(runs).fit(r_max=D + 2)
    assert np.isnan(fit.alpha)


def test_one_size_only(runs):
    other = Run(z=[1.0], F=[0], D=5, extras={"interface_y": np.zeros((1, 3))})
    with pytest.raises(ValueError):
        InterfaceProfile(depths=[1.0]).compute(runs + [other])


def test_lambda_alpha_consistency():
    ok = lambda_alpha_consistency(1.7, 0.02, 1.5, 0.03)
    assert ok.consistent and ok.lambda_pred == pytest.approx(1 + 1 / 1.5)
    assert ok.lambda_pred_se == pytest.approx(0.03 / 1.5**2)
    assert not lambda_alpha_consistency(2.3, 0.02, 1.0, 0.02).consistent


def _curve_fit(r, zi, se, p0, **kw):
    """The naive oracle: scipy's least squares run to a tight optimum."""
    from scipy import optimize

    from tetrisdrag.analysis.interface import _poweroid, _poweroid_jacobian
    tight = dict(ftol=1e-15, xtol=1e-15, gtol=1e-15)
    return optimize.curve_fit(_poweroid, r, zi, p0=p0, sigma=se, absolute_sigma=True,
                              jac=_poweroid_jacobian, **tight, **kw)


@pytest.mark.parametrize("alpha, n", [(1.3, 12), (0.7, 8), (2.5, 6)])
def test_bounded_fit_is_the_least_squares_optimum(alpha, n):
    from tetrisdrag.analysis.interface import _fit_poweroid_bounded
    rng = np.random.default_rng(n)
    r = np.arange(4.0, 4.0 + n)
    se = rng.uniform(0.2, 0.6, n)
    zi = 80 - 0.6 * r**alpha + rng.normal(0, se)
    p, cov = _fit_poweroid_bounded(r, zi, se)
    q, qcov = _curve_fit(r, zi, se, (80, 0.6, alpha), method="lm", maxfev=100_000)
    np.testing.assert_allclose(p, q, rtol=1e-6)
    np.testing.assert_allclose(cov, qcov, rtol=1e-5)


def test_bounded_fit_finds_an_optimum_on_the_bound():
    """A profile flatter than any poweroid within the bounds (a logarithm) puts alpha on
    its lower bound, where the trust region from alpha = 1 needs hundreds of steps."""
    from tetrisdrag.analysis.interface import _BOUNDS, _fit_poweroid_bounded
    r = np.arange(5.0, 9.0)
    zi, se = 60 - 20 * np.log(r), np.full(4, 0.3)
    p, _ = _fit_poweroid_bounded(r, zi, se)
    q, _ = _curve_fit(r, zi, se, (zi[0] + 5, 5, 1.0), bounds=_BOUNDS, max_nfev=100_000)
    assert p[2] == _BOUNDS[0][2] == pytest.approx(q[2], rel=1e-9)
    np.testing.assert_allclose(p, q, rtol=1e-6)


def test_resampled_alphas_are_each_resamples_own_fit(runs):
    """The resamples fitted together give the alphas each one's own fit gives (the naive
    oracle: :meth:`InterfaceProfile.fit` from the whole sample's fits, run by run)."""
    from tetrisdrag.analysis.interface import resampled_alphas
    from tetrisdrag.analysis.stats import resample_runs
    prof = InterfaceProfile(depths=[40.0, 60.0, 150.0]).compute(runs)
    fits = prof.fit()
    assert np.isnan(fits[2].alpha)          # nothing lifted that deep: the line start
    profiles = [prof.resampled(rows) for rows in resample_runs(len(runs), 40, 2)]
    ours = resampled_alphas(profiles, fits)
    naive = np.array([[f.alpha for f in p.fit(start=fits)] for p in profiles])
    assert np.isfinite(ours[:, :2]).all() and ours.shape == (40, 3)
    np.testing.assert_allclose(ours, naive, rtol=1e-6)
