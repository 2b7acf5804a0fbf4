"""Tracers follow the dimers they were given."""

import numpy as np
import pytest

from tetrisdrag.model import Params
from tetrisdrag.observables import Tracers
from tetrisdrag.simulation import Simulation

PARAMS = Params(W=32, H0=20, D=2, seed=1)


class Positions:
    def __init__(self):
        self.x, self.y = [], []

    def update(self, sim, record):
        self.x.append(sim.state.x.copy())
        self.y.append(sim.state.y.copy())


def test_positions_are_those_of_the_ids():
    sim = Simulation(PARAMS, engine="reference")
    ids = Tracers.on_grid(sim, 4, 3)
    settled = sim.state
    tracers = sim.attach(Tracers(ids))
    seen = sim.attach(Positions())
    sim.run()
    ds = tracers.to_dataset()
    np.testing.assert_array_equal(ds.tracer_id.values, ids)
    np.testing.assert_array_equal(ds.tracer_x0.values, settled.x[ids])
    np.testing.assert_array_equal(ds.tracer_y0.values, settled.y[ids])
    np.testing.assert_array_equal(ds.tracer_x.values, np.array(seen.x)[:, ids])
    np.testing.assert_array_equal(ds.tracer_y.values, np.array(seen.y)[:, ids])
    assert ds.tracer_x.dims == ("step", "tracer") and ds.tracer_x.dtype == np.int16
    assert (ds.tracer_y.values != ds.tracer_y0.values).any(), "nothing moved: a weak test"


@pytest.mark.parametrize("nx, ny", [(5, 4), (16, 6), (64, 12)])
def test_on_grid_picks_the_nearest_dimers(nx, ny):
    sim = Simulation(PARAMS, engine="reference")
    ids = Tracers.on_grid(sim, nx, ny)
    st, W = sim.state, PARAMS.W
    expected = []
    for j in range(ny):
        for i in range(nx):
            gx, gy = (i + 0.5) * W / nx, (j + 0.5) * sim.h_s / ny
            d2 = [min(abs(x + s / 2 - gx), W - abs(x + s / 2 - gx)) ** 2 + (y + 0.5 - gy) ** 2
                  for x, y, s in zip(st.x, st.y, st.s)]
            if int(np.argmin(d2)) not in expected:
                expected.append(int(np.argmin(d2)))
    np.testing.assert_array_equal(ids, expected)
    assert len(ids) > nx  # the grid spans rows, not one point


def test_state_dict_round_trip():
    sim = Simulation(PARAMS, engine="reference")
    tracers = sim.attach(Tracers([3, 50, 120]))
    sim.run()
    other = Simulation(PARAMS, engine="reference")
    restored = other.attach(Tracers([3, 50, 120]))
    restored.load_state_dict(tracers.state_dict())
    assert restored.to_dataset().identical(tracers.to_dataset())
    with pytest.raises(ValueError, match="other dimer ids"):
        other.attach(Tracers([3, 50])).load_state_dict(tracers.state_dict())


def test_bad_ids():
    with pytest.raises(ValueError, match="distinct"):
        Tracers([1, 1])
    sim = Simulation(PARAMS, engine="reference")
    with pytest.raises(ValueError, match="tracer ids must be in 0.."):
        sim.attach(Tracers([10**6]))
