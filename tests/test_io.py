"""Results files: round trips through xarray and plain h5py, atomic writes, errors."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

from tetrisdrag.io import (NONE_IS, REQUIRED_ATTRS, ResultsFileError, atomic_write,
                           params_from_results, read_results, write_results)
from tetrisdrag.model import PROTOCOL, RECORD_FIELDS, LatticeOverflow, Params
from tetrisdrag import observables
from tetrisdrag.observables import InterfaceProfile, Snapshots, Tracers
from tetrisdrag.runner import RunSpec, run_to_file
from tetrisdrag.simulation import Simulation
from tetrisdrag.trace import config_sha256

PARAMS = Params(W=32, H0=20, D=2, seed=1)


@pytest.fixture(scope="module")
def run():
    """A finished reference run with every extra attached."""
    sim = Simulation(PARAMS, engine="reference")
    extras = [sim.attach(InterfaceProfile()), sim.attach(Tracers(Tracers.on_grid(sim, 4, 3))),
              sim.attach(Snapshots(3))]
    sim.run()
    return sim, extras


def scalar(v):
    """An attribute as a Python value: h5py gives netCDF numbers as 1-element arrays."""
    return np.asarray(v).reshape(-1)[0].item() if not isinstance(v, str) else v


def check_attrs(attrs, sim):
    attrs = {k: scalar(v) for k, v in attrs.items()}
    assert set(REQUIRED_ATTRS) <= set(attrs)
    for name in ("W", "H", "H0", "D", "p_right", "seed"):
        assert attrs[name] == getattr(sim.params, name)
    assert attrs["max_sweeps"] == -1 and attrs["steps"] == -1
    assert attrs["none_is"] == NONE_IS
    assert attrs["protocol"] == (1 if sim.params.is_v1 else PROTOCOL)
    assert attrs["shape"] == sim.params.shape and attrs["drive"] == sim.params.drive_text
    assert attrs["h_s"] == sim.h_s
    assert attrs["n_dimers"] == sim.settled.n_dimers
    assert attrs["settle_moves"] == sim.settled.settle_moves
    assert attrs["settle_sweeps"] == sim.settled.settle_sweeps
    assert attrs["packing_fraction"] == sim.packing_fraction
    assert attrs["engine"] == "reference"
    assert attrs["n_steps"] == sim.k and attrs["finished"] == 1
    assert attrs["xc0"] == sim.params.xc
    st = sim.state
    assert attrs["final_config_sha256"] == config_sha256(st.x, st.y, st.s)
    assert attrs["wall_time_s"] == 1.5
    assert "error" not in attrs


@pytest.mark.parametrize("suffix", [".nc", ".h5"])
def test_round_trip_xarray(run, tmp_path, suffix):
    sim, extras = run
    path = write_results(tmp_path / f"run{suffix}", sim, wall_time_s=1.5, extras=extras)
    with xr.open_dataset(path) as ds:
        rec = sim.records.as_arrays()
        for name in RECORD_FIELDS:
            assert ds[name].dims == ("step",)
            assert ds[name].dtype == (np.float64 if name == "z" else np.int64)
            np.testing.assert_array_equal(ds[name].values, rec[name])
        assert "units" in ds["z"].attrs and "force" in ds["F"].attrs["long_name"]
        check_attrs(ds.attrs, sim)
        assert {"interface_y", "tracer_x", "snapshot_x"} <= set(ds.data_vars)
    assert os.listdir(tmp_path) == [path.name]


def test_v2_run_round_trip(tmp_path):
    """A slanted plate: protocol 2, its shape and drive, and xc per step, read back."""
    sim = Simulation(Params(W=32, H0=20, D=2, seed=1, shape="plate", drive=(-1, 2)))
    sim.run()
    path = write_results(tmp_path / "v2.nc", sim, wall_time_s=1.5)
    ds = read_results(path)
    assert scalar(ds.attrs["protocol"]) == 2 and ds.attrs["drive"] == "-1:2"
    assert ds.attrs["shape"] == "plate"
    np.testing.assert_array_equal(ds["xc"].values, sim.records.xc)
    assert len(set(sim.records.xc.tolist())) > 1
    assert params_from_results(ds) == sim.params


def test_v1_file_reads_as_the_default_shape_and_drive(run, tmp_path):
    """A file written before protocol 2 (no shape, drive or xc) still reads."""
    sim, _ = run
    path = write_results(tmp_path / "v1.nc", sim, wall_time_s=1.5)
    with h5py.File(path, "a") as f:
        del f["xc"]
        for name in ("shape", "drive", "data_sha256"):  # older than all three
            del f.attrs[name]
    ds = read_results(path)
    assert ds.attrs["shape"] == "diamond" and ds.attrs["drive"] == "0:1"
    assert (ds["xc"].values == sim.params.xc).all() and len(ds["xc"]) == sim.k
    assert params_from_results(ds) == sim.params


@pytest.mark.parametrize("suffix", [".nc", ".h5"])
def test_round_trip_plain_h5py(run, tmp_path, suffix):
    sim, extras = run
    path = write_results(tmp_path / f"run{suffix}", sim, wall_time_s=1.5, extras=extras)
    with h5py.File(path, "r") as f:
        for name, values in sim.records.as_arrays().items():
            np.testing.assert_array_equal(f[name][()], values)
        check_attrs(dict(f.attrs), sim)
        assert f["snapshot_x"].compression == "gzip"


def test_opens_without_tetrisdrag(run, tmp_path):
    sim, extras = run
    path = write_results(tmp_path / "run.h5", sim, wall_time_s=1.5, extras=extras)
    code = ("import sys, h5py, xarray\n"
            f"f = h5py.File({str(path)!r}, 'r'); print(int(f['F'][()].sum()))\n"
            f"print(int(xarray.open_dataset({str(path)!r}).F.sum()))\n"
            "assert 'tetrisdrag' not in sys.modules\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == [str(sim.records.F.sum())] * 2


def test_read_results_and_params(run, tmp_path):
    sim, extras = run
    path = write_results(tmp_path / "run.nc", sim, wall_time_s=1.5, extras=extras)
    ds = read_results(path)
    os.remove(path)  # loaded into memory, the file closed
    np.testing.assert_array_equal(ds.tracer_x.values[-1], sim.state.x[extras[1].ids])
    assert params_from_results(ds) == sim.params


def test_capped_run_stores_its_parameters(tmp_path):
    sim = Simulation(PARAMS.replace(max_sweeps=2, steps=3), engine="reference")
    sim.run()
    ds = read_results(write_results(tmp_path / "run.nc", sim, wall_time_s=0.0))
    assert (ds.attrs["max_sweeps"], ds.attrs["steps"], ds.sizes["step"]) == (2, 3, 3)
    assert params_from_results(ds) == sim.params


def test_overflow_run_records_the_error(tmp_path):
    sim = Simulation(PARAMS.replace(H=26), engine="reference")
    extras = [sim.attach(InterfaceProfile()), sim.attach(Snapshots(2))]
    with pytest.raises(LatticeOverflow) as e:
        sim.run()
    path = write_results(tmp_path / "run.h5", sim, wall_time_s=0.1, extras=extras,
                         error=e.value)
    ds = read_results(path)
    assert ds.attrs["finished"] == 0 and ds.attrs["n_steps"] == e.value.k == ds.sizes["step"]
    assert ds.attrs["error"].startswith("LatticeOverflow: ")


def test_zero_step_run(tmp_path):
    sim = Simulation(PARAMS.replace(steps=0), engine="reference")
    extras = [sim.attach(InterfaceProfile()), sim.attach(Tracers([0, 5]))]
    sim.run()
    ds = read_results(write_results(tmp_path / "run.nc", sim, wall_time_s=0.0, extras=extras))
    assert ds.sizes["step"] == 0 and ds.interface_y.shape == (0, 31)


def test_bad_suffix_names_the_allowed_ones(run, tmp_path):
    with pytest.raises(ValueError, match=r"\.nc or \.h5"):
        write_results(tmp_path / "run.csv", run[0], wall_time_s=0.0)
    assert os.listdir(tmp_path) == []


def test_extras_must_cover_every_step(tmp_path):
    sim = Simulation(PARAMS, engine="reference")
    sim.settle()
    sim.step()
    late = sim.attach(InterfaceProfile())
    sim.step()
    with pytest.raises(ValueError, match="attach observers before the first step"):
        write_results(tmp_path / "run.nc", sim, wall_time_s=0.0, extras=[late])


class Failing:
    """An extra that breaks the writer: before writing, or halfway through it."""

    def __init__(self, midway):
        self.midway = midway

    def to_dataset(self):
        if not self.midway:
            raise RuntimeError("boom")
        # netCDF cannot store Python objects: xarray fails after creating the file.
        bad = np.empty(10, dtype=object)
        bad[:] = [{"a": 1}] * 10
        return xr.Dataset({"bad": ("step", bad)})


@pytest.mark.parametrize("midway", [False, True])
def test_failed_write_keeps_the_old_file(run, tmp_path, midway):
    sim, _ = run
    path = write_results(tmp_path / "run.nc", sim, wall_time_s=1.5)
    before = path.read_bytes()
    with pytest.raises(Exception):
        write_results(path, sim, wall_time_s=2.0, extras=[Failing(midway)])
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["run.nc"]


def test_failed_first_write_leaves_nothing(run, tmp_path):
    with pytest.raises(Exception):
        write_results(tmp_path / "run.nc", run[0], wall_time_s=0.0, extras=[Failing(True)])
    assert os.listdir(tmp_path) == []


def test_atomic_write(tmp_path):
    path = tmp_path / "out.png"
    with atomic_write(path) as tmp:
        assert tmp.parent == tmp_path and tmp.name.startswith(f".out.png.tmp-{os.getpid()}-")
        assert tmp.suffix == ".png" and not path.exists()
        tmp.write_text("new")
    assert path.read_text() == "new" and not tmp.exists()
    with pytest.raises(KeyboardInterrupt):
        with atomic_write(path) as tmp:
            tmp.write_text("partial")
            raise KeyboardInterrupt
    assert path.read_text() == "new"
    assert os.listdir(tmp_path) == ["out.png"]


def test_read_results_errors(tmp_path):
    with pytest.raises(ResultsFileError, match="missing.nc: no such results file"):
        read_results(tmp_path / "missing.nc")
    text = tmp_path / "text.nc"
    text.write_text("k,F\n0,1\n")
    with pytest.raises(ResultsFileError, match="text.nc: not an HDF5/netCDF4 file"):
        read_results(text)
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["F"] = np.arange(3)
    with pytest.raises(ResultsFileError, match="other.h5: not a tetrisdrag results file"):
        read_results(other)
    plain = tmp_path / "plain.nc"
    xr.Dataset({"F": ("step", np.arange(3))}).to_netcdf(plain, engine="h5netcdf")
    with pytest.raises(ResultsFileError, match=r"plain.nc: not a tetrisdrag results file"):
        read_results(plain)


# -- the CF conventions, outside checkers, files of older code ----------------------

OLD_FILE = Path(__file__).resolve().parent / "data" / "results-f032d31.nc"
#: The run of OLD_FILE (tests/data/README.md).
OLD_RUN = dict(interface=True, tracers=(4, 3), snapshot_every=10, surface=True, wake=True)


@pytest.fixture(scope="module")
def cf_file(tmp_path_factory):
    """OLD_FILE's run, written now."""
    path = tmp_path_factory.mktemp("cf") / "run.nc"
    run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=1), **OLD_RUN), path)
    return path


def _tool(name):
    """A command-line checker: beside this Python (pip's scripts) or on PATH.

    Missing is a failure in CI (``.ci/run`` installs them), a skip elsewhere.
    """
    found = Path(sys.executable).with_name(name)
    path = str(found) if found.is_file() else shutil.which(name)
    if path is None:
        if os.environ.get("CI"):
            pytest.fail(f"{name} is not installed; .ci/run installs it")
        pytest.skip(f"{name} is not installed (pip install '.[test]'; apt-get install netcdf-bin)")
    return path


@pytest.fixture(scope="module")
def every_extra(tmp_path_factory):
    """A run written now with every recordable extra."""
    path = tmp_path_factory.mktemp("cf") / "every.nc"
    on = {key: OLD_RUN.get(key, True) for key in observables.options()}
    run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=1), **on), path)
    return path


def test_compliance_checker_passes_the_file_as_cf(every_extra, tmp_path):
    """IOOS compliance-checker, the CF 1.11 suite, strict criteria: no issue at all."""
    report = tmp_path / "cf.json"
    out = subprocess.run([_tool("compliance-checker"), "-t", "cf:1.11", "-c", "strict",
                          "-f", "json", "-o", str(report), str(every_extra)],
                         capture_output=True, text=True)
    result = json.loads(report.read_text())["cf:1.11"]
    problems = [msg for group in ("high_priorities", "medium_priorities", "low_priorities")
                for check in result[group] for msg in check["msgs"]]
    assert out.returncode == 0 and not problems, problems
    assert result["scored_points"] == result["possible_points"] > 0


def test_compliance_checker_finds_the_old_file_not_cf(tmp_path):
    """The checker does fail what is not CF: the file of older code has its unit errors."""
    report = tmp_path / "cf.json"
    out = subprocess.run([_tool("compliance-checker"), "-t", "cf:1.11", "-f", "json", "-o",
                          str(report), str(OLD_FILE)], capture_output=True, text=True)
    msgs = " ".join(m for c in json.loads(report.read_text())["cf:1.11"]["high_priorities"]
                    for m in c["msgs"])
    assert out.returncode != 0 and "lattice rows" in msgs and "UDUNITS" in msgs


def test_ncdump_reads_the_header_and_the_fill_value(cf_file):
    out = subprocess.run([_tool("ncdump"), "-h", str(cf_file)], capture_output=True,
                         text=True, check=True).stdout
    assert ":Conventions = \"CF-1.11\"" in out
    assert "interface_y:_FillValue = -1s" in out
    assert re.search(r'z:units = "1"', out) and "step(step)" in out
    data = subprocess.run([_tool("ncdump"), "-v", "F", str(cf_file)], capture_output=True,
                          text=True, check=True).stdout
    with h5py.File(cf_file) as f:
        F = f["F"][()]
    assert re.search(r"F = ([\d, \n]+);", data).group(1).replace("\n", "").replace(" ", "") \
        == ",".join(map(str, F))


def test_plain_h5py_reads_cf_attributes(cf_file):
    with h5py.File(cf_file) as f:
        attrs = f.attrs
        assert attrs["Conventions"] == "CF-1.11"
        assert attrs["references"].startswith("T. M. Kott and S. Boettcher")
        assert "tetrisdrag run" not in attrs["title"] and attrs["title"].startswith("Tetris")
        assert attrs["history"].split(" written by: ")[0] == attrs["created_utc"]
        assert f"git commit {attrs['git_commit']}" in attrs["source"] \
            if "git_commit" in attrs else "not recorded" in attrs["source"]
        prof = f["interface_y"]
        assert prof.attrs["_FillValue"][0] == -1 and (prof[()] == -1).any()
        assert all(f[name].attrs["units"] == "1" for name in ("k", "z", "F", "yc", "r"))
        assert list(f["step"][()]) == list(f["k"][()])


def test_history_names_the_command_line(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["/usr/local/bin/tetrisdrag", "run", "--D", "2", "-o",
                                      "a b.nc"])
    sim = Simulation(Params(W=32, H0=12, D=2, seed=1))
    sim.run()
    ds = read_results(write_results(tmp_path / "r.nc", sim, wall_time_s=0.1))
    assert ds.attrs["history"].endswith("written by: tetrisdrag run --D 2 -o 'a b.nc'")


def test_to_xarray_is_the_dataset_the_file_holds(tmp_path):
    sim = Simulation(Params(W=32, H0=20, D=2, seed=1))
    for kind in (InterfaceProfile(), Tracers(Tracers.on_grid(sim, 4, 3)), Snapshots(5)):
        sim.attach(kind)
    sim.run()
    mem = sim.to_xarray()
    disk = read_results(write_results(tmp_path / "r.nc", sim, wall_time_s=0.5,
                                      extras=sim.observers))
    assert set(mem.variables) == set(disk.variables) and set(mem.coords) == set(disk.coords)
    for name in mem.variables:
        assert mem[name].dtype == disk[name].dtype, name
        np.testing.assert_array_equal(mem[name].values, disk[name].values, err_msg=name)
    assert mem.interface_y.isnull().any() and mem.interface_y.encoding["_FillValue"] == -1
    assert mem.F.sel(step=3).item() == sim.records.F[3]
    assert mem.z.dims == ("step",) and "z" in mem.coords
    assert np.isnan(mem.attrs["wall_time_s"]) and disk.attrs["wall_time_s"] == 0.5


def test_the_old_file_reads_as_the_same_run_written_now(cf_file):
    old, new = read_results(OLD_FILE), read_results(cf_file)
    assert "Conventions" not in old.attrs and old.attrs["tetrisdrag_version"] == "0.1.0"
    assert set(old.variables) == set(new.variables) and set(old.coords) == set(new.coords)
    for name in new.variables:
        assert old[name].dims == new[name].dims and old[name].dtype == new[name].dtype, name
        np.testing.assert_array_equal(old[name].values, new[name].values, err_msg=name)
    assert int(old.interface_y.isnull().sum()) == int((h5py.File(OLD_FILE)["interface_y"][()]
                                                       == -1).sum()) > 0
    assert params_from_results(old) == params_from_results(new)


def test_the_analysis_reads_old_and_new_files_alike(cf_file):
    from tetrisdrag.analysis.interface import InterfaceProfile as Profile
    from tetrisdrag.analysis.runs import Run
    old, new = (Run.from_dataset(read_results(p)) for p in (OLD_FILE, cf_file))
    for name in ("interface_y", "tracer_x", "surface_y", "wake_void"):
        np.testing.assert_array_equal(old.extras[name], new.extras[name], err_msg=name)
    a, b = (Profile(depths=[4.0, 8.0]).compute([r]) for r in (old, new))
    np.testing.assert_array_equal(a.z_I, b.z_I)
    assert np.isfinite(a.z_I).any()


@pytest.mark.parametrize("file", ["new", "legacy"])
def test_read_results_reads_what_xarrays_h5netcdf_engine_reads(run, tmp_path, file):
    """read_results reads through netCDF-C; the other standard reader gives the same run."""
    from tetrisdrag.io import as_current
    sim, extras = run
    path = (write_results(tmp_path / "run.nc", sim, wall_time_s=1.5, extras=extras)
            if file == "new" else Path(__file__).parent / "data" / "results-f032d31.nc")
    theirs = as_current(xr.load_dataset(path, engine="h5netcdf", phony_dims="access"))
    xr.testing.assert_identical(read_results(path), theirs)
