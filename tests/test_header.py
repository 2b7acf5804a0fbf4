"""A results file's header against its oracle, the whole file read by read_results."""

from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

from tetrisdrag import observables
from tetrisdrag.analysis.runs import Run
from tetrisdrag.header import HEADER_ARRAYS, KEPT_BYTES, UNKEPT, read_header, read_headers
from tetrisdrag.io import ResultsFileError, read_results, with_checksum
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file

OLD_FILE = Path(__file__).resolve().parent / "data" / "results-f032d31.nc"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A file of a plain v1 run, a v2 run with every extra, and the file of older code."""
    d = tmp_path_factory.mktemp("header")
    plain = run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=1)), d / "plain.nc")
    on = {key: True for key in observables.options()}
    on.update(tracers=(4, 3), snapshot_every=10)
    every = run_to_file(RunSpec(Params(W=32, H0=24, D=2, seed=2, shape="disk", drive="1:2"),
                                **on), d / "every.nc")
    return {"plain": plain.path, "every": every.path, "old": OLD_FILE}


def _stored_bytes(path, name):
    with h5py.File(path, "r") as f:
        return f[name].nbytes if name in f else 0


@pytest.mark.parametrize("name", ["plain", "every", "old"])
def test_the_header_holds_what_read_results_reads(files, name):
    ds, h = read_results(files[name]), read_header(files[name])
    assert h.variables == {k: v.dims for k, v in ds.variables.items()}
    assert h.data_vars == tuple(ds.data_vars)
    for key, value in h.attrs.items():
        assert value == np.asarray(ds.attrs[key]).item() if not isinstance(value, str) \
            else value == ds.attrs[key]
    for key in HEADER_ARRAYS:
        np.testing.assert_array_equal(h.arrays[key], ds[key].values)
        assert h.arrays[key].dtype == ds[key].dtype
    assert set(h.kept) == {k for k in ds.data_vars if k not in HEADER_ARRAYS + UNKEPT
                           and _stored_bytes(files[name], k) <= KEPT_BYTES}
    assert h.kept or name != "every"          # a file with extras has small ones
    for key, var in ds.variables.items():
        ours = h.read(key)
        assert ours.dtype == var.dtype
        np.testing.assert_array_equal(h.values(key), var.values)
        assert h.values(key).dtype == var.dtype
        xr.testing.assert_identical(xr.Variable(ours.dims, ours.values),
                                    xr.Variable(var.dims, var.values))


@pytest.mark.parametrize("name", ["plain", "every", "old"])
def test_a_run_from_its_header_is_the_run_from_its_dataset(files, name):
    a, b = Run.from_header(read_header(files[name])), Run.from_dataset(read_results(files[name]))
    for field in ("D", "h_s", "H0", "W", "seed", "shape", "drive", "max_sweeps", "p_right",
                  "steps", "finished", "error"):
        assert getattr(a, field) == getattr(b, field)
        assert type(getattr(a, field)) is type(getattr(b, field))
    np.testing.assert_array_equal(a.z, b.z)
    np.testing.assert_array_equal(a.F, b.F)
    assert list(a.extras) == list(b.extras) and a.n_variables == b.n_variables
    for key in a.extras:
        x, y = np.asarray(a.extras[key]), np.asarray(b.extras[key])
        assert x.dtype == y.dtype
        np.testing.assert_array_equal(x, y)


def test_the_header_refuses_what_read_results_refuses(files, tmp_path):
    altered = tmp_path / "altered.nc"
    altered.write_bytes(files["plain"].read_bytes())
    with h5py.File(altered, "r+") as f:
        f["F"][0] += 1
    damaged = tmp_path / "damaged.nc"
    damaged.write_bytes(files["plain"].read_bytes()[:2000])
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["F"] = np.arange(3)
    other.write_bytes(with_checksum(other.read_bytes()))
    for path in (tmp_path / "missing.nc", altered, damaged, other):
        with pytest.raises(ResultsFileError) as theirs:
            read_results(path)
        with pytest.raises(ResultsFileError) as ours:
            read_header(path)
        assert str(ours.value) == str(theirs.value)


def test_read_headers_keeps_the_order_and_the_errors(files, tmp_path):
    paths = [files["plain"], tmp_path / "missing.nc", files["every"]] * 3
    out = read_headers(paths, workers=2)
    assert [type(h) for h in out] == [type(read_header(files["plain"])), ResultsFileError,
                                      type(read_header(files["plain"]))] * 3
    assert [h.path for h in out[::3]] == [files["plain"]] * 3


@pytest.mark.parametrize("workers", [1, 2])
def test_read_headers_calls_meanwhile_once_in_this_process(files, workers):
    import os
    called = []
    paths = [files["plain"], files["every"]] * 4
    out = read_headers(paths, workers=workers, meanwhile=lambda: called.append(os.getpid()))
    assert called == [os.getpid()]
    assert [h.path for h in out] == paths


def test_a_plain_file_is_read_without_importing_dask(files):
    import subprocess
    import sys
    code = ("import sys; from tetrisdrag.header import read_header; "
            f"h = read_header({str(files['plain'])!r}); "
            "[(h.values(k), h.read(k)) for k in h.variables]; "
            "print('dask' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
