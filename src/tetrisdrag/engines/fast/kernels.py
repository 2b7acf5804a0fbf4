"""Numba kernels of the fast engine: flat arrays and scalars in, nothing else.

Layout (shared by every kernel).  Sites are numbered ``y * W2 + (x >> 1)``
with ``W2 = W // 2`` (only ``x + y`` even is a site, so each row has ``W2``).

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

Semantics are MODEL.md's to the last random draw; see
:mod:`tetrisdrag.engines.reference` for the literal reading.
"""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ...model import FREE, OBJECT
from ._numba import inline_once, kernel, nogc
from .pcg import random as draw

U1 = np.uint64(1)
ALL = np.uint64(0xFFFFFFFFFFFFFFFF)
NO_MOVE, DROP, ALONG, ACROSS = 0, 1, 2, 3

# Fields of a dimer's record: lower site (X, Y), leaning S; EVENT, the id of
# the last relaxation that moved it (ids are never reused, so the moved list
# needs no clearing).
X, Y, S, EVENT = range(4)
N_FIELDS = 4


# -- sites -------------------------------------------------------------------

@nogc
def wrap(x, W):
    """``x mod W`` for ``-W <= x < 2W`` (offsets here are small)."""
    if x < 0:
        return x + W
    if x >= W:
        return x - W
    return x


@nogc
def site(x, y, W, W2):
    """The index of site ``(x, y)``, unsigned: numba then skips the check for
    negative indices on every access (callers never pass ``y < 0``)."""
    return np.uintp(y * W2 + (wrap(x, W) >> 1))


@nogc
def has(bits, i):
    """Bit ``i`` of the bitmap ``bits``."""
    return bits[i >> 6] & (U1 << np.uint64(i & 63)) != 0


@nogc
def put(bits, i):
    bits[i >> 6] |= U1 << np.uint64(i & 63)


@nogc
def drop(bits, i):
    bits[i >> 6] &= ~(U1 << np.uint64(i & 63))


@nogc
def lean(bits, i):
    """The leaning of the dimer whose lower site is site ``i``; 0 if none."""
    if has(bits[1], i):
        return 1
    if has(bits[2], i):
        return -1
    return 0


@nogc
def _free_at(occ, i):
    """Site ``i`` is free, as 0 or 1 (for arithmetic without branches)."""
    return np.int64(((occ[np.uintp(i) >> 6] >> np.uint64(i & 63)) & U1) ^ U1)


@inline_once
def first_move(occ, x, y, s, W, W2):
    """The first allowed falling move (MODEL.md section 2's table), or NO_MOVE.

    Sites are indexed within their rows (``x >> 1``; a row's parity is
    ``y & 1``), and all four are read and the move selected without
    branching on them: the sites are random, so such branches mispredict.
    """
    xi = x >> 1
    row = y * W2
    side = _free_at(occ, row + wrap(xi + s, W2))  # (x + 2s, y)
    diag = along = below = 0
    if y >= 1:  # (x +- 1, y - 1) has index xi + (y & 1) - (1 if leftwards else 0)
        up = (y & 1) - (1 if s < 0 else 0)
        diag = _free_at(occ, row - W2 + wrap(xi + up, W2))             # (x + s, y - 1)
        along = _free_at(occ, row - W2 + wrap(xi + (y & 1) - 1 + (1 if s < 0 else 0), W2))
        if y >= 2:
            below = _free_at(occ, row - 2 * W2 + xi)                   # (x, y - 2)
    code = ACROSS if diag & side else NO_MOVE
    code = ALONG if along else code
    return DROP if diag & below else code


@nogc
def dimer_at(bits, x, y, W, W2):
    """``(x0, y0, s)``: the dimer ``(x0, y0, s)`` covering site ``(x, y)``; ``s`` is 0
    if none does (a free site or the object's).  Only the leaning bits are read:
    a site is a dimer's lower site, or the upper site of the dimer leaning onto
    it from below, or neither."""
    x = wrap(x, W)
    i = site(x, y, W, W2)
    if has(bits[1], i):
        return x, y, 1
    if has(bits[2], i):
        return x, y, -1
    if y > 0:
        if has(bits[1], site(x - 1, y - 1, W, W2)):
            return wrap(x - 1, W), y - 1, 1
        if has(bits[2], site(x + 1, y - 1, W, W2)):
            return wrap(x + 1, W), y - 1, -1
    return x, y, 0


@nogc
def place(x, y, s, bits, W, W2):
    """Cover the sites of dimer ``(x, y, s)`` in ``bits``."""
    lo = site(x, y, W, W2)
    put(bits[0], lo)
    put(bits[0], site(x + s, y + 1, W, W2))
    put(bits[1] if s > 0 else bits[2], lo)


@nogc
def remove(x, y, s, bits, W, W2):
    lo = site(x, y, W, W2)
    drop(bits[0], lo)
    drop(bits[0], site(x + s, y + 1, W, W2))
    drop(bits[1] if s > 0 else bits[2], lo)


@nogc
def cover(d, upper, s):
    """The ``owner`` value of a site covered by dimer ``d`` (its upper site or not)."""
    return (d << 2) | (upper << 1) | (1 if s > 0 else 0)


@nogc
def set_ids(x, y, s, d, owner, W, W2):
    """Write dimer ``d`` on its sites in ``owner``, or free them if ``d`` is FREE."""
    owner[site(x, y, W, W2)] = FREE if d == FREE else cover(d, 0, s)
    owner[site(x + s, y + 1, W, W2)] = FREE if d == FREE else cover(d, 1, s)


# -- random numbers (MODEL.md section 4) --------------------------------------

@nogc
def shuffle(a, n, rs):
    """MODEL.md's shuffle of ``a[:n]``, drawing from the PCG64 state ``rs`` (:mod:`.pcg`)."""
    for i in range(n - 1, 0, -1):
        j = int(draw(rs) * (i + 1))
        t = a[i]
        a[i] = a[j]
        a[j] = t


# -- the candidates ----------------------------------------------------------------

#: Rows above the lattice's top that exist in every site and candidate array and
#: hold nothing: a site freed in row ``H - 1`` wakes rows up to ``H + 1``.
GHOST_ROWS = 2


def rows_allocated(H):
    """Rows of every site and candidate array for a lattice of ``H`` rows."""
    return H + GHOST_ROWS


def site_words(W, H):
    """Words of each site bitmap: the rows allocated, and two words more, which
    :func:`_chunk` may read past the last site."""
    return (rows_allocated(H) * (W // 2) + 63) // 64 + 2


@nogc
def words(W):
    """``(NW, NS)``: candidate words and summary words a row."""
    nw = ((W >> 1) + 63) >> 6
    return nw, (nw + 63) >> 6


@nogc
def is_candidate(xi, y, cand, NW):
    return cand[np.uintp(y * NW + (xi >> 6))] & (U1 << np.uint64(xi & 63)) != 0


@nogc
def add_candidate(xi, y, cands, NW, NS):
    """Make the dimer with lower site ``(2 xi or 2 xi + 1, y)`` a candidate.

    The word's summary bit and the row's bit are set whether or not they were
    (a branch on it mispredicts)."""
    cand, csum, rowbits = cands
    # Indices are unsigned, so that numba skips its check for negative ones.
    w = xi >> 6
    cand[np.uintp(y * NW + w)] |= U1 << np.uint64(xi & 63)
    csum[np.uintp(y * NS + (w >> 6))] |= U1 << np.uint64(w & 63)
    rowbits[np.uintp(y >> 6)] |= U1 << np.uint64(y & 63)


@nogc
def remove_candidate(xi, y, cands, NW, NS):
    cand, csum, rowbits = cands
    w = xi >> 6
    cw = y * NW + w
    cand[cw] &= ~(U1 << np.uint64(xi & 63))
    if cand[cw] != 0:
        return
    sw = y * NS + (w >> 6)
    csum[sw] &= ~(U1 << np.uint64(w & 63))
    for i in range(y * NS, y * NS + NS):
        if csum[i] != 0:
            return
    rowbits[y >> 6] &= ~(U1 << np.uint64(y & 63))


@nogc
def _chunk(bits, at):
    """Bits ``at .. at + 63`` of the bitmap ``bits`` as one word (``at >= -1``;
    bit ``-1`` reads as 0).  The words past the last site exist
    (:func:`site_words`), so no other edge needs a test."""
    if at < 0:  # -1: bit 0 of the word is before the first
        return bits[0] << U1
    w = np.uintp(at >> 6)
    r = np.uint64(at & 63)
    # Shifting by 64 is undefined: the next word goes in two shifts, by 1 + (63 - r).
    return bits[w] >> r | (bits[w + 1] << U1) << (np.uint64(63) - r)


@inline_once
def _movable_word(y, c, cw, bits, W, W2):
    """Which of the candidates ``cw`` (a word of row ``y``'s candidate bits, the
    sites ``xi = 64 c ...``) can move now, 64 at a time.

    A dimer at ``(xi, y)`` can move iff ``diag & (below | side) | along``
    (MODEL.md section 2's table) over the sites' freedom, and each of those
    is a word of ``occ`` read at an offset: ``(x + 2s, y)`` is ``xi + s``,
    ``(x + s, y - 1)`` and ``(x - s, y - 1)`` are ``xi + (y & 1) - 1`` and
    ``xi + (y & 1)`` (by leaning), ``(x, y - 2)`` is ``xi``.  Only the row's
    first and last sites have neighbours across the periodic boundary, where
    the offsets read the next or previous row: those two are decided one by one.
    """
    occ = bits[0]
    at = y * W2 + 64 * c
    right = _chunk(bits[1], at) & cw
    left = _chunk(bits[2], at) & cw
    side_r = ~_chunk(occ, at + 1)
    side_l = ~_chunk(occ, at - 1)
    lo = hi = below = np.uint64(0)
    if y >= 1:
        p = y & 1
        lo = ~_chunk(occ, at - W2 + p - 1)   # xi + p - 1: diag of the left-leaning
        hi = ~_chunk(occ, at - W2 + p)       # xi + p: diag of the right-leaning
        if y >= 2:
            below = ~_chunk(occ, at - 2 * W2)
    mov = right & ((hi & (below | side_r)) | lo) | left & ((lo & (below | side_l)) | hi)
    for xi in (0, W2 - 1):  # across the boundary: one by one
        b = xi - 64 * c
        if 0 <= b < 64 and cw & (U1 << np.uint64(b)) != 0:
            s = 1 if right & (U1 << np.uint64(b)) != 0 else -1
            if first_move(occ, 2 * xi + (y & 1), y, s, W, W2) != NO_MOVE:
                mov |= U1 << np.uint64(b)
            else:
                mov &= ~(U1 << np.uint64(b))
    return mov, right


@inline_once
def take_row(y, cands, NW, NS, bits, W, W2, buf):
    """Empty row ``y``'s candidates; list the movable ones in ``buf`` as
    ``xi << 1 | (s > 0)``, by ascending ``x`` (MODEL.md's ``M``); return how many."""
    cand, csum, rowbits = cands
    rowbits[np.uintp(y >> 6)] &= ~(U1 << np.uint64(y & 63))
    m = 0
    for si in range(y * NS, y * NS + NS):
        sw = csum[np.uintp(si)]
        csum[np.uintp(si)] = 0
        while sw != 0:
            w = (si - y * NS) * 64 + np.int64(trailing_zeros(sw))
            sw &= sw - U1
            cw = cand[np.uintp(y * NW + w)]
            cand[np.uintp(y * NW + w)] = 0
            mov, right = _movable_word(y, w, cw, bits, W, W2)
            while mov != 0:
                b = np.int64(trailing_zeros(mov))
                mov &= mov - U1
                buf[np.uintp(m)] = (w * 64 + b) << 1 | (1 if right & (U1 << np.uint64(b)) else 0)
                m += 1
    return m


@inline_once
def _wake(xi, y, low_a, low_b, cands, W2, NW, NS):
    """Make the dimer with lower site ``(xi, y)`` (index in its row), if it has one
    in ``low_a`` or ``low_b`` (the leaning bitmaps it may be in), a candidate:
    whether it can move is left to the sweep that reaches its row, which checks
    anyway.  Without branches (whether a dimer is there is random, so a branch
    mispredicts): a bit of 0 sets nothing.  Rows ``H`` and ``H + 1`` exist and
    hold nothing (:func:`rows_allocated`), so a wake above the top needs no test.
    """
    cand, csum, rowbits = cands
    i = np.uintp(y * W2 + xi)
    t = ((low_a[i >> 6] | low_b[i >> 6]) >> np.uint64(i & 63)) & U1
    cand[np.uintp(y * NW + (xi >> 6))] |= t << np.uint64(xi & 63)
    csum[np.uintp(y * NS + (xi >> 12))] |= t << np.uint64((xi >> 6) & 63)
    rowbits[np.uintp(y >> 6)] |= t << np.uint64(y & 63)


def _freed(ai, b, bits, cands, W2, NW, NS):
    """Site ``ai`` of row ``b`` (index in its row) became free: every dimer that
    needs it may now move.

    A dimer with lower site ``(x, y)`` needs ``(x, y-2)``, ``(x±1, y-1)`` and
    ``(x+2s, y)``, so those needing ``(a, b)`` have their lower site at
    ``(a, b+2)``, ``(a±1, b+1)``, or ``(a∓2, b)`` with ``s = ±1``.  In row
    ``b + 1`` the columns ``a - 1`` and ``a + 1`` have the indices
    ``ai + (b & 1) - 1`` and ``ai + (b & 1)``.
    """
    p = b & 1
    rgt, lft = bits[1], bits[2]
    _wake(ai, b + 2, rgt, lft, cands, W2, NW, NS)
    _wake(wrap(ai + p - 1, W2), b + 1, rgt, lft, cands, W2, NW, NS)
    _wake(wrap(ai + p, W2), b + 1, rgt, lft, cands, W2, NW, NS)
    _wake(wrap(ai - 1, W2), b, rgt, rgt, cands, W2, NW, NS)
    _wake(wrap(ai + 1, W2), b, lft, lft, cands, W2, NW, NS)


freed_inline = inline_once(_freed)  # for apply_move, the hot path
_freed_at = nogc(_freed)


@nogc
def freed(a, b, bits, cands, W, W2, NW, NS):
    """Site ``(a, b)`` became free: :func:`_freed` by its column ``a``."""
    _freed_at(wrap(a, W) >> 1, b, bits, cands, W2, NW, NS)


@nogc
def add_movable(bits, cands, W):
    """Make every dimer a candidate (the first sweep tests them, 64 at a time)."""
    W2 = W // 2
    NW, NS = words(W)
    rgt, lft = bits[1], bits[2]
    for w in range(rgt.shape[0]):
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y = i // W2
            add_candidate(i - y * W2, y, cands, NW, NS)


@nogc
def next_row(rowbits, y, H):
    """The lowest row ``>= y`` with a candidate, or -1."""
    if y >= H:
        return -1
    w = y >> 6
    bits = rowbits[w] & (ALL << np.uint64(y & 63))
    while bits == 0:
        w += 1
        if w >= rowbits.shape[0]:
            return -1
        bits = rowbits[w]
    return w * 64 + np.int64(trailing_zeros(bits))


# -- deposition (MODEL.md section 5) --------------------------------------------

@nogc
def deposit(bits, W, H0, p_right, rs, row, track, owner, dim, ext, int_of, pid):
    """Fill rows ``0..H0-1``; return the number of dimers placed.

    ``row`` (``W2`` entries) is scratch.  With ``track``, the dimers are
    numbered internally by position (rows, then columns), so that neighbours
    on the lattice are neighbours in memory (the deposition's own order is
    shuffled within each row): ``ext[i]`` is the persistent id (deposition
    order) of internal dimer ``i``, ``int_of`` the inverse, ``dim`` their
    records and ``owner`` their sites; ``pid`` (``W2`` entries) is scratch.
    """
    W2 = W // 2
    occ = bits[0]
    n = 0
    c = 0
    for y in range(H0):
        p = y & 1
        for i in range(W2):  # the row's sites by index: x = 2 i + p
            row[i] = i
        shuffle(row, W2, rs)
        for i in range(W2):
            xi = row[i]
            lo = np.uintp(y * W2 + xi)
            if has(occ, lo):
                continue
            s = 1 if draw(rs) < p_right else -1
            up = np.uintp((y + 1) * W2 + wrap(xi + p - (1 if s < 0 else 0), W2))  # (x + s, y + 1)
            if not has(occ, up):
                put(occ, lo)
                put(occ, up)
                put(bits[1] if s > 0 else bits[2], lo)
                if track:
                    pid[xi] = n
                n += 1
        if track:  # the row's new dimers (the only lower sites on it yet), by ascending x
            for xi in range(W2):
                s = lean(bits, np.uintp(y * W2 + xi))
                if s != 0:
                    x = 2 * xi + (y & 1)
                    set_ids(x, y, s, c, owner, W, W2)
                    dim[c * N_FIELDS + X] = x
                    dim[c * N_FIELDS + Y] = y
                    dim[c * N_FIELDS + S] = s
                    dim[c * N_FIELDS + EVENT] = -1
                    ext[c] = pid[xi]
                    int_of[pid[xi]] = c
                    c += 1
    return n


@nogc
def load_dimers(bits, x, y, s, W):
    """Cover the sites of the dimers ``x, y, s`` in ``bits``."""
    W2 = W // 2
    for d in range(x.shape[0]):
        place(x[d], y[d], s[d], bits, W, W2)


@nogc
def cover_all(owner, dim, n, W):
    """Write dimers ``0..n-1`` (records already filled) on their sites in ``owner``."""
    W2 = W // 2
    for d in range(n):
        set_ids(dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], d,
                owner, W, W2)


@kernel
def column_tops(bits, W):
    """Per column, 1 + the highest row covered by a dimer (0 if none)."""
    W2 = W // 2
    rgt, lft = bits[1], bits[2]
    top = np.zeros(W, np.int64)
    for w in range(rgt.shape[0]):
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y = i // W2
            x = 2 * (i - y * W2) + (y & 1)
            if y + 1 > top[x]:
                top[x] = y + 1
            xu = wrap(x + (1 if has(rgt, i) else -1), W)
            if y + 2 > top[xu]:
                top[xu] = y + 2
    return top


@kernel
def column_tops_from(bits, W, cols, start):
    """Per column in ``cols``: 1 + the highest row ``<= start`` covered by a dimer (0 if none)."""
    W2 = W // 2
    out = np.zeros(cols.shape[0], np.int64)
    for i in range(cols.shape[0]):
        x = cols[i]
        y = start[i]
        if (x + y) & 1:
            y -= 1
        while y >= 0 and dimer_at(bits, x, y, W, W2)[2] == 0:
            y -= 2
        out[i] = y + 1 if y >= 0 else 0
    return out


@kernel
def lower_sites(bits, W, n):
    """``x, y, s`` of every dimer, by row, then column."""
    W2 = W // 2
    rgt, lft = bits[1], bits[2]
    x, y, s = np.empty(n, np.int32), np.empty(n, np.int32), np.empty(n, np.int32)
    d = 0
    for w in range(rgt.shape[0]):
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y[d] = i // W2
            x[d] = 2 * (i - y[d] * W2) + (y[d] & 1)
            s[d] = 1 if has(rgt, i) else -1
            d += 1
    return x, y, s


# -- relaxation (MODEL.md section 6) --------------------------------------------

@inline_once
def apply_move(xi, y, s, code, bits, cands, track, ids, event, n_moved, W, W2, NW, NS):
    """Move the dimer with lower site ``(xi, y)`` by its first allowed move ``code``;
    return the number of dimers in ``moved``.

    Sites by their index in the row: rows ``y - 1`` and ``y + 1`` have the same
    parity, so column ``x + s`` has the same index ``iu`` in both (``ib`` for
    ``x - s``); ``x + 2s`` in row ``y`` is ``xi + s``.
    """
    occ = bits[0]
    low = bits[1] if s > 0 else bits[2]
    p = y & 1
    iu = wrap(xi + p - (1 if s < 0 else 0), W2)
    if code == DROP:  # new lower site (li, ly), new upper (ui, ly + 1)
        ly, li, ui = y - 2, xi, iu
    elif code == ALONG:
        ly, li, ui = y - 1, wrap(xi + p - (1 if s > 0 else 0), W2), xi
    else:
        ly, li, ui = y - 1, iu, wrap(xi + s, W2)
    if is_candidate(xi, y, cands[0], NW):  # re-added by an earlier move of this row: it leaves
        remove_candidate(xi, y, cands, NW, NS)
    old = np.uintp(y * W2 + xi)
    drop(low, old)
    drop(occ, old)
    drop(occ, np.uintp((y + 1) * W2 + iu))
    new = np.uintp(ly * W2 + li)
    put(occ, new)
    put(occ, np.uintp((ly + 1) * W2 + ui))
    put(low, new)
    if track:
        owner, dim, moved = ids
        x, nx = 2 * xi + p, 2 * li + (ly & 1)
        d = owner[old] >> 2
        set_ids(x, y, s, FREE, owner, W, W2)
        dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y] = nx, ly
        set_ids(nx, ly, s, d, owner, W, W2)
        if dim[d * N_FIELDS + EVENT] != event:
            dim[d * N_FIELDS + EVENT] = event
            moved[n_moved] = d
            n_moved += 1
    # The freed sites: the old upper one, and the old lower one unless sliding along
    # made it the new upper one.  A loop, so that numba inlines one copy of freed.
    for j in range(1 if code == ALONG else 2):
        freed_inline(iu if j == 0 else xi, y + 1 - j, bits, cands, W2, NW, NS)
    add_candidate(li, ly, cands, NW, NS)  # the sweep that reaches its row tests it
    return n_moved


@nogc
def relax(bits, cands, track, ids, W, H, max_sweeps, rs, buf, event):
    """Sweeps until one moves nothing, or ``max_sweeps`` of them (<= 0: no cap).

    Returns ``(moves, sweeps, n_moved)``; with ``track``, ``moved[:n_moved]``
    lists the dimers moved at least once, each once (their EVENT field set to
    ``event``).
    """
    W2 = W // 2
    NW, NS = words(W)
    rowbits = cands[2]
    moves = 0
    sweeps = 0
    n_moved = 0
    while max_sweeps <= 0 or sweeps < max_sweeps:
        applied = 0
        y = next_row(rowbits, 0, H)
        while y >= 0:
            m = take_row(y, cands, NW, NS, bits, W, W2, buf)
            shuffle(buf, m, rs)
            for i in range(m):
                xi = buf[i] >> 1
                s = 1 if buf[i] & 1 else -1
                # A move lands below the row, so each entry's dimer is still there.
                code = first_move(bits[0], 2 * xi + (y & 1), y, s, W, W2)
                if code != NO_MOVE:
                    n_moved = apply_move(xi, y, s, code, bits, cands, track, ids, event,
                                         n_moved, W, W2, NW, NS)
                    applied += 1
            y = next_row(rowbits, y + 1, H)
        if applied == 0:
            break
        moves += applied
        sweeps += 1
    return moves, sweeps, n_moved


# -- one step (MODEL.md section 7) ------------------------------------------------

@nogc
def _entry(x, y, s):
    """A cluster entry: dimer ``(x, y, s)`` packed in an int64 (no division to unpack)."""
    return np.int64(y) << 32 | np.int64(x) << 1 | (1 if s > 0 else 0)


@nogc
def _lower_of(e):
    """``(x, y, s)`` of a cluster entry."""
    return (e >> 1) & 0x7FFFFFFF, e >> 32, 1 if e & 1 else -1


@nogc
def _tag_site(x, y, bits, W, W2, cluster, n):
    """Tag the dimer covering ``(x, y)``, if any not yet tagged; return the count.

    A tagged dimer's leaning bit is cleared (its sites stay covered), so that
    its sites no longer name it: that is its mark.
    """
    x0, y0, s = dimer_at(bits, x, y, W, W2)
    if s == 0:
        return n
    if n < cluster.shape[0]:  # else the caller grows ``cluster`` and tags again
        drop(bits[1] if s > 0 else bits[2], site(x0, y0, W, W2))
        cluster[n] = _entry(x0, y0, s)
    return n + 1


@nogc
def tag(bits, W, H, xc, yc, new_off, push_x, push_y, cluster):
    """Tag the lifted cluster into ``cluster``; return its size and its top.

    Starts from the object's newly occupied sites ``(xc, yc) + new_off`` and
    follows ``site + push`` from every tagged dimer.  The top is the highest
    row a lifted dimer would reach.  The tagged dimers' leaning bits are
    cleared: :func:`lift` moves them, :func:`untag` puts them back.  A size
    beyond ``len(cluster)`` says that ``cluster`` was too short: untag, grow
    it, tag again.
    """
    W2 = W // 2
    n = 0
    for i in range(new_off.shape[0]):
        y = yc + new_off[i, 1]
        if y < H:
            n = _tag_site(xc + new_off[i, 0], y, bits, W, W2, cluster, n)
    head = 0
    top = -1
    while head < min(n, cluster.shape[0]):
        x, y, s = _lower_of(cluster[head])
        head += 1
        if y + 1 + push_y > top:
            top = y + 1 + push_y
        for k in range(2):
            ty = y + k + push_y
            if ty < H:
                n = _tag_site(x + k * s + push_x, ty, bits, W, W2, cluster, n)
    return n, top


@nogc
def untag(bits, W, cluster, n):
    """Undo :func:`tag` (a refused step changes nothing)."""
    W2 = W // 2
    for i in range(min(n, cluster.shape[0])):
        x, y, s = _lower_of(cluster[i])
        put(bits[1] if s > 0 else bits[2], site(x, y, W, W2))


@nogc
def lift(bits, cands, track, ids, lifted, W, H, xc, yc, freed_off, new_off, push_x, push_y,
         cluster, n):
    """Move the object and the tagged cluster by the push vector, all at once.

    The object is kept as its edges: ``freed_off`` (``O \\ (O + push)``) and
    ``new_off`` (``(O + push) \\ O``), offsets from the old centre.  With
    ``track``, ``lifted[:n]`` gets the lifted dimers' ids.
    """
    W2 = W // 2
    NW, NS = words(W)
    owner, dim = ids[0], ids[1]
    for i in range(n):  # their rows change: leave the candidates first
        x, y, s = _lower_of(cluster[i])
        if is_candidate(x >> 1, y, cands[0], NW):
            remove_candidate(x >> 1, y, cands, NW, NS)
        drop(bits[0], site(x, y, W, W2))
        drop(bits[0], site(x + s, y + 1, W, W2))
        if track:
            lifted[i] = owner[site(x, y, W, W2)] >> 2
            set_ids(x, y, s, FREE, owner, W, W2)
    for i in range(freed_off.shape[0]):
        fs = site(xc + freed_off[i, 0], yc + freed_off[i, 1], W, W2)
        drop(bits[0], fs)
        if track:
            owner[fs] = FREE
    for i in range(n):
        x, y, s = _lower_of(cluster[i])
        x, y = wrap(x + push_x, W), y + push_y
        place(x, y, s, bits, W, W2)
        cluster[i] = _entry(x, y, s)
        if track:
            d = lifted[i]
            dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y] = x, y
            set_ids(x, y, s, d, owner, W, W2)
    for i in range(new_off.shape[0]):
        ns = site(xc + new_off[i, 0], yc + new_off[i, 1], W, W2)
        put(bits[0], ns)
        if track:
            owner[ns] = OBJECT
    # Only sites left behind can free anyone; most are covered again at once.
    for i in range(n):
        x, y, s = _lower_of(cluster[i])
        add_candidate(x >> 1, y, cands, NW, NS)  # tested by the sweep, 64 at a time
        for k in range(2):
            fx, fy = x + k * s - push_x, y + k - push_y
            if not has(bits[0], site(fx, fy, W, W2)):
                freed(fx, fy, bits, cands, W, W2, NW, NS)
    for i in range(freed_off.shape[0]):
        x, y = xc + freed_off[i, 0], yc + freed_off[i, 1]
        if not has(bits[0], site(x, y, W, W2)):
            freed(x, y, bits, cands, W, W2, NW, NS)


# -- the configuration's text (MODEL.md section 10) ---------------------------------

@kernel
def row_major_order(x, y):
    """The indices that sort ``(y, x)`` pairs (non-negative) by ``y``, then ``x``.

    Two stable counting sorts (by ``x``, then by ``y``): O(n + max x + max y),
    where a comparison sort of a large bed costs more than hashing it.
    """
    n = x.shape[0]
    by_x = np.empty(n, np.int64)
    out = np.empty(n, np.int64)
    if n == 0:
        return out
    for keys, src, dst in ((x, np.arange(n), by_x), (y, by_x, out)):
        count = np.zeros(keys.max() + 2, np.int64)
        for i in range(n):
            count[keys[i] + 1] += 1
        for k in range(1, count.shape[0]):
            count[k] += count[k - 1]
        for i in range(n):
            j = src[i]
            dst[count[keys[j]]] = j
            count[keys[j]] += 1
    return out


@nogc
def _write_int(buf, at, v):
    """Write ``v`` in decimal at ``buf[at:]``; return the position after it.

    Unsigned division by 10, which LLVM turns into a multiplication (signed
    floor division keeps a sign fix-up per digit): hashing a large bed
    writes tens of millions of numbers.
    """
    if v < 0:
        buf[at] = 45  # '-'
        at += 1
        v = -v
    u = np.uint64(v)
    digits = 1
    t = u
    while t >= 10:
        t //= np.uint64(10)
        digits += 1
    for k in range(digits - 1, -1, -1):
        buf[at + k] = 48 + u % np.uint64(10)
        u //= np.uint64(10)
    return at + digits


#: The longest line ``"{x} {y} {s}\n"`` of int32 values.
MAX_LINE = 11 + 1 + 11 + 1 + 2 + 1


@nogc
def config_text(x, y, s, order, start, buf):
    """Write the lines ``"{x} {y} {s}\\n"`` of dimers ``order[start:]`` into ``buf``
    while they surely fit; return ``(next start, bytes written)``."""
    at = 0
    i = start
    while i < order.shape[0] and at + MAX_LINE <= buf.shape[0]:
        d = order[i]
        at = _write_int(buf, at, x[d])
        buf[at] = 32
        at = _write_int(buf, at + 1, y[d])
        buf[at] = 32
        at = _write_int(buf, at + 1, s[d])
        buf[at] = 10
        at += 1
        i += 1
    return i, at


@nogc
def config_text_bits(bits, W, start, buf):
    """Write the lines ``"{x} {y} {s}\\n"`` of the dimers whose lower sites are in
    words ``start, start + 1, ...`` of the leaning bitmaps into ``buf``, in
    ``(y, x)`` order (site order is that order), while they surely fit; return
    ``(next word, bytes written)``."""
    W2 = W // 2
    rgt, lft = bits[1], bits[2]
    at = 0
    w = start
    while w < rgt.shape[0] and at + 64 * MAX_LINE <= buf.shape[0]:
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y = i // W2
            at = _write_int(buf, at, 2 * (i - y * W2) + (y & 1))
            buf[at] = 32
            at = _write_int(buf, at + 1, y)
            buf[at] = 32
            at = _write_int(buf, at + 1, 1 if has(rgt, i) else -1)
            buf[at] = 10
            at += 1
        w += 1
    return w, at
