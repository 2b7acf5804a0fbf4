"""Numba kernels of the fast engine: flat arrays and scalars in, nothing else.

Layout (shared by every kernel):

- ``owner``: int32 over the lattice's sites, ``y * W2 + (x >> 1)`` with
  ``W2 = W // 2`` (only ``x + y`` even is a site, so each row has ``W2``):
  ``FREE``, ``OBJECT``, or for a dimer ``d`` covering the site
  ``d << 2 | upper << 1 | (s > 0)`` (:func:`cover`).  Which site of which
  leaning a site is, is then known without reading the dimer's record.
- ``dim``: one int32 record of ``N_FIELDS`` fields per dimer, flat: field ``F``
  of dimer ``d`` is ``dim[d * N_FIELDS + F]``: its lower site, its leaning, and
  the last event (a step's tagging, a relaxation's move) that touched it.
  Four records share a cache line.
- the candidates, ``cands = (cand, csum, rowbits)``: a superset of the
  movable dimers, as one bit per site at each candidate's lower site
  (``cand``: ``NW = ceil(W2 / 64)`` words a row), a summary bit per non-zero
  word (``csum``: ``NS = ceil(NW / 64)`` words a row) and a bit per row that
  has any (``rowbits``).  A row's candidates so come in ascending ``x``, as
  MODEL.md's ``M`` is listed, at the cost of the words that hold them.  A
  dimer can only become movable when one of the sites it needs becomes free
  or when it moves itself, so only those dimers are checked, and added if
  movable then; a sweep checks a row's candidates again when it reaches the
  row (other moves may have blocked them) and drops those that cannot move.
  A relaxation so costs what it moves, not what the lattice holds.

Semantics are MODEL.md's to the last random draw; see
:mod:`tetrisdrag.engines.reference` for the literal reading.
"""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ...model import FREE, OBJECT
from ._numba import inline_once, kernel, nogc

U1 = np.uint64(1)
ALL = np.uint64(0xFFFFFFFFFFFFFFFF)
NO_MOVE, DROP, ALONG, ACROSS = 0, 1, 2, 3

# Fields of a dimer's record: lower site (X, Y), leaning S; EVENT, the id of
# the last tagging or relaxation that touched it (ids are never reused, so
# one field marks both what a step tagged and what a relaxation moved).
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
def is_free(owner, x, y, W, W2):
    """Free: not a dimer, not the object, not the floor (MODEL.md 1-2)."""
    return y >= 0 and owner[site(x, y, W, W2)] == FREE


@nogc
def first_move(owner, x, y, s, W, W2):
    """The first allowed falling move (MODEL.md section 2's table), or NO_MOVE."""
    diag = is_free(owner, x + s, y - 1, W, W2)  # needed by drop and by slide across
    if diag and is_free(owner, x, y - 2, W, W2):
        return DROP
    if is_free(owner, x - s, y - 1, W, W2):
        return ALONG
    if diag and is_free(owner, x + 2 * s, y, W, W2):
        return ACROSS
    return NO_MOVE


@nogc
def cover(d, upper, s):
    """The ``owner`` value of a site covered by dimer ``d`` (its upper site or not)."""
    return (d << 2) | (upper << 1) | (1 if s > 0 else 0)


@nogc
def move_of(owner, dim, d, W, W2):
    return first_move(owner, dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], W, W2)


# -- random numbers (MODEL.md section 4) --------------------------------------

@nogc
def shuffle(a, n, rng):
    for i in range(n - 1, 0, -1):
        j = int(rng.random() * (i + 1))
        t = a[i]
        a[i] = a[j]
        a[j] = t


# -- the candidates ----------------------------------------------------------------

@nogc
def words(W):
    """``(NW, NS)``: candidate words and summary words a row."""
    nw = ((W >> 1) + 63) >> 6
    return nw, (nw + 63) >> 6


@nogc
def is_candidate(xi, y, cand, NW):
    return cand[y * NW + (xi >> 6)] & (U1 << np.uint64(xi & 63)) != 0


@nogc
def add_candidate(xi, y, cands, NW, NS):
    """Make the dimer with lower site ``(2 xi or 2 xi + 1, y)`` a candidate."""
    cand, csum, rowbits = cands
    w = xi >> 6
    cand[y * NW + w] |= U1 << np.uint64(xi & 63)
    csum[y * NS + (w >> 6)] |= U1 << np.uint64(w & 63)
    rowbits[y >> 6] |= U1 << np.uint64(y & 63)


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
def take_row(y, cands, NW, NS, owner, W, W2, buf):
    """Empty row ``y``'s candidates; list the movable ones in ``buf`` as
    ``d << 2 | first move``, by ascending ``x`` (MODEL.md's ``M``); return how many."""
    cand, csum, rowbits = cands
    rowbits[y >> 6] &= ~(U1 << np.uint64(y & 63))
    m = 0
    for si in range(y * NS, y * NS + NS):
        sw = csum[si]
        csum[si] = 0
        while sw != 0:
            w = (si - y * NS) * 64 + np.int64(trailing_zeros(sw))
            sw &= sw - U1
            cw = cand[y * NW + w]
            cand[y * NW + w] = 0
            while cw != 0:
                xi = w * 64 + np.int64(trailing_zeros(cw))
                cw &= cw - U1
                o = owner[np.uintp(y * W2 + xi)]
                s = 1 if o & 1 else -1
                code = first_move(owner, 2 * xi + (y & 1), y, s, W, W2)
                if code != NO_MOVE:
                    buf[m] = (o >> 2) << 2 | code
                    m += 1
    return m


@nogc
def add_if_movable(xi, y, s, owner, cands, W, W2, NW, NS):
    """Add the dimer at lower site ``(xi, y)`` if it can move now; if it cannot,
    only a site it needs becoming free (or its own move) can change that, and
    either adds it again."""
    if not is_candidate(xi, y, cands[0], NW) and \
            first_move(owner, 2 * xi + (y & 1), y, s, W, W2) != NO_MOVE:
        add_candidate(xi, y, cands, NW, NS)


@inline_once
def _wake(x, y, need_s, owner, cands, W, W2, NW, NS, H):
    """Add the dimer with lower site ``(x, y)``, if any (of leaning ``need_s``
    unless that is 0), should it be able to move now."""
    if y < H:
        x = wrap(x, W)
        o = owner[site(x, y, W, W2)]
        if o >= 0 and o & 2 == 0:  # a dimer's lower site
            s = 1 if o & 1 else -1
            if need_s == 0 or s == need_s:
                add_if_movable(x >> 1, y, s, owner, cands, W, W2, NW, NS)


def _freed(a, b, owner, cands, W, W2, NW, NS, H):
    """Site ``(a, b)`` became free: every dimer that needs it may now move.

    A dimer with lower site ``(x, y)`` needs ``(x, y-2)``, ``(x±1, y-1)`` and
    ``(x+2s, y)``, so those needing ``(a, b)`` have their lower site at
    ``(a, b+2)``, ``(a±1, b+1)``, or ``(a∓2, b)`` with ``s = ±1``.
    """
    _wake(a, b + 2, 0, owner, cands, W, W2, NW, NS, H)
    _wake(a - 1, b + 1, 0, owner, cands, W, W2, NW, NS, H)
    _wake(a + 1, b + 1, 0, owner, cands, W, W2, NW, NS, H)
    _wake(a - 2, b, 1, owner, cands, W, W2, NW, NS, H)
    _wake(a + 2, b, -1, owner, cands, W, W2, NW, NS, H)


freed = nogc(_freed)
freed_inline = inline_once(_freed)  # for apply_move, the hot path


@nogc
def add_movable(n, owner, dim, cands, W):
    """Add every movable dimer of ``0..n-1``."""
    W2 = W // 2
    NW, NS = words(W)
    for d in range(n):
        y = dim[d * N_FIELDS + Y]
        add_if_movable(dim[d * N_FIELDS + X] >> 1, y, dim[d * N_FIELDS + S], owner, cands,
                       W, W2, NW, NS)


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
def deposit(owner, W, H0, p_right, rng, dim, ext, int_of, row, row_s):
    """Fill rows ``0..H0-1``; return the number of dimers placed.

    Dimers are numbered internally by position (rows, then columns), so that
    neighbours on the lattice are neighbours in memory: the deposition's own
    order is shuffled within each row.  ``ext[i]`` is the persistent id
    (deposition order) of internal dimer ``i``, ``int_of`` the inverse.  While
    its row is walked, a dimer's sites hold ``-3 - persistent id``; ``row`` and
    ``row_s`` (``W2`` entries each) are scratch.
    """
    W2 = W // 2
    n = 0
    for y in range(H0):
        for i in range(W2):
            row[i] = (y & 1) + 2 * i
        shuffle(row, W2, rng)
        first = n
        for i in range(W2):
            x = row[i]
            if owner[y * W2 + (x >> 1)] != FREE:
                continue
            s = 1 if rng.random() < p_right else -1
            up = site(x + s, y + 1, W, W2)
            if owner[up] == FREE:
                owner[y * W2 + (x >> 1)] = -3 - n
                owner[up] = -3 - n
                row_s[n - first] = s
                n += 1
        i = first
        for xi in range(W2):  # the row's new dimers, by ascending x
            o = owner[y * W2 + xi]
            if o <= -3:
                p = -3 - o
                s = row_s[p - first]
                x = 2 * xi + (y & 1)
                owner[y * W2 + xi] = cover(i, 0, s)
                owner[site(x + s, y + 1, W, W2)] = cover(i, 1, s)
                dim[i * N_FIELDS + X] = x
                dim[i * N_FIELDS + Y] = y
                dim[i * N_FIELDS + S] = s
                dim[i * N_FIELDS + EVENT] = -1
                ext[i] = p
                int_of[p] = i
                i += 1
    return n


@nogc
def cover_all(owner, dim, n, W):
    """Cover the sites of dimers ``0..n-1`` (records already filled)."""
    W2 = W // 2
    for d in range(n):
        _set_dimer(dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], d,
                   owner, W, W2)


@kernel
def column_tops(dim, W):
    """Per column, 1 + the highest row covered by a dimer (0 if none)."""
    top = np.zeros(W, np.int64)
    for d in range(dim.shape[0] // N_FIELDS):
        x, y = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y]
        if y + 1 > top[x]:
            top[x] = y + 1
        xu = wrap(x + dim[d * N_FIELDS + S], W)
        if y + 2 > top[xu]:
            top[xu] = y + 2
    return top


@kernel
def column_tops_from(owner, W, cols, start):
    """Per column in ``cols``: 1 + the highest row ``<= start`` covered by a dimer (0 if none)."""
    W2 = W // 2
    out = np.zeros(cols.shape[0], np.int64)
    for i in range(cols.shape[0]):
        x = cols[i]
        y = start[i]
        if (x + y) & 1:
            y -= 1
        while y >= 0 and owner[y * W2 + (x >> 1)] < 0:
            y -= 2
        out[i] = y + 1 if y >= 0 else 0
    return out


# -- relaxation (MODEL.md section 6) --------------------------------------------

@nogc
def _set_dimer(x, y, s, d, owner, W, W2):
    """Cover dimer ``d``'s sites, or free them if ``d`` is FREE."""
    owner[site(x, y, W, W2)] = FREE if d == FREE else cover(d, 0, s)
    owner[site(x + s, y + 1, W, W2)] = FREE if d == FREE else cover(d, 1, s)


@inline_once
def apply_move(d, code, owner, dim, cands, W, W2, NW, NS, H):
    """Move dimer ``d`` by its first allowed move ``code``."""
    x, y, s = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S]
    if is_candidate(x >> 1, y, cands[0], NW):  # re-added by an earlier move of this row: it leaves
        remove_candidate(x >> 1, y, cands, NW, NS)
    _set_dimer(x, y, s, FREE, owner, W, W2)
    if code == DROP:
        nx, ny = x, y - 2
    elif code == ALONG:
        nx, ny = wrap(x - s, W), y - 1
    else:
        nx, ny = wrap(x + s, W), y - 1
    dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y] = nx, ny
    _set_dimer(nx, ny, s, d, owner, W, W2)
    # The freed sites: the old upper one, and the old lower one unless sliding along
    # made it the new upper one.  A loop, so that numba inlines one copy of freed.
    for j in range(1 if code == ALONG else 2):
        freed_inline(x + s if j == 0 else x, y + 1 if j == 0 else y, owner, cands, W, W2,
                     NW, NS, H)
    add_if_movable(nx >> 1, ny, s, owner, cands, W, W2, NW, NS)


@nogc
def relax(owner, dim, cands, W, H, max_sweeps, rng, buf, event, moved):
    """Sweeps until one moves nothing, or ``max_sweeps`` of them (<= 0: no cap).

    Returns ``(moves, sweeps, n_moved)``; ``moved[:n_moved]`` lists the dimers
    moved at least once, each once (their EVENT field is set to ``event``).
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
            m = take_row(y, cands, NW, NS, owner, W, W2, buf)
            shuffle(buf, m, rng)
            for i in range(m):
                d = buf[i] >> 2
                # Until the row's first move, nothing has changed since take_row.
                code = buf[i] & 3 if i == 0 else move_of(owner, dim, d, W, W2)
                if code != NO_MOVE:
                    apply_move(d, code, owner, dim, cands, W, W2, NW, NS, H)
                    applied += 1
                    if dim[d * N_FIELDS + EVENT] != event:
                        dim[d * N_FIELDS + EVENT] = event
                        moved[n_moved] = d
                        n_moved += 1
            y = next_row(rowbits, y + 1, H)
        if applied == 0:
            break
        moves += applied
        sweeps += 1
    return moves, sweeps, n_moved


# -- one step (MODEL.md section 7) ------------------------------------------------

@nogc
def tag(owner, dim, W, H, xc, yc, new_off, push_x, push_y, event, cluster):
    """Tag the lifted cluster into ``cluster``; return its size and its top.

    Starts from the object's newly occupied sites ``(xc, yc) + new_off`` and
    follows ``site + push`` from every tagged dimer (its EVENT field set to
    ``event``).  The top is the highest row a lifted dimer would reach.
    """
    W2 = W // 2
    n = 0
    for i in range(new_off.shape[0]):
        y = yc + new_off[i, 1]
        if y < H:
            o = owner[site(xc + new_off[i, 0], y, W, W2)] >> 2
            if o >= 0 and dim[o * N_FIELDS + EVENT] != event:
                dim[o * N_FIELDS + EVENT] = event
                cluster[n] = o
                n += 1
    head = 0
    top = -1
    while head < n:
        d = cluster[head]
        head += 1
        x, y, s = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S]
        if y + 1 + push_y > top:
            top = y + 1 + push_y
        for k in range(2):
            ty = y + k + push_y
            if ty < H:
                o = owner[site(x + k * s + push_x, ty, W, W2)] >> 2
                if o >= 0 and dim[o * N_FIELDS + EVENT] != event:
                    dim[o * N_FIELDS + EVENT] = event
                    cluster[n] = o
                    n += 1
    return n, top


@nogc
def lift(owner, dim, cands, W, H, xc, yc, freed_off, new_off, push_x, push_y, cluster, n):
    """Move the object and the tagged cluster by the push vector, all at once.

    The object is kept as its edges: ``freed_off`` (``O \\ (O + push)``) and
    ``new_off`` (``(O + push) \\ O``), offsets from the old centre.
    """
    W2 = W // 2
    NW, NS = words(W)
    for i in range(n):  # their rows change: leave the candidates first
        d = cluster[i]
        x, y, s = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S]
        if is_candidate(x >> 1, y, cands[0], NW):
            remove_candidate(x >> 1, y, cands, NW, NS)
        _set_dimer(x, y, s, FREE, owner, W, W2)
    for i in range(freed_off.shape[0]):
        owner[site(xc + freed_off[i, 0], yc + freed_off[i, 1], W, W2)] = FREE
    for i in range(n):
        d = cluster[i]
        dim[d * N_FIELDS + X] = wrap(dim[d * N_FIELDS + X] + push_x, W)
        dim[d * N_FIELDS + Y] += push_y
        _set_dimer(dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], d, owner, W, W2)
    for i in range(new_off.shape[0]):
        owner[site(xc + new_off[i, 0], yc + new_off[i, 1], W, W2)] = OBJECT
    # Only sites left behind can free anyone; most are covered again at once.
    for i in range(n):
        d = cluster[i]
        x, y, s = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S]
        add_if_movable(x >> 1, y, s, owner, cands, W, W2, NW, NS)
        for k in range(2):
            fx, fy = x + k * s - push_x, y + k - push_y
            if owner[site(fx, fy, W, W2)] == FREE:
                freed(fx, fy, owner, cands, W, W2, NW, NS, H)
    for i in range(freed_off.shape[0]):
        x, y = xc + freed_off[i, 0], yc + freed_off[i, 1]
        if owner[site(x, y, W, W2)] == FREE:
            freed(x, y, owner, cands, W, W2, NW, NS, H)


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
    """Write ``v`` in decimal at ``buf[at:]``; return the position after it."""
    if v < 0:
        buf[at] = 45  # '-'
        at += 1
        v = -v
    digits = 1
    t = v
    while t >= 10:
        t //= 10
        digits += 1
    for k in range(digits - 1, -1, -1):
        buf[at + k] = 48 + v % 10
        v //= 10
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
