"""Ensembles: every combination of parameter values and seeds, one results file each.

A sweep writes into one directory: a results file per run (the format of
:mod:`tetrisdrag.io`, named after the run's parameters), ``index.csv`` (one
row per run: file, every parameter, n_steps, finished, error, wall_time_s,
status) and ``sweep.toml`` (the sweep's definition, which ``--config`` and
``--resume`` read back).

A run is finished iff its results file exists: files appear atomically, so
an existing file is complete.  Running the same sweep again checks each
existing file (it opens, and its parameters are the run's), redoes the ones
that fail the check, and runs the rest.  An interrupted sweep loses at most
the runs in flight.  One sweep at a time per directory; a sweep with other
values or seeds may reuse it (index.csv and sweep.toml then describe the
latest), but not with other recording options (interface, tracers, snapshots).

Each run's seed goes straight to :class:`~tetrisdrag.model.Params`, so a run
of a sweep is redone alone by ``tetrisdrag run --seed S`` with its other
parameters.

Examples
--------
>>> sweep = Sweep({"W": 32, "H0": 20}, {"D": [2, 3]}, seeds="0:4", out_dir="results")
>>> len(sweep.specs())
8
>>> sweep.specs()[0][1].name
'W32_H0-20_H49_D2_p0.5_ms-none_seed0.nc'
>>> result = sweep.run(workers=2)                 # doctest: +SKIP
>>> result.index.groupby("D").n_steps.mean()      # doctest: +SKIP
>>> datasets = load_sweep("results")              # doctest: +SKIP

Scripts that call :meth:`Sweep.run` without ``client`` or ``executor`` need
the usual ``if __name__ == "__main__":`` guard: the local pool starts its
workers with "spawn".
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import itertools
import json
import logging
import multiprocessing
import numbers
import os
import re
import signal
import threading
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

from . import observables
from .config import KEYS, ConfigError, _closest, read_toml
from .engines import ENGINE_NAMES
from .io import REQUIRED_ATTRS, atomic_write, params_from_results, read_results
from .model import InvalidParameters, Params, TetrisError, WrapWarning, parse_drive
from .progress import progress_bar
from .runner import PeriodicCheckpoint, RunSpec, run_to_file

#: Parameters a sweep can take several values of.
AXES = ("W", "H", "H0", "D", "p_right", "max_sweeps", "shape", "drive")
#: What a run records besides its steps: runs in one directory must agree on it.
RECORDING = tuple(observables.options())
OPTIONS = ("engine", "check") + RECORDING
#: The keys of a ``[sweep]`` table.
SWEEP_KEYS = AXES + ("seeds", "steps") + OPTIONS + ("output",)

INDEX, SWEEP_TOML = "index.csv", "sweep.toml"
INDEX_COLUMNS = ("file",) + tuple(f.name for f in dataclasses.fields(Params)) + (
    "n_steps", "finished", "error", "wall_time_s", "status", "cpu_time_s")
#: Seconds between rewrites of index.csv while runs finish (it is rewritten whole).
INDEX_EVERY_S = 1.0
#: Seconds of a run's wall time between its checkpoints: a sweep killed in the
#: middle of a long run loses at most this much of it.
CHECKPOINT_EVERY_S = 300.0
#: The folder of a sweep's directory that holds the checkpoints of runs in flight.
CHECKPOINTS = "checkpoints"


log = logging.getLogger(__name__)


class SweepError(TetrisError, ValueError):
    """A sweep's definition is wrong, or its directory holds a different sweep."""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a sweep: pending runs were cancelled, finished ones are kept.

    Attributes
    ----------
    finished, not_started : int
        Runs of the sweep with a results file, and the others.
    """

    def __init__(self, finished: int, not_started: int):
        self.finished, self.not_started = finished, not_started
        super().__init__(f"interrupted: {finished} runs finished, {not_started} not started; "
                         f"rerun the same command to resume")


def parse_seeds(seeds) -> list[int]:
    """Seeds from ``"A:B"`` (A..B-1, half-open), integers, or a mix; repeats dropped.

    Parameters
    ----------
    seeds : str, int or iterable of str and int
        A string may hold several items separated by spaces or commas.

    Raises
    ------
    SweepError

    Examples
    --------
    >>> parse_seeds("0:3 7")
    [0, 1, 2, 7]
    >>> parse_seeds([5, "0:2", 1])
    [5, 0, 1]
    """
    if isinstance(seeds, str):
        items = seeds.replace(",", " ").split()
    elif isinstance(seeds, numbers.Integral):
        items = [seeds]
    else:
        items = list(seeds)
    out = []
    for item in items:
        text = str(item).strip()
        if not re.fullmatch(r"\d+(:\d+)?", text):
            raise SweepError(f"bad seeds item {item!r}: use A:B (seeds A..B-1), integers >= 0, "
                             f"or both, e.g. 0:100 or 0 1 5")
        a, _, b = text.partition(":")
        if b and int(b) <= int(a):
            raise SweepError(f"seeds {text!r} is empty: A:B means A..B-1, so B must exceed A")
        out.extend(range(int(a), int(b)) if b else [int(a)])
    if not out:
        raise SweepError("no seeds given: use A:B (seeds A..B-1) or integers, e.g. 0:100")
    return list(dict.fromkeys(out))


def seed_ranges(seeds) -> list:
    """``seeds`` as short as :func:`parse_seeds` reads it back: runs of 3+ as ``"A:B"``.

    >>> seed_ranges([0, 1, 2, 3, 7, 9, 10])
    ['0:4', 7, 9, 10]
    """
    out = []
    for _, group in itertools.groupby(enumerate(seeds), lambda t: t[1] - t[0]):
        run = [s for _, s in group]
        out.extend([f"{run[0]}:{run[-1] + 1}"] if len(run) >= 3 else run)
    return out


def run_file_name(params: Params) -> str:
    """The results file of a run in a sweep, fixed by its parameters.

    A shape other than the diamond and a drive other than ``0:1`` are in the
    name (``m`` for a minus sign); v1 runs keep their v1 names.

    >>> run_file_name(Params(W=1024, H0=400, D=16, seed=3, max_sweeps=2))
    'W1024_H0-400_H580_D16_p0.5_ms-2_seed3.nc'
    >>> run_file_name(Params(W=1024, H0=400, D=16, seed=3, shape="disk", drive=(-1, 2)))
    'W1024_H0-400_H580_D16_p0.5_ms-none_disk_drivem1x2_seed3.nc'
    """
    ms = "none" if params.max_sweeps is None else params.max_sweeps
    return (f"W{params.W}_H0-{params.H0}_H{params.H}_D{params.D}_p{params.p_right!r}_ms-{ms}"
            f"{params.v2_tag}_seed{params.seed}.nc")


def _value(key, value):
    """A parameter's value as Params and sweep.toml take it (a drive as "a:b")."""
    if isinstance(value, np.generic):
        return value.item()
    if key == "drive":
        return "{}:{}".format(*parse_drive(value))
    return None if key in ("max_sweeps", "steps") and value == "none" else value


def _recording(options: dict) -> dict:
    """The recording options, normalised so that equal choices compare equal."""
    return observables.recording({k: options.get(k) for k in RECORDING})


@dataclass
class SweepResult:
    """What :meth:`Sweep.run` did.

    Attributes
    ----------
    index : pandas.DataFrame
        The rows of ``index.csv``; ``status`` is "done", "pending" or "failed".
    paths : list of pathlib.Path
        Every run's results file, in the index's order (pending ones do not exist).
    ran : int
        Runs finished by this call (the others were there already, or failed).
    """

    index: pd.DataFrame
    paths: list
    ran: int


class Sweep:
    """Every combination of ``grid``'s values, with every seed, on top of ``base``.

    Parameters
    ----------
    base : dict
        Parameters of :class:`~tetrisdrag.model.Params` shared by every run
        (not ``seed``); ``max_sweeps`` and ``steps`` may be the string "none".
    grid : dict
        Parameter name (one of :data:`AXES`) -> list of values.  A name may
        not be in both ``base`` and ``grid``.
    seeds : str, int or iterable
        As :func:`parse_seeds` reads them, e.g. ``"0:100"`` or ``range(100)``.
    out_dir : str or os.PathLike
        The sweep's directory; created by :meth:`run`.
    engine, check, **recording
        As in :class:`~tetrisdrag.runner.RunSpec` (``interface``, ``tracers``, ...;
        see :data:`RECORDING`).

    Raises
    ------
    InvalidParameters
        Naming the first invalid combination, before anything runs.
    SweepError
        For unknown names, empty value lists or bad seeds.
    """

    def __init__(self, base: dict, grid: dict, seeds, out_dir, *, engine="fast", check=False,
                 **recording):
        params = {f.name for f in dataclasses.fields(Params)} - {"seed"}
        for name in base:
            if name == "seed":
                raise SweepError('seed is not shared by the runs: give seeds=, e.g. "0:100"')
            if name not in params:
                raise SweepError(f"unknown parameter {name!r}{_closest(name, params)}")
        grid = {name: [values] if isinstance(values, (str, int, float)) else list(values)
                for name, values in grid.items()}
        for name, values in grid.items():
            if name not in AXES:
                hint = " (it takes one value)" if name in params else _closest(name, AXES)
                raise SweepError(f"cannot sweep {name!r}{hint}; sweepable: {', '.join(AXES)}")
            if name in base:
                raise SweepError(f"{name!r} is in both base and grid; keep one")
            if not values:
                raise SweepError(f"grid[{name!r}] is empty; give it one value or more")
        if engine not in ENGINE_NAMES:
            raise SweepError(f"engine must be one of {', '.join(ENGINE_NAMES)}, got {engine!r}")
        self.base = {k: _value(k, v) for k, v in base.items()}
        self.grid = {k: list(dict.fromkeys(_value(k, v) for v in vs)) for k, vs in grid.items()}
        self.seeds = parse_seeds(seeds)
        self.out_dir = Path(out_dir)
        try:
            rec = observables.recording(recording)
        except ValueError as e:
            raise SweepError(str(e)) from None
        self.options = {"engine": engine, "check": bool(check), **rec}
        self._specs = self._make_specs()

    @classmethod
    def from_config(cls, config: dict, out_dir=None) -> "Sweep":
        """A sweep from a dict like :func:`read_sweep_config`'s: lists are swept.

        ``out_dir`` defaults to the config's ``output``.
        """
        config = dict(config)
        if "seeds" not in config:
            raise SweepError("no seeds given: set seeds, e.g. seeds = \"0:100\"")
        seeds = config.pop("seeds")
        output = config.pop("output", None)
        out_dir = output if out_dir is None else out_dir
        if out_dir is None:
            raise SweepError("no output directory given: set output (or -o DIR)")
        options = {k: config.pop(k) for k in OPTIONS if k in config}
        grid = {k: v for k, v in config.items() if isinstance(v, (list, tuple))}
        base = {k: v for k, v in config.items() if k not in grid}
        return cls(base, grid, seeds, out_dir, **options)

    def _make_specs(self) -> list:
        axes = {**{k: [v] for k, v in self.base.items()}, **self.grid}
        names = list(axes)
        specs = []
        for values in itertools.product(*axes.values()):
            combo = dict(zip(names, values))
            try:
                first = Params(**combo, seed=self.seeds[0])
            except InvalidParameters as e:
                what = ", ".join(f"{k}={v}" for k, v in combo.items())
                raise InvalidParameters(f"invalid combination {what}: {e}") from None
            # Once per combination here, not once per run in the workers.
            first.warn_if_wrapping()
            for seed in self.seeds:
                params = first.replace(seed=seed)
                specs.append((RunSpec(params, **self.options),
                              self.out_dir / run_file_name(params)))
        return specs

    def specs(self) -> list[tuple[RunSpec, Path]]:
        """Every run and its results file, in the index's order (seeds innermost)."""
        return list(self._specs)

    def pending(self) -> list[tuple[RunSpec, Path]]:
        """The runs without a valid results file (warns about invalid ones)."""
        _, todo = self._scan()
        return [self._specs[i] for i in todo]

    # -- running -----------------------------------------------------------------

    def run(self, workers: int | None = None, client=None, executor=None,
            progress: bool = True) -> SweepResult:
        """Run the runs that are not finished; rewrite ``index.csv`` as they finish.

        Parameters
        ----------
        workers : int, optional
            Processes of the local pool (default ``os.cpu_count()``).
        client : dask.distributed.Client, optional
            Run on its cluster instead; the workers must see ``out_dir`` at
            the same path (a shared file system) and import tetrisdrag.
        executor : concurrent.futures.Executor, optional
            Run on it instead (it is not shut down), e.g. a pool kept warm.
        progress : bool
            Show a progress bar with ETA on stderr.

        Returns
        -------
        SweepResult

        Raises
        ------
        SweepInterrupted
            On Ctrl-C: pending runs are cancelled and the local pool's workers
            stopped (their runs are lost and redone on the next run).
        SweepError
            If ``out_dir`` holds runs recorded with other interface, tracers
            or snapshot_every options.
        """
        if sum(x is not None for x in (workers, client, executor)) > 1:
            raise ValueError("give at most one of workers, client and executor")
        if workers is not None and workers < 1:
            raise SweepError(f"workers must be >= 1, got {workers}")
        self._prepare_dir()
        rows, todo = self._scan()
        self._write_index(rows)
        self._write_toml()
        log.info("%s: %d runs, %d finished before, %d to run", self.out_dir, len(rows),
                 len(rows) - len(todo), len(todo))
        if todo:
            bar = progress_bar(len(todo), "sweep", quiet=not progress, unit="run")
            try:
                if client is not None:
                    ex = client.get_executor(pure=False)
                    self._execute(ex, rows, todo, bar, stop=lambda fs: ex.shutdown(wait=False))
                elif executor is not None:
                    self._execute(executor, rows, todo, bar, stop=_cancel)
                else:
                    with local_pool(min(workers or os.cpu_count(), len(todo))) as pool:
                        self._execute(pool, rows, todo, bar, stop=lambda fs: _stop_workers(pool))
            except KeyboardInterrupt:
                # A run may have written its file before its result arrived.
                for i in todo:
                    spec, path = self._specs[i]
                    found = _read_finished(path, spec.params) if path.exists() else None
                    if isinstance(found, dict):
                        rows[i].update(found, status="done")
                self._write_index(rows)
                done = sum(row["status"] == "done" for row in rows)
                raise SweepInterrupted(done, len(rows) - done) from None
            finally:
                bar.close()
            self._write_index(rows)
        return SweepResult(pd.DataFrame(rows, columns=INDEX_COLUMNS),
                           [path for _, path in self._specs],
                           sum(rows[i]["status"] == "done" for i in todo))

    def _prepare_dir(self):
        out = self.out_dir
        out.mkdir(parents=True, exist_ok=True)
        toml = out / SWEEP_TOML
        if toml.is_file():
            old, new = _recording(read_sweep_config(toml)), _recording(self.options)
            diff = [f"{k}={old[k]}, not {new[k]}" for k in RECORDING if old[k] != new[k]]
            if diff:
                raise SweepError(f"{out}: its runs were recorded with {diff[0]}; rerun with the "
                                 f"same options (or --resume) or use another directory")
        # Left by a killed run (atomic_write's temporaries): never counted as
        # finished, but clutter.  Nothing of this sweep is in flight yet.
        ours = {path.name for _, path in self._specs} | {INDEX, SWEEP_TOML}
        for tmp in out.glob(".*.tmp-*"):
            if tmp.name[1:].split(".tmp-")[0] in ours:
                tmp.unlink(missing_ok=True)

    def _scan(self):
        """The index's rows, with the finished runs filled in, and the runs to do."""
        rows, todo = [], []
        for i, (spec, path) in enumerate(self._specs):
            row = dict.fromkeys(INDEX_COLUMNS)
            row.update(file=path.name, **spec.params.as_dict(), status="pending")
            row["drive"] = spec.params.drive_text
            if path.exists():
                found = _read_finished(path, spec.params)
                if isinstance(found, str):
                    warnings.warn(f"{path}: {found}; running it again")
                else:
                    row.update(found, status="done")
            if row["status"] != "done":
                todo.append(i)
            rows.append(row)
        return rows, todo

    def _execute(self, executor, rows, todo, bar, stop):
        """Fill in the rows of ``todo`` as their runs finish; on Ctrl-C, ``stop(futures)``."""
        futures = {}
        last = time.monotonic()
        try:
            for i in todo:
                spec, path = self._specs[i]
                futures[executor.submit(_run_one, spec, str(path.resolve()))] = i
            for future in cf.as_completed(futures):
                row = rows[futures[future]]
                try:
                    row.update(future.result(), status="done")
                except Exception as e:
                    row.update(error=f"{type(e).__name__}: {e}", status="failed")
                bar.update(1)
                if time.monotonic() - last > INDEX_EVERY_S:
                    self._write_index(rows)
                    last = time.monotonic()
        except KeyboardInterrupt:
            stop(futures)
            raise

    def _write_index(self, rows):
        with atomic_write(self.out_dir / INDEX) as tmp:
            pd.DataFrame(rows, columns=INDEX_COLUMNS).to_csv(tmp, index=False)

    def _write_toml(self):
        lines = ["# The sweep of this directory, written by tetrisdrag; rerun it with",
                 "#   tetrisdrag sweep -o <this directory> --resume", "[sweep]"]
        for key, value in {**self.base, **self.grid}.items():
            lines.append(f"{key} = {_toml_value(value)}")
        lines.append(f"seeds = {_toml_value(seed_ranges(self.seeds))}")
        for key, value in self.options.items():
            if value is not None:
                lines.append(f"{key} = {_toml_value(value)}")
        with atomic_write(self.out_dir / SWEEP_TOML) as tmp:
            tmp.write_text("\n".join(lines) + "\n")


def _toml_value(value) -> str:
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(map(_toml_value, value)) + "]"
    if value is None:
        return '"none"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    return repr(value)


def _read_finished(path: Path, params: Params):
    """The index's fields from a results file of ``params``, or why it does not count."""
    try:
        with h5py.File(path, "r") as f:
            missing = [a for a in REQUIRED_ATTRS if a not in f.attrs]
            if missing:
                return f"not a complete results file (no attribute {missing[0]!r})"
            theirs = params_from_results(f)
            attrs = {k: np.asarray(f.attrs[k]).item() for k in ("n_steps", "finished",
                                                                 "wall_time_s")}
            attrs["cpu_time_s"] = float(np.asarray(f.attrs.get("cpu_time_s", np.nan)).item())
            error = f.attrs.get("error")
    except (OSError, TetrisError) as e:
        return f"cannot be read as a results file ({e})"
    diff = [f"{k}={getattr(theirs, k)!r}, not {getattr(params, k)!r}"
            for k in params.as_dict() if getattr(theirs, k) != getattr(params, k)]
    if diff:
        return f"its attributes say {diff[0]}"
    return {**attrs, "finished": bool(attrs["finished"]), "error": error}


def checkpoint_path(path) -> Path:
    """Where a sweep keeps the checkpoint of the run whose results file is ``path``."""
    path = Path(path)
    return path.parent / CHECKPOINTS / f"{path.name}.ckpt.h5"


def _run_one(spec: RunSpec, path: str, every_s: float | None = None) -> dict:
    """A worker's task: one run to its file; the index's fields.

    The run is checkpointed every ``every_s`` seconds (default
    :data:`CHECKPOINT_EVERY_S`) and continues from its checkpoint, if one
    is there, bit for bit; the checkpoint goes when the results file is in
    place.
    """
    ckpt = checkpoint_path(path)
    sim, before = _resumed(spec, ckpt)
    ckpt.parent.mkdir(exist_ok=True)
    hook = PeriodicCheckpoint(ckpt, CHECKPOINT_EVERY_S if every_s is None else every_s, before)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WrapWarning)  # the sweep warned once per combination
        out = run_to_file(spec if sim is None else sim, path, [hook], before=before)
    ckpt.unlink(missing_ok=True)
    return {"n_steps": out.n_steps, "finished": out.finished, "error": out.error,
            "wall_time_s": out.wall_s, "cpu_time_s": out.cpu_s}


def _resumed(spec: RunSpec, ckpt: Path):
    """The run of ``spec`` continued from ``ckpt`` and its (wall, CPU) seconds so far.

    ``(None, (0, 0))`` where there is nothing to continue.

    A checkpoint that cannot be read, or that holds another run (other
    parameters, engine or recorded extras), is removed with a warning and
    the run starts afresh.
    """
    if not ckpt.is_file():
        return None, (0.0, 0.0)
    from .checkpoint import checkpoint_attrs
    from .simulation import Simulation
    try:
        attrs = checkpoint_attrs(ckpt)
        before = (float(attrs.get("elapsed_s", 0.0)), float(attrs.get("cpu_s", 0.0)))
        sim = Simulation.from_checkpoint(ckpt)
    except (OSError, TetrisError) as e:
        why = str(e)
    else:
        wanted = sorted(type(o).__name__ for o in _observers_of(spec, sim))
        got = sorted(type(o).__name__ for o in sim.observers)
        if sim.params == spec.params and sim.engine_name == spec.engine and wanted == got:
            return sim, before
        why = "it holds another run"
    warnings.warn(f"{ckpt}: {why}; starting the run afresh")
    ckpt.unlink(missing_ok=True)
    return None, (0.0, 0.0)


def _observers_of(spec: RunSpec, sim) -> list:
    """The observers ``spec`` asks for (made, not attached)."""
    return [observables.registry()[key].from_option(value, sim)
            for key, value in spec.recording.items() if value]


# -- the local pool ------------------------------------------------------------------

def local_pool(workers: int) -> cf.ProcessPoolExecutor:
    """The process pool :meth:`Sweep.run` uses by default ("spawn": numba and fork mix badly)."""
    return cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_init_worker, initargs=(os.getpid(),))


def _init_worker(parent: int):
    # Ctrl-C reaches the whole process group; the parent alone decides what it means.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()


def _exit_with_parent(parent: int):
    # A parent killed by SIGKILL cannot stop its workers: without this they
    # would finish their run and then wait for work forever.
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)


def _cancel(futures):
    for future in futures:
        future.cancel()


def _stop_workers(pool: cf.ProcessPoolExecutor):
    # Runs in flight are lost anyway (the next run redoes them); without this
    # the pool's shutdown would wait for them.  The pool then fails the
    # pending futures itself (cancelling them first makes Python 3.11's pool
    # raise InvalidStateError).  Python 3.14 has a public method for this.
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list(pool._processes.values()):
        process.terminate()


# -- reading -------------------------------------------------------------------------

def read_sweep_config(path) -> dict:
    """Read and check a sweep config: a TOML file with one ``[sweep]`` table.

    .. code-block:: toml

        [sweep]
        W = 1024
        H0 = 400
        D = [4, 8, 16, 32]      # a list is swept; a single value is shared
        max_sweeps = ["none", 3]
        seeds = "0:100"         # or a list: [0, 1, 5] or ["0:100", 200]
        interface = true        # run options: engine, check, interface, tracers,
        output = "results"      # snapshot_every; steps (one value); output

    Returns
    -------
    dict
        The keys as written (see :meth:`Sweep.from_config`).

    Raises
    ------
    ConfigError
        One line naming the file, the key and the fix.
    """
    path = Path(path)
    doc = read_toml(path, "sweep config")
    outside = [k for k in doc if k != "sweep"]
    if outside:
        raise ConfigError(f"{path}: {outside[0]!r} is outside the [sweep] table; a sweep config "
                          f"holds its keys in [sweep] only")
    table = doc.get("sweep")
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: no [sweep] table; write [sweep] on its own line above the "
                          f"sweep's keys")
    for key, value in table.items():
        if key not in SWEEP_KEYS:
            raise ConfigError(f"{path}: unknown key {key!r} in [sweep]{_closest(key, SWEEP_KEYS)}; "
                              f"allowed keys: {', '.join(SWEEP_KEYS)}")
        if key == "seeds":
            try:
                parse_seeds(value)
            except SweepError as e:
                raise ConfigError(f"{path}: key 'seeds' in [sweep]: {e}") from None
            continue
        swept = key in AXES and isinstance(value, list)
        what, ok, example = KEYS[key]
        bad = [v for v in (value if swept else [value]) if not ok(v)]
        if bad or (swept and not value):
            got = bad[0] if bad else value
            raise ConfigError(f"{path}: key {key!r} in [sweep] must be {what}"
                              f"{' or a non-empty list of them' if key in AXES else ''}, got "
                              f"{got!r}; write e.g. {key} = {'[' * swept}{example}{']' * swept}")
    return table


def load_sweep(out_dir) -> list:
    """The finished runs of a sweep, as in-memory xarray Datasets in the index's order.

    Each dataset's ``attrs`` hold its parameters; ``index.csv`` (pandas) has
    one row per run.

    >>> runs = load_sweep("results")                          # doctest: +SKIP
    >>> {ds.attrs["D"]: ds.F.mean().item() for ds in runs}    # doctest: +SKIP
    """
    out = Path(out_dir)
    index = pd.read_csv(out / INDEX)
    return [read_results(out / name) for name in index.file[index.status == "done"]]
