import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tetrisdrag.analysis import (
    Collapse,
    EffectiveSizeCollapse,
    ForceCurve,
    collapse_quality,
)


def scaling(z, D, d0=0.0):
    """D^2 f(z/D) with f not a power law, so (a, b) are identifiable."""
    s = D + d0
    return s**2 * (2 * (z / s) + 0.5 * (z / s) ** 2)


def curve(x, y, se):
    return ForceCurve(np.asarray(x, float), np.asarray(y, float), np.full(len(x), se),
                      np.full(len(x), 10))


def test_quality_is_chi2_per_point():
    x = np.arange(10.0)
    # Offset of 1 with se1^2 + se2^2 = 1: chi2 per point is exactly 1.
    q, pairs = collapse_quality({1: curve(x, x, 0.5**0.5), 2: curve(x, x + 1, 0.5**0.5)}, 0, 0)
    assert q == pytest.approx(1.0) and pairs == {(1, 2): pytest.approx(1.0)}
    q, _ = collapse_quality({1: curve(x, x, 0.5**0.5), 2: curve(x, x + 3, 0.5**0.5)}, 0, 0)
    assert q == pytest.approx(9.0)


def test_quality_interpolates_in_overlap_only():
    # Curve 2 on a coarser grid reaching further: only x in [2, 8] is compared.
    q, _ = collapse_quality({1: curve(np.arange(9.0), 3 * np.arange(9.0), 1),
                             2: curve([2, 5, 8, 30], [6, 15, 24, 0], 1)}, 0, 0)
    assert q == pytest.approx(0.0, abs=1e-12)


def test_interpolated_points_carry_propagated_variance():
    # Curve 2 (se 1) at x = 0, 2, 4 is interpolated at x = 1, 3 with variance
    # (1/2)^2 + (1/2)^2 = 1/2: chi2 there is 2, at its own points 1.
    q, _ = collapse_quality({1: curve(np.arange(5.0), np.zeros(5), 1e-6),
                             2: curve([0, 2, 4], np.ones(3), 1)}, 0, 0)
    assert q == pytest.approx((3 * 1 + 2 * 2) / 5)


def test_no_overlap_is_nan():
    q, pairs = collapse_quality({1: curve([0, 1, 2], [0, 1, 2], 1),
                                 2: curve([5, 6, 7], [0, 1, 2], 1)}, 0, 0)
    assert np.isnan(q) and pairs == {}


def test_collapsing_curves_have_quality_near_one(make_runs):
    col = Collapse(a=2, b=1).compute(make_runs([2, 4, 8], 12, scaling, seed=0))
    assert 0.6 < col.quality < 1.5
    assert set(col.pair_quality) == {(2, 4), (2, 8), (4, 8)}
    np.testing.assert_allclose(col.x[4], col.curves[4].z / 4)
    np.testing.assert_allclose(col.y[4], col.curves[4].mean / 16)


def test_non_collapsing_curves_have_large_quality(make_runs):
    runs = make_runs([2, 4, 8], 12, lambda z, D: D**0.3 * scaling(z, D), seed=0)
    assert Collapse(a=2, b=1).compute(runs).quality > 20


def test_fit_exponents_recovers_truth(make_runs):
    # The bootstrap intervals cover well from a few tens of runs per size on
    # (about 75 % instead of 95 % with 12).
    col = Collapse(a=1.8, b=1.1, n_boot=40).compute(make_runs([2, 4, 8], 30, scaling, seed=0))
    fit = col.fit_exponents()
    assert fit.a_ci[0] < 2 < fit.a_ci[1] and fit.b_ci[0] < 1 < fit.b_ci[1]
    assert fit.a_ci[1] - fit.a_ci[0] < 0.3 and fit.b_ci[1] - fit.b_ci[0] < 0.15
    assert fit.quality < 1.5 and fit.samples.shape == (40, 2)


def test_fit_exponents_excludes_wrong_truth(make_runs):
    runs = make_runs([2, 4, 8], 30, lambda z, D: D**0.3 * scaling(z, D), seed=0)
    fit = Collapse(n_boot=40).compute(runs).fit_exponents()
    assert not fit.a_ci[0] < 2 < fit.a_ci[1]
    assert fit.a_ci[0] < 2.3 < fit.a_ci[1]


def test_effective_size_recovers_d0(make_runs):
    runs = make_runs([2, 4, 8], 12, lambda z, D: scaling(z, D, d0=1.5), seed=0)
    assert Collapse().compute(runs).quality > 20
    col = EffectiveSizeCollapse(n_boot=40).compute(runs)
    assert col.d0_ci[0] < 1.5 < col.d0_ci[1] and col.d0_ci[1] - col.d0_ci[0] < 0.5
    assert col.quality < 1.5
    np.testing.assert_allclose(col.x[2], col.curves[2].z / (2 + col.d0))


def test_onset_drops_small_sizes(make_runs):
    # D = 1 and 2 break the collapse (a correction decaying with D), larger D obey it.
    f = lambda z, D: scaling(z, D) * (1 + 0.5 * (D < 3) / D)
    col = Collapse().compute(make_runs([1, 2, 4, 8], 12, f, seed=0))
    onset, qualities = col.onset(threshold=2.0)
    assert onset == 4
    assert list(qualities) == [1, 2, 4] and qualities[1] > qualities[2] > 2 >= qualities[4]
    good = Collapse().compute(make_runs([1, 2, 4, 8], 12, scaling, seed=0))
    assert good.onset()[0] == 1


def _naive_quality(curves, a, b, d0, min_overlap=3):
    """The quality as NumPy expressions: each pair interpolated onto ``union1d``."""
    from tetrisdrag.analysis.stats import interpolate
    sc = {}
    for D, c in curves.items():
        ok = np.isfinite(c.se) & (c.se > 0)
        s = float(D) + d0
        sc[D] = (c.z[ok] / s**b, c.mean[ok] / s**a, (c.se[ok] / s**a) ** 2)
    sizes, pairs, total, count = list(sc), {}, 0.0, 0
    for i, D1 in enumerate(sizes):
        for D2 in sizes[i + 1:]:
            (x1, y1, v1), (x2, y2, v2) = sc[D1], sc[D2]
            if len(x1) < 2 or len(x2) < 2:
                continue
            lo, hi = max(x1[0], x2[0]), min(x1[-1], x2[-1])
            x = np.union1d(x1[(x1 >= lo) & (x1 <= hi)], x2[(x2 >= lo) & (x2 <= hi)])
            if len(x) < min_overlap:
                continue
            (f1, w1), (f2, w2) = interpolate(x, x1, y1, v1), interpolate(x, x2, y2, v2)
            chi2 = (f1 - f2) ** 2 / (w1 + w2)
            pairs[(D1, D2)] = float(chi2.mean())
            total, count = total + chi2.sum(), count + len(x)
    return (total / count if count else np.nan), pairs


def test_quality_is_the_naive_quality_to_the_last_bit():
    """The compiled quality does the NumPy expressions' arithmetic in their order: a
    Nelder-Mead fit on it takes the same path."""
    rng = np.random.default_rng(3)
    for _ in range(300):
        curves = {}
        for D in sorted(rng.choice([1, 2, 4, 8, 16], rng.integers(1, 5), replace=False)):
            m = int(rng.integers(0, 300))
            z = np.sort(rng.choice(np.arange(0, 700, 2.0) + D, m, replace=False))
            se = np.abs(rng.standard_normal(m))
            se[rng.random(m) < 0.05] = np.nan
            curves[int(D)] = ForceCurve(z, D * z + 3 * rng.standard_normal(m), se,
                                        np.ones(m, int))
        a, b, d0 = rng.uniform(0, 3), rng.uniform(0.2, 2), rng.uniform(-0.5, 2)
        q, pairs = collapse_quality(curves, a, b, d0)
        q0, pairs0 = _naive_quality(curves, a, b, d0)
        assert pairs == pairs0 and (q == q0 or (np.isnan(q) and np.isnan(q0)))


@given(st.lists(st.floats(-1e12, 1e12, allow_nan=False), max_size=1200), st.integers(0, 40))
@settings(max_examples=300, deadline=None)
def test_the_pairwise_sum_is_numpys_sum(values, lo):
    from tetrisdrag.analysis._kernels import pairwise_sum
    a = np.concatenate([np.full(lo, np.pi), values])
    assert pairwise_sum(a, lo, len(values)) == np.sum(a[lo:])


def test_the_pairwise_sum_adds_in_numpys_order():
    """Long sums of values of many magnitudes, which a sum in any other order misses."""
    from tetrisdrag.analysis._kernels import pairwise_sum
    rng = np.random.default_rng(0)
    for n in [7, 8, 9, 127, 128, 129, 136, 1000, 8191, 8193, 20000]:
        a = rng.standard_normal(n) * 10.0 ** rng.uniform(-8, 8, n)
        assert pairwise_sum(a, 0, n) == np.sum(a)
        assert pairwise_sum(a, 3, n - 3) == np.sum(a[3:])
