import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.similarity import SizeSpread, start_depths_D


def runs_of(sizes, d0=0.0, n_runs=30, z0_D=40, seed=0):
    """``F = (D + d0)^2 f(z / (D + d0))`` with ``f(q) = q^1.8``, Poisson noise; ``H0 ~ D``."""
    rng = np.random.default_rng(seed)
    out = []
    for D in sizes:
        for _ in range(n_runs):
            z = z0_D * D + rng.uniform(0, 2) - 2.0 * np.arange(z0_D * D // 2)
            s = D + d0
            out.append(Run(z=z, F=rng.poisson(s**2 * np.maximum(z / s, 0) ** 1.8), D=D))
    return out


def test_start_depths():
    got = start_depths_D(runs_of((2, 4), n_runs=3))
    assert got[2] == pytest.approx(40.5, abs=0.6) and got[4] == pytest.approx(40.25, abs=0.3)


def test_an_exact_collapse_has_a_small_spread():
    sp = SizeSpread(z_D=(5, 10, 20), n_boot=100).compute(runs_of((2, 4, 8)))
    assert np.all(sp.spread < 0.03)
    assert np.all(sp.spread_ci[0] <= sp.spread) and np.all(sp.spread <= sp.spread_ci[1])
    np.testing.assert_allclose(sp.value, np.array([5, 10, 20])[:, None] ** 1.8 * np.ones(3),
                               rtol=0.03)


def test_corrections_to_scaling_shrink_with_D_and_d0_absorbs_them():
    sp = SizeSpread(z_D=(5, 10, 20), n_boot=50).compute(runs_of((2, 4, 8, 16), d0=2.0))
    assert np.all(sp.spread > 0.05)
    # F / D^2 = ((D + 2) / D)^0.2 q^1.8: the deviation from D = 16 falls as D grows.
    dev = np.abs(sp.deviation[:, :-1])
    assert np.all(np.diff(dev, axis=1) < 0)
    np.testing.assert_allclose(sp.deviation[:, 0], (4 / 2) ** 0.2 / (18 / 16) ** 0.2 - 1,
                               atol=0.02)
    assert sp.fit_d0() == pytest.approx(2.0, abs=0.5)
    assert np.all(sp.spread < 0.03)


def test_a_depth_outside_a_size_window_is_missing():
    sp = SizeSpread(z_D=(5, 60), n_boot=10).compute(runs_of((2, 4), z0_D=40))
    assert np.all(np.isfinite(sp.value[0])) and np.all(np.isnan(sp.value[1]))
    assert np.isnan(sp.spread[1])
