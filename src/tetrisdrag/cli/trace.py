"""``tetrisdrag trace``: MODEL.md section 10's JSON-lines trace on stdout."""

from __future__ import annotations

import sys

from .. import trace as lines
from ..runner import Hook, drive
from .errors import EXIT_OVERFLOW
from .options import add_single_run, check_checkpoint_args, checkpoint_hooks, start_run


def add_parser(subparsers):
    p = subparsers.add_parser("trace", help="print MODEL.md section 10's JSON-lines trace",
                              description="Print the run as JSON lines (MODEL.md section 10). "
                                          "Exit 2: invalid parameters; 3: LatticeOverflow.")
    add_single_run(p)
    p.set_defaults(func=cmd_trace)
    return p


class _PrintSteps(Hook):
    reads_state = False

    def update(self, sim, r):
        xc = None if sim.params.is_v1 else r.xc  # MODEL.md section 10: v2 runs carry xc
        print(lines.step_line(r.k, r.yc, r.z, r.F, r.moves, r.sweeps, xc), flush=True)


def cmd_trace(args) -> int:
    check_checkpoint_args(args)
    # A trace reads no dimer ids, unless a checkpoint or the checks need them.
    ids = bool(args.checkpoint or args.check)
    sim = start_run(args, {}, ids=ids)
    if not args.resume:
        s = sim.settle()
        print(lines.settled_line(s.h_s, s.n_dimers, s.settle_moves, s.settle_sweeps,
                                 sim.config_sha256()), flush=True)
    error = drive(sim, [_PrintSteps(), *checkpoint_hooks(args)])
    if error is not None:
        print(lines.error_line(error.k, str(error)), flush=True)
        print(f"tetrisdrag: LatticeOverflow: {error}", file=sys.stderr)
        return EXIT_OVERFLOW
    print(lines.final_line(sim.config_sha256(), sim.k), flush=True)
    return 0
