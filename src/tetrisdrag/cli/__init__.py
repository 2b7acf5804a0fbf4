"""The ``tetrisdrag`` command: one module per subcommand, registered in :data:`COMMANDS`.

User errors (bad parameters, config, files) print one line on stderr and
exit with status 2; a LatticeOverflow exits with status 3 (MODEL.md section
10); the statuses are in :mod:`tetrisdrag.cli.errors`.  Heavy libraries are
imported by the subcommands that need them, so that ``tetrisdrag trace``
starts fast.

A subcommand is a module here with ``add_parser(subparsers)``, which adds
its parser and sets ``func`` (called with the parsed arguments, returning
the exit status), and its name in :data:`COMMANDS`.
"""

from __future__ import annotations

import importlib
import sys
import warnings

from ..invariants import InvariantViolation
from ..model import TetrisError
from .errors import EXIT_BUG, EXIT_INTERRUPTED, EXIT_USER_ERROR, UserError
from .options import Parser, show_warning

#: The subcommands' modules, in the order ``tetrisdrag --help`` lists them.
COMMANDS = ("run", "trace", "snapshot", "bench", "sweep", "analyze", "figures", "reproduce",
            "animate", "view")

__all__ = ["COMMANDS", "UserError", "build_parser", "main"]


def build_parser() -> Parser:
    top = Parser(prog="tetrisdrag", description="Simulate the Tetris model for granular drag.")
    sub = top.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").add_parser(sub)
    return top


def _import_numba_without_scipy():
    """Import numba while SciPy is hidden, then unhide it.

    Numba imports SciPy, to check its version (on ``import numba``) and
    whether SciPy's BLAS is there for ``np.dot`` and the like in compiled code
    (``numba.np.arraymath``, imported when the first compiled function
    loads): 0.2 s of CPU, a quarter of a small ``trace``'s start, for what no
    kernel here uses.
    Numba then just counts BLAS as missing; a command that needs SciPy
    imports it as usual later.  Not done on ``import tetrisdrag``: a library
    must not change what numba offers its other users.
    """
    if "numba" in sys.modules or "scipy" in sys.modules:
        return
    sys.modules["scipy"] = None  # makes "import scipy" raise ImportError
    try:
        import numba  # noqa: F401
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules["scipy"]


def main(argv=None) -> int:
    """Entry point of the ``tetrisdrag`` console script; returns the exit status."""
    warnings.showwarning = show_warning
    _import_numba_without_scipy()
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
        return EXIT_INTERRUPTED
