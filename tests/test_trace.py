"""The configuration hash of MODEL.md section 10, against a plain reading of it, and
the runs without dimer ids that ``tetrisdrag trace`` makes."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tetrisdrag import Params, Simulation, trace
from tetrisdrag.observables import InterfaceProfile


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


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32), st.sampled_from([(64, 40, 4), (1100, 30, 2), (96, 60, 5)]),
       st.integers(0, 6), st.sampled_from([1, 5000, 1 << 20]))
def test_runs_without_ids_hash_and_report_the_same(seed, size, steps, chunk):
    """A run without dimer ids (``tetrisdrag trace``'s) has the same records as
    one with them, and its hash, written from the bitmaps in chunks (four-digit
    columns on the wide bed), is the plain one of the tracked run's dimers."""
    W, H0, D = size
    p = Params(W=W, H0=H0, D=D, seed=seed, steps=steps)
    with_ids, without = Simulation(p), Simulation(p, ids=False)
    with_ids.run()
    without.run()
    assert without.settled == with_ids.settled
    for name, a in with_ids.records.as_arrays().items():
        assert np.array_equal(getattr(without.records, name), a), name
    st_ = with_ids.state
    want = plain_sha256(st_.x.tolist(), st_.y.tolist(), st_.s.tolist())
    assert without._engine.config_sha256(chunk) == want
    assert without.config_sha256() == with_ids.config_sha256() == want


def test_runs_without_ids_refuse_what_needs_them():
    p = Params(W=64, H0=40, D=4, seed=1, steps=2)
    sim = Simulation(p, ids=False)
    sim.run()
    with pytest.raises(RuntimeError, match="ids=False"):
        sim.state
    with pytest.raises(ValueError, match="ids=True"):
        sim.attach(InterfaceProfile())
    with pytest.raises(ValueError, match="ids=True"):
        Simulation(p, ids=False, check=True)
