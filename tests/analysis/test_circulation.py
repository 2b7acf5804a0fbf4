"""Enclosed areas and turning back on paths of known shape."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
import pytest

from tetrisdrag.analysis.circulation import enclosed_area, turned_back, unwrap


def test_a_square_counter_clockwise_and_clockwise():
    x = np.array([0, 3, 3, 0, 0])
    y = np.array([0, 0, 3, 3, 0])
    area = enclosed_area(np.c_[x, x], np.c_[y, -y])
    np.testing.assert_allclose(area, [9.0, -9.0])


def test_a_straight_displacement_encloses_nothing():
    t = np.arange(10.0)
    np.testing.assert_allclose(enclosed_area(np.c_[2 * t], np.c_[3 * t]), [0.0])


def test_an_open_arc_is_closed_by_its_chord():
    """Up the middle, out to the side and down: half a roll, closed by the chord."""
    x = np.array([0, 0, 2, 2])
    y = np.array([0, 2, 2, 0])
    assert enclosed_area(np.c_[x], np.c_[y])[0] == pytest.approx(-4.0)


def test_periodic_columns_are_unwrapped():
    W = 16
    x = np.array([14, 15, 0, 1, 1, 0, 15, 14, 14]) % W
    y = np.array([0, 0, 0, 0, 2, 2, 2, 2, 0])
    np.testing.assert_allclose(unwrap(np.c_[x], W).ravel(), [14, 15, 16, 17, 17, 16, 15, 14, 14])
    assert enclosed_area(np.c_[x], np.c_[y], W)[0] == pytest.approx(6.0)
    assert enclosed_area(np.c_[x], np.c_[y])[0] != pytest.approx(6.0)


@pytest.mark.parametrize("path, back", [
    ([0, 1, 2, 3, 2, 1], True),       # up 3, down 2
    ([0, -1, -2, -1, 0], True),       # down 2, up 2
    ([0, 1, 2, 3, 4], False),         # up only
    ([0, 1, 0, 1, 0, 1], False),      # jitter of one row
    ([0, -3, -1, -2.5], True),        # down 3, then up 2
    ([0, -3, -1.5, -2.5], False),     # down 3, up 1.5, down 1
    ([0, 2, 1, 3, 1.5], False),       # up 3, back 1.5 at most
])
def test_turned_back(path, back):
    assert turned_back(np.c_[path], min_rows=2).tolist() == [back]


def test_min_rows_must_be_positive():
    with pytest.raises(ValueError, match="min_rows"):
        turned_back(np.zeros((3, 1)), min_rows=0)


def _naive_turned_back(y, min_rows):
    """The definition, one path at a time: rose min_rows above its lowest point so far,
    then fell min_rows below its highest point after that (or the mirror of it)."""
    def goes_and_returns(z):
        rise = z - np.minimum.accumulate(z)
        hit = np.flatnonzero(rise >= min_rows)
        if not len(hit):
            return False
        after = z[hit[0]:]
        return bool((np.maximum.accumulate(after) - after >= min_rows).any())
    return np.array([goes_and_returns(c) or goes_and_returns(-c)
                     for c in np.asarray(y, float).T], dtype=bool)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 25), st.integers(1, 12), st.sampled_from([0.5, 1, 2, 3]),
       st.integers(0, 2**32 - 1))
def test_turned_back_is_the_definition_path_by_path(n, m, min_rows, seed):
    y = np.cumsum(np.random.default_rng(seed).integers(-2, 3, size=(n, m)), axis=0)
    assert turned_back(y, min_rows).tolist() == _naive_turned_back(y, min_rows).tolist()
