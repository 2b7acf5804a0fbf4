"""Ensembles: every combination of parameter values and seeds, one results file each.

A sweep writes into one directory: a results file per run (the format of
:mod:`tetrisdrag.io`, named after the run's parameters), ``index.csv`` (one
row per run: file, every parameter, n_steps, finished, error, wall_time_s,
status) and ``sweep.toml`` (the sweep's definition, which ``--config`` and
``--resume`` read back).

A run is finished iff its results file exists and passes the check: files
appear atomically, so an existing file is complete unless something else
damaged it.  Running the same sweep again checks each existing file (it
opens, its parameters are the run's, its data match its stored checksum),
moves the ones that fail aside (``<name>.rejected``) and redoes them, and
runs the rest.  A run in flight is checkpointed every few minutes
(``checkpoints/``) and continued from there, so an interrupted sweep loses
at most a few minutes of each run in flight.
One sweep at a time per directory, possibly in several shards at once
(:class:`Shard`: the tasks of a job array); a sweep with other values or
seeds may reuse it (index.csv and sweep.toml then describe the latest),
but not with other recording options (interface, tracers, snapshots).

Each run's seed goes straight to :class:`~tetrisdrag.model.Params`, so a run
of a sweep is redone alone by ``tetrisdrag run --seed S`` with its other
parameters.

The modules: :mod:`~tetrisdrag.sweep.naming` (seeds, file names),
:mod:`~tetrisdrag.sweep.config` (``sweep.toml``),
:mod:`~tetrisdrag.sweep.ensemble` (the :class:`Sweep` and running it),
:mod:`~tetrisdrag.sweep.pool` (the local pool),
:mod:`~tetrisdrag.sweep.directory` (checking files, the index, its lock),
:mod:`~tetrisdrag.sweep.worker` (one run, checkpointed),
:mod:`~tetrisdrag.sweep.shard` and :mod:`~tetrisdrag.sweep.load`.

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

from .config import AXES, OPTIONS, RECORDING, SWEEP_KEYS, read_sweep_config
from .directory import INDEX, INDEX_COLUMNS, REJECTED, SWEEP_TOML
from .ensemble import INDEX_EVERY_S, Sweep, SweepResult
from .errors import ClusterLost, SweepError, SweepInterrupted
from .load import load_sweep
from .naming import parse_seeds, run_file_name, seed_ranges
from .pool import local_pool
from .shard import Shard
from .worker import CHECKPOINT_EVERY_S, CHECKPOINTS, checkpoint_path

__all__ = ["AXES", "CHECKPOINTS", "CHECKPOINT_EVERY_S", "ClusterLost", "INDEX", "INDEX_COLUMNS", "INDEX_EVERY_S", "OPTIONS", "RECORDING",
           "REJECTED", "SWEEP_KEYS", "SWEEP_TOML", "Shard", "Sweep", "SweepError",
           "SweepInterrupted", "SweepResult", "load_sweep", "local_pool", "parse_seeds",
           "checkpoint_path", "read_sweep_config", "run_file_name", "seed_ranges"]
