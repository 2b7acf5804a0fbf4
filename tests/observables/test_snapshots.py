"""Snapshots keep the configuration at the steps they promise."""

import numpy as np
import pytest

from tetrisdrag.io import read_results, write_results
from tetrisdrag.model import Params
from tetrisdrag.observables import Snapshots
from tetrisdrag.observables._rows import position_dtype
from tetrisdrag.simulation import Simulation

PARAMS = Params(W=32, H0=20, D=2, seed=1)


class Configurations:
    """Every configuration, keyed by the step after which it was seen (-1: settled)."""

    def __init__(self):
        self.seen = {}

    def start(self, sim):
        sim.settle()
        self.update(sim, None)

    def update(self, sim, record):
        st = sim.state
        self.seen[-1 if record is None else record.k] = (st.x.copy(), st.y.copy(), st.yc)


@pytest.mark.parametrize("every", [1, 3])
def test_round_trip_equals_the_configuration(tmp_path, every):
    sim = Simulation(PARAMS, engine="reference")
    snaps = sim.attach(Snapshots(every))
    configs = sim.attach(Configurations())
    sim.run()
    ds = read_results(write_results(tmp_path / "run.nc", sim, wall_time_s=0.0,
                                    extras=[snaps]))
    steps = [-1] + [k for k in range(sim.k) if (k + 1) % every == 0]
    np.testing.assert_array_equal(ds.snapshot_step.values, steps)
    assert ds.snapshot_x.dims == ("snapshot", "dimer") and ds.snapshot_x.dtype == np.int16
    assert ds.dimer_s.dtype == np.int8
    np.testing.assert_array_equal(ds.dimer_s.values, sim.state.s)
    for i, k in enumerate(steps):
        x, y, yc = configs.seen[k]
        np.testing.assert_array_equal(ds.snapshot_x.values[i], x)
        np.testing.assert_array_equal(ds.snapshot_y.values[i], y)
        assert ds.snapshot_yc.values[i] == yc and ds.snapshot_xc.values[i] == PARAMS.xc


def test_state_dict_round_trip():
    sim = Simulation(PARAMS, engine="reference")
    snaps = sim.attach(Snapshots(4))
    sim.run()
    other = Simulation(PARAMS, engine="reference")
    restored = other.attach(Snapshots(4))
    restored.load_state_dict(snaps.state_dict())
    assert restored.to_dataset().identical(snaps.to_dataset())
    with pytest.raises(ValueError, match="every 4"):
        other.attach(Snapshots(5)).load_state_dict(snaps.state_dict())


@pytest.mark.parametrize("bad", [0, 2.0, None])
def test_bad_every(bad):
    with pytest.raises(ValueError, match="every"):
        Snapshots(bad)


def test_positions_widen_for_large_lattices():
    assert position_dtype(32766, 100) == np.int16
    assert position_dtype(100, 32768) == np.int32
