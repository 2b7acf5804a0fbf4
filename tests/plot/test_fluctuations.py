"""Tests of tetrisdrag.plot.fluctuations."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from plot_helpers import _check_axes  # noqa: E402

from tetrisdrag.plot.fluctuations import (fluctuations_plot, residual_acf_plot,  # noqa: E402
                                          stick_slip_plot)
from tetrisdrag.plot.style import as_runs  # noqa: E402


def test_fluctuations_plot_is_dF_over_F_of_one_run(datasets):
    ds = datasets[-1]
    ax = fluctuations_plot(ds, ensemble=datasets)
    _check_axes(ax)
    run = as_runs(ds)[0]
    line = next(li for li in ax.lines if li.get_label().startswith("one run"))
    z, F = line.get_xdata(), line.get_ydata()
    k = np.searchsorted(-run.z, -z[0])  # z decreases with k
    assert F[0] == pytest.approx((run.F[k + 1] - run.F[k]) / run.F[k])
    assert len(ax.collections) == 1  # the ensemble band


def test_stick_slip_plot_marks_the_largest_slip(datasets):
    ax = stick_slip_plot(datasets)
    _check_axes(ax)
    assert ax.void_ax.get_ylabel()
    ev, i = ax.slips.events, ax.event
    assert ev.size[i] == ev.size.max()
    span = [p for p in ax.patches]
    assert span, "the event is shaded"
    x0, x1 = span[0].get_x(), span[0].get_x() + span[0].get_width()
    assert x1 - x0 == 1
    force = ax.lines[0]
    k = int(x0)
    steps, F = force.get_xdata(), force.get_ydata()
    drop = F[steps == k][0] - F[steps == k + 1][0]
    assert drop == ev.size[i] > 0
    c = ax.coincidence
    assert 0 <= c["fraction"] <= 1 and 0 <= c["base_rate"] <= 1


def test_stick_slip_plot_shows_the_claims_events(datasets):
    """Fig. 5 draws the slips the stick-slip section counts, in the same windows."""
    from tetrisdrag.analysis.report import analyze
    from tetrisdrag.plot.figures import windows_of
    res = analyze(datasets, n_boot=5, n_boot_exponents=2)
    ax = stick_slip_plot(datasets, windows=windows_of(res))
    st = res.stickslip
    assert len(ax.slips.events.k) == st.n_events
    assert ax.slips.events.threshold == pytest.approx(st.threshold_relative)
    assert ax.coincidence["hits"] == st.coincide_void_collapse
    assert ax.coincidence["base_rate"] == pytest.approx(st.base_rate_void_collapse)


def test_stick_slip_plot_needs_the_wake(datasets):
    bare = [ds.drop_vars(["wake_void", "wake_depth", "wake_truncated"]) for ds in datasets]
    with pytest.raises(KeyError, match="wake_void"):
        stick_slip_plot(bare)


def test_residual_acf_plot_draws_the_analysis_acf(analysis):
    ax = residual_acf_plot(analysis)
    _check_axes(ax)
    fl = analysis.fluctuations
    pooled = next(li for li in ax.lines if li.get_label().startswith("pooled"))
    np.testing.assert_allclose(pooled.get_ydata(), np.asarray(fl.acf, float))
    assert "band" in ax.get_legend().get_texts()[0].get_text()
    assert ("uncorrelated" if fl.uncorrelated else "correlated") in ax.get_title()
    sizes = {li.get_label() for li in ax.lines if li.get_label().startswith("D = ")}
    assert sizes == {f"D = {D}" for D in fl.per_size}
