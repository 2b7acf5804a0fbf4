"""The candidates: the set of dimers that may be movable (:mod:`.kernels`), the
events that add to it, and a sweep's test of a row's candidates, 64 at a time."""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ._numba import inline_once, inner, nogc
from .sites import ALL, NO_MOVE, U1, first_move, row_bits, wrap, wrap_if


@nogc
def words(W):
    """``(NW, NS)``: candidate words and summary words a row."""
    nw = ((W >> 1) + 63) >> 6
    return nw, (nw + 63) >> 6


@inner
def is_candidate(xi, y, cand, NW):
    return cand[np.uintp(y * NW + (xi >> 6))] & (U1 << np.uint64(xi & 63)) != 0


@inner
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


@inner
def remove_candidate(xi, y, cands, NW, NS):
    cand, csum, rowbits = cands
    w = xi >> 6
    cw = np.uintp(y * NW + w)  # unsigned, as in add_candidate
    cand[cw] &= ~(U1 << np.uint64(xi & 63))
    if cand[cw] != 0:
        return
    sw = np.uintp(y * NS + (w >> 6))
    csum[sw] &= ~(U1 << np.uint64(w & 63))
    row = np.uintp(y * NS)
    for i in range(NS):
        if csum[row + np.uintp(i)] != 0:
            return
    rowbits[np.uintp(y >> 6)] &= ~(U1 << np.uint64(y & 63))


@inner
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
def _movable_word(y, c, cw, bits, W, W2, R):
    """Which of the candidates ``cw`` (a word of row ``y``'s candidate bits, the
    sites ``xi = 64 c ...``) can move now, 64 at a time.

    A dimer at ``(xi, y)`` can move iff ``diag & (below | side) | along``
    (MODEL.md section 2's table) over the sites' freedom, and each of those
    is a word of ``occ`` read at an offset: ``(x + 2s, y)`` is ``xi + s``,
    ``(x + s, y - 1)`` and ``(x - s, y - 1)`` are ``xi + (y & 1) - 1`` and
    ``xi + (y & 1)`` (by leaning), ``(x, y - 2)`` is ``xi``.  Only the row's
    first and last sites have neighbours across the periodic boundary, where
    the offsets read a neighbouring row or its padding: those two are decided one
    by one.
    """
    occ = bits[0]
    at = y * R + 64 * c
    right = _chunk(bits[1], at) & cw
    left = _chunk(bits[2], at) & cw
    side_r = ~_chunk(occ, at + 1)
    side_l = ~_chunk(occ, at - 1)
    lo = hi = below = np.uint64(0)
    if y >= 1:
        p = y & 1
        lo = ~_chunk(occ, at - R + p - 1)   # xi + p - 1: diag of the left-leaning
        hi = ~_chunk(occ, at - R + p)       # xi + p: diag of the right-leaning
        if y >= 2:
            below = ~_chunk(occ, at - 2 * R)
    mov = right & ((hi & (below | side_r)) | lo) | left & ((lo & (below | side_l)) | hi)
    if c == 0 or c == (W2 - 1) >> 6:  # the words of the first and last sites
        for xi in (0, W2 - 1):  # across the boundary: one by one
            b = xi - 64 * c
            if 0 <= b < 64 and cw & (U1 << np.uint64(b)) != 0:
                s = 1 if right & (U1 << np.uint64(b)) != 0 else -1
                if first_move(occ, 2 * xi + (y & 1), y, s, W, R) != NO_MOVE:
                    mov |= U1 << np.uint64(b)
                else:
                    mov &= ~(U1 << np.uint64(b))
    return mov, right


@inline_once
def take_row(y, cands, NW, NS, bits, W, W2, R, buf):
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
            mov, right = _movable_word(y, w, cw, bits, W, W2, R)
            while mov != 0:
                b = np.int64(trailing_zeros(mov))
                mov &= mov - U1
                buf[np.uintp(m)] = (w * 64 + b) << 1 | (1 if right & (U1 << np.uint64(b)) else 0)
                m += 1
    return m


@inline_once
def _wake(xi, y, low_a, low_b, cands, R, NW, NS):
    """Make the dimer with lower site ``(xi, y)`` (index in its row), if it has one
    in ``low_a`` or ``low_b`` (the leaning bitmaps it may be in), a candidate:
    whether it can move is left to the sweep that reaches its row, which checks
    anyway.  Without branches (whether a dimer is there is random, so a branch
    mispredicts): a bit of 0 sets nothing.  Rows ``H`` and ``H + 1`` exist and
    hold nothing (:func:`rows_allocated`), so a wake above the top needs no test.
    """
    cand, csum, rowbits = cands
    i = np.uintp(y * R + xi)
    t = ((low_a[i >> 6] | low_b[i >> 6]) >> np.uint64(i & 63)) & U1
    cand[np.uintp(y * NW + (xi >> 6))] |= t << np.uint64(xi & 63)
    csum[np.uintp(y * NS + (xi >> 12))] |= t << np.uint64((xi >> 6) & 63)
    rowbits[np.uintp(y >> 6)] |= t << np.uint64(y & 63)


def _freed(ai, b, bits, cands, W2, R, NW, NS, edge):
    """Site ``ai`` of row ``b`` (index in its row) became free: every dimer that
    needs it may now move.  Unless ``edge``, ``ai`` is not a row's first or last
    site, and no index here wraps.

    A dimer with lower site ``(x, y)`` needs ``(x, y-2)``, ``(x±1, y-1)`` and
    ``(x+2s, y)``, so those needing ``(a, b)`` have their lower site at
    ``(a, b+2)``, ``(a±1, b+1)``, or ``(a∓2, b)`` with ``s = ±1``.  In row
    ``b + 1`` the columns ``a - 1`` and ``a + 1`` have the indices
    ``ai + (b & 1) - 1`` and ``ai + (b & 1)``.
    """
    p = b & 1
    rgt, lft = bits[1], bits[2]
    _wake(ai, b + 2, rgt, lft, cands, R, NW, NS)
    _wake(wrap_if(ai + p - 1, W2, edge), b + 1, rgt, lft, cands, R, NW, NS)
    _wake(wrap_if(ai + p, W2, edge), b + 1, rgt, lft, cands, R, NW, NS)
    _wake(wrap_if(ai - 1, W2, edge), b, rgt, rgt, cands, R, NW, NS)
    _wake(wrap_if(ai + 1, W2, edge), b, lft, lft, cands, R, NW, NS)


_freed_at = inline_once(_freed)


@inner
def _at(bits, row, xi, R):
    """Bit ``xi`` (index in its row) of row ``row`` of the bitmap ``bits``, as 0 or 1."""
    i = np.uintp(row * R + xi)
    return (bits[i >> 6] >> np.uint64(i & 63)) & U1


@inner
def _mark(xi, y, t, cand, csum, NW, NS):
    """Set the candidate bit of ``(xi, y)`` and its word's summary bit to ``t`` (0 or
    1; 0 sets nothing); the row's bit is the caller's."""
    cand[np.uintp(y * NW + (xi >> 6))] |= t << np.uint64(xi & 63)
    csum[np.uintp(y * NS + (xi >> 12))] |= t << np.uint64((xi >> 6) & 63)


@inline_once
def moved_away(xi, y, s, lower_freed, bits, cands, W2, R, NW, NS, edge):
    """The dimer with lower site ``(xi, y)`` and leaning ``s`` left its upper site and,
    if ``lower_freed`` (1, else 0: it slid along its axis onto it), its lower site:
    every dimer that needs one of them may now move.  Unless ``edge``, ``xi`` is
    at least two sites from either end of its row, and no index here wraps.

    :func:`_freed` of both sites names ten lower sites, of which three are the same
    twice or the freed upper site itself; these are the seven others, in rows ``y``
    to ``y + 3``, and the four rows' bits are set in one go.  With ``x`` the column
    and ``u = x + s``: ``(x, y + 2)``, ``(x + 2s, y + 2)``, ``(u, y + 3)`` (any leaning;
    they need the upper site), ``(u + 2s, y + 1)`` (leaning ``-s``), ``(x - s, y + 1)``
    (leaning ``s``, or any if the lower site is free), and if it is, ``(x - 2, y)``
    (leaning right) and ``(x + 2, y)`` (leaning left).
    """
    cand, csum, rowbits = cands
    rgt, lft = bits[1], bits[2]
    same, other = (rgt, lft) if s > 0 else (lft, rgt)
    p = y & 1
    iu = wrap_if(xi + p - (1 if s < 0 else 0), W2, edge)   # column x + s in rows y +- 1
    ib = wrap_if(xi + p - (1 if s > 0 else 0), W2, edge)   # column x - s
    keep = np.uint64(lower_freed)
    t = _at(rgt, y + 2, xi, R) | _at(lft, y + 2, xi, R)
    _mark(xi, y + 2, t, cand, csum, NW, NS)
    i2 = wrap_if(xi + s, W2, edge)
    t2 = _at(rgt, y + 2, i2, R) | _at(lft, y + 2, i2, R)
    _mark(i2, y + 2, t2, cand, csum, NW, NS)
    t3 = _at(rgt, y + 3, iu, R) | _at(lft, y + 3, iu, R)
    _mark(iu, y + 3, t3, cand, csum, NW, NS)
    iw = wrap_if(iu + s, W2, edge)
    t1 = _at(other, y + 1, iw, R)
    _mark(iw, y + 1, t1, cand, csum, NW, NS)
    tb = _at(same, y + 1, ib, R) | (_at(other, y + 1, ib, R) & keep)
    _mark(ib, y + 1, tb, cand, csum, NW, NS)
    il, ir = wrap_if(xi - 1, W2, edge), wrap_if(xi + 1, W2, edge)
    tl = _at(rgt, y, il, R) & keep
    _mark(il, y, tl, cand, csum, NW, NS)
    tr = _at(lft, y, ir, R) & keep
    _mark(ir, y, tr, cand, csum, NW, NS)
    rows = (tl | tr) | (t1 | tb) << U1 | (t | t2) << np.uint64(2) | t3 << np.uint64(3)
    sh = np.uint64(y & 63)
    rowbits[np.uintp(y >> 6)] |= rows << sh
    if sh > 60:  # rows y + 1 .. y + 3 may be in the next word
        rowbits[np.uintp((y >> 6) + 1)] |= rows >> (np.uint64(64) - sh)


@inner
def freed(a, b, bits, cands, W, W2, R, NW, NS):
    """Site ``(a, b)`` became free: :func:`_freed` by its column ``a``."""
    ai = wrap(a, W) >> 1
    if 1 <= ai < W2 - 1:  # every neighbour is in the row
        _freed_at(ai, b, bits, cands, W2, R, NW, NS, False)
    else:
        _freed_at(ai, b, bits, cands, W2, R, NW, NS, True)


@nogc
def add_movable(bits, cands, W):
    """Make every dimer a candidate (the first sweep tests them, 64 at a time):
    row by row, a word of the leaning bitmaps at a time."""
    W2, R = W // 2, row_bits(W)
    NW, NS = words(W)
    cand, csum, rowbits = cands
    last = ALL if W2 & 63 == 0 else (U1 << np.uint64(W2 & 63)) - U1  # the row's last word
    for y in range(cand.shape[0] // NW):
        for c in range(NW):
            at = y * R + 64 * c
            word = (_chunk(bits[1], at) | _chunk(bits[2], at)) & (last if c == NW - 1 else ALL)
            if word != 0:
                cand[np.uintp(y * NW + c)] |= word
                csum[np.uintp(y * NS + (c >> 6))] |= U1 << np.uint64(c & 63)
                rowbits[np.uintp(y >> 6)] |= U1 << np.uint64(y & 63)


@inner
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
