"""Runs grouped by a parameter that the depth window does not see: cap, shape, drive.

:class:`~tetrisdrag.analysis.runs.Run` keeps the parameters every
analysis needs (``D, H0, W, seed, h_s``); the ensembles of the paper's
proposed extensions differ in another one, read here from each results
file's attributes. Each run also keeps its per-step ``sweeps`` record as
an extra (the relaxation's length, which a cap cuts short).

Examples
--------
>>> import numpy as np, xarray as xr
>>> from tetrisdrag.analysis.grouping import runs_by_attr
>>> def ds(cap):
...     return xr.Dataset({"z": ("step", [5.0, 3.0]), "F": ("step", [4, 2]),
...                        "sweeps": ("step", [3, 1])}, attrs={"D": 1, "max_sweeps": cap})
>>> groups = runs_by_attr([ds(-1), ds(4), ds(1)], "max_sweeps")
>>> list(groups)
[1, 4, None]
>>> groups[None][0].extras["sweeps"]
array([3, 1])
"""

from __future__ import annotations

from dataclasses import replace

from .runs import Run

#: Attribute values that mean "none" (no cap), as the results files write it.
NONE_VALUES = (-1,)


def _label(value):
    if hasattr(value, "item"):
        value = value.item()
    return None if value in NONE_VALUES else value


def _order(label):
    """Numbers ascending, then strings, then ``None`` (no cap) last."""
    if label is None:
        return (2, 0, "")
    if isinstance(label, str):
        return (1, 0, label)
    return (0, label, "")


def runs_by_attr(datasets, attr: str, default=None) -> dict:
    """``{value: [Run, ...]}`` of the datasets by their attribute ``attr``.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
    attr : str
        An attribute of the results files, e.g. ``"max_sweeps"``,
        ``"shape"`` or ``"drive"``; ``-1`` reads as ``None``.
    default : optional
        The value of files without the attribute (protocol v1 files have no
        ``shape`` or ``drive``: pass ``"diamond"`` or ``"0:1"``).

    Returns
    -------
    dict
        Ordered: numbers ascending, then strings, then ``None``.
    """
    groups: dict = {}
    for ds in datasets:
        run = Run.from_dataset(ds)
        if "sweeps" in ds.variables:
            run = replace(run, extras={**run.extras, "sweeps": ds["sweeps"].values})
        groups.setdefault(_label(ds.attrs.get(attr, default)), []).append(run)
    return dict(sorted(groups.items(), key=lambda kv: _order(kv[0])))
