"""Numba kernels of the fast engine: flat arrays and scalars in, nothing else.

Layout (shared by every kernel):

- ``owner``: int32 over the lattice's sites, ``y * W2 + (x >> 1)`` with
  ``W2 = W // 2`` (only ``x + y`` even is a site, so each row has ``W2``):
  ``FREE``, ``OBJECT``, or for a dimer ``d`` covering the site
  ``d << 2 | upper << 1 | (s > 0)`` (:func:`cover`).  Which site of which
  leaning a site is, is then known without reading the dimer's record.
- ``dim``: one int32 record of ``N_FIELDS`` fields per dimer, flat: field ``F``
  of dimer ``d`` is ``dim[d * N_FIELDS + F]``: its lower site and leaning, and
  the engine's bookkeeping.  One record is half a cache line: what a step
  does to a dimer costs one memory access.
- the candidates: a superset of the movable dimers, bucketed by row.  Field
  CFLAG is 1 iff ``d`` is one; each row's candidates form a doubly linked
  list (``chead[row]``, fields CNEXT and CPREV), and
  ``rows = (chead, ccount, rowbits, ctot)`` holds the heads, the counts per
  row, a bit per row that has any, and the total.  A dimer can only become
  movable when one of the sites it needs becomes free or when it moves
  itself, so only those dimers are checked, and added if movable then; a
  sweep checks a row's candidates again when it reaches the row (other moves
  may have blocked them) and drops those that cannot move.  A relaxation so
  costs what it moves, not what the lattice holds.

Semantics are MODEL.md's to the last random draw; see
:mod:`tetrisdrag.engines.reference` for the literal reading.
"""

import numpy as np

from ...model import FREE, OBJECT
from ._numba import inline_once, kernel, nogc

U1 = np.uint64(1)
ALL = np.uint64(0xFFFFFFFFFFFFFFFF)
NO_MOVE, DROP, ALONG, ACROSS = 0, 1, 2, 3

# Fields of a dimer's record: lower site (X, Y), leaning S; candidate flag and
# links; the step that last tagged it (STAMP), the relaxation that last moved
# it (MARK).
X, Y, S, CFLAG, CNEXT, CPREV, STAMP, MARK = range(8)
N_FIELDS = 8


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
def add_candidate(d, row, dim, rows):
    chead, ccount, rowbits, ctot = rows
    if dim[d * N_FIELDS + CFLAG]:
        return
    dim[d * N_FIELDS + CFLAG] = 1
    head = chead[row]
    dim[d * N_FIELDS + CPREV] = -1
    dim[d * N_FIELDS + CNEXT] = head
    if head >= 0:
        dim[head * N_FIELDS + CPREV] = d
    chead[row] = d
    ccount[row] += 1
    if ccount[row] == 1:
        rowbits[row >> 6] |= U1 << np.uint64(row & 63)
    ctot[0] += 1


@nogc
def remove_candidate(d, row, dim, rows):
    chead, ccount, rowbits, ctot = rows
    dim[d * N_FIELDS + CFLAG] = 0
    p, n = dim[d * N_FIELDS + CPREV], dim[d * N_FIELDS + CNEXT]
    if p >= 0:
        dim[p * N_FIELDS + CNEXT] = n
    else:
        chead[row] = n
    if n >= 0:
        dim[n * N_FIELDS + CPREV] = p
    ccount[row] -= 1
    if ccount[row] == 0:
        rowbits[row >> 6] &= ~(U1 << np.uint64(row & 63))
    ctot[0] -= 1


@nogc
def _take_row(row, rows):
    """Empty ``row``'s list; return its old head: the caller walks it with CNEXT
    and clears each CFLAG."""
    chead, ccount, rowbits, ctot = rows
    head = chead[row]
    chead[row] = -1
    ctot[0] -= ccount[row]
    ccount[row] = 0
    rowbits[row >> 6] &= ~(U1 << np.uint64(row & 63))
    return head


@nogc
def add_if_movable(d, owner, dim, rows, W, W2):
    """Add ``d`` if it can move now; if it cannot, only a site it needs becoming
    free (or its own move) can change that, and either adds it again."""
    if not dim[d * N_FIELDS + CFLAG] and move_of(owner, dim, d, W, W2) != NO_MOVE:
        add_candidate(d, dim[d * N_FIELDS + Y], dim, rows)


@inline_once
def _wake(x, y, need_s, owner, dim, rows, W, W2, H):
    """Add the dimer with lower site ``(x, y)``, if any (of leaning ``need_s``
    unless that is 0), should it be able to move now."""
    if y < H:
        x = wrap(x, W)
        o = owner[site(x, y, W, W2)]
        if o >= 0 and o & 2 == 0:  # a dimer's lower site
            s = 1 if o & 1 else -1
            if (need_s == 0 or s == need_s) and first_move(owner, x, y, s, W, W2) != NO_MOVE:
                add_candidate(o >> 2, y, dim, rows)


def _freed(a, b, owner, dim, rows, W, W2, H):
    """Site ``(a, b)`` became free: every dimer that needs it may now move.

    A dimer with lower site ``(x, y)`` needs ``(x, y-2)``, ``(x±1, y-1)`` and
    ``(x+2s, y)``, so those needing ``(a, b)`` have their lower site at
    ``(a, b+2)``, ``(a±1, b+1)``, or ``(a∓2, b)`` with ``s = ±1``.
    """
    _wake(a, b + 2, 0, owner, dim, rows, W, W2, H)
    _wake(a - 1, b + 1, 0, owner, dim, rows, W, W2, H)
    _wake(a + 1, b + 1, 0, owner, dim, rows, W, W2, H)
    _wake(a - 2, b, 1, owner, dim, rows, W, W2, H)
    _wake(a + 2, b, -1, owner, dim, rows, W, W2, H)


freed = nogc(_freed)
freed_inline = inline_once(_freed)  # for apply_move, the hot path


@nogc
def add_movable(n, owner, dim, rows, W):
    for d in range(n):
        add_if_movable(d, owner, dim, rows, W, W // 2)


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
    b = 0
    for width in (32, 16, 8, 4, 2, 1):
        low = (U1 << np.uint64(width)) - U1
        if bits & low == 0:
            bits >>= np.uint64(width)
            b += width
    return w * 64 + b


# -- deposition (MODEL.md section 5) --------------------------------------------

@kernel
def deposit(owner, W, H0, p_right, rng, dx, dy, ds):
    """Fill rows ``0..H0-1``; returns the number of dimers placed."""
    W2 = W // 2
    row = np.empty(W2, np.int64)
    n = 0
    for y in range(H0):
        for i in range(W2):
            row[i] = (y & 1) + 2 * i
        shuffle(row, W2, rng)
        for i in range(W2):
            x = row[i]
            if owner[y * W2 + (x >> 1)] != FREE:
                continue
            s = 1 if rng.random() < p_right else -1
            up = site(x + s, y + 1, W, W2)
            if owner[up] == FREE:  # the engine renumbers and encodes these
                owner[y * W2 + (x >> 1)] = n
                owner[up] = n
                dx[n], dy[n], ds[n] = x, y, s
                n += 1
    return n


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
def apply_move(d, code, owner, dim, rows, W, W2, H):
    """Move dimer ``d`` by its first allowed move ``code``."""
    x, y, s = dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S]
    if dim[d * N_FIELDS + CFLAG]:  # re-added to its row by an earlier move of this row: it leaves
        remove_candidate(d, y, dim, rows)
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
        freed_inline(x + s if j == 0 else x, y + 1 if j == 0 else y, owner, dim, rows, W, W2, H)
    add_if_movable(d, owner, dim, rows, W, W2)


@nogc
def _sort(a, n):
    """Sort ``a[:n]`` in place: insertion sort for the usual short rows, else heapsort."""
    if n <= 24:
        for i in range(1, n):
            v = a[i]
            j = i - 1
            while j >= 0 and a[j] > v:
                a[j + 1] = a[j]
                j -= 1
            a[j + 1] = v
        return
    for start in range(n // 2 - 1, -1, -1):
        _sift(a, start, n)
    for end in range(n - 1, 0, -1):
        a[0], a[end] = a[end], a[0]
        _sift(a, 0, end)


@nogc
def _sift(a, root, end):
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and a[child + 1] > a[child]:
            child += 1
        if a[root] >= a[child]:
            return
        a[root], a[child] = a[child], a[root]
        root = child


@nogc
def relax(owner, dim, rows, W, H, max_sweeps, rng, buf, mark_id, moved):
    """Sweeps until one moves nothing, or ``max_sweeps`` of them (<= 0: no cap).

    Returns ``(moves, sweeps, n_moved)``; ``moved[:n_moved]`` lists the dimers
    moved at least once, each once (``dim[d * N_FIELDS + MARK] == mark_id`` marks them).
    """
    W2 = W // 2
    rowbits, ctot = rows[2], rows[3]
    moves = 0
    sweeps = 0
    n_moved = 0
    while ctot[0] > 0 and (max_sweeps <= 0 or sweeps < max_sweeps):
        applied = 0
        y = next_row(rowbits, 0, H)
        while y >= 0:
            m = 0
            d = _take_row(y, rows)
            while d >= 0:  # M: the row's movable dimers, by ascending x
                dim[d * N_FIELDS + CFLAG] = 0
                code = move_of(owner, dim, d, W, W2)
                if code != NO_MOVE:
                    buf[m] = dim[d * N_FIELDS + X] << 2 | code  # x orders the keys: x are distinct
                    m += 1
                d = dim[d * N_FIELDS + CNEXT]
            _sort(buf, m)
            for i in range(m):
                buf[i] = (owner[y * W2 + (buf[i] >> 3)] >> 2) << 2 | (buf[i] & 3)
            shuffle(buf, m, rng)
            for i in range(m):
                d = buf[i] >> 2
                # Until the row's first move, nothing has changed since the walk.
                code = buf[i] & 3 if i == 0 else move_of(owner, dim, d, W, W2)
                if code != NO_MOVE:
                    apply_move(d, code, owner, dim, rows, W, W2, H)
                    applied += 1
                    if dim[d * N_FIELDS + MARK] != mark_id:
                        dim[d * N_FIELDS + MARK] = mark_id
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
def tag(owner, dim, W, H, xc, yc, new_off, push_x, push_y, stamp_id, cluster):
    """Tag the lifted cluster into ``cluster``; return its size and its top.

    Starts from the object's newly occupied sites ``(xc, yc) + new_off`` and
    follows ``site + push`` from every tagged dimer (``dim[d * N_FIELDS + STAMP] ==
    stamp_id``).  The top is the highest row a lifted dimer would reach.
    """
    W2 = W // 2
    n = 0
    for i in range(new_off.shape[0]):
        y = yc + new_off[i, 1]
        if y < H:
            o = owner[site(xc + new_off[i, 0], y, W, W2)] >> 2
            if o >= 0 and dim[o * N_FIELDS + STAMP] != stamp_id:
                dim[o * N_FIELDS + STAMP] = stamp_id
                cluster[n] = o
                n += 1
    head = 0
    top = -1
    while head < n:
        d = cluster[head]
        head += 1
        if dim[d * N_FIELDS + Y] + 1 + push_y > top:
            top = dim[d * N_FIELDS + Y] + 1 + push_y
        for k in range(2):
            ty = dim[d * N_FIELDS + Y] + k + push_y
            if ty < H:
                o = owner[site(dim[d * N_FIELDS + X] + k * dim[d * N_FIELDS + S] + push_x, ty, W, W2)] >> 2
                if o >= 0 and dim[o * N_FIELDS + STAMP] != stamp_id:
                    dim[o * N_FIELDS + STAMP] = stamp_id
                    cluster[n] = o
                    n += 1
    return n, top


@nogc
def lift(owner, dim, rows, W, H, xc, yc, freed_off, new_off, push_x, push_y, cluster, n):
    """Move the object and the tagged cluster by the push vector, all at once.

    The object is kept as its edges: ``freed_off`` (``O \\ (O + push)``) and
    ``new_off`` (``(O + push) \\ O``), offsets from the old centre.
    """
    W2 = W // 2
    for i in range(n):  # their rows change: leave the candidate lists first
        d = cluster[i]
        if dim[d * N_FIELDS + CFLAG]:
            remove_candidate(d, dim[d * N_FIELDS + Y], dim, rows)
        _set_dimer(dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y], dim[d * N_FIELDS + S], FREE, owner, W, W2)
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
        add_if_movable(d, owner, dim, rows, W, W2)
        for k in range(2):
            x, y = dim[d * N_FIELDS + X] + k * dim[d * N_FIELDS + S] - push_x, dim[d * N_FIELDS + Y] + k - push_y
            if owner[site(x, y, W, W2)] == FREE:
                freed(x, y, owner, dim, rows, W, W2, H)
    for i in range(freed_off.shape[0]):
        x, y = xc + freed_off[i, 0], yc + freed_off[i, 1]
        if owner[site(x, y, W, W2)] == FREE:
            freed(x, y, owner, dim, rows, W, W2, H)
