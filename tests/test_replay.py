"""Replay: any step, reached by seeking in any order, is the step of a fresh run."""

import numpy as np
import pytest

from tetrisdrag.model import Params
from tetrisdrag.replay import Replay
from tetrisdrag.simulation import Simulation

PARAMS = Params(W=48, H0=30, D=3, seed=4)


@pytest.fixture(scope="module")
def fresh():
    """States and per-dimer lift / move counts of an uninterrupted run, after every step."""
    sim = Simulation(PARAMS)
    sim.settle()
    n = sim.state.n_dimers
    lifted, moved = np.zeros(n, int), np.zeros(n, int)
    states, counts = [sim.state], [(lifted.copy(), moved.copy())]
    while not sim.finished:
        sim.step()
        lifted[sim.last_cluster] += 1
        moved[sim.last_moved] += 1
        states.append(sim.state)
        counts.append((lifted.copy(), moved.copy()))
    return states, counts, sim.records.as_arrays()


@pytest.mark.parametrize("every", [None, 1, 4])
def test_seeking_gives_the_uninterrupted_run(fresh, every):
    states, counts, records = fresh
    replay = Replay(PARAMS, every=every)
    assert replay.n_steps == len(states) - 1
    for name, values in records.items():
        np.testing.assert_array_equal(replay.records[name], values)
    order = [5, 2, 9, replay.n_steps, 0, 6, 7, 3, replay.n_steps - 1, 1]
    for n in order:
        frame, want = replay.at(n), states[n]
        for name in ("x", "y", "s", "last_cluster", "last_moved"):
            np.testing.assert_array_equal(getattr(frame.state, name), getattr(want, name))
        assert (frame.state.xc, frame.state.yc) == (want.xc, want.yc)
        np.testing.assert_array_equal(frame.n_lifted, counts[n][0])
        np.testing.assert_array_equal(frame.n_moved, counts[n][1])


def test_extent_covers_every_step(fresh):
    states, _, _ = fresh
    replay = Replay(PARAMS, every=None)
    W = PARAMS.W
    for st in states[1:]:
        dx = (st.x[st.last_cluster] - st.xc + W // 2) % W - W // 2
        assert len(dx) == 0 or np.abs(dx).max() < replay.reach
        assert st.y.max() + 1 < replay.top and st.object_sites()[:, 1].max() + 1 < replay.top
    assert len(replay.wake_void) == replay.n_steps


def test_out_of_range_and_bad_every():
    replay = Replay(Params(W=32, H0=20, D=2, seed=1, steps=3), every=2)
    with pytest.raises(ValueError, match="0..3"):
        replay.at(4)
    with pytest.raises(ValueError, match="every"):
        Replay(PARAMS, every=0)
