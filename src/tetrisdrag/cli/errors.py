"""The ``tetrisdrag`` command's error and every exit status, each defined once."""

from __future__ import annotations

from ..model import TetrisError

#: An invariant violated under ``--check``, or a run of a sweep that raised: a bug.
EXIT_BUG = 1
#: A bad parameter or combination, config key, or file: one line names the fix.
EXIT_USER_ERROR = 2
#: A LatticeOverflow (MODEL.md section 10): the lattice was too short.
EXIT_OVERFLOW = 3
#: Ctrl-C or SIGTERM (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130


class UserError(TetrisError):
    """A mistake on the command line; the message says what to do."""


def one_line(text) -> str:
    """``text`` with line breaks and other unprintable characters escaped (``\\r``, ``\\u202e``):
    an error quoting what the user typed stays one line on the terminal."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in str(text))
