"""Deposition (MODEL.md section 5)."""

import numpy as np

from ._numba import nogc
from .pcg import IH, IL, SH, SL, advance, shuffled
from .sites import EVENT, N_FIELDS, S, X, Y, has, lean, put, row_bits, set_ids, wrap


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
    W2, R = W // 2, row_bits(W)
    occ = bits[0]
    n = 0
    c = 0
    sh, sl, ih, il = rs[SH], rs[SL], rs[IH], rs[IL]  # the generator, in locals
    for y in range(H0):
        p = y & 1
        for i in range(W2):  # the row's sites by index: x = 2 i + p
            row[i] = i
        sh, sl = shuffled(row, W2, sh, sl, ih, il)
        for i in range(W2):
            xi = row[i]
            lo = np.uintp(y * R + xi)
            if has(occ, lo):
                continue
            sh, sl, u = advance(sh, sl, ih, il)
            s = 1 if u < p_right else -1
            up = np.uintp((y + 1) * R + wrap(xi + p - (1 if s < 0 else 0), W2))  # (x + s, y + 1)
            if not has(occ, up):
                put(occ, lo)
                put(occ, up)
                put(bits[1] if s > 0 else bits[2], lo)
                if track:
                    pid[xi] = n
                n += 1
        if track:  # the row's new dimers (the only lower sites on it yet), by ascending x
            for xi in range(W2):
                s = lean(bits, np.uintp(y * R + xi))
                if s != 0:
                    x = 2 * xi + (y & 1)
                    set_ids(x, y, s, c, owner, W, R)
                    dim[c * N_FIELDS + X] = x
                    dim[c * N_FIELDS + Y] = y
                    dim[c * N_FIELDS + S] = s
                    dim[c * N_FIELDS + EVENT] = -1
                    ext[c] = pid[xi]
                    int_of[pid[xi]] = c
                    c += 1
    rs[SH], rs[SL] = sh, sl
    return n
