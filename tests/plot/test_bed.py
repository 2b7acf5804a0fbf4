"""Tests of tetrisdrag.plot.bed."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from plot_helpers import H0, W  # noqa: E402

from tetrisdrag.model import Params, push_vector  # noqa: E402
from tetrisdrag.plot import COLORS  # noqa: E402
from tetrisdrag.plot.bed import snapshot_panels  # noqa: E402
from tetrisdrag.simulation import Simulation  # noqa: E402

# -- Fig. 2 ---------------------------------------------------------------------------

def _bars(ax):
    from matplotlib.collections import LineCollection
    lc = next(c for c in ax.collections if isinstance(c, LineCollection))
    return [tuple(np.round(c, 3)) for c in lc.get_colors()]


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("shape,drive,k", [("diamond", (0, 1), 5), ("disk", (1, 1), 5),
                                           ("plate", (-3, 1), 9), ("diamond", (2, 5), 12)])
def test_panel_a_is_the_bed_between_lift_and_relaxation(shape, drive, k):
    """Also for slanted pushes and across the periodic boundary (-3:1 wraps): panel
    (a) is the bed before the step with the cluster and the object moved by the
    step's push (MODEL.md section 7), nothing else moved, no site covered twice."""
    p = Params(W=W, H0=H0, D=4, seed=3, shape=shape, drive=drive)
    sim = Simulation(p)
    sim.settle()
    for _ in range(k):
        sim.step()
    before = sim.state
    vx, vy = push_vector(*p.drive, *sim.drive_progress)
    lifted, after = snapshot_panels(sim, k, mode="vector").states[:2]
    C = lifted.last_cluster
    assert len(C) > 0 and np.array_equal(C, after.last_cluster)
    want_x, want_y = before.x.copy(), before.y.copy()
    want_x[C], want_y[C] = (want_x[C] + vx) % W, want_y[C] + vy
    np.testing.assert_array_equal(lifted.x, want_x)
    np.testing.assert_array_equal(lifted.y, want_y)
    np.testing.assert_array_equal(lifted.s, before.s)
    assert (lifted.xc, lifted.yc) == ((before.xc + vx) % W, before.yc + vy)
    grid = lifted.occupancy()
    assert np.sum(grid >= 0) == 2 * lifted.n_dimers
    assert np.sum(grid == -2) == len(p.offsets()) and len(lifted.last_moved) == 0


def test_snapshot_panels_three_panels_one_legend():
    fig = snapshot_panels(Params(W=W, H0=H0, D=4, seed=1), 6, mode="vector")
    assert isinstance(fig, Figure)
    axes = fig.axes
    assert len(axes) == 3 and all(ax.get_xlabel() for ax in axes)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in axes)
    green, orange = tuple(np.round(to_rgba(COLORS["lifted"]), 3)), \
        tuple(np.round(to_rgba(COLORS["moved"]), 3))
    a, b, c = (_bars(ax) for ax in axes)
    assert green in a and orange not in a
    assert orange in b and green not in b
    assert green in c and orange not in c
    sa, sb, sc = fig.states
    assert len(sa.last_cluster) > 0 and len(sb.last_moved) > 0
    assert f"F = {len(sa.last_cluster)}" in axes[0].get_title()
    assert "before the relaxation" in fig.caption


def test_snapshot_panels_after_steps_and_errors():
    p = Params(W=W, H0=H0, D=4, seed=1)
    fig = snapshot_panels(p, 2, exact=False, mode="vector")
    assert "after the step's relaxation" in fig.caption
    sim = Simulation(p)
    sim.run()
    with pytest.raises(ValueError):
        snapshot_panels(sim, 3)
    with pytest.raises(ValueError, match="ends"):
        snapshot_panels(p, sim.k - 1)
