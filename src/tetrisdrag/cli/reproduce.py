"""The ``tetrisdrag reproduce`` subcommand.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.
User errors raise :class:`tetrisdrag.cli.errors.UserError` (one line on stderr, exit 2).

Examples
--------
.. code-block:: console

    $ tetrisdrag reproduce --quick -o report/
    $ tetrisdrag reproduce --preset scale -o /data/scale      # resumes where it stopped
    $ tetrisdrag reproduce --preset scale --status /data/scale
"""

from __future__ import annotations

from pathlib import Path

from .errors import UserError
from .options import finish


def add_parser(subparsers):
    """Add ``reproduce`` to the ``tetrisdrag`` subcommands."""
    from ..reproduce import PRESETS, target_files
    full, quick = target_files(PRESETS["full"]), target_files(PRESETS["quick"])
    p = subparsers.add_parser(
        "reproduce", help="sweep, analyze and draw: report.md with the paper's claims",
        description="Run the ensembles every study needs (into OUT/runs/; rerunning resumes "
                    "them), analyze them, draw every study's figures and write OUT/report.md "
                    "with the claims table, parameters, seeds, runtime and versions. Without "
                    f"--quick or --preset: the full ensemble, {full} runs. A run in flight is "
                    "checkpointed every few minutes, so a killed call loses little.")
    p.add_argument("--quick", action="store_true",
                   help=f"the quick ensemble ({quick} runs, every claim)")
    p.add_argument("--preset", choices=sorted(PRESETS),
                   help="the ensemble to run: quick, full (the default), scale (the "
                        "asymptotic study: CPU hours; run it in the background) or tiny "
                        "(seconds, for tests)")
    p.add_argument("--status", metavar="OUT",
                   help="print what of the preset's runs in OUT is done, in flight and "
                        "pending, and the CPU time left; run nothing")
    p.add_argument("-o", "--output", metavar="OUT", default="report",
                   help="the report's directory (default report/)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes (default: the number of cores)")
    p.add_argument("--shard", metavar="I/N",
                   help="run only shard I of N of every sweep (0 <= I < N), or 'slurm' for "
                        "the task of a SLURM job array; the shards fill OUT together, and a "
                        "call without --shard analyses once they are done")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the sweeps on a running dask.distributed scheduler, e.g. "
                        "tcp://head:8786 (its workers see OUT at the same path)")
    return finish(p, cmd_reproduce, "no progress", dask_workers=None)


def cmd_reproduce(args) -> int:
    from ..reproduce import ReproduceError, reproduce
    if args.quick and args.preset and args.preset != "quick":
        raise UserError(f"--quick and --preset {args.preset} contradict each other; give one")
    preset = args.preset or ("quick" if args.quick else "full")
    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers must be >= 1, got {args.workers}")
    if args.status is not None:
        return _print_status(preset, Path(args.status))
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: exists and is not a directory; give a directory")
    from ..sweep import Shard, SweepError
    from .sweep import dask_client
    try:
        shard = None if args.shard is None else Shard.parse(args.shard)
    except SweepError as e:
        raise UserError(str(e)) from None
    try:
        with dask_client(args) as client:
            path = reproduce(out, preset=preset, workers=args.workers, progress=not args.quiet,
                             shard=shard, client=client)
    except ReproduceError as e:
        raise UserError(str(e)) from None
    print(f"wrote {path}")
    return 0


def _print_status(preset: str, out: Path) -> int:
    from ..reproduce import PRESETS
    from ..status import preset_status, render_status
    if not (out / "runs").is_dir():
        raise UserError(f"--status {out}: no runs/ directory there; give the -o directory of a "
                        f"reproduce call")
    print(render_status(preset_status(PRESETS[preset], out / "runs")))
    return 0
