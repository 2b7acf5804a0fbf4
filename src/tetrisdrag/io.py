"""Results files: one run as netCDF4/HDF5, written atomically.

A results file opens with ``xarray.open_dataset`` and with plain
``h5py.File``, without tetrisdrag.  It holds the per-step records of MODEL.md
section 8 on the dimension ``step``, every parameter and the provenance as
attributes, and the optional extras of :mod:`tetrisdrag.observables`.  As in
every netCDF4 file, h5py reads a numeric attribute as a 1-element array.

Examples
--------
>>> from tetrisdrag.model import Params
>>> from tetrisdrag.simulation import Simulation
>>> sim = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
>>> _ = sim.run()
>>> write_results("run.nc", sim, wall_time_s=0.2)      # doctest: +SKIP
>>> read_results("run.nc").F.values                    # doctest: +SKIP
"""

from __future__ import annotations

import contextlib
import datetime
import importlib.metadata
import os
import platform
import secrets
from pathlib import Path

import h5py
import numpy as np
import xarray as xr

from .model import RECORD_FIELDS, SHAPES, Params, TetrisError
from .trace import config_sha256

SUFFIXES = (".nc", ".h5")

#: Stored for ``max_sweeps`` and ``steps`` when they are None: netCDF
#: attributes cannot be None.
NONE = -1
NONE_IS = "-1 means none (max_sweeps: no cap; steps: no limit)"

PARAM_ATTRS = ("W", "H", "H0", "D", "p_right", "seed", "max_sweeps", "steps")

#: Protocol v2's parameters (MODEL.md section 3): the shape's name, the drive as "a:b".
#: A file without them (protocol 1) is a diamond pulled straight up.
V2_ATTRS = {"shape": SHAPES[0], "drive": "0:1"}

#: The per-step variables every results file has; ``xc`` came with protocol 2.
V1_RECORDS = ("k", "yc", "z", "F", "moves", "sweeps")

REQUIRED_ATTRS = PARAM_ATTRS + (
    "none_is", "protocol", "h_s", "n_dimers", "settle_moves", "settle_sweeps",
    "packing_fraction", "engine", "n_steps", "finished", "xc0", "tetrisdrag_version",
    "numpy_version", "numba_version", "xarray_version", "h5py_version", "python_version",
    "wall_time_s", "created_utc", "final_config_sha256")

RECORD_ATTRS = {
    "k": {"long_name": "step index", "units": "1"},
    "xc": {"long_name": "column of the object's centre before the step's move (periodic)",
           "units": "lattice columns"},
    "yc": {"long_name": "row of the object's centre before the step's move",
           "units": "lattice rows"},
    "z": {"long_name": "depth of the object's top below the initial surface h_s",
          "units": "lattice rows"},
    "F": {"long_name": "force = number of dimers lifted", "units": "dimers"},
    "moves": {"long_name": "dimer moves in the step's relaxation", "units": "moves"},
    "sweeps": {"long_name": "sweeps of the step's relaxation that moved a dimer",
               "units": "sweeps"},
}

_ZLIB = {"zlib": True, "complevel": 4}


class ResultsFileError(TetrisError):
    """A path is not a readable tetrisdrag results file."""


@contextlib.contextmanager
def atomic_write(path):
    """Yield a temporary path next to ``path``; move it over ``path`` on success.

    A reader of ``path`` sees the old file or the complete new one, never a
    partial write: the new file appears by one ``os.replace`` in the same
    directory, and only if the ``with`` body finished. On an exception the
    temporary file is removed and the exception propagates.

    The temporary name is ``.{name}.tmp-{pid}-{random}{suffix}``: it keeps the
    suffix because some writers (matplotlib) choose the format from it.

    Parameters
    ----------
    path : str or os.PathLike

    Yields
    ------
    pathlib.Path
        Where the body should write; it does not exist yet.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}{path.suffix}")
    try:
        yield tmp
        # Flush to disk before the rename, so that a crash cannot leave an
        # empty file at ``path`` on file systems that reorder the two.
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def _attrs(sim, wall_time_s: float, error, cpu_time_s: float | None = None) -> dict:
    p, settled, state = sim.params, sim.settled, sim.state
    attrs = {name: NONE if getattr(p, name) is None else getattr(p, name)
             for name in PARAM_ATTRS}
    attrs.update(
        shape=p.shape, drive=p.drive_text,
        none_is=NONE_IS, protocol=1 if p.is_v1 else 2, h_s=settled.h_s, n_dimers=settled.n_dimers,
        settle_moves=settled.settle_moves, settle_sweeps=settled.settle_sweeps,
        packing_fraction=sim.packing_fraction, engine=sim.engine_name, n_steps=sim.k,
        finished=int(sim.finished), xc0=p.xc,
        tetrisdrag_version=_version("tetrisdrag"), numpy_version=_version("numpy"),
        numba_version=_version("numba"), xarray_version=_version("xarray"),
        h5py_version=_version("h5py"), python_version=platform.python_version(),
        wall_time_s=float(wall_time_s),
        created_utc=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        final_config_sha256=config_sha256(state.x, state.y, state.s))
    if cpu_time_s is not None:
        attrs["cpu_time_s"] = float(cpu_time_s)
    if error is not None:
        attrs["error"] = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return attrs


def results_dataset(sim, *, wall_time_s: float, extras=(), error=None,
                    cpu_time_s: float | None = None) -> xr.Dataset:
    """The dataset :func:`write_results` writes, without writing it.

    Parameters are those of :func:`write_results`.
    """
    if sim.settled is None:
        raise ValueError("the simulation has not settled; call sim.settle() or sim.run() first")
    arrays = sim.records.as_arrays()
    ds = xr.Dataset({name: ("step", arrays[name], RECORD_ATTRS[name]) for name in RECORD_FIELDS},
                    attrs=_attrs(sim, wall_time_s, error, cpu_time_s))
    for extra in extras:
        extra_ds = extra.to_dataset()
        n = extra_ds.sizes.get("step", sim.k)
        if n != sim.k:
            raise ValueError(f"{type(extra).__name__} recorded {n} steps but the run has "
                             f"{sim.k}; attach observers before the first step")
        clash = set(extra_ds.data_vars) & set(ds.data_vars)
        if clash:
            raise ValueError(f"{type(extra).__name__} would overwrite {sorted(clash)}")
        ds = ds.merge(extra_ds, join="exact", combine_attrs="override")
    return ds


def write_results(path, sim, *, wall_time_s: float, extras=(), error=None,
                  cpu_time_s: float | None = None) -> Path:
    """Write one run to ``path`` (netCDF4/HDF5 through h5netcdf), atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Ends in ``.nc`` or ``.h5``; both get the same netCDF4 (HDF5) file.
    sim : tetrisdrag.simulation.Simulation
        A settled simulation, run to its end or stopped early.
    wall_time_s : float
        Seconds the run took, stored as provenance.
    extras : iterable
        Observers (:mod:`tetrisdrag.observables`) whose ``to_dataset()`` is
        merged in; their multi-dimensional variables are zlib-compressed.
    error : str or Exception, optional
        Why the run stopped early (a :class:`~tetrisdrag.model.LatticeOverflow`);
        stored as the attribute ``error``.
    cpu_time_s : float, optional
        CPU seconds the run took (its process's), stored as ``cpu_time_s``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ValueError
        For another suffix, an unsettled simulation, or an extra that does not
        cover every step.
    """
    path = Path(path)
    if path.suffix not in SUFFIXES:
        raise ValueError(f"{path}: a results file must end in {' or '.join(SUFFIXES)}, "
                         f"not {path.suffix!r}")
    ds = results_dataset(sim, wall_time_s=wall_time_s, extras=extras, error=error,
                         cpu_time_s=cpu_time_s)
    # No _FillValue: every value is real data (missing entries are -1, said in
    # each variable's attributes), and plain h5py readers see no CF clutter.
    encoding = {name: {"_FillValue": None} for name in ds.variables}
    for name in ds.data_vars:
        if name not in RECORD_FIELDS and ds[name].ndim >= 2 and ds[name].size:
            encoding[name].update(_ZLIB)
    with atomic_write(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)
    return path


def read_results(path) -> xr.Dataset:
    """Load a results file into memory (the file is closed on return).

    Raises
    ------
    ResultsFileError
        If the file is missing, not HDF5/netCDF4, or not a tetrisdrag results file.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultsFileError(f"{path}: no such results file; check the path "
                               f"(write_results and the CLI's --output make one)")
    if not h5py.is_hdf5(path):
        raise ResultsFileError(f"{path}: not an HDF5/netCDF4 file; pass a .nc or .h5 file "
                               f"written by tetrisdrag")
    try:
        ds = xr.load_dataset(path, engine="h5netcdf", phony_dims="access")
    except Exception as e:
        raise ResultsFileError(f"{path}: HDF5 but not readable as netCDF4 ({e}); pass a "
                               f"file written by tetrisdrag") from e
    missing = [a for a in REQUIRED_ATTRS if a not in ds.attrs] + \
              [v for v in V1_RECORDS if v not in ds.variables]
    if missing:
        raise ResultsFileError(f"{path}: not a tetrisdrag results file (missing "
                               f"{', '.join(missing)}); pass a file written by tetrisdrag")
    return _as_v2(ds)


def _as_v2(ds) -> xr.Dataset:
    """A protocol-1 file read as protocol 2: the default shape and drive, and the
    object's column, which never changed (``xc0``)."""
    for name, default in V2_ATTRS.items():
        ds.attrs.setdefault(name, default)
    if "xc" not in ds.variables:
        ds["xc"] = ("step", np.full(ds.sizes.get("step", 0), int(ds.attrs["xc0"]), np.int64),
                    RECORD_ATTRS["xc"])
    return ds


def params_from_results(ds) -> Params:
    """The :class:`~tetrisdrag.model.Params` of a results dataset (``-1`` back to None)."""
    kw = {name: np.asarray(ds.attrs[name]).item() for name in PARAM_ATTRS}
    for name in ("max_sweeps", "steps"):
        kw[name] = None if kw[name] == NONE else kw[name]
    kw.update({name: str(ds.attrs.get(name, default)) for name, default in V2_ATTRS.items()})
    return Params(**kw)
