"""Results files: one run as netCDF4/HDF5, written atomically.

A results file opens with ``xarray.open_dataset``, ``ncdump`` and plain
``h5py.File``, without tetrisdrag.  It holds the per-step records of MODEL.md
section 8 on the dimension ``step`` (a coordinate, the step index ``k``, with
the depth ``z`` as a second coordinate along it), every parameter and the
provenance as attributes, and the optional extras of
:mod:`tetrisdrag.observables`.  As in every netCDF4 file, h5py reads a
numeric attribute as a 1-element array.

The file follows the CF conventions (:mod:`tetrisdrag.cf`): ``Conventions``,
``title``, ``history`` (when and by which command line it was written),
``source`` (tetrisdrag's version and git commit, also in ``tetrisdrag_version``,
``git_commit`` and ``git_dirty``), ``references``; UDUNITS units with the
meaning in ``long_name``; missing entries declared as each variable's
``_FillValue`` (xarray reads them as NaN).  Files written before these
attributes existed, with ``-1`` for a missing ``interface_y`` and no fill
value, read back the same way (:func:`read_results`).

The dataset in memory (:func:`results_dataset`, ``Simulation.to_xarray()``)
is the one :func:`read_results` returns for the file written from it.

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
import hashlib
import importlib.metadata
import io
import os
import platform
import secrets
import shlex
import sys
from pathlib import Path

import h5py
import numpy as np
import xarray as xr

from . import cf
from ._provenance import provenance_attrs
from .model import DEFAULT_SHAPE, RECORD_FIELDS, Params, TetrisError

SUFFIXES = (".nc", ".h5")

#: Stored for ``max_sweeps`` and ``steps`` when they are None: netCDF
#: attributes cannot be None.
NONE = -1
NONE_IS = "-1 means none (max_sweeps: no cap; steps: no limit)"

PARAM_ATTRS = ("W", "H", "H0", "D", "p_right", "seed", "max_sweeps", "steps")

#: Protocol v2's parameters (MODEL.md section 3): the shape's name, the drive as "a:b".
#: A file without them (protocol 1) is a diamond pulled straight up.
V2_ATTRS = {"shape": DEFAULT_SHAPE, "drive": "0:1"}

#: The per-step variables every results file has; ``xc`` came with protocol 2.
V1_RECORDS = ("k", "yc", "z", "F", "moves", "sweeps")

REQUIRED_ATTRS = PARAM_ATTRS + (
    "none_is", "protocol", "h_s", "n_dimers", "settle_moves", "settle_sweeps",
    "packing_fraction", "engine", "n_steps", "finished", "xc0", "tetrisdrag_version",
    "numpy_version", "numba_version", "xarray_version", "h5py_version", "python_version",
    "wall_time_s", "created_utc", "final_config_sha256")

RECORD_ATTRS = {
    "k": cf.count("step index"),
    "xc": cf.columns("column of the object's centre before the step's move (periodic)"),
    "yc": cf.rows("row of the object's centre before the step's move"),
    "z": cf.rows("depth of the object's top below the initial surface h_s"),
    "F": cf.count("force: the number of dimers the step lifted"),
    "moves": cf.count("dimer moves in the step's relaxation"),
    "sweeps": cf.count("sweeps of the step's relaxation that moved a dimer"),
}

#: The coordinate variable of the dimension ``step``: the step index ``k``.
STEP_ATTRS = cf.count("step index (k)")

#: Per-step records that are coordinates along ``step`` besides it.
STEP_COORDS = ("z",)

#: Missing entries of files written before they were declared as ``_FillValue``.
LEGACY_FILL = {"interface_y": -1}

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
    fsync_dir(path.parent)


def fsync_dir(directory):
    """Flush a directory's entries to disk, so that a rename in it survives a crash."""
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def _attrs(sim, wall_time_s: float, error, cpu_time_s: float | None = None) -> dict:
    p, settled = sim.params, sim.settled
    protocol = 1 if p.is_v1 else 2
    created = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    code = provenance_attrs()
    attrs = {"Conventions": cf.CONVENTIONS, "title": _title(p),
             "history": f"{created} written by: {_command_line()}", "source": _source(code),
             "references": cf.REFERENCES % protocol}
    attrs.update({name: NONE if getattr(p, name) is None else getattr(p, name)
                  for name in PARAM_ATTRS})
    attrs.update(
        shape=p.shape, drive=p.drive_text,
        none_is=NONE_IS, protocol=protocol, h_s=settled.h_s, n_dimers=settled.n_dimers,
        settle_moves=settled.settle_moves, settle_sweeps=settled.settle_sweeps,
        packing_fraction=sim.packing_fraction, engine=sim.engine_name, n_steps=sim.k,
        finished=int(sim.finished), xc0=p.xc, **code, numpy_version=_version("numpy"),
        numba_version=_version("numba"), xarray_version=_version("xarray"),
        h5py_version=_version("h5py"), python_version=platform.python_version(),
        wall_time_s=float(wall_time_s), created_utc=created,
        final_config_sha256=sim.config_sha256())
    if cpu_time_s is not None:
        attrs["cpu_time_s"] = float(cpu_time_s)
    if error is not None:
        attrs["error"] = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return attrs


def _title(p: Params) -> str:
    return (f"Tetris model for granular drag: a {p.shape} of size D={p.D} drawn out "
            f"(drive {p.drive_text}) of a bed W={p.W}, H0={p.H0}, seed {p.seed}")


def _source(code: dict) -> str:
    commit = code.get("git_commit", "not recorded")
    dirty = ", with uncommitted changes" if code.get("git_dirty") else ""
    return f"tetrisdrag {code['tetrisdrag_version']} (git commit {commit}{dirty})"


def _command_line() -> str:
    """The command line of this process, the program by its name (``tetrisdrag run ...``)."""
    argv = list(sys.argv) or ["python"]
    argv[0] = Path(argv[0]).name or "python"
    return shlex.join(argv)


def results_dataset(sim, *, wall_time_s: float = float("nan"), extras=(), error=None,
                    cpu_time_s: float | None = None) -> xr.Dataset:
    """The dataset :func:`write_results` writes, without writing it.

    Parameters are those of :func:`write_results` (``wall_time_s`` is NaN
    when not given).  Missing entries are NaN, their fill value in each
    variable's ``encoding``, as xarray reads the file.
    """
    if sim.settled is None:
        raise ValueError("the simulation has not settled; call sim.settle() or sim.run() first")
    arrays = sim.records.as_arrays()
    ds = xr.Dataset({name: ("step", arrays[name], RECORD_ATTRS[name]) for name in RECORD_FIELDS},
                    coords={"step": ("step", arrays["k"], STEP_ATTRS)},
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
    return _decoded(ds.set_coords(list(STEP_COORDS)))


def _decoded(ds) -> xr.Dataset:
    """``ds`` with each declared ``_FillValue`` applied (NaN), as xarray reads a file."""
    return xr.decode_cf(ds, decode_times=False, decode_timedelta=False)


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
    encoding = {name: _encoding(ds[name]) for name in ds.variables}
    for name in ds.data_vars:
        if name not in RECORD_FIELDS and ds[name].ndim >= 2 and ds[name].size:
            encoding[name].update(_ZLIB)
    with _local_locks():
        data = with_checksum(ds.to_netcdf(engine="h5netcdf", encoding=encoding))
    # Built in memory, written by plain file I/O: a full disk is one OSError
    # (HDF5 writing to a full disk crashes the process as it closes the file).
    with atomic_write(path) as tmp:
        tmp.write_bytes(data)
    return path


def _local_locks():
    """Make xarray guard the write with a lock of this process, not a cluster-wide one.

    In a Dask worker xarray would take a ``distributed.Lock`` named after the
    target (one round trip to the scheduler per variable), and cannot for an
    in-memory file; the file is this process's alone.
    """
    if "dask" not in sys.modules:
        return contextlib.nullcontext()
    import dask
    return dask.config.set(scheduler="synchronous")


#: The attribute holding :func:`data_sha256` of the file.  Files written
#: before it existed have none; they are checked by their other attributes only.
CHECKSUM_ATTR = "data_sha256"


def data_sha256(f: h5py.File, attrs: bool = False, values=None) -> str:
    """SHA-256 over every dataset of an open HDF5 file: its name, dtype, shape and values.

    The datasets are taken in the order of their names, as stored (not as
    xarray decodes them), so that any HDF5 reader can recompute it.  With
    ``attrs``, every group's and dataset's attributes too, but
    :data:`CHECKSUM_ATTR`.  ``values``: every dataset's stored values by name,
    already read (``dataset[()]``), where they are all at the file's root (a
    results file's) and ``attrs`` is not asked for.
    """
    digest = hashlib.sha256()
    if values is not None:
        for name in sorted(values):
            _digest_dataset(digest, name, values[name])
        return digest.hexdigest()
    names = []
    f.visit(names.append)
    for name in [""] * attrs + sorted(names):
        obj = f[name] if name else f
        if isinstance(obj, h5py.Dataset):
            _digest_dataset(digest, name, obj[()])
        if attrs:
            digest.update(repr(sorted((k, np.asarray(v).tolist()) for k, v in obj.attrs.items()
                                      if k != CHECKSUM_ATTR)).encode())
    return digest.hexdigest()


def _digest_dataset(digest, name: str, data) -> None:
    data = np.asarray(data)
    digest.update(f"{name}\0{data.dtype.str}\0{data.shape}\0".encode())
    digest.update("\0".join(map(str, data.ravel())).encode() if data.dtype.kind == "O"
                  else np.ascontiguousarray(data).tobytes())


def with_checksum(data) -> bytes:
    """A results file's bytes with :data:`CHECKSUM_ATTR` added."""
    buffer = io.BytesIO(data)
    with h5py.File(buffer, "r+") as f:
        f.attrs[CHECKSUM_ATTR] = data_sha256(f)
    return buffer.getvalue()


def checksum_problem(f: h5py.File, attrs: bool = False, values=None):
    """Why an open file's contents do not match its stored checksum (see
    :func:`data_sha256`, which ``values`` is handed to), or None.

    A file without the attribute (an older file) has nothing to check.
    """
    stored = f.attrs.get(CHECKSUM_ATTR)
    if stored is None:
        return None
    stored = stored.decode() if isinstance(stored, bytes) else str(stored)
    if data_sha256(f, attrs, values) != stored:
        return f"its data do not match its {CHECKSUM_ATTR} (the file was altered or damaged)"
    return None


def _encoding(var) -> dict:
    """A variable's fill value and stored type: none but those declared (no NaN fill
    for floats: every value of a record is real data)."""
    enc = {"_FillValue": var.encoding.get("_FillValue")}
    if "dtype" in var.encoding:
        enc["dtype"] = var.encoding["dtype"]
    return enc


def read_results(path) -> xr.Dataset:
    """Load a results file into memory (the file is closed on return).

    Raises
    ------
    ResultsFileError
        If the file is missing, not HDF5/netCDF4, or not a tetrisdrag results file.
    """
    path = checked_path(path)
    _check_stored_checksum(path)
    try:
        # Read through netCDF-C (netCDF4-python): the same Dataset as h5netcdf's,
        # in a quarter of the time, most of a sweep's loading being per-file.
        ds = xr.load_dataset(path, engine="netcdf4")
    except Exception as e:
        raise ResultsFileError(f"{path}: HDF5 but not readable as netCDF4 ({e}); pass a "
                               f"file written by tetrisdrag") from e
    problem = missing_problem([a for a in REQUIRED_ATTRS if a not in ds.attrs], ds.variables)
    if problem:
        raise ResultsFileError(f"{path}: {problem}")
    return as_current(ds)


def open_results(path) -> xr.Dataset:
    """A results file as :func:`read_results` reads it, its arrays read from the file
    when first used, without the checks (a :func:`~tetrisdrag.header.read_header`
    of the file made them)."""
    return as_current(xr.open_dataset(path, engine="netcdf4"))


def checked_path(path) -> Path:
    """``path``, an existing HDF5 file; else the :class:`ResultsFileError` saying so."""
    path = Path(path)
    if not path.is_file():
        raise ResultsFileError(f"{path}: no such results file; check the path "
                               f"(write_results and the CLI's --output make one)")
    if not h5py.is_hdf5(path):
        raise ResultsFileError(f"{path}: not an HDF5/netCDF4 file; pass a .nc or .h5 file "
                               f"written by tetrisdrag")
    return path


def missing_problem(missing_attrs, variables):
    """Why a file with ``variables`` and without ``missing_attrs`` is not a results
    file, or None."""
    missing = list(missing_attrs) + [v for v in V1_RECORDS if v not in variables]
    if missing:
        return (f"not a tetrisdrag results file (missing {', '.join(missing)}); pass a file "
                f"written by tetrisdrag")
    return None


def _read_or_error(path, read):
    try:
        return read(path)
    except ResultsFileError as e:
        return e


def read_many(paths, workers: int = 1, read=read_results, meanwhile=None) -> list:
    """``read`` (default :func:`read_results`) of each of ``paths``, in order: what it
    returns, or the :class:`ResultsFileError` saying why the file does not read.

    With ``workers > 1`` (and many files), forked processes read them side by
    side, where the platform forks (a read opens, checks and closes its file,
    and numba is not involved); elsewhere one after another. ``meanwhile``, if
    given, is called in this process while the workers read (before the reads
    where there are none): work of its own, such as importing what comes next.
    """
    import functools
    import multiprocessing
    paths, one = list(paths), functools.partial(_read_or_error, read=read)
    if workers <= 1 or len(paths) < 4 * workers or multiprocessing.current_process().daemon \
            or "fork" not in multiprocessing.get_all_start_methods():
        if meanwhile is not None:
            meanwhile()
        return [one(p) for p in paths]
    import concurrent.futures as cf
    with cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork")) as pool:
        out = pool.map(one, paths, chunksize=max(1, len(paths) // (8 * workers)))
        if meanwhile is not None:
            meanwhile()
        return list(out)


def _check_stored_checksum(path):
    try:
        with h5py.File(path, "r") as f:
            problem = checksum_problem(f)
    except OSError as e:
        problem = f"HDF5 but damaged ({e})"
    if problem:
        raise ResultsFileError(f"{path}: {problem}; rerun the run (a sweep's --resume redoes it)")


def as_current(ds) -> xr.Dataset:
    """An older file read as a current one.

    A protocol-1 file gets the default shape and drive, and the object's
    column, which never changed (``xc0``); a file from before the CF
    attributes gets the ``step`` and ``z`` coordinates and its ``-1`` entries
    of :data:`LEGACY_FILL` as missing (NaN), as if they had been declared.
    """
    for name, default in V2_ATTRS.items():
        ds.attrs.setdefault(name, default)
    if "xc" not in ds.variables:
        ds["xc"] = ("step", np.full(ds.sizes.get("step", 0), int(ds.attrs["xc0"]), np.int64),
                    RECORD_ATTRS["xc"])
    if "step" not in ds.coords:
        ds = ds.assign_coords(step=("step", ds["k"].values, STEP_ATTRS))
    ds = ds.set_coords([name for name in STEP_COORDS if name in ds.data_vars])
    legacy = {name: fill for name, fill in LEGACY_FILL.items()
              if name in ds.variables and "_FillValue" not in ds[name].encoding}
    if not legacy:
        return ds
    raw = ds[list(legacy)]
    for name, fill in legacy.items():
        raw[name].attrs["_FillValue"] = raw[name].dtype.type(fill)
    return ds.assign(_decoded(raw).data_vars)


def params_from_results(ds) -> Params:
    """The :class:`~tetrisdrag.model.Params` of a results dataset (``-1`` back to None)."""
    kw = {name: np.asarray(ds.attrs[name]).item() for name in PARAM_ATTRS}
    for name in ("max_sweeps", "steps"):
        kw[name] = None if kw[name] == NONE else kw[name]
    kw.update({name: str(ds.attrs.get(name, default)) for name, default in V2_ATTRS.items()})
    return Params(**kw)
