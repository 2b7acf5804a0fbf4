import numpy as np
import pytest

from tetrisdrag.analysis import (
    LocalExponent,
    WindowedPowerLaw,
    fit_two_term,
    windowed_power_law,
)

C1, C2 = 3.0, 0.4


def two_term(z, D):
    return C1 * D * z + C2 * z**2


def test_local_exponent_of_a_square_law(make_runs):
    le = LocalExponent(n_boot=50).compute(make_runs([4], 20, lambda z, D: 0.3 * z**2, seed=1))
    lam, lo, hi = le.lambda_eff[4], le.lower[4], le.upper[4]
    assert np.all(lo <= hi)
    assert np.mean((lo <= 2) & (2 <= hi)) > 0.5          # 68 % band
    assert abs(np.mean(lam) - 2) < 0.02
    assert le.x[4].min() >= 2 and le.x[4].max() <= 40 - 4  # default depth window


def test_local_exponent_follows_the_two_term_form(make_runs):
    le = LocalExponent(n_boot=50).compute(make_runs([4], 20, two_term, seed=2))
    x, lam = le.x[4], le.lambda_eff[4]
    truth = (C1 + 2 * C2 * x) / (C1 + C2 * x)              # dlog F / dlog z at z = x D
    inner = slice(1, -1)                                   # one-sided differences at the ends
    lam, lo, hi, truth = lam[inner], le.lower[4][inner], le.upper[4][inner], truth[inner]
    assert np.mean((lo <= truth) & (truth <= hi)) > 0.5     # 68 % band
    # Averages over a few bins follow the rise from ~1.25 to ~1.9.
    for part in (slice(0, 5), slice(-5, None)):
        assert abs(lam[part].mean() - truth[part].mean()) < 0.03
    assert truth[-5:].mean() - truth[:5].mean() > 0.3


def test_two_term_fit_recovers_coefficients(make_runs):
    fit = fit_two_term(make_runs([2, 4, 8], 10, two_term, seed=3))
    se = np.sqrt(np.diag(fit.cov))
    assert abs(fit.c1 - C1) < 3 * se[0] and abs(fit.c2 - C2) < 3 * se[1]
    assert se[0] < 0.05 * C1 and se[1] < 0.05 * C2
    assert 0.6 < fit.chi2_red < 1.5
    assert fit.cov[0, 1] < 0                               # D z and z^2 trade off


def test_two_term_fit_flags_a_wrong_form(make_runs):
    fit = fit_two_term(make_runs([2, 4, 8], 10, lambda z, D: 0.01 * z**3, seed=3))
    assert fit.chi2_red > 10


@pytest.mark.parametrize("lam", [2.0, 2.15])
def test_windowed_power_law_ci(lam):
    rng = np.random.default_rng(4)
    z = 120.7 - 2.0 * np.arange(60)
    F_runs = [rng.poisson(0.2 * np.maximum(z, 0) ** lam) for _ in range(30)]
    fit = windowed_power_law(z, F_runs, window=(20, 100), n_boot=300)
    assert fit.ci[0] < lam < fit.ci[1]
    assert fit.ci[1] - fit.ci[0] < 0.05                    # tight enough to tell 2 from 2.15
    assert fit.window == (20, 100) and fit.n_runs == 30
    assert fit.n_points == np.sum((z >= 20) & (z <= 100))
    assert fit.prefactor == pytest.approx(0.2, rel=0.2)


def test_windowed_power_law_takes_per_run_depths():
    rng = np.random.default_rng(0)
    zs = [80.0 + rng.uniform(0, 2) - 2.0 * np.arange(40) for _ in range(30)]
    fit = windowed_power_law(zs, [rng.poisson(0.5 * z.clip(0) ** 2) for z in zs], (20, 70),
                             n_boot=200)
    assert fit.ci[0] < 2 < fit.ci[1]
    with pytest.raises(ValueError):
        windowed_power_law(zs, [np.zeros(40)] * 30, (10, 70))


def test_default_window_excludes_surface_and_floor(make_runs):
    # A square law, spoiled in the surface layer (z < 2D) and near the floor.
    def spoiled(z, D):
        F = 0.3 * z**2
        F = np.where(z < 2 * D, 3 * D * D, F)
        return np.where(z > 37 * D, 0.5 * F, F)           # bottom < ~D above the floor
    runs = make_runs([4], 20, spoiled, seed=6)
    fit = WindowedPowerLaw(n_boot=200).compute(runs).fits[4]
    assert fit.ci[0] < 2 < fit.ci[1]
    assert fit.window[0] == 8 and fit.window[1] < 40 * 4 - 16
    raw = WindowedPowerLaw(z_min_D=0.0, floor_D=-2.0, n_boot=200).compute(runs).fits[4]
    assert not raw.ci[0] < 2 < raw.ci[1]
