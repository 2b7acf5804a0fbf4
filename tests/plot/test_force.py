"""Tests of tetrisdrag.plot.force."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from plot_helpers import SEEDS, SIZES, _check_axes  # noqa: E402

from tetrisdrag.plot.force import collapse_plot, force_vs_depth, lambda_eff_plot  # noqa: E402


def test_force_vs_depth_draws_the_analysis_curves(analysis):
    ax = force_vs_depth(analysis)
    _check_axes(ax)
    lines = {line.get_label(): line for line in ax.lines}
    for D in SIZES:
        c = analysis.force.curves[str(D)]
        z, mean = np.asarray(c["z"], float), np.asarray(c["mean"], float)
        line = lines[f"D = {D} ({len(SEEDS)} runs)"]
        np.testing.assert_allclose(line.get_xdata(), z[z >= 0])
        np.testing.assert_allclose(line.get_ydata(), mean[z >= 0])
    assert len(ax.collections) == len(SIZES)  # one SE band each
    assert "rows" in ax.get_xlabel() and "dimers" in ax.get_ylabel()


def test_collapse_plot_draws_the_claims_collapse(analysis):
    ax = collapse_plot(analysis)
    _check_axes(ax)
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert f"{analysis.collapse.quality:.2f}" in ax.get_title()
    for D in SIZES:
        c = analysis.collapse.curves[str(D)]
        line = next(li for li in ax.lines if li.get_label() == f"D = {D}")
        x, y = np.asarray(c["x"], float), np.asarray(c["y"], float)
        ok = (x > 0) & (y > 0)
        np.testing.assert_allclose(line.get_xdata(), x[ok])
        np.testing.assert_allclose(line.get_ydata(), y[ok])


def test_collapse_plot_effective_size(analysis):
    ax = collapse_plot(analysis, effective=True)
    eff = analysis.collapse.effective
    assert "d_0" in ax.get_title() and f"{eff['d0']:.2f}" in ax.get_title()
    assert f"{eff['quality']:.2f}" in ax.get_title()
    _check_axes(ax)


def test_lambda_eff_plot_draws_the_local_exponent(analysis):
    ax = lambda_eff_plot(analysis)
    _check_axes(ax)
    assert any(np.allclose(li.get_ydata(), 2) for li in ax.lines)
    assert ax.get_xscale() == "log"
    for D in SIZES:
        c = analysis.lambda_.local[str(D)]
        line = next(li for li in ax.lines if li.get_label().startswith(f"D = {D}"))
        np.testing.assert_allclose(line.get_xdata(), np.asarray(c["z_D"], float))
        inside = np.where(c["trusted"], np.asarray(c["lambda_eff"], float), np.nan)
        np.testing.assert_allclose(line.get_ydata(), inside)
    if analysis.lambda_.two_term:
        assert any("two-term" in li.get_label() for li in ax.lines)


def test_the_claims_figures_say_what_the_analysis_lacks():
    from tetrisdrag.analysis.results import AnalysisResults
    empty = AnalysisResults.from_dict({k: None for k in (
        "ensemble", "force", "collapse", "history", "immersion", "lambda_", "interface",
        "fluctuations", "stickslip", "heave", "tracers", "checks")})
    with pytest.raises(ValueError, match="the analysis has no collapse"):
        collapse_plot(empty)
    with pytest.raises(ValueError, match="the analysis has no mean force"):
        force_vs_depth(empty)
