"""Which runs an analysis uses: the one selection rule of the report, the figures and
``reproduce``.

Runs are grouped into *families* of equal ``(W, p_right, max_sweeps, steps,
shape, drive)`` (a file without the last two, protocol 1, is the diamond pulled
straight up); the largest family is analysed (the others are counted in ``ignored``).
Within it the *primary* fill height ``H0`` is the one with the most sizes
(then the most runs): every per-size analysis and figure uses the primary
runs; the other fill heights feed the history comparison. Runs that stopped
early are left out, duplicates (same ``H0, D, seed``) are counted once, the
copy with more recorded extras kept.
"""

from __future__ import annotations

import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .designs import DEFAULTS
from .errors import AnalysisError

#: The parameters that make a family.
FAMILY = ("W", "p_right", "max_sweeps", "steps", "shape", "drive")


def attr(ds, name, default=None):
    """The attribute ``name`` of a results Dataset as a Python scalar."""
    v = ds.attrs.get(name, default)
    return v if v is None else np.asarray(v).item()


# -- input -----------------------------------------------------------------------------

def load_results(path) -> list:
    """The finished runs under ``path``, as in-memory Datasets.

    ``path`` is a results file, a sweep directory (with ``index.csv``: its
    finished runs, :func:`~tetrisdrag.sweep.load_sweep`), or a directory
    holding sweep directories and/or results files at any depth (hidden
    temporaries and a sweep's checkpoints of runs in flight are skipped).
    """
    from ..io import ResultsFileError, read_results
    path = Path(path)
    if path.is_file():
        return [read_results(path)]
    if not path.is_dir():
        raise ResultsFileError(f"{path}: no such file or directory; give a results file or a "
                               f"directory of them (a sweep's output)")
    out = _sweep_runs(path)
    listed = out is not None
    out = out or []
    from ..sweep.worker import CHECKPOINTS
    for child in sorted(path.iterdir()):
        if child.name.startswith(".") or (listed and child.name == CHECKPOINTS):
            continue                  # a sweep's checkpoints are runs in flight, not results
        if child.is_dir():
            out += load_results(child)
        elif not listed and child.suffix in (".nc", ".h5"):
            try:
                out.append(read_results(child))
            except ResultsFileError as e:
                warnings.warn(f"ignored {child}: {e}")
    return out


def _sweep_runs(path):
    """The finished runs listed in ``path/index.csv``; None if there is no sweep index."""
    from ..sweep import load_sweep
    if not (path / "index.csv").is_file():
        return None
    try:
        return load_sweep(path)
    except (AttributeError, KeyError, ValueError) as e:  # no file/status columns, or unparsable
        warnings.warn(f"ignored {path / 'index.csv'}: not a sweep index ({e}); reading the "
                      f"results files instead")
        return None


def as_datasets(data) -> list:
    """Datasets from a Dataset, a path (see :func:`load_results`) or a sequence of them."""
    if isinstance(data, (str, Path)):
        return load_results(data)
    if hasattr(data, "data_vars"):
        return [data]
    out = []
    for d in data:
        out += as_datasets(d) if isinstance(d, (str, Path)) else [d]
    return out


# -- the selection ---------------------------------------------------------------------

@dataclass
class Selection:
    """The runs an analysis uses (see the module docstring).

    Attributes
    ----------
    family : dict
        ``W, p_right, max_sweeps, steps`` of the analysed family.
    by_h0 : dict
        ``{H0: [Dataset]}``: the family's runs, each once.
    primary_H0 : int
    ignored : int
        Runs left out: stopped early, of another family, or duplicates.
    notes : list of str
        Why each left-out group was left out.
    finished : list
        Every finished run, of any family: the studies
        (:mod:`~tetrisdrag.analysis.studies`) find their own ensembles in it.
    """

    family: dict
    by_h0: dict
    primary_H0: int
    ignored: int
    notes: list = field(default_factory=list)
    finished: list = field(default_factory=list)

    @property
    def primary(self) -> list:
        """The primary fill height's Datasets."""
        return self.by_h0[self.primary_H0]

    @property
    def n_runs(self) -> int:
        return sum(len(v) for v in self.by_h0.values())

    def sizes(self, H0: int) -> list[int]:
        """The sizes D with runs at fill height ``H0``, ascending."""
        return sorted({int(attr(d, "D")) for d in self.by_h0[H0]})


def family_key(ds) -> tuple:
    """The parameters that make ``ds``'s family (the protocol-2 defaults where a file
    lacks one, -1 for the others)."""
    return tuple(attr(ds, k, DEFAULTS.get(k, -1)) for k in FAMILY)


def _finished(dss, notes):
    good = [ds for ds in dss if "error" not in ds.attrs and bool(attr(ds, "finished", 1))]
    if len(good) < len(dss):
        notes.append(f"{len(dss) - len(good)} run(s) that stopped early were left out")
    if not good:
        raise AnalysisError("no finished runs to analyze")
    return good


def _dedup(dss, notes):
    chosen, seen = [], {}
    for ds in dss:
        key = tuple(attr(ds, k) for k in ("H0", "D", "seed"))
        if key not in seen:
            seen[key] = len(chosen)
            chosen.append(ds)
        elif len(ds.data_vars) > len(chosen[seen[key]].data_vars):
            chosen[seen[key]] = ds  # keep the copy with more recorded extras
    if len(chosen) < len(dss):
        notes.append(f"{len(dss) - len(chosen)} duplicate run(s) (same H0, D, seed) counted "
                     f"once")
    return chosen


def select_runs(data) -> Selection:
    """The :class:`Selection` of the results ``data`` (Datasets, paths or a directory).

    Raises
    ------
    ValueError
        If there are no results, or none that finished.
    """
    all_ds = as_datasets(data)
    if not all_ds:
        raise AnalysisError("no results to analyze")
    notes = []
    good = _finished(all_ds, notes)
    fams = Counter(family_key(ds) for ds in good)
    family = fams.most_common(1)[0][0]
    other = sum(n for k, n in fams.items() if k != family)
    if other:
        notes.append(f"{other} run(s) of other ({', '.join(FAMILY)}) were left out")
    chosen = _dedup([ds for ds in good if family_key(ds) == family], notes)
    by_h0 = {}
    for ds in chosen:
        by_h0.setdefault(int(attr(ds, "H0")), []).append(ds)
    primary_H0 = max(by_h0, key=lambda h: (len({int(attr(d, "D")) for d in by_h0[h]}),
                                           len(by_h0[h]), -h))
    return Selection(dict(zip(FAMILY, family)), by_h0, primary_H0,
                     len(all_ds) - len(chosen), notes, good)
