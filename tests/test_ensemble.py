"""One Dataset over (run, step): padding, coordinates, attributes, a file of it, load_sweep."""

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.ensemble import PER_RUN, combine_runs
from tetrisdrag.io import read_results
from tetrisdrag.model import Params
from tetrisdrag.observables import InterfaceProfile, Snapshots
from tetrisdrag.simulation import Simulation
from tetrisdrag.sweep import Sweep, load_sweep

OLD_FILE = Path(__file__).resolve().parent / "data" / "results-f032d31.nc"

#: Runs of different lengths, sizes, shapes and drives (D=1 at H0=12 leaves first).
RUNS = [dict(D=1, H0=12, seed=0), dict(D=2, H0=20, seed=1),
        dict(D=2, H0=20, seed=2, shape="disk", drive=(1, 2), max_sweeps=3)]


@pytest.fixture(scope="module")
def sims():
    out = []
    for kw in RUNS:
        sim = Simulation(Params(W=32, **kw))
        sim.attach(InterfaceProfile())
        sim.attach(Snapshots(4))
        sim.run()
        out.append(sim)
    return out


@pytest.fixture(scope="module")
def ensemble(sims):
    return combine_runs([sim.to_xarray() for sim in sims])


def test_records_over_run_and_step_padded_with_nan(sims, ensemble):
    lengths = [sim.k for sim in sims]
    assert len(set(lengths)) > 1
    assert ensemble.F.dims == ("run", "step") and ensemble.sizes["step"] == max(lengths)
    for i, sim in enumerate(sims):
        F = ensemble.F.isel(run=i).values
        np.testing.assert_array_equal(F[:sim.k], sim.records.F)
        assert np.isnan(F[sim.k:]).all()
        assert ensemble.n_steps.isel(run=i).item() == sim.k == ensemble.F.isel(run=i).count()
    assert ensemble.F.encoding["_FillValue"] != ensemble.F.encoding["_FillValue"]  # NaN
    assert list(ensemble.step.values) == list(range(max(lengths)))


def test_parameters_are_coordinates_along_run(ensemble):
    for name in ("D", "H0", "seed", "shape", "drive"):
        assert ensemble[name].dims == ("run",) and name in ensemble.coords
    assert list(ensemble.D.values) == [1, 2, 2] and list(ensemble.seed.values) == [0, 1, 2]
    assert list(ensemble.shape.values) == ["diamond", "diamond", "disk"]
    assert list(ensemble.drive.values) == ["0:1", "0:1", "1:2"]
    assert list(ensemble.max_sweeps.values) == [np.inf, np.inf, 3.0]
    assert ensemble.F.where(ensemble.D == 2, drop=True).sizes["run"] == 2
    assert ensemble.z.dims == ("run", "step") and "z" in ensemble.coords


def test_per_run_results_are_variables_and_shared_attributes_stay(sims, ensemble):
    for name in ("h_s", "n_dimers", "finished"):
        assert name in PER_RUN and ensemble[name].dims == ("run",)
    assert list(ensemble.h_s.values) == [sim.h_s for sim in sims]
    assert ensemble.attrs["Conventions"] == "CF-1.11"
    assert "3 runs" in ensemble.attrs["title"] and "D" not in ensemble.attrs


def test_dimensions_without_coordinates_pad_too(sims, ensemble):
    """Snapshots of beds with different numbers of dimers."""
    n = [sim.settled.n_dimers for sim in sims]
    assert len(set(n)) > 1 and ensemble.sizes["dimer"] == max(n)
    x = ensemble.snapshot_x.isel(run=int(np.argmin(n)), snapshot=0).values
    assert np.isnan(x[min(n):]).all() and not np.isnan(x[:min(n)]).any()
    assert ensemble.interface_y.dims == ("run", "step", "r")


def test_the_ensemble_writes_a_file_that_declares_its_fill(ensemble, tmp_path):
    path = tmp_path / "ensemble.nc"
    ensemble.to_netcdf(path, engine="h5netcdf")
    back = xr.load_dataset(path, engine="h5netcdf")
    assert np.isnan(back.F.encoding["_FillValue"])
    xr.testing.assert_identical(back.F, ensemble.F)
    assert list(back.shape.values) == list(ensemble.shape.values)


def test_old_and_new_files_combine(sims, tmp_path):
    ds = combine_runs([read_results(OLD_FILE), sims[1].to_xarray()])
    assert list(ds.tetrisdrag_version.values)[0] == "0.1.0"
    assert list(ds.git_commit.values)[0] == ""  # not recorded then
    assert ds.interface_y.isel(run=0).isnull().any()


def test_no_runs_is_an_error():
    with pytest.raises(ValueError, match="no runs"):
        combine_runs([])


def test_load_sweep_combine(tmp_path):
    sweep = Sweep({"W": 32, "H0": 12}, {"D": [1, 2]}, seeds="0:2", out_dir=tmp_path)
    with ThreadPoolExecutor(2) as ex:
        sweep.run(executor=ex, progress=False)
    runs = load_sweep(tmp_path)
    ds = load_sweep(tmp_path, combine=True)
    assert ds.sizes["run"] == len(runs) == 4
    assert list(ds.D.values) == [1, 1, 2, 2] and list(ds.seed.values) == [0, 1, 0, 1]
    for i, run in enumerate(runs):
        np.testing.assert_array_equal(ds.F.isel(run=i).values[:run.sizes["step"]], run.F.values)


def test_an_extra_some_runs_lack_is_missing_there(sims):
    plain = Simulation(Params(W=32, H0=12, D=2, seed=3))
    plain.run()
    ds = combine_runs([sims[0].to_xarray(), plain.to_xarray()])
    assert ds.interface_y.isel(run=1).isnull().all()
    assert ds.interface_y.isel(run=0).notnull().any()
