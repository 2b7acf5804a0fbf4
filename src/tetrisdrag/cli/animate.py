"""The ``tetrisdrag animate`` subcommand: a withdrawal as MP4 or GIF.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.

Examples
--------
.. code-block:: console

    $ tetrisdrag animate --W 128 --H0 60 --D 6 -o run.gif
    $ tetrisdrag animate --from run.nc --stride 2 --crop full -o run.mp4
"""

from __future__ import annotations

import sys
from pathlib import Path

from .errors import UserError
from .options import finish
from .replayed import COLOR_MODES, add_run_arguments, load_run


def add_parser(subparsers):
    """Add ``animate`` to the ``tetrisdrag`` subcommands."""
    p = subparsers.add_parser(
        "animate", help="an MP4 or GIF of a withdrawal, frame by frame",
        description="Re-run a withdrawal and write one frame per step (or per --stride steps) "
                    "in the style of the paper's Fig. 2, beside a panel of F against z.")
    add_run_arguments(p, positional=False)
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="run.mp4 or run.gif")
    p.add_argument("--stride", type=int, default=1, metavar="N", help="a frame every N steps")
    p.add_argument("--fps", type=int, default=10, help="frames per second (default 10)")
    p.add_argument("--crop", default="auto", help="'auto' (a window that follows the object and "
                   "its wedge), 'full', or x0,x1,y0,y1")
    p.add_argument("--scale", type=int, metavar="PX", help="pixels per lattice column and row "
                   "(default: the bed about 720 px wide)")
    p.add_argument("--color", default="lifted", metavar="MODE",
                   help=f"colour mode: {COLOR_MODES} (default lifted)")
    return finish(p, cmd_animate, "no progress bars")


def cmd_animate(args) -> int:
    from ..plot import frames
    from ..plot.animate import SUFFIXES, frame_steps, write_animation
    from ..progress import progress_bar
    out = Path(args.output)
    if out.suffix.lower() not in SUFFIXES:
        raise UserError(f"-o {out}: an animation must end in .mp4 or .gif")
    if not out.parent.is_dir():
        raise UserError(f"-o {out}: the directory {out.parent} does not exist; create it first")
    try:
        frames.check_mode(args.color)
        crop = frames.parse_crop(args.crop)
        frame_steps(0, args.stride)
    except ValueError as e:
        raise UserError(str(e)) from None
    run = load_run(args, every=None, need_tracks=args.color == "tracers", quiet=args.quiet)
    n = len(frame_steps(run.replay.n_steps, args.stride))
    bar = progress_bar(n, "frames", quiet=args.quiet, unit="frame")
    done = [0]

    def progress(i):
        bar.update(i - done[0])
        done[0] = i

    try:
        n = write_animation(run.replay, out, stride=args.stride, fps=args.fps, progress=progress,
                            mode=args.color, crop=crop, scale=args.scale, tracks=run.tracks)
    except ValueError as e:
        raise UserError(str(e)) from None
    finally:
        bar.close()
    print(f"wrote {out} ({n} frames, {run.label})", file=sys.stderr if args.quiet else sys.stdout)
    return 0
