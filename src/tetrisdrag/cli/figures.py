"""The ``tetrisdrag figures`` subcommand: every figure a directory of results supports.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.
Figures whose data are missing (extras not recorded, too few runs) are
skipped with a note on stderr; exit status 0 if at least one was written.

Examples
--------
.. code-block:: console

    $ tetrisdrag sweep --W 512 --H0 200 --D 4 8 16 --seeds 0:24 --interface --tracers 16x8 -o res/
    $ tetrisdrag figures res/                      # res/figures/*.png and *.pdf
    $ tetrisdrag figures res/ -o paper/ --format pdf
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

from .errors import UserError
from .options import finish

FORMATS = ("png", "pdf", "svg")


def add_parser(subparsers):
    """Add ``figures`` to the ``tetrisdrag`` subcommands (``subparsers`` of build_parser)."""
    p = subparsers.add_parser(
        "figures", help="the paper's figures from a directory of results files",
        description="Load every results file (*.nc, *.h5) under RESULTS_DIR (a sweep's "
                    "directory, or a directory of sweeps such as reproduce's OUT/runs) and "
                    "write each figure of every study the results support (Figs. 2-6 of the "
                    "paper, the local exponent, the interface, the history windows, the "
                    "studies' figures; the same set reproduce draws) as PNG and PDF. Figures "
                    "whose runs or extras are missing are skipped with a note.")
    p.add_argument("results_dir", metavar="RESULTS_DIR",
                   help="directory of results files, e.g. the -o of tetrisdrag sweep")
    p.add_argument("-o", "--output", dest="out_dir", metavar="OUT_DIR",
                   help="where the figures go (created; default RESULTS_DIR/figures)")
    p.add_argument("--format", dest="formats", nargs="+", choices=FORMATS,
                   default=["png", "pdf"], metavar="FMT",
                   help=f"file formats, any of {', '.join(FORMATS)} (default: png pdf)")
    p.add_argument("--dpi", type=int, default=200, help="resolution of PNGs (default 200)")
    p.add_argument("--analysis", metavar="JSON",
                   help="the analysis of these results (the -o of tetrisdrag analyze) for the "
                        "claims' figures to draw; default: analyze them here")
    p.add_argument("--n-boot", dest="n_boot", type=int, default=200,
                   help="bootstrap resamples of the analysis run here (default 200)")
    p.add_argument("--no-snapshot", dest="snapshot", action="store_false",
                   help="skip Fig. 2 (it reruns the smallest size)")
    return finish(p, cmd_figures, "print only the notes on skipped figures and ignored files")


class _Notes(logging.Handler):
    """Print the figure module's notes as ``tetrisdrag figures: ...`` lines on stderr."""

    def emit(self, record):
        print(f"tetrisdrag figures: {record.getMessage()}", file=sys.stderr)


def cmd_figures(args) -> int:
    """Run ``tetrisdrag figures``; returns the exit status."""
    src = Path(args.results_dir)
    if not src.exists():
        raise UserError(f"{src}: no such directory; give the directory of results files "
                        f"(the -o of tetrisdrag run or sweep)")
    if not src.is_dir():
        raise UserError(f"{src}: not a directory; give the directory that holds the results "
                        f"files, not a file")
    if args.dpi < 1:
        raise UserError(f"--dpi must be >= 1, got {args.dpi}")
    if args.n_boot < 1:
        raise UserError(f"--n-boot must be >= 1, got {args.n_boot}")
    analysis = _read_analysis(args.analysis) if args.analysis else None
    out = Path(args.out_dir) if args.out_dir else src / "figures"
    if out.exists() and not out.is_dir():
        raise UserError(f"-o {out}: exists and is not a directory; give a directory")

    from ..plot import figures  # matplotlib and the analysis: only for this subcommand
    if not any(p.suffix in figures.RESULTS_SUFFIXES for p in src.rglob("*")):
        raise UserError(f"{src}: no results files (*.nc, *.h5) in it; run tetrisdrag run or "
                        f"sweep with -o {src} first")
    log = logging.getLogger(figures.__name__)
    handler = _Notes(level=logging.WARNING if args.quiet else logging.INFO)
    old_level, old_propagate = log.level, log.propagate
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    log.propagate = False
    try:
        paths = figures.make_figures(src, out, formats=tuple(dict.fromkeys(args.formats)),
                                     dpi=args.dpi, snapshot=args.snapshot, n_boot=args.n_boot,
                                     analysis=analysis)
    except figures.NoResultsError as e:
        raise UserError(f"{e}; every file there was skipped (see the notes above)") from None
    finally:
        log.removeHandler(handler)
        log.setLevel(old_level)
        log.propagate = old_propagate
    if not paths:
        raise UserError(f"{src}: the results support no figure (see the notes above)")
    if not args.quiet:
        print(f"wrote {len(paths)} files to {out}")
    return 0


def _read_analysis(path) -> dict:
    """The analysis JSON at ``path`` as a dict; a UserError if it is not one."""
    try:
        d = json.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        raise UserError(f"--analysis {path}: cannot read it ({e}); give the JSON file that "
                        f"tetrisdrag analyze wrote") from None
    if not isinstance(d, dict) or "force" not in d:
        raise UserError(f"--analysis {path}: not the output of tetrisdrag analyze; give the "
                        f"JSON file it wrote (-o)")
    return d
