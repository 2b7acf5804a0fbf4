"""A results file's header: what a run is, read in one pass, its checksum verified.

Reading a whole results file through xarray costs far more than its bytes
(every variable's metadata decoded and wrapped), and an analysis of thousands
of files needs of each only its parameters, its depths and forces, and the
names of its other variables, which it reads later, one by one, where a
study asks for them. :func:`read_header` opens the file once with h5py,
checks it as :func:`~tetrisdrag.io.read_results` does (the stored checksum
over every dataset, the required attributes and records) and keeps that
much; :func:`~tetrisdrag.io.read_results` of the same file is its oracle (the
header's attributes, arrays and variables are the Dataset's).

Examples
--------
>>> h = read_header("run.nc")                          # doctest: +SKIP
>>> h.attrs["D"], h.arrays["F"][:3], h.variables["F"]  # doctest: +SKIP
>>> h.read("interface_y").values                       # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np
import xarray as xr

from .io import (LEGACY_FILL, PARAM_ATTRS, REQUIRED_ATTRS, STEP_COORDS, V1_RECORDS,
                 V2_ATTRS, ResultsFileError, checked_path, checksum_problem, missing_problem,
                 open_results, read_many)

#: The attributes a header holds: the parameters and what a run's fields read.
HEADER_ATTRS = PARAM_ATTRS + tuple(V2_ATTRS) + ("h_s", "finished", "error", "xc0", "protocol")

#: The arrays a header holds by default: the per-step depth and force.
HEADER_ARRAYS = ("z", "F")

#: A header also keeps the values of every other data variable (not a coordinate) of
#: at most this many bytes stored (a run's small extras: a wake's or the surface's
#: per-step values, a tracer's start), read with the checksum anyway.
KEPT_BYTES = 8192

#: Not kept: the records of every step and their index, which every file has and few
#: readers ask for (an ensemble's headers would hold them all).
UNKEPT = ("step", "xc") + tuple(name for name in V1_RECORDS if name not in HEADER_ARRAYS)

# Attributes under which a dataset's stored values are not what xarray reads.
_DECODED_BY = ("_FillValue", "missing_value", "scale_factor", "add_offset", "_Unsigned")

# How netCDF-4 marks a dimension that has no coordinate variable.
_DIMENSION_ONLY = b"This is a netCDF dimension but not a netCDF variable"


@dataclass(frozen=True)
class ResultsHeader:
    """What :func:`read_header` keeps of a results file.

    Attributes
    ----------
    path : pathlib.Path
    attrs : dict
        The file's :data:`HEADER_ATTRS` that it has, as Python scalars and
        strings (as ``np.asarray(v).item()`` of the Dataset's).
    arrays : dict of str to ndarray
        :data:`HEADER_ARRAYS`, as xarray reads them.
    variables : dict of str to tuple
        Every variable of the Dataset :func:`~tetrisdrag.io.read_results`
        returns (coordinates too) and its dimensions' names.
    data_vars : tuple of str
        The variables that are not coordinates, in the file's order.
    kept : dict of str to ndarray
        The values, as xarray reads them, of the data variables but
        :data:`UNKEPT` of at most :data:`KEPT_BYTES` stored.
    """

    path: Path
    attrs: dict
    arrays: dict
    variables: dict
    data_vars: tuple
    kept: dict = field(default_factory=dict)

    def read(self, name: str) -> xr.Variable:
        """The variable ``name`` as :func:`~tetrisdrag.io.read_results` reads it
        (:func:`read_variable`)."""
        return read_variable(self.path, name, self.variables[name])

    def values(self, name: str) -> np.ndarray:
        """The values of :meth:`read`, kept or read from the file (:func:`read_values`)."""
        if name in self.kept:
            return self.kept[name]
        return read_values(self.path, name, self.variables[name])


def read_header(path, arrays=HEADER_ARRAYS) -> ResultsHeader:
    """The header of the results file ``path``, after the checks of
    :func:`~tetrisdrag.io.read_results`.

    Raises
    ------
    ResultsFileError
        If the file is missing, not HDF5/netCDF4, damaged, altered since it
        was written, or not a tetrisdrag results file.
    """
    path = checked_path(path)
    try:
        with h5py.File(path, "r") as f:
            stored, flat = _root_datasets(f)
            problem = checksum_problem(f, values={n: d.values for n, d in stored.items()}
                                       if flat else None)
            if problem is None:
                return _header(path, f, stored, arrays)
    except OSError as e:
        problem = f"HDF5 but damaged ({e})"
    raise ResultsFileError(f"{path}: {problem}; rerun the run (a sweep's --resume redoes it)")


@dataclass(frozen=True)
class _Stored:
    """A dataset at a file's root, opened and read once (through h5py's low-level
    interface: its high-level objects cost more than a small file's reading)."""

    id: h5py.h5d.DatasetID
    dtype: np.dtype
    shape: tuple
    attr_names: frozenset
    values: np.ndarray

    @classmethod
    def open(cls, f, name: bytes) -> "_Stored":
        d = h5py.h5d.open(f.id, name)
        dtype, shape = d.dtype, d.shape
        if dtype.kind in "iuf" and shape is not None:
            values = np.empty(shape, dtype)
            if values.size:
                d.read(h5py.h5s.ALL, h5py.h5s.ALL, values)
        else:
            values = h5py.Dataset(d)[()]
        return cls(d, dtype, shape, _attr_names(d), values)

    @property
    def attrs(self):
        return h5py.Dataset(self.id).attrs


def _root_datasets(f) -> tuple[dict, bool]:
    """``({name: _Stored}, flat)``: the datasets at the file's root, and whether it holds
    nothing else."""
    root = h5py.h5g.open(f.id, b"/")
    stored, flat = {}, True
    for i, name in enumerate(root):
        if root.get_objtype_by_idx(i) == h5py.h5g.DATASET:
            stored[name.decode()] = _Stored.open(f, name)
        else:
            flat = False
    return stored, flat


def read_headers(paths, workers: int = 1, meanwhile=None) -> list:
    """:func:`read_header` of each of ``paths``, in order: a header, or the
    :class:`~tetrisdrag.io.ResultsFileError` saying why the file does not read
    (``workers`` processes and ``meanwhile``, as :func:`~tetrisdrag.io.read_many`)."""
    return read_many(paths, workers, read=read_header, meanwhile=meanwhile)


def read_variable(path, name: str, dims) -> xr.Variable:
    """The variable ``name`` (of dimensions ``dims``) of a checked results file, as
    :func:`~tetrisdrag.io.read_results` reads it: its stored values decoded by
    xarray's CF decoder, an older file's as :func:`~tetrisdrag.io.as_current` reads it."""
    with h5py.File(path, "r") as f:
        if name in f and not _dimension_only(f[name]):
            return _decoded(f[name], name, dims)
    with open_results(path) as ds:           # made as in a current file
        return ds[name].variable.load()


def read_values(path, name: str, dims) -> np.ndarray:
    """The values of :func:`read_variable` (a dataset with nothing to decode,
    :func:`_plain`, as stored)."""
    with h5py.File(path, "r") as f:
        if name in f and not _dimension_only(f[name]):
            d = f[name]
            return d[()] if _plain(d.dtype, d.attrs, name) else _cf_decoded(d, name, dims).values
    return read_variable(path, name, dims).values


def _decoded(d, name, dims) -> xr.Variable:
    """The dataset ``d``'s values as xarray reads them: decoded by its CF decoder
    (a file of older code with ``-1`` for a missing entry as if it were declared)."""
    return (_variable(dims, d[()]) if _plain(d.dtype, d.attrs, name)
            else _cf_decoded(d, name, dims))


def _variable(dims, values, attrs=None) -> xr.Variable:
    """A Variable of the array ``values`` as it is (xarray's fast path: a Variable made
    otherwise looks for a Dask array among its types, which imports Dask)."""
    return xr.Variable(dims, values, attrs, fastpath=isinstance(values, np.ndarray))


def _decoded_values(d: _Stored, name, dims) -> np.ndarray:
    """The values of :func:`_decoded` of a dataset read already: one with nothing to decode
    (:func:`_plain`) as stored."""
    if _plain(d.dtype, d.attr_names, name):
        return d.values
    return _cf_decoded(d, name, dims, d.values).values


def _plain(dtype, attr_names, name) -> bool:
    """Whether xarray's CF decoder leaves the values of a dataset of type ``dtype``, with
    attributes named ``attr_names``, as stored: numbers in the machine's byte order with
    none of the attributes it decodes by."""
    return (dtype.kind in "iuf" and dtype.isnative and name not in LEGACY_FILL
            and not any(k in attr_names for k in _DECODED_BY))


def _cf_decoded(d, name, dims, values=None) -> xr.Variable:
    """:func:`_decoded` through xarray's CF decoder."""
    attrs = d.attrs
    kept = {k: attrs[k] for k in _DECODED_BY if k in attrs}
    values = d[()] if values is None else values
    if name in LEGACY_FILL and "_FillValue" not in kept:
        kept["_FillValue"] = values.dtype.type(LEGACY_FILL[name])
    var = _variable(dims, values, {k: np.asarray(v).item() if np.size(v) == 1 else v
                                   for k, v in kept.items()})
    return xr.conventions.decode_cf_variable(name, var, decode_times=False,
                                             decode_timedelta=False)


def _header(path, f, datasets, arrays) -> ResultsHeader:
    scales = {name: d for name, d in datasets.items() if h5py.h5ds.is_scale(d.id)}
    variables = {name: _dims(d, name, scales) for name, d in datasets.items()
                 if name not in scales or not _dimension_only(d)}
    attr_names = _attr_names(f.id)
    problem = missing_problem([a for a in REQUIRED_ATTRS if a not in attr_names], variables)
    if problem:
        raise ResultsFileError(f"{path}: {problem}")
    coords = (set(scales) & set(variables)) | set(STEP_COORDS)
    data_vars = [name for name in variables if name not in coords]
    for name in ("step", "xc"):       # what an older file gets, read as a current one
        if name not in variables:
            variables[name] = ("step",)
            data_vars += [name] if name == "xc" else []

    def values(name):
        return _decoded_values(datasets[name], name, variables[name])

    kept = [name for name in data_vars if name in datasets and name not in arrays
            and name not in UNKEPT and datasets[name].values.nbytes <= KEPT_BYTES]
    attrs = f.attrs
    return ResultsHeader(
        path, {name: _attr(attrs[name]) for name in HEADER_ATTRS if name in attr_names},
        {name: values(name) for name in arrays}, variables, tuple(data_vars),
        {name: values(name) for name in kept})


def _attr_names(obj_id) -> frozenset:
    """The names of an HDF5 object's attributes."""
    names = []
    h5py.h5a.iterate(obj_id, lambda attr, *_: names.append(attr.decode()))
    return frozenset(names)


def _dims(d, name, scales) -> tuple:
    """A dataset's dimensions' names: the scale attached to each axis (a scale is its
    own dimension); ``phony_dim_<i>`` where none is, as netCDF-4 readers name it."""
    if name in scales:
        return (name,)
    out = []
    for axis, n in enumerate(d.shape):
        out.append(next((s for s, scale in scales.items() if scale.shape == (n,)
                         and h5py.h5ds.is_attached(d.id, scale.id, axis)),
                        f"phony_dim_{axis}"))
    return tuple(out)


def _dimension_only(d) -> bool:
    name = d.attrs.get("NAME", b"")
    return (name.encode() if isinstance(name, str) else bytes(name)).startswith(_DIMENSION_ONLY)


def _attr(value):
    """An attribute as the Dataset holds it, made a Python scalar or str."""
    if isinstance(value, bytes):
        return value.decode()
    value = np.asarray(value)
    return value.item() if value.size == 1 else value.tolist()
