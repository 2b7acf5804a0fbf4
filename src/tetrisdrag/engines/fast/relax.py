"""Relaxation (MODEL.md section 6): sweeps over the candidates' rows."""

import numpy as np

from ...model import FREE
from ._numba import inline_once, nogc
from .candidates import (
    add_candidate, is_candidate, moved_away, next_row, remove_candidate, take_row, words,
)
from .pcg import shuffle
from .sites import (
    ALONG, DROP, EVENT, N_FIELDS, NO_MOVE, X, Y, drop, first_move_at, put, row_bits, set_ids,
    wrap_if,
)


@inline_once
def apply_move(xi, y, s, code, bits, cands, track, ids, event, n_moved, W, W2, R, NW, NS,
               edge):
    """Move the dimer with lower site ``(xi, y)`` by its first allowed move ``code``;
    return the number of dimers in ``moved``.

    Sites by their index in the row: rows ``y - 1`` and ``y + 1`` have the same
    parity, so column ``x + s`` has the same index ``iu`` in both (``ib`` for
    ``x - s``); ``x + 2s`` in row ``y`` is ``xi + s``.  Unless ``edge``, ``xi`` is at
    least two sites from either end of its row, and no index wraps.
    """
    occ = bits[0]
    low = bits[1] if s > 0 else bits[2]
    p = y & 1
    iu = wrap_if(xi + p - (1 if s < 0 else 0), W2, edge)
    ib = wrap_if(xi + p - (1 if s > 0 else 0), W2, edge)
    i2 = wrap_if(xi + s, W2, edge)
    # The new lower site (li, ly) and upper one (ui, ly + 1), by arithmetic on the
    # code: a drop (li, ly, ui) = (xi, y - 2, iu), along (ib, y - 1, xi), across
    # (iu, y - 1, i2).  The code is random, so branches on it mispredict.
    dr = np.int64(code == DROP)
    al = np.int64(code == ALONG)
    ly = y - 1 - dr
    li = iu + dr * (xi - iu) + al * (ib - iu)
    ui = i2 + dr * (iu - i2) + al * (xi - i2)
    if is_candidate(xi, y, cands[0], NW):  # re-added by an earlier move of this row: it leaves
        remove_candidate(xi, y, cands, NW, NS)
    old = np.uintp(y * R + xi)
    drop(low, old)
    drop(occ, old)
    drop(occ, np.uintp((y + 1) * R + iu))
    new = np.uintp(ly * R + li)
    put(occ, new)
    put(occ, np.uintp((ly + 1) * R + ui))
    put(low, new)
    if track:
        owner, dim, moved = ids
        x, nx = 2 * xi + p, 2 * li + (ly & 1)
        d = owner[old] >> 2
        set_ids(x, y, s, FREE, owner, W, R)
        dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y] = nx, ly
        set_ids(nx, ly, s, d, owner, W, R)
        if dim[d * N_FIELDS + EVENT] != event:
            dim[d * N_FIELDS + EVENT] = event
            moved[n_moved] = d
            n_moved += 1
    # The freed sites: the old upper one, and the old lower one unless sliding along
    # made it the new upper one.
    moved_away(xi, y, s, 1 - al, bits, cands, W2, R, NW, NS, edge)
    add_candidate(li, ly, cands, NW, NS)  # the sweep that reaches its row tests it
    return n_moved


@nogc
def relax(bits, cands, track, ids, W, H, max_sweeps, rs, buf, event):
    """Sweeps until one moves nothing, or ``max_sweeps`` of them (<= 0: no cap).

    Returns ``(moves, sweeps, n_moved)``; with ``track``, ``moved[:n_moved]``
    lists the dimers moved at least once, each once (their EVENT field set to
    ``event``).  The sweeps are compiled twice, ``track`` a constant in each: the
    untracked copy keeps no id arrays live in its registers.
    """
    if track:
        return _sweeps(bits, cands, True, ids, W, H, max_sweeps, rs, buf, event)
    return _sweeps(bits, cands, False, ids, W, H, max_sweeps, rs, buf, event)


@inline_once
def _sweeps(bits, cands, track, ids, W, H, max_sweeps, rs, buf, event):
    """:func:`relax`'s sweeps."""
    W2, R = W // 2, row_bits(W)
    NW, NS = words(W)
    rowbits = cands[2]
    moves = 0
    sweeps = 0
    n_moved = 0
    while max_sweeps <= 0 or sweeps < max_sweeps:
        applied = 0
        y = next_row(rowbits, 0, H)
        while y >= 0:
            m = take_row(y, cands, NW, NS, bits, W, W2, R, buf)
            shuffle(buf, m, rs)
            for i in range(m):
                xi = buf[i] >> 1
                s = 1 if buf[i] & 1 else -1
                # A move lands below the row, so each entry's dimer is still there.
                if 2 <= xi < W2 - 2:  # nothing it moves or wakes is across the boundary
                    code = first_move_at(bits[0], xi, y, s, W2, R, False)
                    if code != NO_MOVE:
                        n_moved = apply_move(xi, y, s, code, bits, cands, track, ids, event,
                                             n_moved, W, W2, R, NW, NS, False)
                        applied += 1
                else:
                    code = first_move_at(bits[0], xi, y, s, W2, R, True)
                    if code != NO_MOVE:
                        n_moved = apply_move(xi, y, s, code, bits, cands, track, ids, event,
                                             n_moved, W, W2, R, NW, NS, True)
                        applied += 1
            y = next_row(rowbits, y + 1, H)
        if applied == 0:
            break
        moves += applied
        sweeps += 1
    return moves, sweeps, n_moved
