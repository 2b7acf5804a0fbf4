"""InterfaceProfile against a brute-force reading of the occupancy grid."""

import dataclasses

import numpy as np
import pytest

from tetrisdrag.model import Params, WrapWarning
from tetrisdrag.observables import InterfaceProfile
from tetrisdrag.simulation import Simulation


class BruteForce:
    """Per step, the lowest row of each column (offset r from xc) covered by a lifted dimer,
    where the lift put it: its position before the step, 2 rows up (MODEL.md 7.4)."""

    def __init__(self):
        self.rows = []

    def start(self, sim):
        sim.settle()
        self.before = sim.state

    def update(self, sim, record):
        st = sim.state
        ids = st.last_cluster
        lifted_state = dataclasses.replace(
            st, x=self.before.x[ids], y=self.before.y[ids] + 2, s=self.before.s[ids],
            last_cluster=np.arange(len(ids)))
        self.before = st
        grid, lifted = lifted_state.occupancy(), set(range(len(ids)))
        row = []
        for r in range(-(st.W // 2 - 1), st.W // 2):
            column = grid[:, (st.xc + r) % st.W]
            ys = [y for y in range(st.H) if column[y] in lifted]
            row.append(min(ys) if ys else -1)
        self.rows.append(row)


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("params", [
    Params(W=32, H0=20, D=2, seed=1),
    Params(W=34, H0=20, D=3, seed=2, p_right=0.8),   # W/2 odd: xc = W/2 + 1
    Params(W=16, H0=20, D=2, seed=3),                # the wedge wraps around
    Params(W=18, H0=20, D=2, seed=1),                # ... and column 0 is at r = +8
])
def test_matches_brute_force(params):
    sim = Simulation(params, engine="reference")
    brute = sim.attach(BruteForce())
    full = sim.attach(InterfaceProfile())
    narrow = sim.attach(InterfaceProfile(half_width=3))
    sim.run()
    expected = np.array(brute.rows)
    ds = full.to_dataset()
    assert ds.interface_y.dims == ("step", "r") and ds.interface_y.dtype == np.int16
    np.testing.assert_array_equal(ds.r.values, np.arange(-(params.W // 2 - 1), params.W // 2))
    np.testing.assert_array_equal(ds.interface_y.values, expected)
    centre = params.W // 2 - 1
    np.testing.assert_array_equal(narrow.to_dataset().interface_y.values,
                                  expected[:, centre - 3:centre + 4])
    assert (expected >= 0).any() and (expected == -1).any()


def test_wrapping_bed_warns():
    with pytest.warns(WrapWarning):
        Simulation(Params(W=16, H0=20, D=2, seed=3), engine="reference")


def test_state_dict_round_trip():
    sim = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
    prof = sim.attach(InterfaceProfile())
    sim.run()
    other = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
    restored = other.attach(InterfaceProfile())
    restored.load_state_dict(prof.state_dict())
    assert restored.to_dataset().identical(prof.to_dataset())
    with pytest.raises(ValueError, match="half_width"):
        other.attach(InterfaceProfile(half_width=2)).load_state_dict(prof.state_dict())


@pytest.mark.parametrize("bad", [-1, 1.5, True])
def test_bad_half_width(bad):
    with pytest.raises(ValueError, match="half_width"):
        InterfaceProfile(half_width=bad)


def test_half_width_must_not_wrap():
    sim = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
    with pytest.raises(ValueError, match="at most W // 2 - 1 = 15"):
        sim.attach(InterfaceProfile(half_width=16))


@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
def test_engines_agree():
    out = []
    for engine in ("fast", "reference"):
        sim = Simulation(Params(W=40, H0=24, D=3, seed=4, max_sweeps=2), engine=engine)
        prof = sim.attach(InterfaceProfile())
        sim.run()
        out.append(prof.to_dataset().interface_y.values)
    np.testing.assert_array_equal(*out)
