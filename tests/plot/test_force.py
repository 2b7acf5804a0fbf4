"""Tests of tetrisdrag.plot.force."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from plot_helpers import SEEDS, SIZES, _check_axes  # noqa: E402

from tetrisdrag.analysis import Collapse, MeanForce  # noqa: E402
from tetrisdrag.plot.force import (collapse_plot, force_vs_depth, lambda_eff_plot,  # noqa: E402
                                   local_exponent_curves)
from tetrisdrag.plot.style import as_runs  # noqa: E402


def test_force_vs_depth_draws_the_mean_force(datasets):
    ax = force_vs_depth(datasets)
    _check_axes(ax)
    lines = {line.get_label(): line for line in ax.lines}
    runs = [r.masked(r.z >= 0) for r in as_runs(datasets)]
    mf = MeanForce().compute(runs)
    for D in SIZES:
        line = lines[f"D = {D} ({len(SEEDS)} runs)"]
        np.testing.assert_allclose(line.get_ydata(), mf.curves[D].mean)
        np.testing.assert_allclose(line.get_xdata(), mf.curves[D].z)
    assert len(ax.collections) == len(SIZES)  # one SE band each
    assert "rows" in ax.get_xlabel() and "dimers" in ax.get_ylabel()


def test_collapse_plot_log_log_with_quality(datasets):
    ax = collapse_plot(datasets)
    _check_axes(ax)
    assert ax.get_xscale() == ax.get_yscale() == "log"
    q = Collapse(a=2, b=1).compute(as_runs(datasets)).quality
    assert f"{q:.2f}" in ax.get_title()
    assert ax.collapse.quality == pytest.approx(q)
    assert ax.get_legend() is not None


def test_collapse_plot_effective_size(datasets):
    ax = collapse_plot(datasets, effective=True, n_boot=5)
    assert "d_0" in ax.get_title() and np.isfinite(ax.collapse.d0)
    _check_axes(ax)


def test_lambda_eff_plot_has_bands_and_the_line_at_two(datasets):
    ax = lambda_eff_plot(datasets, n_boot=20)
    _check_axes(ax)
    assert any(np.allclose(li.get_ydata(), 2) for li in ax.lines)
    assert set(ax.curves) == set(SIZES)
    assert ax.get_xscale() == "log"
    assert ax.two_term is not None and ax.windowed is not None


def test_local_exponent_curves_auto_widens_bins():
    from tetrisdrag.analysis import Run
    z = 400.5 - 2.0 * np.arange(198)
    runs = [Run(z=z + 0.3 * i, F=np.round(0.5 * z**2).astype(int), D=2) for i in range(3)]
    x, lam, lo, hi = local_exponent_curves(runs, "auto", n_boot=5)[2]
    assert np.all(np.diff(x) > 0)
    np.testing.assert_allclose(lam[x * 2 > 20], 2, atol=0.03)  # binning bias ~ 1/z^2 below
    gaps = np.diff(x * 2)
    assert gaps[-1] > 4 * gaps[0]  # deeper bins are wider
