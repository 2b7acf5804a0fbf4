"""Finite-size scaling fits on curves of known corrections."""

import numpy as np
import pytest

from tetrisdrag.analysis.scaling import fit_corrections, size_exponents

D = np.array([4, 8, 16, 32, 64])
X = np.linspace(2, 25, 12)


def curves(omega, b, noise, seed=0):
    y = X[None, :] ** 2 * (1 + b * D[:, None] ** -omega)
    se = noise * y
    return y + np.random.default_rng(seed).normal(size=y.shape) * se, se


@pytest.mark.parametrize("omega", [0.3, 0.7, 1.5])
def test_the_correction_exponent_is_recovered(omega):
    y, se = curves(omega, 1.5, 0.002)
    fit = fit_corrections(D, y, se)
    assert fit.omega == pytest.approx(omega, rel=0.1)
    np.testing.assert_allclose(fit.y, X**2, rtol=0.02)
    np.testing.assert_allclose(fit.b, 1.5, rtol=0.2)
    np.testing.assert_allclose(fit.correction([16])[0], 1.5 * 16.0**-omega, rtol=0.25)
    assert 0.5 < fit.chi2_per_dof < 1.6 and fit.dof == D.size * X.size - 2 * X.size - 1


def test_an_exact_collapse_has_no_correction():
    y, se = curves(0.7, 0.0, 0.002)
    fit = fit_corrections(D, y, se)
    assert np.all(np.abs(fit.correction(D)) < 0.01)
    np.testing.assert_allclose(fit.y, X**2, rtol=0.01)


def test_omega_at_its_bound_is_flagged():
    y, se = curves(0.7, 1.5, 0.002)
    assert not fit_corrections(D, y, se).at_bound
    assert fit_corrections(D, y, se, omega_range=(0.02, 0.4)).at_bound


def test_sizes_that_do_not_reach_are_left_out():
    y, se = curves(0.7, 1.5, 0.002)
    y[:2, -3:] = np.nan  # two sizes short of the three deepest x: three sizes remain there
    y[:3, -1] = np.nan   # two sizes at the deepest: not fitted
    fit = fit_corrections(D, y, se)
    assert np.isnan(fit.y[-1]) and np.isfinite(fit.y[-2])
    assert fit.omega == pytest.approx(0.7, rel=0.1)


def test_two_sizes_cannot_fix_omega():
    y, se = curves(0.7, 1.5, 0.002)
    with pytest.raises(ValueError, match="three sizes"):
        fit_corrections(D[:2], y[:2], se[:2])


def test_size_exponents():
    F = D[:, None] ** 2.0 * X[None, :] ** 2 * (1 + 2.0 * D[:, None] ** -1.0)
    a = size_exponents(D, F)
    assert a.shape == (len(D) - 1, len(X))
    assert np.all(a < 2) and np.all(np.diff(a, axis=0) > 0)  # the drift shrinks toward 2
    np.testing.assert_allclose(size_exponents(D, D[:, None] ** 2.5 * np.ones((1, 3))), 2.5)
    with pytest.raises(ValueError, match="increase"):
        size_exponents([4, 2], np.ones((2, 1)))
