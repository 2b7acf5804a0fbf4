"""The ``tetrisdrag`` command: one module per subcommand, registered in :data:`COMMANDS`.

User errors (bad parameters, config, files) print one line on stderr and
exit with status 2; a LatticeOverflow exits with status 3 (MODEL.md section
10); the statuses are in :mod:`tetrisdrag.cli.errors`.  Heavy libraries are
imported by the subcommands that need them, and only the named subcommand's
module is imported, so that ``tetrisdrag trace`` starts fast (see
:func:`console` for the rest of the start-up).

A subcommand is a module here with ``add_parser(subparsers)``, which adds
its parser and sets ``func`` (called with the parsed arguments, returning
the exit status), and its name in :data:`COMMANDS`.

Every subcommand takes ``-v`` (the library's log, ``tetrisdrag``'s logger,
down to DEBUG) and ``-q`` (warnings and errors only); by default INFO
messages show.  Log lines go to stderr as ``tetrisdrag CMD: ...``.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import logging
import os
import sys
import warnings

#: The subcommands' modules, in the order ``tetrisdrag --help`` lists them.
COMMANDS = ("run", "trace", "snapshot", "bench", "sweep", "analyze", "figures", "reproduce",
            "animate", "view")

__all__ = ["COMMANDS", "build_parser", "console", "main"]


def build_parser(only: str | None = None):
    """The ``tetrisdrag`` parser, with every subcommand or ``only`` the one named."""
    from .options import Parser

    top = Parser(prog="tetrisdrag", description="Simulate the Tetris model for granular drag.")
    top.add_argument("--version", action=_PrintVersion,
                     help="print the version and the git commit it was built from, and exit")
    sub = top.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMANDS if only is None else (only,):
        importlib.import_module(f"{__name__}.{name}").add_parser(sub)
    for p in sub.choices.values():
        add_verbosity(p)
    return top


class _PrintVersion(argparse.Action):
    """``--version``: the version text is made only when asked (it may run git)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from .._provenance import version_text
        print(version_text())
        parser.exit()


def add_verbosity(p):
    """``-v`` (more log, repeatable) and, where the subcommand has none, ``-q`` (less)."""
    p.add_argument("-v", "--verbose", action="count", default=0,
                   help="log more of what the command does (stderr)")
    if "-q" not in p._option_string_actions:
        p.add_argument("-q", "--quiet", action="store_true", help="log warnings and errors only")


class _LogLines(logging.Formatter):
    """``tetrisdrag CMD: message``, with ``warning:`` before warnings and errors."""

    def __init__(self, command: str):
        super().__init__()
        self.command = command

    def format(self, record):
        kind = "" if record.levelno < logging.WARNING else f"{record.levelname.lower()}: "
        return f"tetrisdrag {self.command}: {kind}{record.getMessage()}"


def log_to_stderr(args) -> logging.Handler:
    """Show the library's log on stderr at the level ``-v`` / ``-q`` ask for; returns the
    handler, for :func:`main` to remove when the command ends."""
    log = logging.getLogger("tetrisdrag")
    level = (logging.WARNING if getattr(args, "quiet", False)
             else logging.DEBUG if getattr(args, "verbose", 0) else logging.INFO)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_LogLines(args.command))
    log.addHandler(handler)
    log.setLevel(level)
    return handler


def _import_numba_lightly():
    """Import numba with SciPy hidden, and PyYAML too where numba would not use it.

    Numba imports SciPy, to check its version (on ``import numba``) and
    whether SciPy's BLAS is there for ``np.dot`` and the like in compiled code
    (``numba.np.arraymath``, imported when the first compiled function
    loads): 0.2 s of CPU, a quarter of a small ``trace``'s start, for what no
    kernel here uses.  Numba then just counts BLAS as missing; a command that
    needs SciPy imports it as usual later.  PyYAML (0.01 s) only reads a
    ``.numba_config.yaml`` in the working directory, so it is hidden only
    where there is none.  Not done on ``import tetrisdrag``: a library must not
    change what numba offers its other users.
    """
    if "numba" in sys.modules:
        return
    hidden = [m for m in ("scipy", "yaml") if m not in sys.modules]
    if os.path.exists(".numba_config.yaml") and "yaml" in hidden:
        hidden.remove("yaml")
    for module in hidden:
        sys.modules[module] = None  # makes "import module" raise ImportError
    try:
        import numba  # noqa: F401
        import numba.np.arraymath  # noqa: F401
    finally:
        for module in hidden:
            del sys.modules[module]


def _skip_numba_extensions():
    """Mark numba's extensions as loaded, so that numba does not look for them.

    Before its first compilation or cached load numba looks up the
    ``numba_extensions`` entry points, reading the metadata of every installed
    distribution, to load third-party extensions; no kernel here uses one.  For
    the console script's process alone: a program that calls :func:`main` keeps
    the extensions it has installed.
    """
    from numba.core import entrypoints

    entrypoints._already_initialized = True


def console(*, leave: bool = True) -> int:
    """Entry point of the ``tetrisdrag`` console script: :func:`main`, started and ended fast.

    Four settings for this process alone (not on ``import tetrisdrag``, nor in
    :func:`main`, which tests and other programs call in-process):

    - the garbage collector is off until the command starts: start-up creates
      about a million long-lived objects (NumPy's, numba's typing registries),
      and collecting among them, 200 times, found nothing to free and cost
      0.05 s; they are then frozen (:func:`gc.freeze`) so that no collection
      traverses them again;
    - OpenBLAS gets one thread unless ``OPENBLAS_NUM_THREADS`` says otherwise:
      nothing here multiplies large matrices, its threads cost CPU at start,
      and a sweep's parallelism is one run per process (Dask's workers set the
      same);
    - numba's extensions are not looked for (:func:`_skip_numba_extensions`);
    - with ``leave``, the process ends when the command is done (:func:`_leave`),
      without freeing those objects one by one; without, the command's exit
      status is returned.
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    gc.disable()
    status = main(own_process=True)
    return _leave(status) if leave else status


#: The exit status of an interpreter whose standard output cannot be flushed at exit.
_UNFLUSHED = 120


def _leave(status: int) -> int:
    """End the process with ``status`` as the interpreter's exit does, but for its last
    step: freeing every object one at a time, which after numba's start-up is a
    sizeable part of a small command.

    What an exit promises is done first: the standard streams are flushed and the
    functions registered with :mod:`atexit` run; then the C library's ``exit`` runs
    what is registered at that level (HDF5 closes what is still open, C streams are
    flushed). Where another thread is alive, a profiler or tracer is attached (it
    writes its results after the script returns: ``python -m cProfile``), a stream
    does not flush (a closed pipe) or the platform is not POSIX, ``status`` is
    returned for the interpreter's own exit.
    """
    import atexit
    import threading

    watched = sys.getprofile() is not None or sys.gettrace() is not None
    if os.name != "posix" or threading.active_count() > 1 or watched or not _flushed():
        return status
    atexit._run_exitfuncs()
    if not _flushed():
        status = status or _UNFLUSHED
    import ctypes
    ctypes.CDLL(None).exit(status)


def _flushed() -> bool:
    """Whether the standard streams flushed."""
    try:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:
                stream.flush()
    except (OSError, ValueError):
        return False
    return True


def main(argv=None, *, own_process: bool = False) -> int:
    """Run ``tetrisdrag argv`` (default ``sys.argv[1:]``); return the exit status.

    ``own_process``: :func:`console` runs it, in a process of its own, with the
    garbage collector off, to be turned on, with start-up's objects frozen, once
    the command is parsed; numba's extensions are not looked for.
    """
    from .options import show_warning

    warnings.showwarning = show_warning
    _import_numba_lightly()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser(argv[0] if argv and argv[0] in COMMANDS else None).parse_args(argv)
    if own_process:
        _skip_numba_extensions()
        gc.freeze()
        gc.enable()
    log = logging.getLogger("tetrisdrag")
    level = log.level
    handler = log_to_stderr(args)
    try:
        return _run(args)
    finally:
        log.removeHandler(handler)
        log.setLevel(level)


def _run(args) -> int:
    """``args.func(args)``, with the exceptions a user can cause turned into exit statuses."""
    from ..invariants import InvariantViolation
    from ..model import TetrisError
    from .errors import EXIT_BUG, EXIT_INTERRUPTED, EXIT_USER_ERROR, one_line
    try:
        return args.func(args)
    except InvariantViolation as e:
        print(one_line(f"tetrisdrag {args.command}: {e} (a bug in the engine: please report "
                       f"it with the command line)"), file=sys.stderr)
        return EXIT_BUG
    except TetrisError as e:
        print(one_line(f"tetrisdrag {args.command}: error: {e}"), file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        print(one_line(f"tetrisdrag {args.command}: error: the output's reader closed the pipe "
                       f"(Broken pipe); let it read to the end, or redirect the output to a "
                       f"file"), file=sys.stderr)
        return EXIT_USER_ERROR
    except OSError as e:
        where = f" {e.filename}:" if e.filename else ""
        print(one_line(f"tetrisdrag {args.command}: error:{where} {e.strerror or e}; check the "
                       f"path and its permissions"), file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("tetrisdrag: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
