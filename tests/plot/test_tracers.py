"""Tests of tetrisdrag.plot.tracers."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
from plot_helpers import SIZES, _check_axes  # noqa: E402

from tetrisdrag.analysis import tracks  # noqa: E402
from tetrisdrag.plot.style import as_runs  # noqa: E402
from tetrisdrag.plot.tracers import displacement_field_plot, tracer_tracks_plot  # noqa: E402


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


def test_displacement_field_plot_quiver_is_the_analysis_field(analysis):
    ax = displacement_field_plot(analysis)
    _check_axes(ax)
    f = analysis.tracers.sizes[str(max(SIZES))]["field"]
    count = np.asarray(f["count"])
    ok = count > 0
    from matplotlib.quiver import Quiver
    q = next(c for c in ax.collections if isinstance(c, Quiver))
    np.testing.assert_allclose(np.sort(q.U), np.sort(np.asarray(f["dx"], float)[ok]))
    np.testing.assert_allclose(np.sort(q.V), np.sort(np.asarray(f["dy"], float)[ok]))
    np.testing.assert_allclose(np.sort(q.X), np.sort(np.asarray(f["x_mean"], float)[ok]))
