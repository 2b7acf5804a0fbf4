"""The configuration hash of MODEL.md section 10, against a plain reading of it."""

from __future__ import annotations

import hashlib

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tetrisdrag import trace


def plain_sha256(x, y, s) -> str:
    rows = sorted(zip(y, x, s))
    return hashlib.sha256("".join(f"{a} {b} {c}\n" for b, a, c in rows).encode()).hexdigest()


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 70000), st.integers(0, 70000)), unique=True,
                max_size=200),
       st.lists(st.sampled_from([1, -1]), min_size=200, max_size=200),
       st.sampled_from([1, 64, trace.CHUNK]))
def test_config_sha256_is_the_plain_one(sites, s, chunk):
    """Any unique sites, in any order; chunks small enough that the text spans many
    (a chunk below one line is rounded up to one)."""
    x = [a for a, _ in sites]
    y = [b for _, b in sites]
    s = s[:len(sites)]
    got = trace.config_sha256(np.array(x, np.int32), np.array(y, np.int32),
                              np.array(s, np.int32), chunk=chunk)
    assert got == plain_sha256(x, y, s)
