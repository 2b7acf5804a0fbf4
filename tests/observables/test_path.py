"""Distances across and along the object's path (observables/_path.py)."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tetrisdrag.model import shape_offsets
from tetrisdrag.observables._path import path_coordinates, rear_extent


@settings(max_examples=300, deadline=None)
@given(st.integers(-30, 30), st.integers(1, 10), st.integers(0, 63), st.integers(0, 40),
       st.integers(0, 63), st.integers(0, 40))
def test_path_coordinates_are_the_nearest_image_by_trigonometry(a, b, x, y, xc, yc):
    W = 64
    across, along = path_coordinates([x], [y], xc, yc, (a, b), W)
    t = math.atan2(b, a)
    images = [(dx * math.sin(t) - (y - yc) * math.cos(t), dx * math.cos(t) + (y - yc) * math.sin(t))
              for dx in x - xc + W * np.arange(-40, 41)]  # shallow lines: images far out
    best = min(abs(c) for c, _ in images)
    assert abs(abs(across[0]) - best) < 1e-9
    assert any(abs(across[0] - c) < 1e-9 and abs(along[0] - s) < 1e-9 for c, s in images)


def test_vertical_drive_is_v1s_column_offset():
    """Pulled straight up: across is x - xc wrapped into [-W/2, W/2), along is y - yc."""
    x, y = np.arange(64), np.arange(64) % 7
    across, along = path_coordinates(x, y, 10, 3, (0, 1), 64)
    assert across.tolist() == ((x - 10 + 32) % 64 - 32).tolist()
    assert along.tolist() == (y - 3).tolist()


def test_rear_extent():
    assert rear_extent(shape_offsets("diamond", 4), (0, 1)) == 4
    assert rear_extent(shape_offsets("plate", 4), (0, 1)) == 0
    assert rear_extent(shape_offsets("diamond", 4), (1, 1)) == 4 / math.sqrt(2)
    assert rear_extent(shape_offsets("plate", 4), (-1000, 1)) > 3.99  # its far end, sideways
