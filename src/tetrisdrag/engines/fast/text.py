"""The configuration's text (MODEL.md section 10), written in compiled code for hashing."""

import numpy as np
from numba.cpython.unsafe.numbers import trailing_zeros

from ._numba import kernel, nogc
from .sites import U1, has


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
