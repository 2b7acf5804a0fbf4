"""Tests of tetrisdrag.plot.tracers."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from plot_helpers import SIZES, _check_axes  # noqa: E402

from tetrisdrag.analysis import DisplacementField, tracks  # noqa: E402
from tetrisdrag.plot.style import as_runs  # noqa: E402
from tetrisdrag.plot.tracers import (_spacing, displacement_field_plot,  # noqa: E402
                                     tracer_tracks_plot)


def test_tracer_tracks_start_at_initial_positions(datasets):
    ds = datasets[-1]
    ax = tracer_tracks_plot(ds)
    _check_axes(ax)
    t = tracks(as_runs(ds)[0])
    starts = {(float(x), float(y)) for x, y in zip(t.x0, t.y0)}
    segs = [c for c in ax.collections if hasattr(c, "get_segments")][0].get_segments()
    assert segs, "some tracer moved"
    assert all((s[0][0], s[0][1]) in starts for s in segs)
    assert ax.get_aspect() == 1.0


def test_displacement_field_plot_quiver_is_the_field(datasets):
    ax = displacement_field_plot(datasets, cell=(8.0, 8.0))
    _check_axes(ax)
    f = DisplacementField(cell=(8.0, 8.0)).compute(
        [r for r in as_runs(datasets) if r.D == max(SIZES)])
    from matplotlib.quiver import Quiver
    q = next(c for c in ax.collections if isinstance(c, Quiver))
    ok = f.count > 0
    np.testing.assert_allclose(np.sort(q.U), np.sort(f.dx[ok]))
    np.testing.assert_allclose(np.sort(q.V), np.sort(f.dy[ok]))


def test_grid_spacing_from_jittered_points():
    rng = np.random.default_rng(0)
    v = np.repeat(np.arange(5) * 8.0 + 4, 6) + rng.integers(-1, 2, 30)
    assert _spacing(v) == pytest.approx(8.0, abs=0.5)
