"""The ``tetrisdrag analyze`` subcommand.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.
User errors raise :class:`tetrisdrag.cli.errors.UserError` (one line on stderr, exit 2).

Examples
--------
.. code-block:: console

    $ tetrisdrag analyze results/ -o analysis.json
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path

from .errors import UserError
from .options import finish


def add_parser(subparsers):
    """Add ``analyze`` to the ``tetrisdrag`` subcommands."""
    p = subparsers.add_parser(
        "analyze", help="analyze an ensemble: collapse, exponents, interface, fluctuations, ...",
        description="Analyze the results files under RESULTS_DIR (a sweep's directory, or a "
                    "directory of sweeps or results files): print a table of the measured "
                    "values and the verdicts on the paper's claims, and write every number as "
                    "JSON.")
    p.add_argument("results", metavar="RESULTS_DIR", help="directory of results (or one file)")
    p.add_argument("-o", "--output", metavar="JSON", default="analysis.json",
                   help="where to write the numbers (default analysis.json; written atomically)")
    p.add_argument("--n-boot", dest="n_boot", type=int, default=200, metavar="N",
                   help="bootstrap resamples for the intervals (default 200)")
    p.add_argument("--n-boot-exponents", dest="n_boot_exponents", type=int, default=50,
                   metavar="N", help="resamples for the collapse exponents (a, b), the slow "
                                     "part (default 50)")
    p.add_argument("--seed", type=int, default=0, help="seed of the bootstraps (default 0)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes reading the files and computing the studies side by side "
                        "(default: the cores this process may use; the numbers are the same "
                        "for any N)")
    return finish(p, cmd_analyze, "no table, no progress")


def _cores() -> int:
    """The cores this process may run on."""
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity else os.cpu_count() or 1


def _import_analysis():
    """Import the studies' modules (SciPy, numba's kernels), while the workers read."""
    import importlib
    importlib.import_module("tetrisdrag.analysis.report")


def cmd_analyze(args) -> int:
    from ..analysis.selection import load_results
    from ..io import ResultsFileError
    src = Path(args.results)
    if not src.exists():
        raise UserError(f"{src}: no such directory; give a sweep's output directory (e.g. the "
                        f"-o of tetrisdrag sweep)")
    if args.workers is not None and args.workers < 1:
        raise UserError(f"--workers {args.workers}: give 1 or more")
    if args.n_boot < 2 or args.n_boot_exponents < 2:
        raise UserError("--n-boot and --n-boot-exponents must be >= 2")
    workers = args.workers or _cores()
    out = Path(args.output)
    if out.suffix.lower() != ".json":
        raise UserError(f"-o {out}: the output must end in .json")
    if not out.parent.is_dir():
        raise UserError(f"-o {out}: the directory {out.parent} does not exist; create it first")
    try:
        datasets = load_results(src, workers, meanwhile=_import_analysis)
    except ResultsFileError as e:
        raise UserError(str(e)) from None
    if not datasets:
        raise UserError(f"{src}: no tetrisdrag results files (*.nc, *.h5) found")
    from ..analysis.report import analyze, format_table
    progress = logging.getLogger("tetrisdrag.analysis").info
    try:
        res = analyze(datasets, n_boot=args.n_boot, n_boot_exponents=args.n_boot_exponents,
                      seed=args.seed, progress=progress,
                      workers=workers)
    except ValueError as e:
        raise UserError(f"{src}: {e}") from None
    res.to_json(out)
    if not args.quiet:
        print(format_table(res))
    print(f"wrote {out}", file=sys.stderr if args.quiet else sys.stdout)
    return 0
