"""The :class:`Sweep`: its runs, and running the unfinished ones on a pool or cluster."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import itertools
import os
import time
import logging
import warnings
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .. import observables
from ..config import _closest
from ..engines import ENGINE_NAMES
from ..model import InvalidParameters, Params, WrapWarning
from ..progress import progress_bar
from ..runner import RunSpec
from . import directory as d
from .config import AXES, OPTIONS, RECORDING, read_sweep_config, recording, sweep_toml
from .errors import ClusterLost, SweepError, SweepInterrupted
from .naming import param_value, parse_seeds, run_file_name
from .pool import cancel, local_pool, stop_workers
from .shard import Shard
from .worker import run_one

#: Seconds between rewrites of index.csv while runs finish (it is rewritten whole).
INDEX_EVERY_S = 1.0

log = logging.getLogger(__name__)


@dataclass
class SweepResult:
    """What :meth:`Sweep.run` did.

    Attributes
    ----------
    index : pandas.DataFrame
        The rows of ``index.csv``; ``status`` is "done", "pending" or "failed".
        A shard's result holds every run's row, its own as it left them.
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
                 **recording_options):
        grid = {name: [values] if isinstance(values, (str, int, float)) else list(values)
                for name, values in grid.items()}
        _check_names(base, grid)
        if engine not in ENGINE_NAMES:
            raise SweepError(f"engine must be one of {', '.join(ENGINE_NAMES)}, got {engine!r}")
        self.base = {k: param_value(k, v) for k, v in base.items()}
        self.grid = {k: list(dict.fromkeys(param_value(k, v) for v in vs))
                     for k, vs in grid.items()}
        self.seeds = parse_seeds(seeds)
        self.out_dir = Path(out_dir)
        try:
            rec = observables.recording(recording_options)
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

    def pending(self, shard: Shard | None = None) -> list[tuple[RunSpec, Path]]:
        """The runs (of ``shard``) without a valid results file.

        Invalid files are left where they are; :meth:`run` moves them aside.
        """
        _, todo = self._scan(self._mine(shard), move=False)
        return [self._specs[i] for i in todo]

    def _mine(self, shard):
        return range(len(self._specs)) if shard is None else shard.runs(len(self._specs))

    # -- running -----------------------------------------------------------------

    def run(self, workers: int | None = None, client=None, executor=None,
            progress: bool = True, shard: Shard | None = None) -> SweepResult:
        """Run the runs that are not finished; rewrite ``index.csv`` as they finish.

        A results file that fails the check (it does not open, is not the run
        its name says, or its data do not match its checksum) is renamed to
        ``<name>.rejected`` with a warning, and its run is redone.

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
        shard : Shard, optional
            Run only this shard's runs; the other shards may run at the same
            time, in other processes or on other nodes, into the same directory.

        Returns
        -------
        SweepResult

        Raises
        ------
        SweepInterrupted
            On Ctrl-C: pending runs are cancelled and the local pool's workers
            stopped (their runs are lost and redone on the next run).
        ClusterLost
            If the executor cancelled the runs (a Dask scheduler went away).
        SweepError
            If ``out_dir`` holds runs recorded with other interface, tracers
            or snapshot_every options.
        """
        if sum(x is not None for x in (workers, client, executor)) > 1:
            raise ValueError("give at most one of workers, client and executor")
        if workers is not None and workers < 1:
            raise SweepError(f"workers must be >= 1, got {workers}")
        mine = self._mine(shard)
        self._prepare_dir(mine)
        rows, todo = self._scan(mine, move=True)
        log.info("%s: %d runs, %d finished before, %d to run", self.out_dir, len(mine),
                 len(mine) - len(todo), len(todo))
        with d.locked(self.out_dir):
            self._write_index(rows, shard)
            d.write_text(self.out_dir, d.SWEEP_TOML,
                         sweep_toml({**self.base, **self.grid}, self.seeds, self.options))
        if todo:
            self._run_todo(rows, todo, shard, workers, client, executor, progress)
        return SweepResult(pd.DataFrame(rows, columns=d.INDEX_COLUMNS),
                           [path for _, path in self._specs],
                           sum(rows[i]["status"] == "done" for i in todo))

    def _run_todo(self, rows, todo, shard, workers, client, executor, progress):
        bar = progress_bar(len(todo), "sweep", quiet=not progress, unit="run")
        try:
            if client is not None:
                ex = client.get_executor(pure=False)
                self._execute(ex, rows, todo, shard, bar,
                              stop=lambda fs: ex.shutdown(wait=False))
            elif executor is not None:
                self._execute(executor, rows, todo, shard, bar, stop=cancel)
            else:
                with local_pool(min(workers or os.cpu_count(), len(todo))) as pool:
                    self._execute(pool, rows, todo, shard, bar,
                                  stop=lambda fs: stop_workers(pool))
        except (KeyboardInterrupt, cf.CancelledError) as e:
            self._count_written(rows, todo)
            self._locked_index(rows, shard)
            done = sum(rows[i]["status"] == "done" for i in self._mine(shard))
            lost = ClusterLost if isinstance(e, cf.CancelledError) else SweepInterrupted
            raise lost(done, len(self._mine(shard)) - done) from None
        finally:
            bar.close()
        self._locked_index(rows, shard)
        # Every run of ours is over: what a killed worker left of one is stale.
        d.remove_temporaries(self.out_dir, [self._specs[i][1].name for i in todo])

    def _count_written(self, rows, todo):
        # A run may have written its file before its result arrived.
        for i in todo:
            spec, path = self._specs[i]
            found = d.read_finished(path, spec.params) if path.exists() else None
            if isinstance(found, dict):
                rows[i].update(found, status="done")

    def _prepare_dir(self, mine):
        out = self.out_dir
        out.mkdir(parents=True, exist_ok=True)
        toml = out / d.SWEEP_TOML
        if toml.is_file():
            old, new = recording(read_sweep_config(toml)), recording(self.options)
            diff = [f"{k}={old[k]}, not {new[k]}" for k in RECORDING if old[k] != new[k]]
            if diff:
                raise SweepError(f"{out}: its runs were recorded with {diff[0]}; rerun with the "
                                 f"same options (or --resume) or use another directory")
        # Left by a killed run: never counted as finished, but clutter.  Only
        # this process's runs: another shard's may be in flight.
        d.remove_temporaries(out, [self._specs[i][1].name for i in mine])

    def _scan(self, mine, move: bool):
        """The index's rows, with the finished runs of ``mine`` filled in, and those to do."""
        rows = [d.blank_row(spec.params, path.name) for spec, path in self._specs]
        todo = []
        for i in mine:
            spec, path = self._specs[i]
            found = d.read_finished(path, spec.params) if path.exists() else None
            if isinstance(found, str):
                if move:
                    warnings.warn(f"{path}: {found}; moved it to {d.move_aside(path).name} and "
                                  f"running it again")
                else:
                    warnings.warn(f"{path}: {found}; it will be run again")
            if isinstance(found, dict):
                rows[i].update(found, status="done")
            else:
                todo.append(i)
        return rows, todo

    def _execute(self, executor, rows, todo, shard, bar, stop):
        """Fill in the rows of ``todo`` as their runs finish; on Ctrl-C, ``stop(futures)``."""
        futures = {}
        last = time.monotonic()
        try:
            for i in todo:
                spec, path = self._specs[i]
                futures[executor.submit(run_one, spec, str(path.resolve()))] = i
            for future in cf.as_completed(futures):
                row = rows[futures[future]]
                try:
                    row.update(future.result(), status="done")
                except cf.CancelledError:
                    raise
                except Exception as e:
                    row.update(error=f"{type(e).__name__}: {e}", status="failed")
                bar.update(1)
                if time.monotonic() - last > INDEX_EVERY_S:
                    self._locked_index(rows, shard)
                    last = time.monotonic()
        except KeyboardInterrupt:
            stop(futures)
            raise

    def _locked_index(self, rows, shard):
        with d.locked(self.out_dir):
            self._write_index(rows, shard)

    def _write_index(self, rows, shard):
        d.write_index(self.out_dir, rows, None if shard is None else self._mine(shard))


def _check_names(base, grid):
    params = {f.name for f in dataclasses.fields(Params)} - {"seed"}
    for name in base:
        if name == "seed":
            raise SweepError('seed is not shared by the runs: give seeds=, e.g. "0:100"')
        if name not in params:
            raise SweepError(f"unknown parameter {name!r}{_closest(name, params)}")
    for name, values in grid.items():
        if name not in AXES:
            hint = " (it takes one value)" if name in params else _closest(name, AXES)
            raise SweepError(f"cannot sweep {name!r}{hint}; sweepable: {', '.join(AXES)}")
        if name in base:
            raise SweepError(f"{name!r} is in both base and grid; keep one")
        if not values:
            raise SweepError(f"grid[{name!r}] is empty; give it one value or more")
