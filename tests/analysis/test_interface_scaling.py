"""The tied poweroid and the rescaled profiles on interfaces of known shape."""

import numpy as np
import pytest

from tetrisdrag.analysis.interface_scaling import (alpha_against_r_min, fit_tied_poweroid,
                                                   rescaled_profiles)

R = np.arange(1.0, 80.0)


@pytest.mark.parametrize("alpha", [0.8, 1.0, 1.7])
def test_alpha_is_recovered_with_noise(alpha):
    rng = np.random.default_rng(0)
    z_I = 200 - 0.3 * R**alpha + rng.normal(0, 0.5, R.size)
    fit = fit_tied_poweroid(R, z_I, np.full(R.size, 0.5), apex=200.0, r_min=4)
    assert abs(fit.alpha - alpha) < 3 * fit.alpha_se + 0.01
    assert fit.n_points == 76 and fit.alpha_se < 0.05


def test_a_free_offset_is_not_fitted():
    """A profile straight but for a flat top near the path: the tied fit says so."""
    z_I = np.where(R < 10, 190.0, 200 - R)
    low = fit_tied_poweroid(R, z_I, np.full(R.size, 0.1), apex=200.0, r_min=1)
    high = fit_tied_poweroid(R, z_I, np.full(R.size, 0.1), apex=200.0, r_min=20)
    assert high.alpha == pytest.approx(1.0, abs=0.01)
    assert abs(low.alpha - high.alpha) > 10 * max(low.alpha_se, high.alpha_se)


def test_alpha_against_r_min_skips_cuts_without_points():
    z_I = 100 - 0.5 * R
    fits = alpha_against_r_min(R, z_I, np.full(R.size, 0.1), 100.0, [2, 10, 78, 200])
    assert [f.r_min for f in fits] == [2, 10]
    assert all(f.alpha == pytest.approx(1.0) for f in fits)


def test_too_few_points():
    with pytest.raises(ValueError, match="three points"):
        fit_tied_poweroid(R[:2], 10 - R[:2], np.ones(2), apex=10.0)


def test_a_self_similar_wedge_collapses_and_a_fixed_one_does_not():
    depths = np.array([50.0, 100.0, 200.0])
    grid = np.linspace(0.05, 0.3, 11)
    similar = np.array([z - 0.5 * z * (R / z) ** 1.5 for z in depths])
    fixed = np.array([z - 0.5 * R**1.5 for z in depths])
    a = rescaled_profiles(depths, R, similar, grid)
    np.testing.assert_allclose(a, a[[0]].repeat(3, 0), rtol=1e-3)
    b = rescaled_profiles(depths, R, fixed, grid)
    assert np.nanmax(np.abs(b - b[[2]])) > 0.05


def test_rescaled_profiles_leave_what_a_depth_does_not_cover():
    out = rescaled_profiles([100.0], R[:10], (100 - R[:10])[None, :], np.array([0.05, 0.5]))
    assert np.isfinite(out[0, 0]) and np.isnan(out[0, 1])
