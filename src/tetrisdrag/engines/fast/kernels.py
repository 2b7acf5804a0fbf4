"""Numba kernels of the fast engine: flat arrays and scalars in, nothing else.

Layout (shared by every kernel).  Sites are numbered ``y * R + (x >> 1)``:
only ``x + y`` even is a site, so each row has ``W2 = W // 2``, and ``R``, the
row stride (:func:`.sites.row_bits`), is ``W2`` or, where that is a power of
two of words, more; the sites past a row's ``W2`` hold nothing, and the
neighbours of a row's ends wrap within its ``W2`` sites.

- ``bits = (occ, rgt, lft)``: three bitmaps over the sites, flat (site ``i``
  is bit ``i & 63`` of word ``i >> 6``): covered (by a dimer or the object),
  the lower site of a right-leaning dimer, of a left-leaning one.  They
  alone decide every move, every tagging and every lift, so the hot loops
  work on 3 bits a site, which stay in cache where a word a site does not.
- the dimers' identities, kept only when ``track`` is set (observers,
  snapshots and checkpoints speak persistent ids; a trace does not):
  ``owner``, int32 per site: ``FREE``, ``OBJECT``, or for a dimer ``d``
  covering it ``d << 2 | upper << 1 | (s > 0)`` (:func:`cover`); ``dim``, one
  int32 record of ``N_FIELDS`` fields per dimer, flat (field ``F`` of ``d`` is
  ``dim[d * N_FIELDS + F]``): its lower site, its leaning, and the last
  relaxation that moved it; ``moved``, the dimers moved by the last
  relaxation.  ``ids = (owner, dim, moved)``; untracked runs pass empty ones.
- the candidates, ``cands = (cand, csum, rowbits)``: a superset of the
  movable dimers, as one bit per site at each candidate's lower site
  (``cand``: ``NW = ceil(W2 / 64)`` words a row), a summary bit per non-zero
  word (``csum``: ``NS = ceil(NW / 64)`` words a row) and a bit per row that
  has any (``rowbits``).  A row's candidates so come in ascending ``x``, as
  MODEL.md's ``M`` is listed, at the cost of the words that hold them.  A
  dimer can only become movable when one of the sites it needs becomes free
  or when it moves itself (or is lifted), so only those dimers become
  candidates, untested; a sweep tests a row's candidates when it reaches the
  row, 64 at a time with word operations, and drops those that cannot move.
  A relaxation so costs what it moves, not what the lattice holds.

The kernels by module: :mod:`.sites` (the layout, bits and dimers),
:mod:`.pcg` (the generator, the shuffle), :mod:`.candidates`, :mod:`.deposit`,
:mod:`.relax`, :mod:`.step` (tagging and lifting), :mod:`.text` (the
configuration's text).  This module is what the engine imports.

Semantics are MODEL.md's to the last random draw; see
:mod:`tetrisdrag.engines.reference` for the literal reading.
"""

from .candidates import add_movable, next_row, words
from .deposit import deposit
from .pcg import shuffle
from .relax import relax
from .sites import (
    EVENT, N_FIELDS, S, X, Y, column_tops, column_tops_from, cover_all, first_move, load_dimers,
    lower_sites, row_bits, rows_allocated, site_words,
)
from .step import lift, tag, untag
from .text import MAX_LINE, config_text_bits

__all__ = [
    "add_movable", "next_row", "words", "deposit", "shuffle", "relax", "EVENT", "N_FIELDS", "S",
    "X", "Y", "column_tops", "column_tops_from", "cover_all", "first_move", "load_dimers",
    "lower_sites", "row_bits", "rows_allocated", "site_words", "lift", "tag", "untag", "MAX_LINE",
    "config_text_bits",
]
