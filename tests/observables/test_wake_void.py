"""WakeVoid against a breadth-first search over the occupancy grid."""

import math
from collections import deque

import pytest

from tetrisdrag.model import FREE, OBJECT, Params
from tetrisdrag.observables import WakeVoid
from tetrisdrag.simulation import Simulation


def across_along(dx, dy, drive, W):
    """Distance from the line of direction ``drive`` through (0, 0), and along it,
    of the nearest periodic image of ``(dx, dy)``: plain trigonometry."""
    angle = math.atan2(drive[1], drive[0])
    best = None
    for image in (dx - W, dx, dx + W):
        along = image * math.cos(angle) + dy * math.sin(angle)
        across = image * math.sin(angle) - dy * math.cos(angle)
        if best is None or abs(across) < abs(best[0]):
            best = (across, along)
    return best


def rear(state, drive):
    """How far the object reaches behind its centre along the path."""
    return max(-across_along(x - state.xc, y - state.yc, drive, state.W)[1]
               for x, y in state.object_sites().tolist())


def cavity(state, reach, drive=(0, 1)):
    """Free sites of the path behind the centre connected to the object, by BFS."""
    grid, W, D, xc, yc = state.occupancy(), state.W, state.D, state.xc, state.yc
    back = rear(state, drive) + reach

    def in_path(x, y):
        if not 0 <= y < state.H:
            return False
        across, along = across_along(x - xc, y - yc, drive, W)
        return abs(across) <= D + 1e-9 and -back - 1e-9 <= along <= 1e-9

    seen, todo = set(), deque()
    for ox, oy in state.object_sites().tolist():
        for ex in (-1, 1):
            for ey in (-1, 1):
                x, y = (ox + ex) % W, oy + ey
                if in_path(x, y) and grid[y, x] == FREE and (x, y) not in seen:
                    seen.add((x, y))
                    todo.append((x, y))
    while todo:
        x, y = todo.popleft()
        for ex in (-1, 1):
            for ey in (-1, 1):
                n = ((x + ex) % W, y + ey)
                if in_path(*n) and grid[n[1], n[0]] == FREE and n not in seen:
                    seen.add(n)
                    todo.append(n)
    return seen


class BruteForce:
    def __init__(self, reach, drive=(0, 1)):
        self.reach, self.drive, self.sizes, self.depths = reach, drive, [], []

    def update(self, sim, record):
        st = sim.state
        assert (st.occupancy()[st.object_sites()[:, 1], st.object_sites()[:, 0]] == OBJECT).all()
        c = cavity(st, self.reach, self.drive)
        self.sizes.append(len(c))
        behind = max((-across_along(x - st.xc, y - st.yc, self.drive, st.W)[1] for x, y in c),
                     default=None)
        self.depths.append(0 if behind is None else math.floor(behind - rear(st, self.drive)
                                                               + 1e-9))


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("params", [Params(W=48, H0=30, D=3, seed=3),
                                    Params(W=64, H0=40, D=4, seed=7, p_right=0.2),
                                    Params(W=48, H0=30, D=3, seed=3, drive=(1, 1)),
                                    Params(W=48, H0=30, D=4, seed=2, drive=(-1, 3), shape="disk"),
                                    Params(W=40, H0=24, D=3, seed=5, drive=(5, 2), shape="plate",
                                           steps=40)])
def test_matches_brute_force(params):
    """The vertical drive, the lattice axis, a steep disk, and a shallow plate that
    wraps around the width."""
    sim = Simulation(params)
    sim.settle()
    wake = sim.attach(WakeVoid())
    brute = sim.attach(BruteForce(8 * params.D + 16, params.drive))
    sim.run()
    ds = wake.to_dataset()
    assert ds.wake_void.values.tolist() == brute.sizes
    assert ds.wake_depth.values.tolist() == brute.depths
    assert max(brute.sizes) > 0  # the object does leave a void


def test_truncation_is_flagged():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=7))
    sim.settle()
    wake = sim.attach(WakeVoid(depth=1))
    sim.run()
    ds = wake.to_dataset()
    assert ds.wake_truncated.values.any() and ds.wake_depth.values.max() <= 1
