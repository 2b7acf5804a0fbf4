"""``tetrisdrag snapshot``: a picture of the bed after a step, like the paper's Fig. 2."""

from __future__ import annotations

from pathlib import Path

from ..runner import drive
from .errors import UserError
from .options import RUN_DEFAULTS, add_single_run, check_checkpoint_args, checkpoint_hooks, \
    start_run


def add_parser(subparsers):
    p = subparsers.add_parser("snapshot", help="draw the bed like the paper's Fig. 2",
                              description="Run to a step and draw the bed: lifted dimers green, "
                                          "moved in the last relaxation orange, object black.")
    add_single_run(p)
    p.add_argument("--at-step", dest="at_step", type=int, metavar="K",
                   help="draw after step K (default: a third of the way out)")
    p.add_argument("-o", "--output", metavar="FILE", default="snapshot.png",
                   help="PNG or PDF (default snapshot.png)")
    p.add_argument("--crop", default="auto",
                   help="'auto' (around the object), 'full', or x0,x1,y0,y1")
    p.add_argument("--mode", choices=("auto", "vector", "raster"), default="auto")
    p.add_argument("--dpi", type=int, default=150)
    p.set_defaults(func=cmd_snapshot)
    return p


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
    from ..plot import save_snapshot
    check_checkpoint_args(args)
    crop = _crop(args.crop)
    if Path(args.output).suffix.lower() not in (".png", ".pdf"):
        raise UserError(f"-o {args.output}: the picture must end in .png or .pdf")
    sim = start_run(args, RUN_DEFAULTS)
    sim.settle()
    target = args.at_step if args.at_step is not None else sim.expected_steps() // 3
    if target < 0:
        raise UserError(f"--at-step must be >= 0, got {target}")
    error = drive(sim, checkpoint_hooks(args), until=target)
    if error is not None:
        raise UserError(str(error))
    save_snapshot(sim.state, args.output, crop=crop, mode=args.mode, dpi=args.dpi,
                  title=f"W={sim.params.W} D={sim.params.D}{sim.params.v2_text} "
                        f"seed={sim.params.seed}, "
                        f"after step {sim.k - 1}")
    print(f"wrote {args.output} (after step {sim.k - 1})")
    return 0
