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


from .errors import AnalysisError
from .runs import Run

#: The parameters that make a family.
FAMILY = ("W", "p_right", "max_sweeps", "steps", "shape", "drive")


# -- input -----------------------------------------------------------------------------

def load_results(path, workers: int = 1, meanwhile=None) -> list[Run]:
    """The finished runs under ``path``, each a :class:`~.runs.Run` of its file's header
    (:func:`~tetrisdrag.header.read_header`, by ``workers`` processes): the file checked,
    its depths and forces read, its extras read when a study asks for them.

    ``path`` is a results file, a sweep directory (with ``index.csv``: its
    finished runs, as :func:`~tetrisdrag.sweep.load_sweep` finds them), or a
    directory holding sweep directories and/or results files at any depth
    (hidden temporaries and a sweep's checkpoints of runs in flight are
    skipped). All the files are read in one pass of the workers, while this
    process calls ``meanwhile`` (:func:`~tetrisdrag.io.read_many`).
    """
    from .._header_cache import read_headers_kept
    from ..header import read_header
    from ..io import ResultsFileError
    from ..sweep.load import checked_runs
    path = Path(path)
    if path.is_file():
        if meanwhile is not None:
            meanwhile()
        return [Run.from_header(read_header(path))]
    if not path.is_dir():
        raise ResultsFileError(f"{path}: no such file or directory; give a results file or a "
                               f"directory of them (a sweep's output)")
    parts = _parts(path)
    read = iter(read_headers_kept([p for files, _ in parts for p in files], workers, meanwhile))
    out = []
    for files, sweep in parts:
        headers = [next(read) for _ in files]
        if sweep:
            out += [Run.from_header(h) for h in checked_runs(files, headers)]
        elif isinstance(headers[0], ResultsFileError):
            warnings.warn(f"ignored {files[0]}: {headers[0]}")
        else:
            out.append(Run.from_header(headers[0]))
    return out


def _parts(path) -> list:
    """What :func:`load_results` reads under the directory ``path``, in order: ``(files,
    True)`` for a sweep's finished runs, ``([file], False)`` for a results file of no
    sweep."""
    from ..sweep.worker import CHECKPOINTS
    listed = _sweep_files(path)
    parts = [] if listed is None else [(listed, True)]
    for child in sorted(path.iterdir()):
        if child.name.startswith(".") or (listed is not None and child.name == CHECKPOINTS):
            continue                  # a sweep's checkpoints are runs in flight, not results
        if child.is_dir():
            parts += _parts(child)
        elif listed is None and child.suffix in (".nc", ".h5"):
            parts.append(([child], False))
    return parts


def _sweep_files(path):
    """The finished runs' files listed in ``path/index.csv``; None if there is no sweep
    index."""
    from ..sweep.load import done_files
    if not (path / "index.csv").is_file():
        return None
    try:
        return done_files(path)
    except (AttributeError, KeyError, ValueError) as e:  # no file/status columns, or unparsable
        warnings.warn(f"ignored {path / 'index.csv'}: not a sweep index ({e}); reading the "
                      f"results files instead")
        return None


def as_datasets(data) -> list:
    """Datasets and runs from a Dataset, a run, a path (its runs, :func:`load_results`)
    or a sequence of them."""
    if isinstance(data, (str, Path)):
        return load_results(data)
    if hasattr(data, "data_vars") or isinstance(data, Run):
        return [data]
    out = []
    for d in data:
        out += as_datasets(d) if isinstance(d, (str, Path)) else [d]
    return out


def load_runs(data) -> list[Run]:
    """Each results file of ``data`` (Datasets, runs, paths or a directory) as one
    :class:`~.runs.Run`."""
    return [d if isinstance(d, Run) else Run.from_dataset(d) for d in as_datasets(data)]


# -- the selection ---------------------------------------------------------------------

@dataclass
class Selection:
    """The runs an analysis uses (see the module docstring).

    Attributes
    ----------
    family : dict
        ``W, p_right, max_sweeps, steps`` of the analysed family.
    by_h0 : dict
        ``{H0: [Run]}``: the family's runs, each once.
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
        """The primary fill height's runs."""
        return self.by_h0[self.primary_H0]

    @property
    def n_runs(self) -> int:
        return sum(len(v) for v in self.by_h0.values())

    def sizes(self, H0: int) -> list[int]:
        """The sizes D with runs at fill height ``H0``, ascending."""
        return sorted({r.D for r in self.by_h0[H0]})


def _as_written(family: dict) -> dict:
    """The family's parameters as the results files write them (-1: no cap, no limit)."""
    return {k: -1 if v is None and k in ("max_sweeps", "steps") else v for k, v in family.items()}


def family_key(run: Run) -> tuple:
    """The parameters that make ``run``'s family."""
    return tuple(getattr(run, k) for k in FAMILY)


def _finished(runs, notes):
    good = [r for r in runs if r.error is None and r.finished]
    if len(good) < len(runs):
        notes.append(f"{len(runs) - len(good)} run(s) that stopped early were left out")
    if not good:
        raise AnalysisError("no finished runs to analyze")
    return good


def _dedup(runs, notes):
    chosen, seen = [], {}
    for run in runs:
        key = (run.H0, run.D, run.seed)
        if key not in seen:
            seen[key] = len(chosen)
            chosen.append(run)
        elif run.n_variables > chosen[seen[key]].n_variables:
            chosen[seen[key]] = run  # keep the copy with more recorded extras
    if len(chosen) < len(runs):
        notes.append(f"{len(runs) - len(chosen)} duplicate run(s) (same H0, D, seed) counted "
                     f"once")
    return chosen


def select_runs(data) -> Selection:
    """The :class:`Selection` of the results ``data`` (Datasets, runs, paths or a directory),
    each results file made one :class:`~.runs.Run` once.

    Raises
    ------
    ValueError
        If there are no results, or none that finished.
    """
    runs = load_runs(data)
    if not runs:
        raise AnalysisError("no results to analyze")
    notes = []
    good = _finished(runs, notes)
    fams = Counter(family_key(r) for r in good)
    family = fams.most_common(1)[0][0]
    other = sum(n for k, n in fams.items() if k != family)
    if other:
        notes.append(f"{other} run(s) of other ({', '.join(FAMILY)}) were left out")
    chosen = _dedup([r for r in good if family_key(r) == family], notes)
    by_h0 = {}
    for run in chosen:
        by_h0.setdefault(int(run.H0), []).append(run)
    primary_H0 = max(by_h0, key=lambda h: (len({d.D for d in by_h0[h]}),
                                           len(by_h0[h]), -h))
    return Selection(_as_written(dict(zip(FAMILY, family))), by_h0, primary_H0,
                     len(runs) - len(chosen), notes, good)
