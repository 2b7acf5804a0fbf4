"""The ``tetrisdrag view`` subcommand: explore one run in the browser.

Registered in :data:`tetrisdrag.cli.COMMANDS`; :func:`add_parser` adds it.

Examples
--------
.. code-block:: console

    $ tetrisdrag view run.nc                      # serves on 127.0.0.1, opens the browser
    $ tetrisdrag view --W 1024 --H0 400 --D 16 --no-browser --port 5006
    $ tetrisdrag view run.nc --export view.html --stride 4 --crop auto
"""

from __future__ import annotations

import signal
import socket
import sys
import webbrowser

from .errors import UserError
from .options import finish
from .replayed import COLOR_MODES, add_run_arguments, load_run

LOOPBACK = "127.0.0.1"


def add_parser(subparsers):
    """Add ``view`` to the ``tetrisdrag`` subcommands."""
    p = subparsers.add_parser(
        "view", help="explore one run in the browser (or --export a self-contained page)",
        description="Re-run a withdrawal and serve a page to explore it: a step slider, "
                    "play/pause, the bed at any zoom, colour modes, the force and the wake "
                    "void against z, a dimer's history under the mouse. Serves on "
                    f"{LOOPBACK} only unless --host is given.")
    add_run_arguments(p, positional=True)
    p.add_argument("--color", default="lifted", metavar="MODE",
                   help=f"first colour mode: {COLOR_MODES} (default lifted)")
    p.add_argument("--host", default=LOOPBACK,
                   help=f"address to listen on (default {LOOPBACK}: this machine only)")
    p.add_argument("--port", type=int, default=0, help="port (default 0: a free one)")
    p.add_argument("--no-browser", dest="no_browser", action="store_true",
                   help="print the URL, do not open a browser")
    p.add_argument("--checkpoint-every", dest="every", type=int, metavar="N",
                   help="in-memory checkpoints every N steps (default 25): a seek steps at "
                        "most N times")
    e = p.add_argument_group("export instead of serving")
    e.add_argument("--export", metavar="PAGE.html",
                   help="write one self-contained HTML file (data embedded, at most ~50 MB)")
    e.add_argument("--stride", type=int, default=1, metavar="N",
                   help="--export: a frame every N steps (default 1)")
    e.add_argument("--crop", default="auto",
                   help="--export: 'auto' (follows the object), 'full', or x0,x1,y0,y1")
    return finish(p, cmd_view, "no progress bars")


def cmd_view(args) -> int:
    crop = _check_args(args)
    if args.export is None:
        _check_listen(args.host, args.port)  # before the re-run, which may take a while
    run = load_run(args, every=args.every, need_tracks=args.color == "tracers",
                   quiet=args.quiet)
    if run.replay.n_steps == 0:
        raise UserError("the run has no steps to view; drop --steps 0")
    if args.export is not None:
        return _export(run, args, crop)
    return _serve(run, args)


def _check_args(args):
    """UserError for a bad option, before anything runs; returns the crop; fills the defaults."""
    from ..plot import frames
    from ..replay import CHECKPOINT_EVERY
    try:
        frames.check_mode(args.color)
        crop = frames.parse_crop(args.crop)
    except ValueError as e:
        raise UserError(str(e)) from None
    if args.stride < 1:
        raise UserError(f"--stride must be >= 1, got {args.stride}")
    if args.export is not None and not args.export.lower().endswith((".html", ".htm")):
        raise UserError(f"--export {args.export}: the page must end in .html")
    args.every = CHECKPOINT_EVERY if args.every is None else args.every
    if args.every < 1:
        raise UserError(f"--checkpoint-every must be >= 1, got {args.every}")
    if args.export is None and not 0 <= args.port <= 65535:
        raise UserError(f"--port must be in 0..65535, got {args.port}")
    return crop


def _export(run, args, crop) -> int:
    from ..progress import progress_bar
    from ..viewer.export import export_html, export_steps
    n = len(export_steps(run.replay.n_steps, args.stride))
    bar = progress_bar(n, "frames", quiet=args.quiet, unit="frame")
    try:
        out = export_html(run, args.export, stride=args.stride, crop=crop, mode=args.color,
                          progress=lambda i: bar.update(i - bar.n))
    except ValueError as e:
        raise UserError(str(e)) from None
    finally:
        bar.close()
    print(f"wrote {args.export} ({out['frames']} frames, {out['bytes'] / 2**20:.1f} MB, "
          f"{run.label})")
    return 0


def _check_listen(host, port):
    """Warn about a host other machines reach; UserError if ``host:port`` cannot be bound."""
    if host != LOOPBACK:
        print(f"tetrisdrag: warning: --host {host}: the viewer may be reachable from other "
              f"machines, with no password; use it only on a network you trust",
              file=sys.stderr)
    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
            s.bind((host, port))
    except OSError as e:
        raise UserError(_listen_error(host, port, e)) from None


def _listen_error(host, port, e) -> str:
    return (f"cannot listen on {host}:{port} ({e.strerror or e}); pass another --port, or "
            f"--port 0 for a free one")


def _serve(run, args) -> int:
    from ..viewer.server import make_server
    try:
        server = make_server(run, mode=args.color, host=args.host, port=args.port)
    except OSError as e:
        raise UserError(_listen_error(args.host, args.port, e)) from None
    host = f"[{args.host}]" if ":" in args.host else args.host
    url = f"http://{host}:{server.port}/"
    server.start()
    print(f"tetrisdrag view: serving {run.label} at {url} (Ctrl-C to stop)", flush=True)
    if not args.no_browser:
        server.io_loop.add_callback(webbrowser.open, url)
    # Ctrl-C stops the loop from the loop itself: a KeyboardInterrupt raised wherever
    # the signal lands can be swallowed (inside a weakref callback, say), and the
    # server would then go on serving.
    loop = server.io_loop.asyncio_loop
    loop.add_signal_handler(signal.SIGINT, server.io_loop.stop)
    try:
        server.io_loop.start()
        print("tetrisdrag view: stopped", file=sys.stderr)
    finally:
        loop.remove_signal_handler(signal.SIGINT)
        server.stop()
    return 0
