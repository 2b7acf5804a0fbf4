"""The fast engine's compiled batches (``FastEngine.steps``) against the reference
engine stepping one step at a time: the same records, the same configuration
(with ids: the same dimer ids, last cluster, moved dimers and occupancy), the
same generator state after every batch, the same overflow at the same step
with nothing of it done; and :meth:`Simulation.advance` as :meth:`Simulation.step`.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from tetrisdrag import Params, Simulation
from tetrisdrag.engines import engine_class
from tetrisdrag.model import LatticeOverflow
from tetrisdrag.runner import Hook, drive
from tetrisdrag.trace import config_sha256

from .test_fast_vs_reference import (  # noqa: F401  (_quiet_wrap_warning: an autouse fixture)
    _quiet_wrap_warning, lockstep_settings, small_params, snapshot, v2_params,
)

#: Batch sizes and budgets (processed dimers), used in turn: single steps,
#: budgets spent after the first step, and whole runs in one call.
BATCHES = st.lists(st.tuples(st.integers(1, 40), st.sampled_from([1, 50, 400, 1 << 30])),
                   min_size=1, max_size=8)


def reference_steps(ref, k, n, max_sweeps):
    """Up to ``n`` steps of the reference engine: its rows and overflow, as ``FastEngine.steps``."""
    rows = []
    for i in range(n):
        try:
            rows.append(ref.step(k + i, max_sweeps))
        except LatticeOverflow as e:
            return rows, e
        if rows[-1][-1]:
            break
    return rows, None


def same_state(fast, ref, ids, where):
    if ids:
        a, b = snapshot(fast), snapshot(ref)
        for key in a:
            va, vb = a[key], b[key]
            same = np.array_equal(va, vb) if isinstance(va, np.ndarray) else va == vb
            assert same, f"{where}: {key} differs"
        return
    x, y, s = (np.asarray(v, dtype=np.int64) for v in ref.configuration())
    assert fast.config_sha256() == config_sha256(x, y, s), f"{where}: hash"
    assert fast.rng.bit_generator.state == ref.rng.bit_generator.state, f"{where}: rng"
    assert (fast.xc, fast.yc, fast.X, fast.Y) == (ref.xc, ref.yc, ref.X, ref.Y), where


def batched_lockstep(p: Params, ids: bool, batches) -> int:
    """Batches of ``batches`` (cycled) of the fast engine against single reference steps;
    returns the steps made."""
    batches = itertools.cycle(batches)
    fast = engine_class("fast")(p, np.random.default_rng(p.seed), ids=ids)
    ref = engine_class("reference")(p, np.random.default_rng(p.seed))
    fast.settle(), ref.settle()
    k = 0
    while p.steps is None or k < p.steps:
        n, budget = next(batches)
        if p.steps is not None:
            n = min(n, p.steps - k)
        rows, overflow = fast.steps(k, n, p.max_sweeps, budget)
        expect, ref_overflow = reference_steps(ref, k, len(rows) if rows else n, p.max_sweeps)
        assert rows == expect, f"batch from step {k}: fast {rows} vs reference {expect}"
        assert len(rows) == n or overflow is not None or rows[-1][-1] or \
            sum(F + moves for _, _, _, F, moves, _, _ in rows) >= budget, "stopped early"
        k += len(rows)
        if overflow is not None:
            _, ref_overflow = reference_steps(ref, k, 1, p.max_sweeps)
            assert ref_overflow is not None and \
                (overflow.k, overflow.needed_H) == (ref_overflow.k, ref_overflow.needed_H) == \
                (k, ref_overflow.needed_H)
        same_state(fast, ref, ids, f"after the batch ending at step {k}")
        if overflow is not None or (rows and rows[-1][-1]):
            break
    return k


@lockstep_settings(300)
@given(small_params(), st.booleans(), BATCHES)
@example(Params(W=16, H0=8, D=1, H=12, seed=1), False, [(3, 1 << 30)])  # overflow at step 1
@example(Params(W=32, H0=20, D=2, H=26, seed=1), True, [(40, 1 << 30)])  # overflow at step 5
@example(Params(W=32, H0=20, D=2, seed=1, steps=3, max_sweeps=2), False, [(2, 1)])
def test_batches_agree_with_single_reference_steps(p, ids, batches):
    batched_lockstep(p, ids, batches)


@lockstep_settings(200)
@given(v2_params(), st.booleans(), BATCHES)
@example(Params(W=20, H0=30, D=2, H=54, seed=1, drive=(4, 1), steps=30), False, [(7, 1 << 30)])
@example(Params(W=32, H0=20, D=2, H=26, seed=1, drive=(1, 1)), True, [(5, 50)])
def test_batches_agree_on_shapes_and_drives(p, ids, batches):
    batched_lockstep(p, ids, batches)


def test_a_batch_grows_the_tagging_list():
    p = Params(W=256, H0=100, D=16, seed=2)
    fast = engine_class("fast")(p, np.random.default_rng(p.seed), ids=False)
    ref = engine_class("fast")(p, np.random.default_rng(p.seed), ids=False)
    fast.tagged = np.empty(1, np.int64)
    fast.settle(), ref.settle()
    rows, _ = fast.steps(0, 30, None, 1 << 30)
    assert rows == [ref.step(k, None) for k in range(len(rows))]
    assert len(fast.tagged) >= max(r[3] for r in rows) > 1


# -- Simulation.advance and drive ------------------------------------------------------

def outcome(p: Params, batched: bool, ids: bool = True):
    sim = Simulation(p, ids=ids)
    sim.settle()
    try:
        while not sim.finished:
            sim.advance() if batched else sim.step()
    except LatticeOverflow as e:
        return sim, (e.k, e.needed_H, e.safe_H)
    return sim, None


@pytest.mark.parametrize("p", [
    Params(W=128, H0=60, D=6, seed=4),
    Params(W=128, H0=60, D=6, seed=4, steps=7, max_sweeps=2),
    Params(W=64, H0=40, D=4, H=60, seed=1),                      # overflows
    Params(W=96, H0=40, D=3, seed=2, shape="disk", drive=(-1, 2)),
])
@pytest.mark.parametrize("ids", [True, False])
def test_advance_makes_the_run_step_makes(p, ids, monkeypatch):
    monkeypatch.setattr(Simulation, "BATCH_STEPS", 5)  # several batches a run
    single, err1 = outcome(p, batched=False)
    batched, err2 = outcome(p, batched=True, ids=ids)
    assert err1 == err2
    assert single.records.as_arrays().keys() == batched.records.as_arrays().keys()
    for name, column in single.records.as_arrays().items():
        assert np.array_equal(column, getattr(batched.records, name)), name
    assert single.finished == batched.finished
    assert single.config_sha256() == batched.config_sha256()
    assert single.rng.bit_generator.state == batched.rng.bit_generator.state


def test_advance_keeps_to_the_step_limit_and_to_max_steps():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=1, steps=9), ids=False)
    sim.settle()
    assert len(sim.advance(4)) == 4 and sim.k == 4
    assert len(sim.advance()) == 5 and sim.finished


def test_advance_refuses_fewer_than_one_step():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=1), ids=False)
    sim.settle()
    with pytest.raises(ValueError, match="max_steps"):
        sim.advance(0)


def test_advance_steps_one_at_a_time_with_observers_or_check():
    sim = Simulation(Params(W=64, H0=40, D=4, seed=1), check=True)
    sim.settle()
    assert len(sim.advance()) == 1


class _Records(Hook):
    def __init__(self, reads_state):
        self.reads_state, self.seen = reads_state, []

    def update(self, sim, record):
        self.seen.append(record)


@pytest.mark.parametrize("reads_state", [False, True])
def test_drive_gives_every_record_to_the_hooks(reads_state, monkeypatch):
    monkeypatch.setattr(Simulation, "BATCH_STEPS", 3)
    sim = Simulation(Params(W=64, H0=40, D=4, seed=1))
    hook = _Records(reads_state)
    assert drive(sim, [hook], until=10) is None
    assert [r.k for r in hook.seen] == list(range(11)) == list(sim.records.k)
