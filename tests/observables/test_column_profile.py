"""ColumnProfile: the column above the object, checked against a naive count on the grid."""

import numpy as np
import pytest

from tetrisdrag.model import NOT_A_SITE, OBJECT, Params
from tetrisdrag.observables import ColumnProfile
from tetrisdrag.simulation import Simulation


class NaiveColumn:
    """The same quantities from the whole occupancy grid, site by site."""

    def __init__(self):
        self.rows = []

    def start(self, sim):
        self.tops0 = self._tops(sim)

    @staticmethod
    def _tops(sim):
        grid = sim._engine.occupancy()
        covered = grid >= 0
        H = grid.shape[0]
        return np.array([1 + max((y for y in range(H) if covered[y, x]), default=-1)
                         for x in range(grid.shape[1])])

    def update(self, sim, record):
        p = sim.params
        grid = sim._engine.occupancy()
        tops = self._tops(sim)
        xc, yc = sim.object_center
        y_top = yc + max(dy for _, dy in p.offsets())
        sites = covered = 0
        cols = [(xc + dx) % p.W for dx in range(-p.D, p.D + 1)]
        for x in cols:
            for y in range(y_top + 1, tops[x]):
                if grid[y, x] != NOT_A_SITE:
                    sites += 1
                    covered += grid[y, x] >= 0
                    assert grid[y, x] != OBJECT
        self.rows.append((sites, covered, np.mean(tops[cols]), np.mean(self.tops0[cols])))


@pytest.mark.parametrize("params", [
    Params(W=32, H0=20, D=2, seed=1),
    Params(W=40, H0=24, D=3, seed=4, shape="disk"),
    Params(W=40, H0=24, D=4, seed=2, shape="plate"),
    Params(W=48, H0=24, D=2, seed=3, drive=(1, 2), H=60),
])
@pytest.mark.parametrize("engine", ["reference", "fast"])
def test_column_matches_a_naive_count(params, engine):
    sim = Simulation(params, engine=engine)
    col = sim.attach(ColumnProfile())
    naive = NaiveColumn()
    sim.settle()
    naive.start(sim)
    while not sim.finished:
        naive.update(sim, sim.step())
    ds = col.to_dataset()
    want = np.array(naive.rows)
    np.testing.assert_array_equal(ds.column_sites.values, want[:, 0])
    np.testing.assert_array_equal(ds.column_covered.values, want[:, 1])
    np.testing.assert_allclose(ds.column_surface.values, want[:, 2], rtol=1e-6)
    np.testing.assert_allclose(ds.column_surface0.values, want[:, 3], rtol=1e-6)
    assert (ds.column_sites.values > 0).any()


def test_column_is_compact_and_survives_a_checkpoint(tmp_path):
    from tetrisdrag.checkpoint import save_checkpoint
    sim = Simulation(Params(W=32, H0=20, D=2, seed=1))
    col = sim.attach(ColumnProfile())
    sim.settle()
    for _ in range(5):
        sim.step()
    save_checkpoint(sim, tmp_path / "c.h5")
    sim.run()
    resumed = Simulation.from_checkpoint(tmp_path / "c.h5")
    resumed.run()
    a, b = col.to_dataset(), resumed.observers[0].to_dataset()
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert {a[v].dtype.itemsize for v in a.data_vars} == {4}
