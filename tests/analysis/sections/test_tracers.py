"""The tracer section."""

import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.sections.tracers import _ends, field, grid_spacing, tracer_zones
from tetrisdrag.analysis.tracers import tracks


def test_tracer_zones_scale_with_the_wedge():
    small = tracer_zones(3.0)     # a wedge narrower than 6 D: the zones of D
    assert small["near"] == (0.0, 2.0) and small["flank"] == (2.0, 6.0)
    assert small["far"] == (6.0, np.inf)
    wide = tracer_zones(18.0)     # a small object's wide wedge
    assert wide["near"] == (0.0, 6.0) and wide["flank"] == (6.0, 18.0)
    assert wide["far"] == (36.0, np.inf)


def test_grid_spacing_from_jittered_points():
    rng = np.random.default_rng(0)
    v = np.repeat(np.arange(5) * 8.0 + 4, 6) + rng.integers(-1, 2, 30)
    assert grid_spacing(v) == pytest.approx(8.0, abs=0.5)


def test_field_folds_the_sides_and_starts_arrows_at_the_mean_position():
    # Two at offsets -9 and 9 on row 0 (one cell when folded), two at offset 1 on row 8.
    x0, y0 = 16 + np.array([-9, 9, 1, 1]), np.array([0, 0, 8, 8])  # the axis at W/2
    run = Run(z=np.array([1.0]), F=np.array([0]), D=1, W=32,
              extras={"tracer_x0": x0, "tracer_y0": y0,
                      "tracer_x": (x0 + np.array([-2, 2, 0, 0]))[None, :],
                      "tracer_y": (y0 + np.array([1, 1, 3, 5]))[None, :]})
    f = field([_ends(tracks(run))])
    assert f["cell"] == [8.0, 8.0] and f["folded"]
    ok = f["count"] > 0
    assert sorted(f["count"][ok]) == [2, 2]
    by_x = dict(zip(f["x_mean"][ok], zip(f["dx"][ok], f["dy"][ok], f["y_mean"][ok])))
    assert by_x[9.0] == (2.0, 1.0, 0.0)      # both outward by 2 once folded
    assert by_x[1.0] == (0.0, 4.0, 8.0)


def _tracer_run(rng, roll, interface=True, n=30, W=128):
    """D = 1, a lifted wedge of half-width 12 columns; tracers inside it rise and (``roll``)
    move out and fall back, those beyond stay put."""
    z = 2.0 * n - 2.0 * np.arange(n)
    h_s = z[0] + 2
    x0 = np.repeat(np.arange(-30, 31, 2), 2) + W // 2
    y0 = np.tile([20, 40], 31)
    off = x0 - W // 2
    inside = np.abs(off) <= 8
    t = np.linspace(0, 1, n)[:, None]
    up = np.where(t < 0.5, 12 * t, 6.0)
    out = np.where(t >= 0.5, 3 * (t - 0.5) * 2, 0.0) if roll else 0 * t
    down = np.where(t >= 0.5, -8 * (t - 0.5), 0.0) if roll else 0 * t
    jitter = rng.integers(-1, 2, size=(n, len(x0))) * (t > 0.9)
    dx = np.where(inside, np.round(np.sign(off) * out), 0)
    dy = np.where(inside, np.round(up + down) + jitter, 0)
    r = np.arange(-40, 41)
    extras = {"tracer_x0": x0, "tracer_y0": y0, "tracer_x": (x0 + dx).astype(int),
              "tracer_y": (y0 + dy).astype(int)}
    if interface:
        extras["interface_y"] = np.where(np.abs(r) <= 12, (h_s - z)[:, None] + np.abs(r), -1)
        extras["r"] = r
    return Run(z=z, F=np.full(n, 10), D=1, W=W, h_s=h_s, extras=extras)


@pytest.mark.parametrize("roll, interface, verdict", [
    (True, True, "supported"),
    (False, True, "not supported"),        # lifted and left there: no circulation
    (True, False, "inconclusive"),         # no measured reach to compare the zone with
])
def test_the_convective_rule_on_paths_of_known_answer(roll, interface, verdict):
    from types import SimpleNamespace

    from tetrisdrag.analysis.claims.convective import CONVECTIVE
    from tetrisdrag.analysis.config import AnalysisConfig
    from tetrisdrag.analysis.results import plain
    from tetrisdrag.analysis.sections.tracers import tracers
    cfg = AnalysisConfig(n_boot=30, z_min_D=2.0, floor_D=2.0)
    rng = np.random.default_rng(0)
    sec = tracers(SimpleNamespace(cfg=cfg, primary=[_tracer_run(rng, roll, interface)
                                                    for _ in range(10)]))
    res = AnalysisResults(config=plain(cfg.__dict__), sections={"tracers": sec})
    row = CONVECTIVE.row(res, "tracers")
    assert row.verdict == verdict, row.measured
    c = sec.sizes["1"]["circulation"]
    assert (c["area_inside"] > 0) is roll
    if interface:
        assert all(b["reach_D"] <= 12 for b in sec.sizes["1"]["by_depth"])
        from tetrisdrag.plot.tracers import convective_plot
        ax1, ax2 = convective_plot(sec.read())
        assert ax1.get_lines()[-1].get_label() == "zone = reach"
        assert len(ax1.containers) == 1 and len(ax2.containers) == 2


@pytest.mark.parametrize("lifted", [True, False])
def test_the_reach_at_heights_of_a_wedge_and_of_nothing_lifted(lifted):
    """The wedge reaches 12 columns at most (D = 1); where nothing is lifted, 0."""
    from tetrisdrag.analysis.config import AnalysisConfig
    from tetrisdrag.analysis.sections.tracers import reach_at_heights
    rng = np.random.default_rng(1)
    runs = [_tracer_run(rng, True) for _ in range(6)]
    if not lifted:
        runs = [Run(z=r.z, F=r.F, D=1, W=r.W, h_s=r.h_s,
                    extras={**r.extras, "interface_y": np.full_like(r.extras["interface_y"], -1)})
                for r in runs]
    value, ci = reach_at_heights(runs, 1, [20.0, 40.0], AnalysisConfig(n_boot=20))
    assert value.shape == (2,) and ci.shape == (2, 2)
    if lifted:
        assert 0 < value.max() <= 12
    else:
        assert not value.any() and not ci.any()
