"""Depth windows."""

import numpy as np

from tetrisdrag.analysis.force import ForceCurve
from tetrisdrag.analysis.windows import history_window


def test_history_window_finds_where_curves_part():
    z = np.arange(5.0, 200.0, 4.0)
    se = np.full(len(z), 2.0)
    a = ForceCurve(z, z**2 / 10, se, np.full(len(z), 10))
    off = np.where(z > 100, 10.0 * (z - 100) / 10, 0.0)
    b = ForceCurve(z + 0.3, (z + 0.3) ** 2 / 10 + off, se, np.full(len(z), 10))
    w = history_window(a, b)
    assert w["window"] is not None
    assert 95 <= w["window"][1] <= 110 and w["window"][0] <= 10
    # Identical curves agree everywhere; curves apart from the start never do.
    assert history_window(a, a)["window"] == (5.0, float(z[-1]))
    far = ForceCurve(z, z**2 / 10 + 50, se, np.full(len(z), 10))
    assert history_window(a, far)["window"] is None
