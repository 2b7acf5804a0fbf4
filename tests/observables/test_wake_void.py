"""WakeVoid against a breadth-first search over the occupancy grid."""

from collections import deque

import pytest

from tetrisdrag.model import FREE, OBJECT, Params
from tetrisdrag.observables import WakeVoid
from tetrisdrag.simulation import Simulation


def cavity(state, reach):
    """Free sites of the path below the centre connected to the object, by BFS."""
    grid, W, D, xc, yc = state.occupancy(), state.W, state.D, state.xc, state.yc
    y0 = max(0, yc - D - reach)

    def in_path(x, y):
        dx = (x - xc + W // 2) % W - W // 2
        return abs(dx) <= D and y0 <= y <= yc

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
    def __init__(self, reach):
        self.reach, self.sizes, self.depths = reach, [], []

    def update(self, sim, record):
        st = sim.state
        assert (st.occupancy()[st.object_sites()[:, 1], st.object_sites()[:, 0]] == OBJECT).all()
        c = cavity(st, self.reach)
        self.sizes.append(len(c))
        self.depths.append(st.yc - st.D - min(y for _, y in c) if c else 0)


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("params", [Params(W=48, H0=30, D=3, seed=3),
                                    Params(W=64, H0=40, D=4, seed=7, p_right=0.2)])
def test_matches_brute_force(params):
    sim = Simulation(params)
    sim.settle()
    wake = sim.attach(WakeVoid())
    brute = sim.attach(BruteForce(8 * params.D + 16))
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
