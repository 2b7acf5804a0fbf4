"""The ``tetrisdrag sweep`` subcommand: an ensemble over parameters and seeds.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.
Exit status: 0; 1 if a run raised (a bug: see index.csv); 2 for a user
error; 3 if a run hit a LatticeOverflow; 130 when interrupted (Ctrl-C or
SIGTERM), after which the same command resumes.

Examples
--------
.. code-block:: console

    $ tetrisdrag sweep --W 1024 --H0 400 --D 4 8 16 32 --seeds 0:100 -o results/
    $ tetrisdrag sweep -o results/ --resume            # the same sweep, from results/sweep.toml
    $ tetrisdrag sweep --config sweep.toml --seeds 100:200 --scheduler tcp://head:8786
    $ tetrisdrag sweep --config sweep.toml --shard slurm   # a task of sbatch --array=0-3
"""

from __future__ import annotations

import contextlib
import logging
import re
import signal
import sys
from pathlib import Path

from .errors import EXIT_BUG, EXIT_INTERRUPTED, EXIT_OVERFLOW, UserError
from .options import (RECORDING_KEYS, RUN_DEFAULTS, SWEPT_KEYS, add_engine, add_extras,
                      add_params, finish)

#: Options whose command-line value, when given, overrides the config's.
FLAG_KEYS = SWEPT_KEYS + ("seeds", "steps", "engine", "check") + RECORDING_KEYS + ("output",)


def add_parser(subparsers):
    """Add ``sweep`` to the ``tetrisdrag`` subcommands (``subparsers`` of build_parser)."""
    p = subparsers.add_parser(
        "sweep", help="an ensemble: every combination of values and seeds, in parallel",
        description="Run every combination of the given parameter values with every seed, in "
                    "parallel: one results file per run, plus index.csv and sweep.toml in the "
                    "output directory.  Rerunning the same command skips finished runs.")
    g = p.add_argument_group("model parameters (one or more values each; MODEL.md section 3)")
    add_params(g, SWEPT_KEYS, many=True)
    g.add_argument("--seeds", nargs="+", metavar="SEEDS",
                   help="A:B (seeds A..B-1), integers, or both, e.g. 0:100 or 0 1 5 (default 0)")
    r = p.add_argument_group("run options")
    add_params(r, ("steps",))
    add_engine(r)
    add_extras(r)
    p.add_argument("--config", metavar="TOML", help="the sweep from a [sweep] table; command-line "
                   "values override it")
    p.add_argument("--resume", action="store_true",
                   help="the sweep recorded in OUT/sweep.toml (command-line values override it)")
    p.add_argument("-o", "--output", metavar="OUT", help="the sweep's directory (created)")
    w = p.add_mutually_exclusive_group()
    w.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: the number of cores)")
    w.add_argument("--dask-workers", dest="dask_workers", type=int, metavar="N",
                   help="start a local dask.distributed cluster of N single-threaded workers")
    w.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on an existing dask.distributed cluster, e.g. tcp://head:8786; its "
                        "workers must see OUT at the same path")
    p.add_argument("--shard", metavar="I/N",
                   help="run only shard I of N (0 <= I < N) of the runs; the N shards may run "
                        "at once into one OUT.  'slurm': the task of a SLURM job array "
                        "(SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT)")
    return finish(p, cmd_sweep, "no progress bar, no summary")


def _options(args) -> dict:
    from ..sweep import SWEEP_TOML, read_sweep_config
    if args.config and args.resume:
        raise UserError("give --config or --resume, not both")
    config = {}
    if args.resume:
        if not args.output:
            raise UserError("--resume needs -o OUT, the directory of the sweep to continue")
        recorded = Path(args.output) / SWEEP_TOML
        if not recorded.is_file():
            raise UserError(f"--resume: {recorded} does not exist; start the sweep with its "
                            f"parameters (or --config) first")
        config = read_sweep_config(recorded)
    elif args.config:
        config = read_sweep_config(args.config)
    opts = {**config, **{k: getattr(args, k) for k in FLAG_KEYS if getattr(args, k) is not None}}
    for key in ("W", "H0", "D"):
        opts.setdefault(key, RUN_DEFAULTS[key])
    opts.setdefault("seeds", [RUN_DEFAULTS["seed"]])
    if not opts.get("output"):
        raise UserError("give the sweep's directory: -o OUT (or output = \"...\" in the config)")
    out = Path(opts["output"])
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: not a directory; give a directory for the sweep's files")
    return opts


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


@contextlib.contextmanager
def dask_client(args):
    """A dask Client if asked for one (closing what it started), else None."""
    if not (args.scheduler or args.dask_workers):
        yield None
        return
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise UserError("--scheduler and --dask-workers need dask.distributed: "
                        "pip install 'tetrisdrag[dask]'") from None
    with contextlib.ExitStack() as stack:
        stack.enter_context(_distributed_quiet())
        if args.scheduler:
            _check_address(args.scheduler)
            try:
                client = stack.enter_context(Client(args.scheduler))
            except ValueError as e:
                raise UserError(f"--scheduler {args.scheduler}: not an address ({e}); give "
                                f"one like tcp://HOST:8786") from None
            except (OSError, TimeoutError) as e:
                raise UserError(f"--scheduler {args.scheduler}: cannot connect ({e}); is the "
                                f"scheduler running there?") from None
        else:
            if args.dask_workers < 1:
                raise UserError(f"--dask-workers must be >= 1, got {args.dask_workers}")
            cluster = stack.enter_context(LocalCluster(
                n_workers=args.dask_workers, threads_per_worker=1, processes=True,
                host="127.0.0.1", dashboard_address=None))
            client = stack.enter_context(Client(cluster))
        yield client


#: A dask.distributed address: an optional protocol, then a host (a name, an IPv4
#: address or a bracketed IPv6 one) and an optional port, in ASCII.
_ADDRESS = re.compile(r"((tcp|tls|ws|wss|ucx)://)?"
                      r"([A-Za-z0-9._-]+|\[[0-9A-Fa-f:.]+\])(:[0-9]{1,5})?")


def _check_address(address):
    """Refuse what cannot be a scheduler's address before dask tries to connect to it."""
    if not _ADDRESS.fullmatch(address):
        raise UserError(f"--scheduler {address}: not an address; give one like "
                        f"tcp://HOST:8786")


@contextlib.contextmanager
def _distributed_quiet():
    """Keep dask.distributed's and tornado's logs (their tracebacks when a scheduler goes
    away) off stderr: the sweep reports a lost cluster itself, in one line."""
    names = ["distributed", "tornado"] + [n for n in logging.root.manager.loggerDict
                                          if n.startswith(("distributed.", "tornado."))]
    levels = {name: logging.getLogger(name).level for name in names}
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for name, level in levels.items():
            logging.getLogger(name).setLevel(level)


def cmd_sweep(args) -> int:
    """Run the sweep ``args`` describes (see :func:`add_parser`)."""
    from ..sweep import INDEX, Shard, Sweep, SweepInterrupted
    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers must be >= 1, got {args.workers}")
    shard = None if args.shard is None else Shard.parse(args.shard)
    opts = _options(args)
    sweep = Sweep.from_config(opts)
    # SIGTERM (a batch system's kill) cancels the sweep cleanly, like Ctrl-C.
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        with dask_client(args) as client:
            result = sweep.run(workers=args.workers, client=client, progress=not args.quiet,
                               shard=shard)
    except SweepInterrupted as e:
        print(f"tetrisdrag sweep: {e}", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGTERM, previous)
    out = sweep.out_dir
    index = result.index if shard is None else result.index.iloc[shard.runs(len(result.index))]
    failed = index[index.status == "failed"]
    overflowed = index[(index.status == "done") & index.error.notna()]
    done = int((index.status == "done").sum())
    of = "" if shard is None else f" of shard {shard}"
    print(f"{done}/{len(index)} runs{of} in {out} ({result.ran} run now); index: {out / INDEX}",
          file=sys.stderr if args.quiet else sys.stdout)
    if len(failed):
        first = failed.iloc[0]
        print(f"tetrisdrag sweep: {len(failed)} runs failed, e.g. {first.file}: {first.error} "
              f"(a bug: please report it; rerun the same command to retry)", file=sys.stderr)
        return EXIT_BUG
    if len(overflowed):
        print(f"tetrisdrag sweep: {len(overflowed)} runs hit a LatticeOverflow (their steps before "
              f"it are in their files; see the error column of {out / INDEX}); rerun those with "
              f"a larger --H", file=sys.stderr)
        return EXIT_OVERFLOW
    return 0
