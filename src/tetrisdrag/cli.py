"""The ``tetrisdrag`` command: run, trace, snapshot, bench.

User errors (bad parameters, config, files) print one line on stderr and
exit with status 2; a LatticeOverflow exits with status 3 (MODEL.md section
10).  Heavy libraries are imported by the subcommands that need them, so
that ``tetrisdrag trace`` starts fast.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

from .engines import ENGINE_NAMES
from .invariants import InvariantViolation
from .model import SHAPES, LatticeOverflow, Params, TetrisError

#: The default withdrawal of ``tetrisdrag run``: seconds on a laptop.
RUN_DEFAULTS = dict(W=512, H0=200, D=8, seed=0)
EXIT_BUG, EXIT_USER_ERROR, EXIT_OVERFLOW = 1, 2, 3
PARAM_KEYS = ("W", "H", "H0", "D", "seed", "p_right", "max_sweeps", "steps", "shape", "drive")


class UserError(TetrisError):
    """A mistake on the command line; the message says what to do."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(EXIT_USER_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _int_or_none(text: str):
    if text.lower() == "none":
        return "none"
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer or 'none', got {text!r}") from None


def _tracer_grid(text: str):
    try:
        parts = [int(p) for p in text.lower().split("x")]
    except ValueError:
        parts = []
    if len(parts) not in (1, 2) or min(parts) < 1:
        raise argparse.ArgumentTypeError(f"expected N or NXxNY (e.g. 8x6), got {text!r}")
    return (parts[0], parts[-1])


def _add_params(p, *, engine=True):
    g = p.add_argument_group("model parameters (MODEL.md section 3)")
    g.add_argument("--W", type=int, help="lattice width, even (run default %d)" % RUN_DEFAULTS["W"])
    g.add_argument("--H", type=int, help="lattice height (default: H0 + 4D + 16 + H0//4)")
    g.add_argument("--H0", type=int, help="fill rows (run default %d)" % RUN_DEFAULTS["H0"])
    g.add_argument("--D", type=int, help="object size (run default %d)" % RUN_DEFAULTS["D"])
    g.add_argument("--seed", type=int, help="seed of the generator (default 0)")
    g.add_argument("--p-right", dest="p_right", type=float, help="P(dimer leans right), default 0.5")
    g.add_argument("--max-sweeps", dest="max_sweeps", type=_int_or_none,
                   help="sweep cap per step's relaxation (finite drive speed); default none")
    g.add_argument("--steps", type=_int_or_none, help="stop after this many steps (default none)")
    g.add_argument("--shape", help=f"the object: {', '.join(SHAPES)} (default {SHAPES[0]})")
    g.add_argument("--drive", metavar="A:B", help="direction of motion a:b, b >= 1 "
                   "(default 0:1, straight up; a negative a as --drive=-1:2)")
    if engine:
        p.add_argument("--engine", choices=ENGINE_NAMES, help="default fast")
    p.add_argument("--check", action="store_true", default=None,
                   help="verify MODEL.md section 9's invariants after every step (slow)")
    p.add_argument("--checkpoint", metavar="FILE", help="write a checkpoint FILE after step K")
    p.add_argument("--checkpoint-at", dest="checkpoint_at", metavar="K", type=int,
                   help="the step (k, from 0) after which --checkpoint is written")
    p.add_argument("--resume", metavar="FILE",
                   help="continue the run saved in a checkpoint (its parameters are used)")


def add_extras(p):
    """The flags of the optional per-step extras (``run`` and ``sweep``)."""
    p.add_argument("--interface", action="store_true", default=None,
                   help="record the lifted cluster's interface profile every step")
    p.add_argument("--tracers", type=_tracer_grid, metavar="NXxNY",
                   help="record tracks of dimers picked on an NX by NY grid")
    p.add_argument("--surface", action="store_true", default=None,
                   help="record the free-surface height of every column every step (heave)")
    p.add_argument("--wake", action="store_true", default=None,
                   help="record the void in the object's wake every step (stick-slip)")
    p.add_argument("--snapshot-every", dest="snapshot_every", type=int, metavar="N",
                   help="store the full configuration every N steps")


def build_parser() -> argparse.ArgumentParser:
    top = _Parser(prog="tetrisdrag", description="Simulate the Tetris model for granular drag.")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="one withdrawal: summary, results file and picture",
                         description="Simulate one withdrawal; print a summary, write a results "
                                     "file (.nc/.h5) and a picture.")
    _add_params(run)
    run.add_argument("--config", metavar="TOML", help="run parameters from a TOML file; "
                     "command-line values override it")
    run.add_argument("-o", "--output", metavar="PATH",
                     help="results file (.nc or .h5) or a directory for it (default: the "
                          "current directory, named after the parameters)")
    run.add_argument("--png", metavar="FILE", help="picture of the final bed (default: beside "
                     "the results file)")
    run.add_argument("--no-png", dest="no_png", action="store_true", help="draw no picture")
    add_extras(run)
    run.add_argument("-q", "--quiet", action="store_true", default=None,
                     help="no progress bar, no summary")
    run.set_defaults(func=cmd_run)

    trace = sub.add_parser("trace", help="print MODEL.md section 10's JSON-lines trace",
                           description="Print the run as JSON lines (MODEL.md section 10). "
                                       "Exit 2: invalid parameters; 3: LatticeOverflow.")
    _add_params(trace)
    trace.set_defaults(func=cmd_trace)

    snap = sub.add_parser("snapshot", help="draw the bed like the paper's Fig. 2",
                          description="Run to a step and draw the bed: lifted dimers green, "
                                      "moved in the last relaxation orange, object black.")
    _add_params(snap)
    snap.add_argument("--at-step", dest="at_step", type=int, metavar="K",
                      help="draw after step K (default: a third of the way out)")
    snap.add_argument("-o", "--output", metavar="FILE", default="snapshot.png",
                      help="PNG or PDF (default snapshot.png)")
    snap.add_argument("--crop", default="auto",
                      help="'auto' (around the object), 'full', or x0,x1,y0,y1")
    snap.add_argument("--mode", choices=("auto", "vector", "raster"), default="auto")
    snap.add_argument("--dpi", type=int, default=150)
    snap.set_defaults(func=cmd_snapshot)

    bench = sub.add_parser("bench", help="measure the engines' speed",
                           description="Median wall times of the benchmark workloads.")
    bench.add_argument("--repeats", type=int, default=3, help="repeats per workload (median)")
    bench.add_argument("--only", metavar="a,b,...", help="run only these workloads")
    bench.add_argument("--quick", action="store_true", help="small workloads (a smoke test)")
    bench.add_argument("--sweep", action="store_true",
                       help="instead: ensemble throughput of a sweep with 1 and 2 workers")
    bench.set_defaults(func=cmd_bench)

    # These modules import UserError from here, so they are imported last.
    from .figures_cli import add_figures_parser
    from .report_cli import add_analyze_parser, add_reproduce_parser
    from .sweep_cli import add_sweep_parser
    add_sweep_parser(sub)
    add_figures_parser(sub)
    add_analyze_parser(sub)
    add_reproduce_parser(sub)
    return top


# -- shared plumbing -------------------------------------------------------------

def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"tetrisdrag: warning: {message}", file=sys.stderr)


def _params(values: dict, defaults: dict) -> Params:
    kw = {k: values.get(k, defaults.get(k)) for k in PARAM_KEYS}
    kw = {k: v for k, v in kw.items() if v is not None}
    for k in ("max_sweeps", "steps"):
        if kw.get(k) == "none":
            kw.pop(k)
    missing = [k for k in ("W", "H0", "D") if k not in kw]
    if missing:
        raise UserError(f"missing parameter{'s' * (len(missing) > 1)} "
                        f"{', '.join('--' + k for k in missing)}")
    return Params(**kw)


def _given(args, keys) -> dict:
    return {k: getattr(args, k, None) for k in keys}


def _check_checkpoint_args(args):
    if (args.checkpoint is None) != (args.checkpoint_at is None):
        raise UserError("--checkpoint FILE and --checkpoint-at K go together; give both")
    if args.checkpoint_at is not None and args.checkpoint_at < 0:
        raise UserError(f"--checkpoint-at must be >= 0, got {args.checkpoint_at}")
    if args.resume:
        given = [k for k in PARAM_KEYS + ("engine",) if getattr(args, k, None) is not None]
        if given:
            raise UserError(f"--resume takes the parameters from the checkpoint; drop "
                            f"{', '.join('--' + k.replace('_', '-') for k in given)}")


def _load_resumed(args):
    from .checkpoint import load_checkpoint
    return load_checkpoint(args.resume, check=args.check)


def _drive(sim, args, on_step):
    """Step ``sim`` to its end, writing the checkpoint when asked."""
    while not sim.finished:
        rec = sim.step()
        on_step(rec)
        if args.checkpoint is not None and rec.k == args.checkpoint_at:
            from .checkpoint import save_checkpoint
            save_checkpoint(sim, args.checkpoint)
    if args.checkpoint is not None and sim.k <= args.checkpoint_at:
        print(f"tetrisdrag: warning: the run ended after {sim.k} steps, before step "
              f"{args.checkpoint_at}; no checkpoint written", file=sys.stderr)


# -- trace ---------------------------------------------------------------------------

def cmd_trace(args) -> int:
    from . import trace
    from .simulation import Simulation
    _check_checkpoint_args(args)
    if args.resume:
        sim = _load_resumed(args)
    else:
        params = _params(_given(args, PARAM_KEYS), {})
        sim = Simulation(params, engine=args.engine or "fast", check=bool(args.check))
        s = sim.settle()
        st = sim.state
        print(trace.settled_line(s.h_s, s.n_dimers, s.settle_moves, s.settle_sweeps,
                                 trace.config_sha256(st.x, st.y, st.s)), flush=True)

    v2 = not sim.params.is_v1

    def on_step(r):
        print(trace.step_line(r.k, r.yc, r.z, r.F, r.moves, r.sweeps, r.xc if v2 else None),
              flush=True)

    try:
        _drive(sim, args, on_step)
    except LatticeOverflow as e:
        print(trace.error_line(e.k, str(e)), flush=True)
        print(f"tetrisdrag: LatticeOverflow: {e}", file=sys.stderr)
        return EXIT_OVERFLOW
    st = sim.state
    print(trace.final_line(trace.config_sha256(st.x, st.y, st.s), sim.k), flush=True)
    return 0


# -- run -----------------------------------------------------------------------------

RUN_KEYS = PARAM_KEYS + ("engine", "check", "output", "png", "interface", "tracers",
                         "snapshot_every", "surface", "wake", "quiet")


def _run_options(args) -> dict:
    from .config import load_config, merge
    config = load_config(args.config) if args.config else {}
    return merge(config, _given(args, RUN_KEYS))


def _output_paths(opts, params, no_png):
    stem = f"run_W{params.W}_H0-{params.H0}_D{params.D}_seed{params.seed}"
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


def cmd_run(args) -> int:
    from .io import write_results
    from .progress import progress_bar
    from .simulation import Simulation

    _check_checkpoint_args(args)
    opts = _run_options(args)
    quiet = bool(opts.get("quiet"))
    t0 = time.perf_counter()
    if args.resume:
        sim = _load_resumed(args)
    else:
        params = _params(opts, RUN_DEFAULTS)
        sim = Simulation(params, engine=opts.get("engine") or "fast",
                         check=bool(opts.get("check")))
    out, png = _output_paths(opts, sim.params, args.no_png)
    sim.settle()
    if not args.resume:
        from .runner import RunSpec, attach_observers
        try:
            spec = RunSpec(sim.params, interface=bool(opts.get("interface")),
                           tracers=opts.get("tracers"), snapshot_every=opts.get("snapshot_every"),
                           surface=bool(opts.get("surface")), wake=bool(opts.get("wake")))
        except ValueError as e:
            raise UserError(str(e)) from None
        attach_observers(sim, spec)
    bar = progress_bar(sim.expected_steps(), "withdrawal", quiet=quiet)
    bar.update(sim.k)
    error = None
    # The picture shows the bed mid-withdrawal, where the lifted wedge is clearest.
    picture_k = max(sim.expected_steps() // 2 - 1, 0)
    picture = {}

    def on_step(rec):
        bar.update(1)
        if png is not None and rec.k == picture_k:
            picture["state"] = sim.state

    try:
        _drive(sim, args, on_step)
    except LatticeOverflow as e:
        error = e
    finally:
        bar.close()
    wall = time.perf_counter() - t0
    write_results(out, sim, wall_time_s=wall, extras=sim.observers, error=error)
    if png is not None:
        from .plot import save_snapshot
        state = picture.get("state", sim.state)
        k = picture_k if "state" in picture else sim.k - 1
        save_snapshot(state, png, title=f"W={sim.params.W} H0={sim.params.H0} D={sim.params.D} "
                                        f"seed={sim.params.seed}: after step {k}")
    if not quiet:
        from .summary import summary
        print(summary(sim, wall))
    print(f"wrote {out}" + (f" and {png}" if png else ""), file=sys.stderr if quiet else sys.stdout)
    if error is not None:
        print(f"tetrisdrag: LatticeOverflow: {error} (the steps before it are in {out})",
              file=sys.stderr)
        return EXIT_OVERFLOW
    return 0


# -- snapshot ------------------------------------------------------------------------

def _crop(text: str):
    if text in ("auto", "full"):
        return None if text == "full" else "auto"
    try:
        x0, x1, y0, y1 = (int(v) for v in text.split(","))
    except ValueError:
        raise UserError(f"--crop {text!r}: use 'auto', 'full' or four integers x0,x1,y0,y1") \
            from None
    return (x0, x1, y0, y1)


def cmd_snapshot(args) -> int:
    from .plot import save_snapshot
    from .simulation import Simulation
    _check_checkpoint_args(args)
    crop = _crop(args.crop)
    if Path(args.output).suffix.lower() not in (".png", ".pdf"):
        raise UserError(f"-o {args.output}: the picture must end in .png or .pdf")
    if args.resume:
        sim = _load_resumed(args)
    else:
        params = _params(_given(args, PARAM_KEYS), RUN_DEFAULTS)
        sim = Simulation(params, engine=args.engine or "fast", check=bool(args.check))
    sim.settle()
    target = args.at_step if args.at_step is not None else sim.expected_steps() // 3
    if target < 0:
        raise UserError(f"--at-step must be >= 0, got {target}")
    try:
        while not sim.finished and sim.k <= target:
            sim.step()
    except LatticeOverflow as e:
        raise UserError(str(e)) from None
    save_snapshot(sim.state, args.output, crop=crop, mode=args.mode, dpi=args.dpi,
                  title=f"W={sim.params.W} D={sim.params.D} seed={sim.params.seed}, "
                        f"after step {sim.k - 1}")
    print(f"wrote {args.output} (after step {sim.k - 1})")
    return 0


# -- bench ---------------------------------------------------------------------------

def cmd_bench(args) -> int:
    from .bench import run_benchmarks
    only = args.only.split(",") if args.only else None
    if args.repeats < 1:
        raise UserError(f"--repeats must be >= 1, got {args.repeats}")
    if args.sweep:
        from .bench_sweep import run_sweep_benchmark
        run_sweep_benchmark(repeats=args.repeats)
    else:
        run_benchmarks(repeats=args.repeats, only=only, quick=args.quick)
    return 0


def main(argv=None) -> int:
    """Entry point of the ``tetrisdrag`` console script."""
    warnings.showwarning = _show_warning
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InvariantViolation as e:
        print(f"tetrisdrag {args.command}: {e} (a bug in the engine: please report it with "
              f"the command line)", file=sys.stderr)
        return EXIT_BUG
    except TetrisError as e:
        print(f"tetrisdrag {args.command}: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except OSError as e:
        where = f" {e.filename}" if e.filename else ""
        print(f"tetrisdrag {args.command}: error:{where}: {e.strerror or e}; check the path and "
              f"its permissions", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("tetrisdrag: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
