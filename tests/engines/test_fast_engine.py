"""The fast engine's memory: its bitmaps and candidates, in one buffer on huge pages
when they are large (:func:`tetrisdrag.engines.fast.engine.zeroed_words`)."""

from __future__ import annotations

import numpy as np

from tetrisdrag import Params
from tetrisdrag.engines.fast import kernels as K
from tetrisdrag.engines.fast.engine import HUGE_FROM, HUGE_PAGE, FastEngine, zeroed_words


def _bounds(a):
    return a.ctypes.data, a.ctypes.data + a.nbytes


def test_large_word_arrays_are_one_buffer_from_a_huge_page():
    sizes = (HUGE_FROM // 16, 3, HUGE_FROM // 16 + 1, 1)
    words = zeroed_words(sizes)
    assert [len(a) for a in words] == list(sizes)
    assert all(a.dtype == np.uint64 and a.flags.c_contiguous and not a.any() for a in words)
    assert words[0].ctypes.data % HUGE_PAGE == 0
    assert len({id(a.base) for a in words}) == 1 and words[0].base is not None
    for a, b in zip(words, words[1:]):  # one after the other, apart
        assert _bounds(a)[1] == _bounds(b)[0]
    words[1][:] = 7
    assert not words[0].any() and not words[2].any()


def test_small_word_arrays_are_their_own():
    words = zeroed_words((10, 20))
    assert [len(a) for a in words] == [10, 20]
    assert all(a.base is None and not a.any() for a in words)


def test_rows_are_padded_where_they_fill_a_power_of_two_of_words():
    """The row stride: the sites of a row, and one word more where those are a power
    of two of words (whose rows would be a power of two of bytes apart)."""
    for W in (8, 64, 100, 4032, 8128):
        assert K.row_bits(W) == W // 2
    for W in (128, 256, 2048, 4096, 8192):
        assert K.row_bits(W) == W // 2 + 64


def test_a_wide_beds_bitmaps_and_candidates_share_the_buffer():
    p = Params(W=4096, H=600, H0=10, D=4, seed=1)
    e = FastEngine(p, np.random.default_rng(1), ids=False)
    arrays = e.bits + e.cands
    NW, NS = K.words(p.W)
    rows = K.rows_allocated(p.H)
    assert [len(a) for a in arrays] == [K.site_words(p.W, p.H)] * 3 + [rows * NW, rows * NS,
                                                                      (rows + 63) // 64]
    assert 8 * sum(len(a) for a in arrays) >= HUGE_FROM
    assert e.bits[0].ctypes.data % HUGE_PAGE == 0
    assert len({id(a.base) for a in arrays}) == 1
    assert e.n > 0 and e.cands[0].any()  # deposited, and the movable found, in place
