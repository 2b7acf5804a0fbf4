"""Tests of tetrisdrag.plot.interface."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
from plot_helpers import SIZES, _check_axes  # noqa: E402

from tetrisdrag.plot.interface import default_depths, interface_plot  # noqa: E402
from tetrisdrag.plot.style import as_runs  # noqa: E402


def test_interface_plot_overlays_poweroid_fits(datasets):
    ax = interface_plot(datasets, depths=[14, 22])
    _check_axes(ax)
    assert len(ax.fits) == 2
    assert ax.yaxis_inverted()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for fit in ax.fits:
        if np.isfinite(fit.alpha):
            assert any(f"{fit.alpha:.2f}" in lab for lab in labels)
    assert any(np.isfinite(f.alpha) for f in ax.fits)


def test_default_depths_inside_the_runs(datasets):
    d = default_depths(datasets)
    runs = [r for r in as_runs(datasets) if r.D == max(SIZES)]
    assert len(d) == 3 and np.all(d <= min(r.z.max() for r in runs))
    assert np.all(d >= 2 * max(SIZES))
