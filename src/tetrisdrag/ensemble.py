"""An ensemble of runs as one :class:`xarray.Dataset` over ``(run, step)``.

:func:`combine_runs` stacks the datasets of :func:`tetrisdrag.io.read_results`
(or ``Simulation.to_xarray()``) along a new dimension ``run``.  Each run's
parameters become coordinates along ``run`` (``D``, ``H0``, ``seed``,
``shape``, ``drive`` and the others of :data:`RUN_COORDS`), so that
``ds.where(ds.D == 8)`` or ``ds.groupby("D")`` select by them; ``step``
stays a coordinate, and ``z``, the depth, a coordinate over ``(run, step)``.

Runs end after different numbers of steps (each leaves the bed when it
leaves it): the shorter ones are padded to the longest with NaN, declared
as the padded variables' ``_FillValue`` (so a file written from the
ensemble says so), and the count of real steps is the variable
``n_steps``.  The other dimensions without coordinates (``tracer``,
``snapshot``, ``dimer``) get an index coordinate, so that runs with
different numbers of dimers are padded the same way, and an extra that
some runs did not record is missing (NaN) in those.  Attributes that all
runs share stay attributes; the others (``h_s``, ``created_utc``, ...)
become variables over ``run``.

Examples
--------
>>> from tetrisdrag import Params, Simulation
>>> runs = []
>>> for D, seed in [(1, 0), (1, 1), (2, 0), (2, 1)]:
...     sim = Simulation(Params(W=32, H0=12, D=D, seed=seed))
...     _ = sim.run()
...     runs.append(sim.to_xarray())
>>> ds = combine_runs(runs)
>>> ds.F.dims, ds.D.values.tolist(), ds.seed.values.tolist()
(('run', 'step'), [1, 1, 2, 2], [0, 1, 0, 1])
>>> bool(ds.F.isel(run=0).count() == ds.n_steps.isel(run=0))
True
"""

from __future__ import annotations

import datetime
import math

import numpy as np
import xarray as xr

from . import cf
from .io import params_from_results

#: The parameters that become coordinates along ``run``.  A ``max_sweeps`` or
#: ``steps`` of none (no cap, no limit) is ``inf`` there.
RUN_COORDS = ("W", "H", "H0", "D", "p_right", "seed", "max_sweeps", "steps", "shape", "drive")

#: Attributes of a run that are variables over ``run`` even where the runs agree:
#: what each run found and when.
PER_RUN = ("h_s", "n_dimers", "settle_moves", "settle_sweeps", "packing_fraction", "n_steps",
           "finished", "xc0", "wall_time_s", "created_utc", "final_config_sha256", "error")

#: Attributes of a run that the coordinates hold already, or that say how to read
#: the ``-1`` of the attributes replaced by those coordinates.
_REPLACED = set(RUN_COORDS) | {"none_is"}


def combine_runs(datasets) -> xr.Dataset:
    """One dataset over ``(run, step)`` from the runs' datasets, in their order.

    Parameters
    ----------
    datasets : iterable of xarray.Dataset
        Results datasets (:func:`tetrisdrag.io.read_results`,
        ``Simulation.to_xarray()``, :func:`tetrisdrag.sweep.load_sweep`).

    Returns
    -------
    xarray.Dataset
        Padded with NaN where a run has no value (see the module's notes).

    Raises
    ------
    ValueError
        If there are no datasets.
    """
    datasets = list(datasets)
    if not datasets:
        raise ValueError("no runs to combine: pass one results dataset or more")
    indexed = [_indexed(ds.drop_attrs()) for ds in datasets]
    out = xr.concat(indexed, dim="run", data_vars="all", coords="all", join="outer",
                    combine_attrs="drop")
    out = out.drop_encoding()
    for name, var in out.variables.items():
        if var.dtype.kind == "f" and "run" in var.dims and var.isnull().any():
            var.encoding["_FillValue"] = np.nan
    out = out.assign_coords(_run_coords(datasets))
    common, varying = _split_attrs([ds.attrs for ds in datasets])
    out = out.assign(varying)
    out.attrs = {**common, "title": f"Tetris model for granular drag: an ensemble of "
                                    f"{len(datasets)} runs",
                 "history": f"{_now()} {len(datasets)} runs combined by "
                            f"tetrisdrag.ensemble.combine_runs"}
    out.attrs.setdefault("Conventions", cf.CONVENTIONS)
    return out


def _indexed(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with an index coordinate on each dimension that has none, so it pads."""
    missing = {dim: np.arange(size) for dim, size in ds.sizes.items() if dim not in ds.coords}
    return ds.assign_coords(missing)


def _run_coords(datasets) -> dict:
    params = [params_from_results(ds) for ds in datasets]
    out = {}
    for name in RUN_COORDS:
        values = [getattr(p, name) for p in params]
        if name in ("max_sweeps", "steps"):
            values = [math.inf if v is None else float(v) for v in values]
        if name == "drive":
            values = [p.drive_text for p in params]
        out[name] = ("run", np.asarray(values), _COORD_ATTRS.get(name, {}))
    return out


_COORD_ATTRS = {
    "W": cf.columns("lattice width"),
    "H": cf.rows("lattice height"),
    "H0": cf.rows("fill height of the bed before settling"),
    "D": cf.count("the object's size D: 2D + 1 columns wide"),
    "p_right": cf.count("probability that a deposited dimer leans right (s = +1)"),
    "seed": cf.count("seed of the run's random number generator"),
    "max_sweeps": cf.count("cap on the sweeps of a step's relaxation (inf: none)"),
    "steps": cf.count("limit on the run's steps (inf: none)"),
    "shape": {"long_name": "the object's shape"},
    "drive": {"long_name": "the drive a:b, the object's displacement per step (a, b)"},
}


def _split_attrs(attrs: list[dict]) -> tuple[dict, dict]:
    """The attributes every run has with one value, and the others (and :data:`PER_RUN`)
    as variables over ``run``."""
    names = dict.fromkeys(k for a in attrs for k in a if k not in _REPLACED)
    common, varying = {}, {}
    for name in names:
        values = [a.get(name) for a in attrs]
        if name not in PER_RUN and all(_same(v, values[0]) for v in values):
            common[name] = values[0]
        else:
            varying[name] = ("run", _column(values))
    return common, varying


def _same(a, b) -> bool:
    return a is not None and b is not None and type(a) is type(b) and bool(np.all(a == b))


def _column(values) -> np.ndarray:
    """The values as one array: numbers with NaN, or strings with ``""``, where absent."""
    present = [v for v in values if v is not None]
    if all(isinstance(v, (int, float, np.number)) for v in present):
        return np.array([np.nan if v is None else v for v in values], dtype=np.float64) \
            if len(present) < len(values) else np.asarray(values)
    return np.array(["" if v is None else str(v) for v in values])


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
