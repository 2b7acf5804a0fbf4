"""Runs as the analysis layer sees them, and the depth window shared by all modules.

A *run* is one withdrawal: per-step depths ``z`` (``z_k = h_s - y_top``,
decreasing by 2 per step), forces ``F`` and the run's parameters. Every
compute object accepts a single run or a list of runs, each an
:class:`xarray.Dataset` (dimension ``step``, variables ``z, F, ...``,
attributes ``D, H0, W, seed, h_s``) or a :class:`Run`.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run, as_runs, select
>>> run = Run(z=np.array([10.5, 8.5, 6.5, 4.5]), F=np.array([9, 7, 4, 2]), D=2)
>>> run.h_s                      # z[0] = h_s - 2D at the start (MODEL.md 3, 7)
14.5
>>> select(as_runs(run), z_min_D=3.0)[0].z
array([10.5,  8.5,  6.5])
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .errors import AnalysisError

_CORE = ("z", "F")
#: Default depth window of the fits, in units of D (see :func:`select`).
Z_MIN_D = 2.0
FLOOR_D = 2.0

# Extras that are not indexed by step; every other extra is, along axis 0.
_STATIC = ("r", "tracer_x0", "tracer_y0")
# Per-step variables of a results file that are records, not extras.
_RECORDS = ("k", "yc", "moves", "sweeps")
#: Records a run also hands out as extras: the relaxation's length, which a cap cuts short.
RECORDED = ("sweeps",)
# The parameters of a results file that are fields of a run; -1 means none (io.NONE).
_NONE = -1


@functools.cache
def object_height(shape: str, D: int) -> int:
    """Rows from the object's lowest site to its top (``2 D`` for the diamond and the disk,
    1 for the plate), from its sites (:func:`~tetrisdrag.model.shape_offsets`)."""
    from ..model import shape_offsets
    dy = shape_offsets(shape, D)[:, 1]
    return int(dy.max() - dy.min())


def floor_edge(h_s: float, D: int, floor_D: float, shape: str = "diamond") -> float:
    """The deepest ``z`` whose object bottom is ``floor_D * D`` rows above the floor."""
    return h_s - object_height(shape, D) - floor_D * D


#: Extras up to this many bytes are kept once made; a larger one (a field over columns
#: or tracers at every step) is made again when asked for again, so that a study
#: going through many runs read from their files holds one run's at a time.
KEPT_BYTES = 1 << 20


class Extras(Mapping):
    """A run's extras by name, each array made when it is first asked for.

    ``load(name)`` makes one; with ``keep``, the per-step extras are cut to
    the steps where ``keep`` is true (the static ones, :data:`_STATIC`, are
    not). A study that reads no interface never reads one. Arrays of at most
    :data:`KEPT_BYTES` are kept.
    """

    def __init__(self, names, load, keep=None):
        self._names, self._load, self._keep, self._cache = tuple(names), load, keep, {}

    def __getitem__(self, name):
        if name not in self._names:
            raise KeyError(name)
        if name in self._cache:
            return self._cache[name]
        value = self._load(name)
        if self._keep is not None and name not in _STATIC:
            value = np.asarray(value)[self._keep]
        if np.asarray(value).nbytes <= KEPT_BYTES:
            self._cache[name] = value
        return value

    def __contains__(self, name):
        """Whether the run has the extra ``name``, without making it."""
        return name in self._names

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)

    def masked(self, keep) -> "Extras":
        """These extras restricted to the steps where ``keep`` is true."""
        return Extras(self._names, self.__getitem__, keep)

    def __repr__(self):
        return f"Extras({', '.join(self._names)})"


def _param(attrs, name, default=None):
    """A file attribute as a Python scalar; ``-1`` (none) and a missing one read ``default``."""
    v = attrs.get(name)
    if v is None:
        return default
    v = np.asarray(v).item()
    return default if v == _NONE and name in ("max_sweeps", "steps") else v


class _FromDataset:
    """Makes a run's extras from its results (a class, not a closure: runs go to other
    processes): a Dataset, or a :class:`_FileSource`."""

    def __init__(self, ds, surface: bool):
        self.ds, self.surface = ds, surface

    def __call__(self, name):
        ds = self.ds
        if self.surface and name == "surface_columns":
            return _values(ds, "surface_y")
        if self.surface and name == "surface_y":
            a = ds.attrs
            D, W = int(a["D"]), int(a["W"])
            start = _values(ds, "surface_y0")[(int(a["xc0"]) + np.arange(-D, D + 1)) % W].mean()
            return np.concatenate([[start], _values(ds, "surface_above_object")[:-1]])
        return _values(ds, name)


def _extras(source, data_vars, dims) -> Extras:
    """The extras of a run's results (see :meth:`Run.from_dataset`), made when asked for:
    the ``data_vars`` along ``step`` (``dims``: each variable's dimensions) but the core
    and the records, the static extras, the records a run hands out."""
    names = [name for name in data_vars if name not in _CORE + _RECORDS
             and dims[name][:1] == ("step",)]
    names += [name for name in _STATIC + RECORDED if name in source.variables]
    surface = "surface_above_object" in names and "surface_y0" in source.variables
    if surface:
        names = [n for n in names if n not in ("surface_above_object", "surface_y")]
        names += ["surface_columns", "surface_y"]
    return Extras(names, _FromDataset(source, surface))


class _FileSource:
    """The part of a results Dataset a run reads, from a results file's header
    (:class:`~tetrisdrag.header.ResultsHeader`): its parameters and variables at
    once, each variable read from the file when asked for."""

    def __init__(self, header):
        self.header = header
        self.attrs, self.variables = header.attrs, header.variables
        self.data_vars = header.data_vars

    def __getitem__(self, name):
        return self.header.read(name)

    def values(self, name):
        return self.header.values(name)


def _values(source, name) -> np.ndarray:
    """The values of the variable ``name`` of a Dataset or a :class:`_FileSource` (kept in
    its header, or read from its file)."""
    return source.values(name) if isinstance(source, _FileSource) else source[name].values


@dataclass(frozen=True)
class Run:
    """One run: per-step ``z`` and ``F``, parameters, and optional extras.

    Each results file becomes one run (:meth:`from_dataset`), whose
    parameters are fields: the studies read ``run.D``, ``run.drive``,
    ``run.max_sweeps``, never the file's attributes.

    Parameters
    ----------
    z : array_like of float
        Depth of the object's top below the initial surface, per step.
    F : array_like of int
        Force (number of lifted dimers), per step.
    D : int
        Object size.
    h_s : float, optional
        Initial surface height. Defaults to ``z[0] + 2*D``, exact for runs
        that start at ``yc = D`` as MODEL.md prescribes.
    H0, W, seed : int, optional
        Fill rows, lattice width, seed.
    extras : mapping of str to ndarray, optional
        Other per-run arrays by name: ``surface_y`` (per step, the mean
        surface height over the object's columns *before* the step's move;
        see :meth:`from_dataset`), ``interface_y``, ``r``, ``tracer_x``,
        ``tracer_y``, ``tracer_x0``, ``tracer_y0``, ``wake_void``, ``sweeps``.
        All but ``r``, ``tracer_x0`` and ``tracer_y0`` are per step, with the
        step as their first axis. A run read from a file makes each when it is
        first asked for (:class:`Extras`).
    shape : str, default "diamond"
        The object's shape (a protocol-1 file's is the diamond).
    drive : str, default "0:1"
        The drive ``"a:b"`` (a protocol-1 file's is straight up).
    max_sweeps : int or None
        The relaxation cap; None: no cap.
    p_right : float, default 0.5
    steps : int or None
        The step limit; None: none.
    finished : bool, default True
        Whether the run completed; ``error`` the message of one that failed.
    source : xarray.Dataset, optional
        The results the run was read from (attributes and variables no field
        holds: provenance, ``surface_y0``): the file's Dataset, or, for a run
        read from a header (:meth:`from_header`), the file's parameters and
        variables, each read from it when asked for.
    """

    z: np.ndarray
    F: np.ndarray
    D: int
    h_s: float | None = None
    H0: int | None = None
    W: int | None = None
    seed: int | None = None
    extras: Mapping = field(default_factory=dict)
    shape: str = "diamond"
    drive: str = "0:1"
    max_sweeps: int | None = None
    p_right: float = 0.5
    steps: int | None = None
    finished: bool = True
    error: str | None = None
    source: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        z = np.asarray(self.z, dtype=np.float64)
        F = np.asarray(self.F)
        if z.shape != F.shape or z.ndim != 1:
            raise AnalysisError(f"z and F must be 1-D of equal length, got {z.shape} and {F.shape}")
        object.__setattr__(self, "z", z)
        object.__setattr__(self, "F", F)
        if self.h_s is None and len(z):
            object.__setattr__(self, "h_s", float(z[0] + object_height(self.shape, self.D)))

    @classmethod
    def from_dataset(cls, ds) -> "Run":
        """Build a run from an :class:`xarray.Dataset` as written by the simulator.

        Extras are the per-step variables (first dimension ``step``), the
        tracers' starting positions and the ``sweeps`` record.  The file's
        ``surface_above_object`` (after each step) becomes ``surface_y``, the
        surface above the object *before* each step's move: step 0's is the
        settled surface over the object's starting columns; the file's
        ``surface_y`` (every column) is ``surface_columns``.
        """
        dims = {name: var.dims for name, var in ds.variables.items()}
        run = cls._fields({"z": ds["z"].values, "F": ds["F"].values}, ds.attrs,
                          _extras(ds, list(ds.data_vars), dims))
        return dataclasses.replace(run, source=ds)

    @classmethod
    def _fields(cls, arrays, a, extras) -> "Run":
        """A run of the arrays ``z`` and ``F``, the file attributes ``a`` and ``extras``."""
        return cls(
            z=arrays["z"], F=arrays["F"], D=int(a["D"]),
            h_s=float(a["h_s"]) if "h_s" in a else None,
            H0=_param(a, "H0"), W=_param(a, "W"), seed=_param(a, "seed"),
            extras=extras, shape=str(_param(a, "shape", "diamond")),
            drive=str(_param(a, "drive", "0:1")), max_sweeps=_param(a, "max_sweeps"),
            p_right=_param(a, "p_right", 0.5), steps=_param(a, "steps"),
            finished=bool(_param(a, "finished", True)),
            error=None if "error" not in a else str(a["error"]))

    @classmethod
    def from_header(cls, header) -> "Run":
        """Build a run from a results file's :class:`~tetrisdrag.header.ResultsHeader`:
        the run :meth:`from_dataset` builds from the file's Dataset, its extras
        read from the file when first asked for."""
        source = _FileSource(header)
        extras = _extras(source, header.data_vars, header.variables)
        return dataclasses.replace(cls._fields(header.arrays, header.attrs, extras),
                                   source=source)

    def has(self, name: str) -> bool:
        """Whether the run's results file holds the variable ``name``."""
        return self.source is not None and name in self.source.variables

    def dims(self, name: str) -> tuple:
        """The dimensions of the results file's variable ``name``, without reading it."""
        dims = self.source.variables[name]
        return tuple(dims.dims) if hasattr(dims, "dims") else tuple(dims)

    def variable(self, name: str) -> np.ndarray:
        """The results file's variable ``name`` as it is stored (every step)."""
        return _values(self.source, name)

    @property
    def n_variables(self) -> int:
        """How many variables its file records (a copy with more holds more extras)."""
        return len(self.source.data_vars) if self.source is not None else 2 + len(self.extras)

    def masked(self, keep: np.ndarray) -> "Run":
        """The run restricted to the steps where ``keep`` is true (extras too)."""
        extras = (self.extras.masked(keep) if isinstance(self.extras, Extras)
                  else Extras(self.extras, self.extras.__getitem__, keep))
        return dataclasses.replace(self, z=self.z[keep], F=self.F[keep], h_s=self.h_s,
                                   extras=extras)


def as_runs(data) -> list[Run]:
    """Normalise a run, a Dataset, or a sequence of them to a list of :class:`Run`."""
    if isinstance(data, Run) or hasattr(data, "data_vars"):
        data = [data]
    return [d if isinstance(d, Run) else Run.from_dataset(d) for d in data]


def by_size(runs: list[Run]) -> dict[int, list[Run]]:
    """Group runs by object size ``D``, in ascending ``D``."""
    groups: dict[int, list[Run]] = {}
    for run in runs:
        groups.setdefault(run.D, []).append(run)
    return dict(sorted(groups.items()))


def select(runs, z_min_D: float = 0.0, floor_D: float | None = None) -> list[Run]:
    """Drop the surface layer and the start at the floor.

    Parameters
    ----------
    runs : Run, Dataset or sequence of them
    z_min_D : float, default 0
        Keep steps with ``z >= z_min_D * D``: near the surface the lifted
        wedge is a few grains and no longer scales.
    floor_D : float, optional
        Keep steps whose object bottom is at least ``floor_D * D`` rows above
        the floor, i.e. ``z <= h_s - (2 + floor_D) * D``: at the start the
        floor, not the bed, bounds the wedge (:func:`floor_edge`: ``2 D``
        is the diamond's height, the plate's is 1). ``None`` keeps them all.

    Returns
    -------
    list of Run
    """
    out = []
    for run in as_runs(runs):
        keep = run.z >= z_min_D * run.D
        if floor_D is not None:
            keep &= run.z <= floor_edge(run.h_s, run.D, floor_D, run.shape)
        out.append(run.masked(keep))
    return out
