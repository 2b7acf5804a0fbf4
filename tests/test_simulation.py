"""Tests of tetrisdrag.simulation beyond the model's: the lifted bed of a step."""

from __future__ import annotations

import numpy as np
import pytest

from tetrisdrag import Params, Simulation

P = Params(W=48, H0=20, D=3, seed=2, drive=(1, 2))


@pytest.mark.parametrize("engine", ["fast", "reference"])
def test_lifted_state_holds_the_engines_lifted_positions(engine):
    """On either engine: the cluster where the engine lifted it, the other dimers
    where they were before the step; kept steps are made one at a time."""
    sim = Simulation(P, engine=engine)
    sim.settle()
    sim.keep_lifted_positions()
    assert len(sim.advance()) == 1
    for _ in range(4):
        before = sim.state
        sim.step()
        lifted = sim.lifted_state(before)
        C = sim.last_cluster
        x, y, s = sim.lifted_positions()
        assert np.array_equal(lifted.x[C], x) and np.array_equal(lifted.y[C], y)
        others = np.setdiff1d(np.arange(before.n_dimers), C)
        assert np.array_equal(lifted.x[others], before.x[others])
        assert np.array_equal(lifted.y[others], before.y[others])
        assert (lifted.xc, lifted.yc) == sim.object_center


def test_lifted_positions_need_keeping_before_the_step():
    sim = Simulation(P)
    sim.settle()
    sim.step()
    with pytest.raises(RuntimeError, match="keep_lifted_positions"):
        sim.lifted_positions()
    sim.keep_lifted_positions()
    with pytest.raises(RuntimeError, match="before the step"):
        sim.lifted_positions()  # the last step was made before
    sim.step()
    assert len(sim.lifted_positions()[0]) == sim.records.F[-1]
    with pytest.raises(ValueError, match="sim.state from before the step"):
        sim.lifted_state(Simulation(Params(W=48, H0=30, D=3, seed=2)).state)
