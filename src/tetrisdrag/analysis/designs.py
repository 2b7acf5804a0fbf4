"""The ensembles of the studies beyond the primary sweep, found by their parameters.

A study is a set of runs that differ in one parameter and agree in every
other one that shapes the force, so each finder groups the results files
by everything but that parameter and keeps the largest group with at
least two values of it:

- :func:`similar_design`: ``H0 = c D`` for one ``c`` (the same start depth
  ``z0 / D`` for every size), at least three sizes;
- :func:`start_series`: per size, several fill heights;
- :func:`cap_series`, :func:`drive_series`, :func:`shape_series`: one
  ``(W, H0, D)`` with several ``max_sweeps``, drives or shapes;
- :func:`other_widths`: the runs of a drive series' drives at another ``W``.

Protocol v1 files have no ``shape`` or ``drive``: they read as the
defaults, ``diamond`` and ``0:1``. Runs that stopped early are left out.

Examples
--------
>>> import xarray as xr
>>> from tetrisdrag.analysis.designs import similar_design
>>> def ds(D, H0, seed=0):
...     return xr.Dataset(attrs={"W": 1024, "D": D, "H0": H0, "seed": seed, "p_right": 0.5,
...                              "max_sweeps": -1})
>>> c, runs = similar_design([ds(2, 100), ds(4, 200), ds(8, 400), ds(8, 420), ds(16, 420)])
>>> c, sorted(int(d.attrs["D"]) for d in runs)
(50, [2, 4, 8])
"""

from __future__ import annotations

import numpy as np

#: The defaults of the protocol-v2 parameters, for files written before them.
DEFAULTS = {"shape": "diamond", "drive": "0:1", "max_sweeps": -1, "p_right": 0.5}


def value(ds, name):
    """A results file's parameter as a Python scalar (the v2 defaults for older files)."""
    v = ds.attrs.get(name, DEFAULTS.get(name))
    return v if v is None else np.asarray(v).item()


def finished(datasets) -> list:
    """The runs that completed (no ``error``, ``finished`` not 0)."""
    return [ds for ds in datasets
            if "error" not in ds.attrs and bool(value(ds, "finished") if "finished" in ds.attrs
                                                else True)]


def _default_drive(ds) -> bool:
    a, b = (int(p) for p in str(value(ds, "drive")).split(":"))
    return a == 0


def _plain(ds) -> bool:
    """Uncapped, straight up, the diamond: the paper's setting."""
    return value(ds, "max_sweeps") == -1 and value(ds, "shape") == "diamond" and _default_drive(ds)


def _dedup(dss, keys=("H0", "D", "seed", "W")) -> list:
    """One run per ``keys``, the copy with the most variables (extras)."""
    best = {}
    for ds in dss:
        key = tuple(value(ds, k) for k in keys)
        if key not in best or len(ds.data_vars) > len(best[key].data_vars):
            best[key] = ds
    return list(best.values())


def similar_design(datasets, min_sizes: int = 3):
    """The runs with ``H0 = c D`` for the ``c`` shared by the most sizes (then runs), one ``W``.

    Returns
    -------
    c : int or None
        ``H0 / D``; ``None`` if no ``c`` has ``min_sizes`` sizes.
    runs : list of Dataset
    """
    groups: dict = {}
    for ds in _dedup([d for d in finished(datasets) if _plain(d)]):
        H0, D = int(value(ds, "H0")), int(value(ds, "D"))
        if H0 % D == 0:
            groups.setdefault((H0 // D, value(ds, "W"), value(ds, "p_right")), []).append(ds)

    def rank(item):
        (c, _, _), dss = item
        return len({value(d, "D") for d in dss}), len(dss), -c

    ok = [item for item in groups.items() if rank(item)[0] >= min_sizes]
    if not ok:
        return None, []
    (c, _, _), dss = max(ok, key=rank)
    return c, dss


def start_series(datasets) -> dict:
    """``{D: [Dataset]}`` of the sizes with two or more fill heights (paper's setting, one W)."""
    plain = _dedup([d for d in finished(datasets) if _plain(d)])
    if not plain:
        return {}
    fams: dict = {}
    for ds in plain:
        fams.setdefault((value(ds, "W"), value(ds, "p_right")), []).append(ds)
    family = max(fams.values(), key=len)
    by_D: dict = {}
    for ds in family:
        by_D.setdefault(int(value(ds, "D")), []).append(ds)
    return {D: dss for D, dss in sorted(by_D.items())
            if len({value(d, "H0") for d in dss}) >= 2}


def _series(datasets, varied: str, others: tuple):
    """The largest group of runs equal in ``others`` with two or more values of ``varied``."""
    groups: dict = {}
    for ds in _dedup(finished(datasets), others + (varied, "seed")):
        groups.setdefault(tuple(value(ds, k) for k in others), []).append(ds)
    ok = [dss for dss in groups.values() if len({value(d, varied) for d in dss}) >= 2]
    if not ok:
        return []
    return max(ok, key=lambda dss: (len({value(d, varied) for d in dss}), len(dss)))


def cap_series(datasets) -> list:
    """Runs of one ``(W, H0, D)``, straight up, diamond, with several ``max_sweeps``."""
    return _series([d for d in datasets if value(d, "shape") == "diamond" and _default_drive(d)],
                   "max_sweeps", ("W", "H0", "D", "p_right"))


def drive_series(datasets) -> list:
    """Runs of one ``(W, H0, D, shape)``, uncapped, with several drives."""
    return _series([d for d in datasets if value(d, "max_sweeps") == -1], "drive",
                   ("W", "H0", "D", "p_right", "shape"))


def shape_series(datasets) -> list:
    """Runs of one ``(W, H0, D)``, uncapped and straight up, with several shapes."""
    return _series([d for d in datasets if value(d, "max_sweeps") == -1 and _default_drive(d)],
                   "shape", ("W", "H0", "D", "p_right"))


def other_widths(datasets, series) -> list:
    """Runs like ``series``' (one ``H0, D, shape``, uncapped) at the most common other ``W``.

    A drive whose force changes with the lattice's width is pushing rows around
    the periodic boundary, not dragging through the bed.
    """
    if not series:
        return []
    ref = {k: value(series[0], k) for k in ("H0", "D", "p_right", "shape", "W")}
    drives = {value(d, "drive") for d in series}
    like = [d for d in finished(datasets)
            if all(value(d, k) == ref[k] for k in ("H0", "D", "p_right", "shape"))
            and value(d, "max_sweeps") == -1 and value(d, "W") != ref["W"]
            and value(d, "drive") in drives]
    by_W: dict = {}
    for d in _dedup(like, ("W", "drive", "seed")):
        by_W.setdefault(value(d, "W"), []).append(d)
    return max(by_W.values(), key=len) if by_W else []
