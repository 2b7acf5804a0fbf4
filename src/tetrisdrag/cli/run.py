"""``tetrisdrag run``: one withdrawal to a results file, a picture and a summary."""

from __future__ import annotations

import sys
from pathlib import Path

from ..runner import Hook
from .errors import EXIT_OVERFLOW, UserError
from .options import PARAM_KEYS, RECORDING_KEYS, RUN_DEFAULTS, add_extras, add_single_run, \
    check_checkpoint_args, checkpoint_hooks, given, params_from

#: The keys of a run config file and of the flags that override it.
RUN_KEYS = PARAM_KEYS + ("engine", "check", "output", "png") + RECORDING_KEYS + ("quiet",)


def add_parser(subparsers):
    p = subparsers.add_parser("run", help="one withdrawal: summary, results file and picture",
                              description="Simulate one withdrawal; print a summary, write a "
                                          "results file (.nc/.h5) and a picture.")
    add_single_run(p)
    p.add_argument("--config", metavar="TOML", help="run parameters from a TOML file; "
                   "command-line values override it")
    p.add_argument("-o", "--output", metavar="PATH",
                   help="results file (.nc or .h5) or a directory for it (default: the "
                        "current directory, named after the parameters)")
    p.add_argument("--png", metavar="FILE", help="picture of the final bed (default: beside "
                   "the results file)")
    p.add_argument("--no-png", dest="no_png", action="store_true", help="draw no picture")
    add_extras(p)
    p.add_argument("-q", "--quiet", action="store_true", default=None,
                   help="no progress bar, no summary")
    p.set_defaults(func=cmd_run)
    return p


def _output_paths(opts, params, no_png):
    stem = f"run_W{params.W}_H0-{params.H0}_D{params.D}{params.v2_tag}_seed{params.seed}"
    out = Path(opts.get("output") or ".")
    if out.suffix not in (".nc", ".h5"):
        if out.exists() and not out.is_dir():
            raise UserError(f"-o {out}: give a results file ending in .nc or .h5, or a directory")
        out = out / f"{stem}.nc"
    if not out.parent.is_dir():
        raise UserError(f"-o {out}: the directory {out.parent} does not exist; create it first")
    png = None if no_png else Path(opts.get("png") or out.with_suffix(".png"))
    if png is not None and png.suffix.lower() not in (".png", ".pdf"):
        raise UserError(f"--png {png}: the picture must end in .png or .pdf")
    return out, png


class _Progress(Hook):
    """The withdrawal's progress bar on stderr."""

    reads_state = False

    def __init__(self, quiet: bool):
        self.quiet, self.bar = quiet, None

    def start(self, sim):
        from ..progress import progress_bar
        self.bar = progress_bar(sim.expected_steps(), "withdrawal", quiet=self.quiet)
        self.bar.update(sim.k)

    def update(self, sim, record):
        self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


class _Picture(Hook):
    """Keeps the bed mid-withdrawal, where the lifted wedge is clearest."""

    def start(self, sim):
        self.k, self.state = max(sim.expected_steps() // 2 - 1, 0), None

    def update(self, sim, record):
        if record.k == self.k:
            self.state = sim.state

    def save(self, sim, path):
        from ..plot import save_snapshot
        state, k = (self.state, self.k) if self.state is not None else (sim.state, sim.k - 1)
        p = sim.params
        save_snapshot(state, path, title=f"W={p.W} H0={p.H0} D={p.D}{p.v2_text} seed={p.seed}: "
                                         f"after step {k}")


def _what_to_run(args, opts):
    """A Simulation resumed from ``--resume``, or the RunSpec of the options."""
    from ..runner import RunSpec
    from ..simulation import Simulation
    if args.resume:
        return Simulation.from_checkpoint(args.resume, check=args.check)
    params = params_from(opts, RUN_DEFAULTS)
    try:
        return RunSpec(params, engine=opts.get("engine") or "fast",
                       check=bool(opts.get("check")), **{k: opts.get(k) for k in RECORDING_KEYS})
    except ValueError as e:
        raise UserError(str(e)) from None


def cmd_run(args) -> int:
    from ..config import load_config, merge
    from ..runner import run_to_file
    config = load_config(args.config) if args.config else {}
    check_checkpoint_args(args, config)
    opts = merge(config, given(args, RUN_KEYS))
    quiet = bool(opts.get("quiet"))
    run = _what_to_run(args, opts)
    out, png = _output_paths(opts, run.params, args.no_png)
    progress, picture = _Progress(quiet), _Picture()
    hooks = [progress, *checkpoint_hooks(args)] + ([picture] if png is not None else [])
    try:
        outcome = run_to_file(run, out, hooks)
    finally:
        progress.close()
    sim = outcome.simulation
    if png is not None:
        picture.save(sim, png)
    if not quiet:
        from ..summary import summary
        print(summary(sim, outcome.wall_s))
    print(f"wrote {out}" + (f" and {png}" if png else ""), file=sys.stderr if quiet else sys.stdout)
    if outcome.error is not None:
        print(f"tetrisdrag: LatticeOverflow: {outcome.error} (the steps before it are in {out})",
              file=sys.stderr)
        return EXIT_OVERFLOW
    return 0
