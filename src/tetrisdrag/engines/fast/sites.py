"""The sites: bits, dimers, identities, and reading a bed's layout back (the layout is
:mod:`.kernels`'s docstring's)."""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ...model import FREE
from ._numba import inline_once, inner, kernel, nogc


U1 = np.uint64(1)
ALL = np.uint64(0xFFFFFFFFFFFFFFFF)
NO_MOVE, DROP, ALONG, ACROSS = 0, 1, 2, 3

# Fields of a dimer's record: lower site (X, Y), leaning S; EVENT, the id of
# the last relaxation that moved it (ids are never reused, so the moved list
# needs no clearing).
X, Y, S, EVENT = range(4)
N_FIELDS = 4


#: Rows above the lattice's top that exist in every site and candidate array and
#: hold nothing: a site freed in row ``H - 1`` wakes rows up to ``H + 1``.
GHOST_ROWS = 2


def rows_allocated(H):
    """Rows of every site and candidate array for a lattice of ``H`` rows."""
    return H + GHOST_ROWS


#: Sites (bits) of padding after a row whose sites fill a power of two of words.
ROW_PAD = 64


@nogc
def row_bits(W):
    """The sites' row stride ``R``: site ``(x, y)`` is bit ``y * R + (x >> 1)``.

    ``W // 2``, the sites of a row, unless they fill a power of two of whole
    words: then :data:`ROW_PAD` more, which hold nothing.  Rows a power of two
    of bytes apart put the sites of one column, which tagging and lifting walk
    row by row, in a few of the first-level cache's sets, which then miss.
    """
    W2 = W // 2
    if W2 >= 64 and W2 & (W2 - 1) == 0:
        return W2 + ROW_PAD
    return W2


def site_words(W, H):
    """Words of each site bitmap: the rows allocated, and two words more, which
    :func:`_chunk` may read past the last site (Python: ``row_bits`` runs uncompiled)."""
    return (rows_allocated(H) * row_bits.py_func(W) + 63) // 64 + 2


# -- sites -------------------------------------------------------------------

@inner
def wrap(x, W):
    """``x mod W`` for ``-W <= x < 2W`` (offsets here are small)."""
    if x < 0:
        return x + W
    if x >= W:
        return x - W
    return x


@inner
def wrap_if(x, W, edge):
    """:func:`wrap` if ``edge``, else ``x`` as it is: away from a row's ends a
    dimer's neighbours need no wrap (a constant ``edge`` folds the test away)."""
    return wrap(x, W) if edge else x


@inner
def site(x, y, W, R):
    """The index of site ``(x, y)`` (``R``: :func:`row_bits`), unsigned: numba then
    skips the check for negative indices on every access (callers never pass ``y < 0``)."""
    return index(wrap(x, W), y, R)


@inner
def index(x, y, R):
    """:func:`site` of a column ``x`` already in ``0 .. W - 1``."""
    return np.uintp(y * R + (x >> 1))


@inner
def has(bits, i):
    """Bit ``i`` of the bitmap ``bits``."""
    return bits[i >> 6] & (U1 << np.uint64(i & 63)) != 0


@inner
def put(bits, i):
    bits[i >> 6] |= U1 << np.uint64(i & 63)


@inner
def drop(bits, i):
    bits[i >> 6] &= ~(U1 << np.uint64(i & 63))


@inner
def put_lean(bits, i, s):
    """Set bit ``i`` of the leaning bitmap of ``s`` (``rgt`` if ``s > 0``, else ``lft``).

    Both words are or-ed, one with 0, instead of choosing the bitmap: ``s`` is
    random, and LLVM makes the choice a branch, which mispredicts.
    """
    w, b = i >> 6, np.uint64(i & 63)
    bits[1][w] |= np.uint64(s > 0) << b
    bits[2][w] |= np.uint64(s < 0) << b


@inner
def lean(bits, i):
    """The leaning of the dimer whose lower site is site ``i``; 0 if none."""
    if has(bits[1], i):
        return 1
    if has(bits[2], i):
        return -1
    return 0


@inner
def _free_at(occ, i):
    """Site ``i`` is free, as 0 or 1 (for arithmetic without branches)."""
    return np.int64(((occ[np.uintp(i) >> 6] >> np.uint64(i & 63)) & U1) ^ U1)


def _move_of(diag, side, along, below):
    """MODEL.md section 2's first allowed move, given which of its sites are free."""
    if diag and below:
        return DROP
    if along:
        return ALONG
    return ACROSS if diag and side else NO_MOVE


#: :func:`_move_of` of every freedom ``diag | side << 1 | along << 2 | below << 3``:
#: a load, where selects on the four (random) bits become branches that mispredict.
MOVE_OF = np.array([_move_of(i & 1, i >> 1 & 1, i >> 2 & 1, i >> 3 & 1) for i in range(16)],
                   np.int64)


@inline_once
def first_move(occ, x, y, s, W, R):
    """The first allowed falling move (MODEL.md section 2's table), or NO_MOVE."""
    return first_move_at(occ, x >> 1, y, s, W // 2, R, True)


@inline_once
def first_move_at(occ, xi, y, s, W2, R, edge):
    """:func:`first_move` of the dimer at index ``xi`` in its row (of ``W2`` sites,
    ``R`` apart); ``edge``: whether ``xi`` may be a row's first or last site (its
    neighbours then wrap).

    All four sites are read and the move looked up in :data:`MOVE_OF` without
    branching on them: the sites are random, so such branches mispredict.
    """
    row = y * R
    side = _free_at(occ, row + wrap_if(xi + s, W2, edge))  # (x + 2s, y)
    diag = along = below = 0
    if y >= 1:  # (x +- 1, y - 1) has index xi + (y & 1) - (1 if leftwards else 0)
        up = (y & 1) - (1 if s < 0 else 0)
        diag = _free_at(occ, row - R + wrap_if(xi + up, W2, edge))     # (x + s, y - 1)
        along = _free_at(occ, row - R + wrap_if(xi + (y & 1) - 1 + (1 if s < 0 else 0), W2,
                                                 edge))                  # (x - s, y - 1)
        if y >= 2:
            below = _free_at(occ, row - 2 * R + xi)                   # (x, y - 2)
    return MOVE_OF[np.uintp(diag | side << 1 | along << 2 | below << 3)]


@inner
def dimer_at(bits, x, y, W, R):
    """``(x0, y0, s)``: the dimer ``(x0, y0, s)`` covering site ``(x, y)``; ``s`` is 0
    if none does (a free site or the object's).  Only the leaning bits are read:
    a site is a dimer's lower site, or the upper site of the dimer leaning onto
    it from below, or neither."""
    x = wrap(x, W)
    i = index(x, y, R)
    if has(bits[1], i):
        return x, y, 1
    if has(bits[2], i):
        return x, y, -1
    if y > 0:
        xl = wrap(x - 1, W)
        if has(bits[1], index(xl, y - 1, R)):
            return xl, y - 1, 1
        xr = wrap(x + 1, W)
        if has(bits[2], index(xr, y - 1, R)):
            return xr, y - 1, -1
    return x, y, 0


@inner
def place(x, y, s, bits, W, R):
    """Cover the sites of dimer ``(x, y, s)`` in ``bits``."""
    place_at(wrap(x, W), y, s, bits, W, R, True)


@inner
def place_at(x, y, s, bits, W, R, edge):
    """:func:`place` of a column ``x`` already in ``0 .. W - 1``; unless ``edge``,
    ``x`` is not a row's first or last column, and the upper site's does not wrap."""
    lo = index(x, y, R)
    put(bits[0], lo)
    put(bits[0], index(wrap_if(x + s, W, edge), y + 1, R))
    put_lean(bits, lo, s)


@inner
def remove(x, y, s, bits, W, R):
    lo = site(x, y, W, R)
    drop(bits[0], lo)
    drop(bits[0], site(x + s, y + 1, W, R))
    drop(bits[1] if s > 0 else bits[2], lo)


@inner
def cover(d, upper, s):
    """The ``owner`` value of a site covered by dimer ``d`` (its upper site or not)."""
    return (d << 2) | (upper << 1) | (1 if s > 0 else 0)


@inner
def set_ids(x, y, s, d, owner, W, R):
    """Write dimer ``d`` on its sites in ``owner``, or free them if ``d`` is FREE."""
    owner[site(x, y, W, R)] = FREE if d == FREE else cover(d, 0, s)
    owner[site(x + s, y + 1, W, R)] = FREE if d == FREE else cover(d, 1, s)


@nogc
def load_dimers(bits, x, y, s, W):
    """Cover the sites of the dimers ``x, y, s`` in ``bits``."""
    R = row_bits(W)
    for d in range(x.shape[0]):
        place(x[d], y[d], s[d], bits, W, R)


@nogc
def cover_all(owner, dim, n, W):
    """Write dimers ``0..n-1`` (records already filled) on their sites in ``owner``."""
    R = row_bits(W)
    for d in range(n):
        set_ids(dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], d,
                owner, W, R)


@kernel
def column_tops(bits, W):
    """Per column, 1 + the highest row covered by a dimer (0 if none)."""
    R = row_bits(W)
    rgt, lft = bits[1], bits[2]
    top = np.zeros(W, np.int64)
    for w in range(rgt.shape[0]):
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y = i // R
            x = 2 * (i - y * R) + (y & 1)
            if y + 1 > top[x]:
                top[x] = y + 1
            xu = wrap(x + (1 if has(rgt, i) else -1), W)
            if y + 2 > top[xu]:
                top[xu] = y + 2
    return top


@kernel
def column_tops_from(bits, W, cols, start):
    """Per column in ``cols``: 1 + the highest row ``<= start`` covered by a dimer (0 if none)."""
    R = row_bits(W)
    out = np.zeros(cols.shape[0], np.int64)
    for i in range(cols.shape[0]):
        x = cols[i]
        y = start[i]
        if (x + y) & 1:
            y -= 1
        while y >= 0 and dimer_at(bits, x, y, W, R)[2] == 0:
            y -= 2
        out[i] = y + 1 if y >= 0 else 0
    return out


@kernel
def lower_sites(bits, W, n):
    """``x, y, s`` of every dimer, by row, then column."""
    R = row_bits(W)
    rgt, lft = bits[1], bits[2]
    x, y, s = np.empty(n, np.int32), np.empty(n, np.int32), np.empty(n, np.int32)
    d = 0
    for w in range(rgt.shape[0]):
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y[d] = i // R
            x[d] = 2 * (i - y[d] * R) + (y[d] & 1)
            s[d] = 1 if has(rgt, i) else -1
            d += 1
    return x, y, s
