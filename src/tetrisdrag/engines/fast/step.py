"""One step (MODEL.md section 7): tagging the lifted cluster, lifting it with the object."""

import numpy as np

from ...model import FREE, OBJECT
from ._numba import inline_once, inner, nogc
from .candidates import add_candidate, freed, is_candidate, remove_candidate, words
from .sites import (
    N_FIELDS, X, Y, dimer_at, drop, has, index, place_at, put, row_bits, set_ids, site, wrap,
)


@inner
def _entry(x, y, s):
    """A cluster entry: dimer ``(x, y, s)`` packed in an int64 (no division to unpack)."""
    return np.int64(y) << 32 | np.int64(x) << 1 | (1 if s > 0 else 0)


@inner
def _lower_of(e):
    """``(x, y, s)`` of a cluster entry."""
    return (e >> 1) & 0x7FFFFFFF, e >> 32, 1 if e & 1 else -1


@inner
def _tag_site(x, y, bits, W, R, cluster, n):
    """Tag the dimer covering ``(x, y)``, if any not yet tagged; return the count.

    A tagged dimer's leaning bit is cleared (its sites stay covered), so that
    its sites no longer name it: that is its mark.
    """
    x0, y0, s = dimer_at(bits, x, y, W, R)
    if s == 0:
        return n
    if n < cluster.shape[0]:  # else the caller grows ``cluster`` and tags again
        drop(bits[1] if s > 0 else bits[2], index(x0, y0, R))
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
    R = row_bits(W)
    n = 0
    for i in range(new_off.shape[0]):
        y = yc + new_off[i, 1]
        if y < H:
            n = _tag_site(xc + new_off[i, 0], y, bits, W, R, cluster, n)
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
                n = _tag_site(x + k * s + push_x, ty, bits, W, R, cluster, n)
    return n, top


@nogc
def untag(bits, W, cluster, n):
    """Undo :func:`tag` (a refused step changes nothing)."""
    R = row_bits(W)
    for i in range(min(n, cluster.shape[0])):
        x, y, s = _lower_of(cluster[i])
        put(bits[1] if s > 0 else bits[2], site(x, y, W, R))


@nogc
def lift(bits, cands, track, ids, lifted, W, H, xc, yc, freed_off, new_off, push_x, push_y,
         cluster, n):
    """Move the object and the tagged cluster by the push vector, all at once.

    The object is kept as its edges: ``freed_off`` (``O \\ (O + push)``) and
    ``new_off`` (``(O + push) \\ O``), offsets from the old centre.  With
    ``track``, ``lifted[:n]`` gets the lifted dimers' ids.  Compiled twice, as
    :func:`.relax.relax` is, ``track`` a constant in each.
    """
    if track:
        _lift(bits, cands, True, ids, lifted, W, H, xc, yc, freed_off, new_off, push_x,
              push_y, cluster, n)
    else:
        _lift(bits, cands, False, ids, lifted, W, H, xc, yc, freed_off, new_off, push_x,
              push_y, cluster, n)


@inline_once
def _lift(bits, cands, track, ids, lifted, W, H, xc, yc, freed_off, new_off, push_x, push_y,
          cluster, n):
    """:func:`lift`'s work."""
    W2, R = W // 2, row_bits(W)
    NW, NS = words(W)
    owner, dim = ids[0], ids[1]
    for i in range(n):  # their rows change: leave the candidates first
        x, y, s = _lower_of(cluster[i])
        if is_candidate(x >> 1, y, cands[0], NW):
            remove_candidate(x >> 1, y, cands, NW, NS)
        drop(bits[0], index(x, y, R))  # a cluster entry's column is in range
        drop(bits[0], site(x + s, y + 1, W, R))
        if track:
            lifted[i] = owner[index(x, y, R)] >> 2
            set_ids(x, y, s, FREE, owner, W, R)
    for i in range(freed_off.shape[0]):
        fs = site(xc + freed_off[i, 0], yc + freed_off[i, 1], W, R)
        drop(bits[0], fs)
        if track:
            owner[fs] = FREE
    for i in range(n):
        x, y, s = _lower_of(cluster[i])
        x, y = wrap(x + push_x, W), y + push_y
        if 1 <= x < W - 1:  # its upper site's column needs no wrap
            place_at(x, y, s, bits, W, R, False)
        else:
            place_at(x, y, s, bits, W, R, True)
        cluster[i] = _entry(x, y, s)
        if track:
            d = lifted[i]
            dim[d * N_FIELDS + X], dim[d * N_FIELDS + Y] = x, y
            set_ids(x, y, s, d, owner, W, R)
    for i in range(new_off.shape[0]):
        ns = site(xc + new_off[i, 0], yc + new_off[i, 1], W, R)
        put(bits[0], ns)
        if track:
            owner[ns] = OBJECT
    # Only sites left behind can free anyone; most are covered again at once.
    for i in range(n):
        x, y, s = _lower_of(cluster[i])
        add_candidate(x >> 1, y, cands, NW, NS)  # tested by the sweep, 64 at a time
        for k in range(2):
            fx, fy = x + k * s - push_x, y + k - push_y
            if not has(bits[0], site(fx, fy, W, R)):
                freed(fx, fy, bits, cands, W, W2, R, NW, NS)
    for i in range(freed_off.shape[0]):
        x, y = xc + freed_off[i, 0], yc + freed_off[i, 1]
        if not has(bits[0], site(x, y, W, R)):
            freed(x, y, bits, cands, W, W2, R, NW, NS)
