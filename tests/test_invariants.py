"""The run-time checker of MODEL.md section 9 (tetrisdrag.invariants).

It must pass on real runs of both engines, capped or not, and catch each
kind of corruption, naming the invariant that broke.  Corruptions are made
through the engines' ``load`` (a configuration that no run produces) or by
writing into an engine's own bookkeeping behind its back.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from tetrisdrag import invariants
from tetrisdrag.engines.fast import kernels as K
from tetrisdrag.invariants import DIMER_COUNT, FORCE, MOVABLE_LEFT, OBJECT_SHAPE, \
    SITE_COVERED_TWICE, InvariantViolation
from tetrisdrag.model import FREE, OBJECT, Params, WrapWarning
from tetrisdrag.simulation import Simulation

ENGINES = ("fast", "reference")
P = Params(W=32, H0=20, D=2, seed=4)


@pytest.fixture(autouse=True)
def _quiet_wrap_warning():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=WrapWarning)
        yield


def stepped(engine, k=3, params=P):
    """A checked simulation, settled and ``k`` steps in."""
    sim = Simulation(params, engine=engine, check=True)
    sim.settle()
    for _ in range(k):
        sim.step()
    return sim


def reload(sim, x, y, s, yc=None):
    e = sim._engine
    e.load(np.asarray(x, np.int32), np.asarray(y, np.int32), np.asarray(s, np.int32),
           e.xc, e.yc if yc is None else yc, e.X, e.Y, e.h_s)


def violation(sim, **kw) -> InvariantViolation:
    with pytest.raises(InvariantViolation) as info:
        sim.check_invariants(**kw)
    return info.value


def assert_names(exc: InvariantViolation, invariant: str):
    assert exc.invariant == invariant, f"{exc.invariant!r} raised, {invariant!r} expected"
    assert invariant in str(exc)


def covered(state) -> set:
    x, y, s = (np.asarray(a, dtype=np.int64) for a in (state.x, state.y, state.s))
    return set(zip(x.tolist(), y.tolist())) | set(zip(((x + s) % state.W).tolist(),
                                                      (y + 1).tolist()))


# -- real runs pass ---------------------------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("max_sweeps", [None, 1, 2])
def test_real_runs_pass(engine, max_sweeps):
    p = P.replace(max_sweeps=max_sweeps, seed=7)
    sim = Simulation(p, engine=engine, check=True)
    left_movable = []

    def on_step(sim, rec):
        st = sim.state
        movable = invariants.movable_mask(st.x, st.y, st.s, st.occupancy(), st.W)
        left_movable.append(int(movable.sum()))

    records = sim.run(on_step=on_step)
    assert sim.finished and len(records) == sim.k > 0
    if max_sweeps is None:
        assert not any(left_movable)
    else:
        # A cap leaves movable dimers behind (so the checker must, and does, allow it)...
        assert any(left_movable)
        # ...and the uncapped check would have refused that state.
        st = sim.state
        if invariants.movable_mask(st.x, st.y, st.s, st.occupancy(), st.W).any():
            assert_names(violation(sim, uncapped=True), MOVABLE_LEFT)


@pytest.mark.parametrize("engine", ENGINES)
def test_passes_at_the_narrowest_and_an_end_of_p_right(engine):
    p = Params(W=12, H0=20, D=4, seed=5, p_right=1.0)  # W = 2D + 4, wraps around
    Simulation(p, engine=engine, check=True).run()


# -- (a) a site covered twice ----------------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("how", ["onto_lower", "onto_upper", "onto_object"])
def test_site_covered_twice(engine, how):
    sim = stepped(engine)
    st = sim.state
    x, y, s = st.x.copy(), st.y.copy(), st.s.copy()
    i, j = 5, 40
    if how == "onto_lower":  # dimer j exactly onto dimer i
        x[j], y[j], s[j] = x[i], y[i], s[i]
    elif how == "onto_upper":  # j's lower site onto i's upper site
        x[j], y[j] = (x[i] + s[i]) % st.W, y[i] + 1
    else:  # j's lower site onto the object's top vertex
        x[j], y[j] = st.xc, st.yc + st.D
    reload(sim, x, y, s)
    assert_names(violation(sim), SITE_COVERED_TWICE)


@pytest.mark.parametrize("engine", ENGINES)
def test_occupancy_disagreeing_with_the_arrays(engine):
    """The engine's bookkeeping claims a dimer where it is not."""
    sim = stepped(engine)
    e, st = sim._engine, sim.state
    free_y, free_x = np.argwhere(st.occupancy() == FREE)[-1]
    if engine == "fast":
        e.owner[free_y * K.row_bits(st.W) + free_x // 2] = 0
    else:
        e.occ[(int(free_x), int(free_y))] = 0
    assert_names(violation(sim), SITE_COVERED_TWICE)
    assert "occupancy" in str(violation(sim))


# -- (b) a dimer lost ---------------------------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("which", [0, -1])
def test_dimer_lost(engine, which):
    sim = stepped(engine)
    st = sim.state
    keep = np.delete(np.arange(st.n_dimers), which)
    reload(sim, st.x[keep], st.y[keep], st.s[keep])
    assert_names(violation(sim), DIMER_COUNT)


@pytest.mark.parametrize("engine", ENGINES)
def test_dimer_lost_is_caught_by_a_checked_step(engine):
    """Simulation(check=True) checks after every step, not only when asked."""
    sim = stepped(engine, k=2)
    st = sim.state
    reload(sim, st.x[1:], st.y[1:], st.s[1:])
    with pytest.raises(InvariantViolation) as info:
        sim.step()
    assert_names(info.value, DIMER_COUNT)


# -- (c) a movable dimer left after an uncapped relaxation --------------------------------

def lift_one(st):
    """Copies of the arrays with one dimer lifted by (0, 2) into free space."""
    occ = covered(st) | {tuple(v) for v in st.object_sites().tolist()}
    for d in np.argsort(-st.y, kind="stable"):  # from the top: free space is there
        x, y, s = int(st.x[d]), int(st.y[d]), int(st.s[d])
        targets = [(x, y + 2), ((x + s) % st.W, y + 3)]
        if y + 3 < st.H and not any(t in occ for t in targets):
            ys = st.y.copy()
            ys[d] += 2
            return st.x.copy(), ys, st.s.copy(), int(d)
    raise AssertionError("no dimer can be lifted into free space")


@pytest.mark.parametrize("engine", ENGINES)
def test_movable_dimer_left(engine):
    sim = stepped(engine)
    x, y, s, d = lift_one(sim.state)
    reload(sim, x, y, s)
    exc = violation(sim, uncapped=True)
    assert_names(exc, MOVABLE_LEFT)
    sim.check_invariants(uncapped=False)  # after a capped relaxation this is allowed


@pytest.mark.parametrize("engine", ENGINES)
def test_movable_dimer_left_after_settling(engine):
    sim = Simulation(P, engine=engine, check=True)
    sim.settle()
    reload(sim, *lift_one(sim.state)[:3])
    assert_names(violation(sim), MOVABLE_LEFT)


# -- (d) the object not at its diamond -------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
def test_yc_changed_without_the_occupancy(engine):
    sim = stepped(engine, k=0)
    sim.run()  # the object ends above the bed, with free space around it
    st = sim.state
    occ = covered(st)
    for delta in (2, 4, 6, -2, -4):
        sites = st.object_sites() + np.array([0, delta])
        if sites[:, 1].min() >= 0 and sites[:, 1].max() < st.H and \
                not any(tuple(v) in occ for v in sites.tolist()):
            break
    else:
        pytest.fail("no free place for the object found: choose another case")
    sim._engine.yc += delta
    assert_names(violation(sim), OBJECT_SHAPE)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("shape", ["disk", "plate"])
def test_object_moved_sideways_without_the_occupancy(engine, shape):
    """Any shape: an object whose column changed behind the grid's back is caught."""
    sim = stepped(engine, k=0, params=P.replace(shape=shape, drive=(1, 1)))
    sim.run()  # the object ends above the bed, with free space around it
    st = sim.state
    occ = covered(st)
    for delta in (2, -2, 4, -4, 6, -6):
        sites = (st.object_sites() + np.array([delta, 0])) % np.array([st.W, st.H + 1])
        if not any(tuple(v) in occ for v in sites.tolist()):
            break
    else:
        pytest.fail("no free place for the object found: choose another case")
    sim._engine.xc = (sim._engine.xc + delta) % P.W
    assert_names(violation(sim), OBJECT_SHAPE)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("shape,drive", [("disk", (0, 1)), ("plate", (0, 1)), ("disk", (2, 1)),
                                         ("plate", (-1, 3)), ("diamond", (-5, 1))])
def test_checked_runs_pass_for_any_shape_and_drive(engine, shape, drive):
    """Every invariant holds after every step of real runs, across the boundary too."""
    p = P.replace(W=24, H0=20, D=5, shape=shape, drive=drive, steps=40)
    sim = stepped(engine, k=0, params=p)
    sim.run()
    assert sim.k > 0 and sim.state.xc != p.xc or drive[0] == 0


@pytest.mark.parametrize("engine", ENGINES)
def test_object_value_written_into_a_free_site(engine):
    sim = stepped(engine)
    e, st = sim._engine, sim.state
    free_y, free_x = np.argwhere(st.occupancy() == FREE)[0]
    if engine == "fast":
        e.owner[free_y * K.row_bits(st.W) + free_x // 2] = OBJECT
    else:
        e.occ[(int(free_x), int(free_y))] = OBJECT
    assert_names(violation(sim), OBJECT_SHAPE)


@pytest.mark.parametrize("engine", ENGINES)
def test_object_site_freed(engine):
    sim = stepped(engine)
    e, st = sim._engine, sim.state
    bx, by = st.xc, st.yc - st.D  # the bottom vertex
    if engine == "fast":
        e.owner[by * K.row_bits(st.W) + bx // 2] = FREE
    else:
        del e.occ[(bx, by)]
    assert_names(violation(sim, uncapped=False), OBJECT_SHAPE)


# -- (e) the force ------------------------------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
def test_force_invariant(engine):
    sim = stepped(engine)
    st, n = sim.state, sim.settled.n_dimers
    with pytest.raises(InvariantViolation) as info:
        invariants.check(st, n_dimers=n, F=-1)
    assert_names(info.value, FORCE)
    with pytest.raises(InvariantViolation) as info:
        invariants.check(st, n_dimers=n, F=3, newly_free=True)
    assert_names(info.value, FORCE)
    # Controls: what the invariant allows.
    invariants.check(st, n_dimers=n, F=3, newly_free=False)
    invariants.check(st, n_dimers=n, F=0, newly_free=True)
    invariants.check(st, n_dimers=n, F=0)


@pytest.mark.parametrize("engine", ENGINES)
def test_wrong_force_is_caught_by_a_checked_step(engine):
    """An engine that reports a force when nothing was in the way is caught."""
    sim = Simulation(P.replace(seed=7), engine=engine, check=True)  # last step: F = 0
    sim.settle()
    real_step = sim._engine.step

    def lying_step(k, max_sweeps=None):
        xc, yc, z, F, moves, sweeps, done = real_step(k, max_sweeps)
        return xc, yc, z, F + 1, moves, sweeps, done

    sim._engine.step = lying_step
    with pytest.raises(InvariantViolation) as info:
        sim.run()
    assert_names(info.value, FORCE)
    # Caught at the first step whose newly occupied sites were all free (the last here).
    assert sim.records.F[-1] == 1 and sim.finished


@pytest.mark.parametrize("shape,drive,both", [("diamond", (0, 1), True), ("disk", (-1, 2), True),
                                              ("plate", (1, 1), False), ("plate", (-3, 1), False)])
def test_newly_occupied_all_free_matches_the_force(shape, drive, both):
    """Real runs: F == 0 exactly when tagging starts from free sites only.  (A plate
    carries a heap out of the bed on its flat top: its force never drops to 0.)"""
    sim = Simulation(P.replace(seed=9, shape=shape, drive=drive), engine="fast")
    sim.settle()
    seen = set()
    while not sim.finished:
        free = invariants.newly_occupied_all_free(sim.state, sim._engine.occupancy(),
                                                  sim.next_push())
        rec = sim.step()
        assert (rec.F == 0) == free
        seen.add(free)
    assert seen == ({True, False} if both else {False})
