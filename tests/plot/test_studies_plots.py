"""The study figures draw what their sections hold."""


import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis.sections import studies
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import AnalysisResults, plain
from tetrisdrag.analysis.sections.study_results import AngleSection
from tetrisdrag.plot import studies as ps

CFG = AnalysisConfig(n_boot=10)


def law(z, D):
    return 5 * np.maximum(z, 0) ** 2


@pytest.fixture
def make_runs():
    """``make_runs(sizes, n, law, H0, seed)``: results-like Datasets with Poisson forces."""
    def make(sizes, n, mean_F, H0, seed=0):
        rng = np.random.default_rng(seed)
        out = []
        for D in sizes:
            for i in range(n):
                h_s = H0 - rng.uniform(0, 2)
                z = h_s - 2 * D - 2.0 * np.arange(int(h_s // 2) - D)
                out.append(xr.Dataset({"z": ("step", z), "F": ("step", rng.poisson(mean_F(z, D)))},
                                      attrs={"W": 512, "H0": H0, "D": D, "seed": i,
                                             "h_s": h_s, "p_right": 0.5}))
        return out
    return make


def as_read(sec):
    """``sec`` in the form the figures take (as read back from ``analysis.json``)."""
    return sec.read()


@pytest.fixture
def similar(make_runs):
    runs = []
    for D in (2, 4, 8):
        runs += make_runs((D,), 5, law, H0=50 * D, seed=D)
    return runs


def test_step_changes_plot(make_runs):
    sec = as_read(studies.step_changes(make_runs((2, 4), 5, law, H0=80), CFG))
    ax1, ax2 = ps.step_changes_plot(sec)
    assert len(ax1.containers) == 2                       # plain and detrended, with intervals
    labels = [t.get_text() for t in ax2.get_legend().get_texts()]
    assert sum(t.startswith("D=") for t in labels) == 2


def test_similar_collapse_plot(similar):
    sec = as_read(studies.similar_collapse(similar, CFG))
    ax1, ax_a, ax2 = ps.similar_collapse_plot(sec)
    assert len(ax1.containers) == len(sec.z_D)
    np.testing.assert_allclose(ax1.containers[0].lines[0].get_xdata(), [2, 4, 8])
    # the exponent between consecutive sizes, at each z/D, beside the rule's a = 2
    assert len(ax_a.containers) == len(sec.z_D)
    np.testing.assert_allclose(ax_a.containers[0].lines[0].get_xdata(), [8**0.5, 32**0.5])
    assert [tuple(line.get_ydata()) for line in ax_a.lines if len(line.get_ydata()) == 2
            and line.get_linestyle() == ":"] == [(2, 2)]


def test_history_study_plot(make_runs):
    runs = make_runs((2,), 4, law, H0=100) + make_runs((2,), 4, law, H0=200, seed=1)
    sec = as_read(studies.history_study(runs, CFG))
    panels = ps.history_study_plot(sec)
    assert [ax.get_title() for ax in panels] == [f"at $z/D$ = {q:g}" for q in CFG.study_at_D]
    ax2 = ps.history_mismatch_plot(sec)
    assert [t.get_text() for t in ax2.get_legend().get_texts()] == ["z", "travelled"]
    # one row per (size, pair of fill heights), labels horizontal, both variables beside it
    assert [t.get_text() for t in ax2.get_yticklabels()] == ["D=2, H0 100 vs 200"]
    assert all(t.get_rotation() == 0 for t in ax2.get_yticklabels())
    assert [c.lines[0].get_ydata()[0] for c in ax2.containers] == [-0.2, 0.2]


def test_speed_angle_shape_plots(make_runs):
    base = make_runs((4,), 3, law, H0=160)
    capped = [ds.assign_attrs(max_sweeps=2) for ds in make_runs((4,), 3, law, H0=160, seed=1)]
    axes = ps.speed_plot(as_read(studies.speed_study(base + capped, CFG)))
    # speed on a log axis in v = 1/cap; the uncapped drive is the reference line at 1
    assert axes[0].get_xscale() == "log" and axes[0].lines[0].get_ydata()[0] == 1
    for ds in base:
        ds["xc"] = ("step", np.full(ds.sizes["step"], 100))
    disks = [ds.assign_attrs(shape="disk") for ds in base]
    ax, _ = ps.shape_plot(as_read(studies.shape_study(base + disks, CFG)))
    assert [t.get_text() for t in ax.get_xticklabels()] == ["H0=160\nD=4"]
    mirrored = [ds.assign_attrs(drive="0:2") for ds in make_runs((4,), 3, law, H0=160, seed=2)]
    for ds in mirrored:
        ds["xc"] = ("step", np.full(ds.sizes["step"], 100))
    angle = studies.angle_study(base + mirrored, CFG)
    ax1, *_ = ps.angle_plot(as_read(angle))
    assert len(ax1.texts) == 2
    # the section as computed (arrays, as reproduce hands it over) draws the same
    assert len(ps.angle_plot(angle)[0].texts) == 2


def _angle(d):
    """An angle section of the entries ``d``, as read back."""
    return AngleSection.from_plain(plain(d))


def test_angle_detail_plot_draws_each_drive_and_the_cluster():
    r = [-1.0, 0.0, 1.0]
    sec = {"D": 2, "H0": 100, "drives": ["0:1", "1:1", "-1:1"], "at_D": [10, 20],
           "curves": {d: {"z": [10.0, 20.0, 40.0], "per_row": [1.0, 4.0, 16.0]}
                      for d in ("0:1", "1:1", "-1:1")},
           "cluster": {"drives": ["0:1", "1:1", "-1:1"], "r_D": r,
                       "profile": np.ones((3, 2, 3)).tolist(),
                       "fraction": np.full((3, 2, 3), 0.9).tolist()}}
    ax1, ax2 = ps.angle_detail_plot(_angle(sec))
    assert [line.get_label() for line in ax1.get_lines()] == sec["drives"]
    assert len(ax2.get_lines()) == 3
    # a mirrored drive is dashed in its partner's colour
    lines = {line.get_label(): line for line in ax1.get_lines()}
    assert lines["-1:1"].get_color() == lines["1:1"].get_color()
    assert lines["-1:1"].get_linestyle() == "--"
    sec.pop("cluster")
    assert len(ps.angle_detail_plot(_angle(sec))) == 1
    # a drive outside the model's applicability is red and says so
    (ax1,) = ps.angle_detail_plot(_angle({**sec, "sideways": [False, True, False]}))
    lines = {line.get_label(): line for line in ax1.get_lines()}
    assert set(lines) == {"0:1", "1:1 (outside the model)", "-1:1"}
    assert lines["1:1 (outside the model)"].get_color() == "tab:red"
    # flags as computed (an array) reach the figure as the results read them
    computed = AngleSection.from_plain({**sec, "sideways": np.array([False, True, False])})
    (ax1,) = ps.angle_detail_plot(AnalysisResults(sections={"angle": computed}).angle)
    assert "1:1 (outside the model)" in [line.get_label() for line in ax1.get_lines()]


def test_history_study_plot_tests_the_start_depth_scaling(make_runs):
    runs = []
    for c in (25, 50):                      # two sizes at each of two z0/D
        for D in (2, 4):
            runs += make_runs((D,), 3, law, H0=c * D, seed=c + D)
    sec = as_read(studies.history_study(runs, CFG))
    assert set(sec.scaling) == {"25", "50"}
    ax3 = ps.history_scaling_plot(sec)
    labels = [t.get_text() for t in ax3.get_legend().get_texts()]
    assert labels == ["D=2", "D=4", "z0/D = 25", "z0/D = 50"]
    # F = 5 z^2 whatever the start: F/D^2 = 5 (z/D)^2 on every curve
    line = next(l for l in ax3.get_lines() if l.get_label() == "z0/D = 50")
    np.testing.assert_allclose(line.get_ydata(), 5 * line.get_xdata() ** 2, rtol=0.05)
