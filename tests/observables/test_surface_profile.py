"""SurfaceProfile against the column heights recomputed from every dimer, every step."""

import numpy as np
import pytest

from tetrisdrag.model import Params
from tetrisdrag.observables import SurfaceProfile
from tetrisdrag.simulation import Simulation


def brute_heights(state):
    top = np.zeros(state.W, dtype=np.int64)
    np.maximum.at(top, state.x, state.y + 1)
    np.maximum.at(top, (state.x + state.s) % state.W, state.y + 2)
    return top


class BruteForce:
    def __init__(self):
        self.rows, self.above = [], []

    def update(self, sim, record):
        st = sim.state
        top = brute_heights(st)
        self.rows.append(top)
        self.above.append(top[(st.xc + np.arange(-st.D, st.D + 1)) % st.W].mean())


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("engine", ["fast", "reference"])
@pytest.mark.parametrize("params", [
    Params(W=48, H0=30, D=3, seed=3),
    Params(W=16, H0=20, D=2, seed=1),                 # the heave wraps around
    Params(W=40, H0=24, D=2, seed=5, max_sweeps=1),   # unrelaxed beds keep moving
])
def test_matches_brute_force(engine, params):
    sim = Simulation(params, engine=engine)
    sim.settle()
    surface = sim.attach(SurfaceProfile())
    brute = sim.attach(BruteForce())
    sim.run()
    ds = surface.to_dataset()
    assert np.array_equal(ds.surface_y.values, np.array(brute.rows))
    assert np.allclose(ds.surface_above_object.values, brute.above)
    assert ds.surface_y0.values.sum() / params.W == sim.h_s  # the same heights as h_s


def test_heave_rises_above_the_initial_surface():
    sim = Simulation(Params(W=128, H0=60, D=6, seed=2))
    surface = sim.attach(SurfaceProfile())
    sim.run()
    heave = surface.to_dataset().surface_y.values.max(axis=1) - sim.h_s
    assert heave.max() > 5  # lifted material bulges above the bed


def test_checkpoint_resume_continues_the_profile(tmp_path):
    from tetrisdrag.checkpoint import save_checkpoint
    from tetrisdrag.observables import WakeVoid

    def fresh():
        sim = Simulation(Params(W=48, H0=30, D=3, seed=3))
        sim.settle()
        return sim, sim.attach(SurfaceProfile()), sim.attach(WakeVoid())

    sim, surface, wake = fresh()
    sim.run()
    sim2, _, _ = fresh()
    for _ in range(4):
        sim2.step()
    save_checkpoint(sim2, tmp_path / "c.h5")
    sim3 = Simulation.from_checkpoint(tmp_path / "c.h5")
    sim3.run()
    surface3, wake3 = sim3.observers
    assert surface3.to_dataset().equals(surface.to_dataset())
    assert wake3.to_dataset().equals(wake.to_dataset())
