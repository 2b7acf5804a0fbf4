"""Triggered averages and the run-level coincidence test on event sequences of known answer."""

import numpy as np
import pytest

from tetrisdrag.analysis.events import coincidence_test, triggered_average


def test_triggered_average_per_run_and_pooled():
    s1 = np.arange(10.0)
    s2 = 100 + np.arange(10.0)
    t = triggered_average([s1, s2], [np.array([2, 5]), np.array([0])], before=1, after=1)
    np.testing.assert_array_equal(t.lags, [-1, 0, 1])
    np.testing.assert_allclose(t.per_run[0], [2.5, 3.5, 4.5])
    np.testing.assert_allclose(t.per_run[1], [np.nan, 100, 101])  # no step before step 0
    np.testing.assert_allclose(t.mean, [2.5, (2 + 5 + 100) / 3, (3 + 6 + 101) / 3])
    assert t.events.tolist() == [2, 1]


def test_a_run_without_events_is_nan():
    t = triggered_average([np.ones(5)], [np.array([], dtype=int)], 1, 1)
    assert np.isnan(t.per_run).all()


def test_aligned_events_coincide_beyond_chance():
    rng = np.random.default_rng(1)
    second = [np.sort(rng.choice(300, 30, replace=False)) for _ in range(6)]
    first = [s[::2] for s in second]
    t = coincidence_test(first, second, [300] * 6, n_shifts=400, seed=2)
    assert t.observed == 1.0 and t.chance == pytest.approx(0.1, abs=0.03) and t.p_value < 0.01


def test_independent_events_are_at_chance():
    rng = np.random.default_rng(3)
    p = []
    for rep in range(40):
        first = [np.sort(rng.choice(200, 10, replace=False)) for _ in range(5)]
        second = [np.sort(rng.choice(200, 40, replace=False)) for _ in range(5)]
        p.append(coincidence_test(first, second, [200] * 5, n_shifts=200, seed=rep).p_value)
    assert 0.3 < np.median(p) < 0.7 and np.mean(np.array(p) < 0.05) < 0.15


def test_the_tolerance_widens_a_coincidence():
    t0 = coincidence_test([np.array([5])], [np.array([6])], [50], n_shifts=10)
    t1 = coincidence_test([np.array([5])], [np.array([6])], [50], n_shifts=10, tolerance=1)
    assert (t0.observed, t1.observed) == (0.0, 1.0)


def test_bad_arguments():
    with pytest.raises(ValueError, match=">= 0"):
        triggered_average([np.ones(3)], [np.array([1])], -1, 1)
    with pytest.raises(ValueError, match="event lists"):
        triggered_average([np.ones(3)], [], 1, 1)
    assert np.isnan(coincidence_test([np.array([], dtype=int)], [np.array([1])], [5]).p_value)
