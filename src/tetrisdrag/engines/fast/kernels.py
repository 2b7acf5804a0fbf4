"""Numba kernels of the fast engine: flat arrays and scalars in, nothing else.

Layout (shared by every kernel):

- ``owner``: int32 over the lattice's sites, ``y * W2 + (x >> 1)`` with
  ``W2 = W // 2`` (only ``x + y`` even is a site, so each row has ``W2``);
  a dimer id, ``FREE`` or ``OBJECT``.
- ``dx, dy, ds``: int32 lower site and leaning of each dimer, by id.
- the movable set ``mv = (mflag, mnext, mprev, mhead, mcount, rowbits, mtot)``:
  ``mflag[d]`` is 1 iff dimer ``d`` is movable now.  The movable dimers of
  each row form a doubly linked list (``mhead[row]``, ``mnext``, ``mprev``),
  ``mcount[row]`` counts them, ``rowbits`` has bit ``row`` set iff the row has
  any, and ``mtot[0]`` is the total.  The set is kept exact after every
  change of occupancy by rechecking only the dimers that need a changed site,
  so a relaxation costs what it moves, not what the lattice holds.

Semantics are MODEL.md's to the last random draw; see
:mod:`tetrisdrag.engines.reference` for the literal reading.
"""

import numpy as np

from ._numba import kernel, leaf, nogc

FREE = -1
OBJECT = -2
U1 = np.uint64(1)
ALL = np.uint64(0xFFFFFFFFFFFFFFFF)
NO_MOVE, DROP, ALONG, ACROSS = 0, 1, 2, 3


# -- sites -------------------------------------------------------------------

@leaf
def wrap(x, W):
    """``x mod W`` for ``-W <= x < 2W`` (offsets here are small)."""
    if x < 0:
        return x + W
    if x >= W:
        return x - W
    return x


@leaf
def site(x, y, W, W2):
    return y * W2 + (wrap(x, W) >> 1)


@leaf
def is_free(owner, x, y, W, W2):
    """Free: not a dimer, not the object, not the floor (MODEL.md 1-2)."""
    return y >= 0 and owner[site(x, y, W, W2)] == FREE


@leaf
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


# -- random numbers (MODEL.md section 4) --------------------------------------

@nogc
def shuffle(a, n, rng):
    for i in range(n - 1, 0, -1):
        j = int(rng.random() * (i + 1))
        t = a[i]
        a[i] = a[j]
        a[j] = t


# -- the movable set ------------------------------------------------------------

@leaf
def _link(d, row, mv):
    mflag, mnext, mprev, mhead, mcount, rowbits, mtot = mv
    mflag[d] = 1
    head = mhead[row]
    mprev[d] = -1
    mnext[d] = head
    if head >= 0:
        mprev[head] = d
    mhead[row] = d
    mcount[row] += 1
    if mcount[row] == 1:
        rowbits[row >> 6] |= U1 << np.uint64(row & 63)
    mtot[0] += 1


@leaf
def _unlink(d, row, mv):
    mflag, mnext, mprev, mhead, mcount, rowbits, mtot = mv
    mflag[d] = 0
    p, n = mprev[d], mnext[d]
    if p >= 0:
        mnext[p] = n
    else:
        mhead[row] = n
    if n >= 0:
        mprev[n] = p
    mcount[row] -= 1
    if mcount[row] == 0:
        rowbits[row >> 6] &= ~(U1 << np.uint64(row & 63))
    mtot[0] -= 1


@leaf
def refresh(d, owner, dx, dy, ds, mv, W, W2):
    """Bring ``mflag[d]`` up to date with the occupancy."""
    movable = first_move(owner, dx[d], dy[d], ds[d], W, W2) != NO_MOVE
    if movable and not mv[0][d]:
        _link(d, dy[d], mv)
    elif not movable and mv[0][d]:
        _unlink(d, dy[d], mv)


# Lower sites of the dimers that need site (a, b): see refresh_around.
NEED_DX = (0, -1, 1, -2, 2)
NEED_DY = (2, 1, 1, 0, 0)


@nogc
def refresh_around(a, b, owner, dx, dy, ds, mv, W, W2, H):
    """Recheck every dimer that needs site ``(a, b)`` for one of its moves.

    A dimer with lower site ``(x, y)`` needs ``(x, y-2)``, ``(x±1, y-1)`` and
    ``(x+2s, y)``, so those needing ``(a, b)`` have their lower site at
    ``(a, b+2)``, ``(a±1, b+1)`` or ``(a±2, b)``.
    """
    for i in range(5):
        y = b + NEED_DY[i]
        if y < H:
            o = owner[site(a + NEED_DX[i], y, W, W2)]
            if o >= 0:
                refresh(o, owner, dx, dy, ds, mv, W, W2)


@nogc
def refresh_all(n, owner, dx, dy, ds, mv, W, W2):
    for d in range(n):
        refresh(d, owner, dx, dy, ds, mv, W, W2)


@nogc
def next_row(rowbits, y, H):
    """The lowest row ``>= y`` with a movable dimer, or -1."""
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
            if owner[up] == FREE:
                owner[y * W2 + (x >> 1)] = n
                owner[up] = n
                dx[n], dy[n], ds[n] = x, y, s
                n += 1
    return n


@nogc
def fill_owner(owner, n, dx, dy, ds, W):
    """Write dimers ``0..n-1`` into ``owner`` (which holds only the object)."""
    W2 = W // 2
    for d in range(n):
        owner[site(dx[d], dy[d], W, W2)] = d
        owner[site(dx[d] + ds[d], dy[d] + 1, W, W2)] = d


@kernel
def column_tops(n, dx, dy, ds, W):
    """Per column, 1 + the highest row covered by a dimer (0 if none)."""
    top = np.zeros(W, np.int64)
    for d in range(n):
        y = dy[d]
        if y + 1 > top[dx[d]]:
            top[dx[d]] = y + 1
        xu = wrap(dx[d] + ds[d], W)
        if y + 2 > top[xu]:
            top[xu] = y + 2
    return top


# -- relaxation (MODEL.md section 6) --------------------------------------------

@leaf
def _set_dimer(d, x, y, value, owner, ds, W, W2):
    owner[site(x, y, W, W2)] = value
    owner[site(x + ds[d], y + 1, W, W2)] = value


@nogc
def apply_move(d, code, owner, dx, dy, ds, mv, W, W2, H):
    """Move dimer ``d`` (movable, so in the set) and recheck what it touched."""
    x, y, s = dx[d], dy[d], ds[d]
    _unlink(d, y, mv)
    _set_dimer(d, x, y, FREE, owner, ds, W, W2)
    if code == DROP:
        nx, ny = x, y - 2
    elif code == ALONG:
        nx, ny = wrap(x - s, W), y - 1
    else:
        nx, ny = wrap(x + s, W), y - 1
    dx[d], dy[d] = nx, ny
    _set_dimer(d, nx, ny, d, owner, ds, W, W2)
    refresh(d, owner, dx, dy, ds, mv, W, W2)
    # Only sites whose occupancy changed can change anyone's movability.
    if code == ALONG:  # the lower site stays covered: it becomes the upper one
        refresh_around(x + s, y + 1, owner, dx, dy, ds, mv, W, W2, H)
        refresh_around(x - s, y - 1, owner, dx, dy, ds, mv, W, W2, H)
    else:
        refresh_around(x, y, owner, dx, dy, ds, mv, W, W2, H)
        refresh_around(x + s, y + 1, owner, dx, dy, ds, mv, W, W2, H)
        refresh_around(nx, ny, owner, dx, dy, ds, mv, W, W2, H)
        refresh_around(nx + s, ny + 1, owner, dx, dy, ds, mv, W, W2, H)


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
def relax(owner, dx, dy, ds, mv, W, H, max_sweeps, rng, buf, mark, mark_id, moved):
    """Sweeps until stable or ``max_sweeps`` (<= 0: no cap).

    Returns ``(moves, sweeps, n_moved)``; ``moved[:n_moved]`` lists the dimers
    moved at least once, each once (``mark[d] == mark_id`` marks them).
    """
    W2 = W // 2
    mhead, mnext, mflag, rowbits, mtot = mv[3], mv[1], mv[0], mv[5], mv[6]
    moves = 0
    sweeps = 0
    n_moved = 0
    while mtot[0] > 0 and (max_sweeps <= 0 or sweeps < max_sweeps):
        applied = 0
        y = next_row(rowbits, 0, H)
        while y >= 0:
            m = 0
            d = mhead[y]
            while d >= 0:  # M: this row's movable dimers, ascending x
                buf[m] = dx[d]
                m += 1
                d = mnext[d]
            _sort(buf, m)
            for i in range(m):
                buf[i] = owner[y * W2 + (buf[i] >> 1)]
            shuffle(buf, m, rng)
            for i in range(m):
                d = buf[i]
                if mflag[d]:
                    code = first_move(owner, dx[d], dy[d], ds[d], W, W2)
                    apply_move(d, code, owner, dx, dy, ds, mv, W, W2, H)
                    applied += 1
                    if mark[d] != mark_id:
                        mark[d] = mark_id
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
def tag(owner, dx, dy, ds, W, H, xc, yc, new_off, push_x, push_y, stamp, stamp_id, cluster):
    """Tag the lifted cluster into ``cluster``; return its size.

    Starts from the object's newly occupied sites ``(xc, yc) + new_off`` and
    follows ``site + push`` from every tagged dimer (``stamp[d] == stamp_id``).
    """
    W2 = W // 2
    n = 0
    for i in range(new_off.shape[0]):
        y = yc + new_off[i, 1]
        if y < H:
            o = owner[site(xc + new_off[i, 0], y, W, W2)]
            if o >= 0 and stamp[o] != stamp_id:
                stamp[o] = stamp_id
                cluster[n] = o
                n += 1
    head = 0
    while head < n:
        d = cluster[head]
        head += 1
        for k in range(2):
            ty = dy[d] + k + push_y
            if ty < H:
                o = owner[site(dx[d] + k * ds[d] + push_x, ty, W, W2)]
                if o >= 0 and stamp[o] != stamp_id:
                    stamp[o] = stamp_id
                    cluster[n] = o
                    n += 1
    return n


@nogc
def lift_top(dy, cluster, n, yc, obj_top, push_y):
    """The highest row anything would reach after the lift (``obj_top``: highest offset)."""
    top = yc + obj_top + push_y
    for i in range(n):
        t = dy[cluster[i]] + 1 + push_y
        if t > top:
            top = t
    return top


@nogc
def _moved_before(x, y, owner, stamp, stamp_id, W, W2, H, push_x, push_y):
    """After a lift: was ``(x, y)`` covered by something that then moved?"""
    ty = y + push_y
    if ty >= H:
        return False
    o = owner[site(x + push_x, ty, W, W2)]
    return o == OBJECT or (o >= 0 and stamp[o] == stamp_id)


@nogc
def _refresh_if_changed(x, y, owner, dx, dy, ds, mv, stamp, stamp_id, W, W2, H, px, py):
    o = owner[site(x, y, W, W2)]
    covered_before = (o >= 0 and stamp[o] != stamp_id) or \
        _moved_before(x, y, owner, stamp, stamp_id, W, W2, H, px, py)
    if covered_before != (o != FREE):
        refresh_around(x, y, owner, dx, dy, ds, mv, W, W2, H)


@nogc
def lift(owner, dx, dy, ds, mv, W, H, xc, yc, freed_off, new_off, push_x, push_y,
         cluster, n, stamp, stamp_id):
    """Move the object and the tagged cluster by the push vector, all at once.

    The object is kept as its edges: ``freed_off`` (``O \\ (O + push)``) and
    ``new_off`` (``(O + push) \\ O``), offsets from the old centre.
    """
    W2 = W // 2
    for i in range(n):  # their rows change: leave the movable lists first
        d = cluster[i]
        if mv[0][d]:
            _unlink(d, dy[d], mv)
        _set_dimer(d, dx[d], dy[d], FREE, owner, ds, W, W2)
    for i in range(freed_off.shape[0]):
        owner[site(xc + freed_off[i, 0], yc + freed_off[i, 1], W, W2)] = FREE
    for i in range(n):
        d = cluster[i]
        dx[d] = wrap(dx[d] + push_x, W)
        dy[d] += push_y
        _set_dimer(d, dx[d], dy[d], d, owner, ds, W, W2)
    for i in range(new_off.shape[0]):
        owner[site(xc + new_off[i, 0], yc + new_off[i, 1], W, W2)] = OBJECT
    for i in range(n):
        refresh(cluster[i], owner, dx, dy, ds, mv, W, W2)
    # Interior sites stay covered; recheck around those that changed.
    for i in range(n):
        d = cluster[i]
        for k in range(2):
            x, y = dx[d] + k * ds[d], dy[d] + k
            _refresh_if_changed(x, y, owner, dx, dy, ds, mv, stamp, stamp_id, W, W2, H,
                                push_x, push_y)
            _refresh_if_changed(x - push_x, y - push_y, owner, dx, dy, ds, mv, stamp, stamp_id,
                                W, W2, H, push_x, push_y)
    for edge in (freed_off, new_off):
        for i in range(edge.shape[0]):
            _refresh_if_changed(xc + edge[i, 0], yc + edge[i, 1], owner, dx, dy, ds, mv,
                                stamp, stamp_id, W, W2, H, push_x, push_y)
