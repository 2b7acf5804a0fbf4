import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.grouping import runs_by_attr
from tetrisdrag.analysis.speed import CapResponse


def run(rng, lam, void, heave, D=4, n=120):
    z = 2.0 * n + rng.uniform(0, 2) - 2.0 * np.arange(n)
    h_s = z[0] + 2 * D
    cols = np.full((n, 8), h_s) + heave * (np.arange(n)[:, None] == n // 2)
    return Run(z=z, F=rng.poisson(np.maximum(z, 1) ** lam), D=D, h_s=h_s,
               extras={"wake_void": np.full(n, void), "surface_columns": cols,
                       "sweeps": rng.integers(1, 10, size=n)})


def test_exponent_void_heave_and_cut_steps_per_cap():
    rng = np.random.default_rng(0)
    groups = {1: [run(rng, 1.0, 50, 30) for _ in range(10)],
              4: [run(rng, 1.5, 20, 10) for _ in range(10)],
              None: [run(rng, 2.0, 10, 5) for _ in range(10)]}
    cr = CapResponse(at_D=(10,), n_boot=30).compute(groups)
    np.testing.assert_allclose(cr.exponent, [1.0, 1.5, 2.0], atol=0.02)
    assert np.all(cr.exponent_ci[0] < cr.exponent) and np.all(cr.exponent < cr.exponent_ci[1])
    np.testing.assert_allclose(cr.wake_void, [50, 20, 10])
    np.testing.assert_allclose(cr.heave, [30, 10, 5])
    np.testing.assert_allclose(cr.speed, [1, 0.25, 0])
    # sweeps uniform on 1..9: a cap of 4 cuts the steps that needed 4 or more.
    assert cr.capped_fraction[0] == 1.0 and cr.capped_fraction[2] == 0.0
    assert cr.capped_fraction[1] == pytest.approx(6 / 9, abs=0.05)
    assert cr.relative_force[2, 0] == 1.0 and cr.relative_force[0, 0] < 0.1


def test_one_size_only():
    rng = np.random.default_rng(1)
    with pytest.raises(ValueError, match="one size"):
        CapResponse().compute({1: [run(rng, 1, 1, 1, D=2)], None: [run(rng, 1, 1, 1, D=4)]})


def test_grouping_reads_the_default_for_files_without_the_attribute():
    ds = xr.Dataset({"z": ("step", [5.0, 3.0]), "F": ("step", [4, 2])}, attrs={"D": 1})
    assert list(runs_by_attr([ds, ds.assign_attrs(shape="disk")], "shape")) == [
        "diamond", "disk"]
