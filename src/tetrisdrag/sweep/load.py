"""Reading a finished sweep back."""

from __future__ import annotations

import warnings
from pathlib import Path

import pandas as pd

from ..io import ResultsFileError, params_from_results, read_many, read_results
from .directory import INDEX
from .naming import run_file_name


def load_sweep(out_dir, combine: bool = False, workers: int = 1, read=read_results):
    """The finished runs of a sweep, as in-memory xarray Datasets in the index's order.

    Each dataset's ``attrs`` hold its parameters; ``index.csv`` (pandas) has
    one row per run.  A file listed as done that does not open, fails its
    checksum, or holds another run than its name says is left out with a
    warning naming it (``tetrisdrag sweep --resume`` redoes it).  With
    ``combine``, one Dataset over ``(run, step)`` instead, the parameters as
    coordinates (:func:`tetrisdrag.ensemble.combine_runs`). ``workers``
    processes read the files (:func:`~tetrisdrag.io.read_many`), each by
    ``read``: :func:`~tetrisdrag.io.read_results`, or anything that returns the
    file's parameters in ``attrs`` (:func:`~tetrisdrag.header.read_header`:
    then the headers, not combined).

    >>> runs = load_sweep("results")                          # doctest: +SKIP
    >>> {ds.attrs["D"]: ds.F.mean().item() for ds in runs}    # doctest: +SKIP
    >>> load_sweep("results", combine=True).F.groupby("D").mean()   # doctest: +SKIP
    """
    paths = done_files(out_dir)
    runs = checked_runs(paths, read_many(paths, workers, read))
    if combine:
        from ..ensemble import combine_runs
        return combine_runs(runs)
    return runs


def done_files(out_dir) -> list[Path]:
    """The results files ``out_dir/index.csv`` lists as done, in its order."""
    out = Path(out_dir)
    index = pd.read_csv(out / INDEX)
    return [out / name for name in index.file[index.status == "done"]]


def checked_runs(paths, read) -> list:
    """Of a sweep's files ``paths`` and what reading each gave (a results object or the
    :class:`~tetrisdrag.io.ResultsFileError` saying why not), the runs that read and
    hold the run their name says, in order; a warning names each one left out."""
    runs = []
    for path, ds in zip(paths, read):
        if isinstance(ds, ResultsFileError):
            warnings.warn(f"ignored {ds}")  # the message starts with the path
            continue
        if run_file_name(params_from_results(ds)) != path.name:
            warnings.warn(f"ignored {path}: it holds the run "
                          f"{run_file_name(params_from_results(ds))}; rerun the sweep with "
                          f"--resume to redo it")
            continue
        runs.append(ds)
    return runs
