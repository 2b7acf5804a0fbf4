"""The configuration's text (MODEL.md section 10), written in compiled code for hashing."""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ._numba import inner, nogc
from .sites import U1, has, row_bits


@inner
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
def config_text_bits(bits, W, start, buf):
    """Write the lines ``"{x} {y} {s}\\n"`` of the dimers whose lower sites are in
    words ``start, start + 1, ...`` of the leaning bitmaps into ``buf``, in
    ``(y, x)`` order (site order is that order), while they surely fit; return
    ``(next word, bytes written)``.  The rows' padding holds no dimer, so the
    text is the same whatever the row stride."""
    R = row_bits(W)
    rgt, lft = bits[1], bits[2]
    at = 0
    w = start
    while w < rgt.shape[0] and at + 64 * MAX_LINE <= buf.shape[0]:
        word = rgt[w] | lft[w]
        while word != 0:
            i = w * 64 + np.int64(trailing_zeros(word))
            word &= word - U1
            y = i // R
            at = _write_int(buf, at, 2 * (i - y * R) + (y & 1))
            buf[at] = 32
            at = _write_int(buf, at + 1, y)
            buf[at] = 32
            at = _write_int(buf, at + 1, 1 if has(rgt, i) else -1)
            buf[at] = 10
            at += 1
        w += 1
    return w, at
