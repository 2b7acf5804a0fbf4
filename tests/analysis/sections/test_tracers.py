"""The tracer section."""

import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.sections.tracers import field, grid_spacing, tracer_zones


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
    f = field([run])
    assert f["cell"] == [8.0, 8.0] and f["folded"]
    ok = f["count"] > 0
    assert sorted(f["count"][ok]) == [2, 2]
    by_x = dict(zip(f["x_mean"][ok], zip(f["dx"][ok], f["dy"][ok], f["y_mean"][ok])))
    assert by_x[9.0] == (2.0, 1.0, 0.0)      # both outward by 2 once folded
    assert by_x[1.0] == (0.0, 4.0, 8.0)
