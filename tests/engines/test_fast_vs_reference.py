"""The fast engine against the reference engine, step by step, on generated cases.

The reference engine (:mod:`tetrisdrag.engines.reference`) is MODEL.md read
literally; the fast one (:mod:`tetrisdrag.engines.fast`) is event-driven
numba code.  MODEL.md fixes every random draw, so the two must agree on
everything, always: the deposited bed, settling, every step's record, the
lifted cluster, the moved dimers, the configuration (with the same dimer ids),
the occupancy grid and the generator's state.  A ``LatticeOverflow`` must come
at the same step, with the same ``needed_H``, and change nothing.

The second half starts both engines from random unphysical configurations
(loose packings, long rows of movable dimers, the object anywhere), and checks
the fast engine's kernels and bookkeeping (first move, candidate set, tagging,
column tops, row bits, shuffle) against the brute-force oracles of
``tests/naive.py``.
"""

from __future__ import annotations

import inspect
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from numba import njit

from tetrisdrag.engines import engine_class
from tetrisdrag.engines.fast import kernels as K
from tetrisdrag.engines.fast import pcg
from tetrisdrag.model import FREE, OBJECT, SHAPES, LatticeOverflow, Params, WrapWarning, \
    default_H
from tetrisdrag.trace import config_sha256

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import naive  # noqa: E402  (tests/naive.py)

ENGINES = ("fast", "reference")


# -- running both engines in lockstep ----------------------------------------------

def snapshot(e) -> dict:
    """Everything observable about an engine's state."""
    x, y, s = e.configuration()
    return {"x": np.asarray(x, dtype=np.int64), "y": np.asarray(y, dtype=np.int64),
            "s": np.asarray(s, dtype=np.int64), "yc": int(e.yc), "xc": int(e.xc),
            "drive_progress": (int(e.X), int(e.Y)), "h_s": float(e.h_s),
            "last_cluster": np.sort(np.asarray(e.last_cluster, dtype=np.int64)),
            "last_moved": np.sort(np.asarray(e.last_moved, dtype=np.int64)),
            "occupancy": np.asarray(e.occupancy()), "rng": e.rng.bit_generator.state}


def assert_same(a: dict, b: dict, where: str):
    """``a`` and ``b`` (snapshots) agree on every field; the message says where not."""
    assert a.keys() == b.keys()
    for key in a:
        va, vb = a[key], b[key]
        if isinstance(va, np.ndarray):
            same = va.shape == vb.shape and np.array_equal(va, vb)
        else:
            same = va == vb and type(va) is type(vb)
        assert same, f"{where}: {key} differs:\n  fast      {va!r}\n  reference {vb!r}"


def lockstep(p: Params) -> dict:
    """Run both engines side by side on ``p``, comparing after every phase.

    Returns a summary (for tests that want to know what happened).
    """
    engines = {}
    for name in ENGINES:
        engines[name] = engine_class(name)(p, np.random.default_rng(p.seed))
    fast, ref = engines["fast"], engines["reference"]
    assert_same(snapshot(fast), snapshot(ref), "after deposition")

    sf, sr = fast.settle(), ref.settle()
    assert tuple(map(int, sf)) == tuple(map(int, sr)), f"settle (moves, sweeps): {sf} vs {sr}"
    assert type(fast.h_s) is float and fast.h_s == ref.h_s
    after_settle = snapshot(fast)
    assert_same(after_settle, snapshot(ref), "after settling")
    assert len(after_settle["x"]) == len(snapshot(ref)["x"])  # n_dimers

    summary = {"n_steps": 0, "overflow": None, "finished": False,
               "n_dimers": len(after_settle["x"])}
    k = 0
    while p.steps is None or k < p.steps:
        before = {name: snapshot(e) for name, e in engines.items()}
        out, err = {}, {}
        for name, e in engines.items():
            try:
                out[name] = e.step(k, p.max_sweeps)
            except LatticeOverflow as exc:
                err[name] = exc
        assert err.keys() == set() or err.keys() == set(ENGINES), \
            f"step {k}: only {sorted(err)} raised LatticeOverflow"
        if err:
            ef, er = err["fast"], err["reference"]
            assert (ef.k, ef.H, ef.needed_H) == (er.k, er.H, er.needed_H) == \
                (k, p.H, er.needed_H), f"step {k}: overflow {vars(ef)} vs {vars(er)}"
            assert er.needed_H > p.H
            for name, e in engines.items():
                assert_same(snapshot(e), before[name], f"{name} after refused step {k}")
            summary["overflow"] = (k, er.needed_H)
            break
        rf, rr = out["fast"], out["reference"]
        # (xc, yc, z, F, moves, sweeps, finished): equal values *and* kinds (z a float).
        assert [type(v) is float for v in rf] == [type(v) is float for v in rr]
        assert tuple(rf) == tuple(rr), f"step {k}: fast {rf} vs reference {rr}"
        assert_same(snapshot(fast), snapshot(ref), f"after step {k}")
        k += 1
        summary["n_steps"] = k
        if rr[-1]:
            summary["finished"] = True
            break
    assert fast.rng.bit_generator.state == ref.rng.bit_generator.state
    return summary


# -- generated cases ------------------------------------------------------------------

P_RIGHT = st.one_of(st.sampled_from([0.0, 1.0, 0.5]), st.floats(0.0, 1.0))


#: Widths whose bitmap rows are padded (``K.row_bits(W) > W // 2``): one row a
#: word, and rows of several words.
PADDED_WIDTHS = (128, 256)


@st.composite
def small_params(draw, widths=None, max_H0=40):
    """Small runs: ``W`` even, 8..64 and >= 2D + 4, or one of ``widths``."""
    D = draw(st.integers(1, 6))
    W = 2 * draw(st.integers(max(4, D + 2), 32)) if widths is None else \
        draw(st.sampled_from(widths))
    H0 = draw(st.integers(2 * D + 2, max_H0))
    H_min, H_def = H0 + 2 * D + 2, default_H(H0, D)
    # Small H provokes LatticeOverflow often enough to test it.
    H = draw(st.one_of(st.integers(H_min, min(H_min + 3, H_def)), st.integers(H_min, H_def),
                       st.just(H_def)))
    return Params(W=W, H0=H0, D=D, H=H, p_right=draw(P_RIGHT),
                  max_sweeps=draw(st.sampled_from([None, 1, 2, 3])),
                  seed=draw(st.integers(0, 2**32)),
                  steps=draw(st.one_of(st.none(), st.integers(0, 15))))


#: Drives whose first push is each of the five push vectors (MODEL.md section 2).
FIRST_PUSH = {(0, 2): (0, 1), (1, 1): (1, 1), (-1, 1): (-1, 1), (2, 0): (1000, 1),
              (-2, 0): (-1000, 1)}


@st.composite
def drives(draw):
    """Drives ``a:b``: vertical, steep, along the axis, shallow, near-horizontal,
    negative ``a``, ``b`` up to 10, and multiples of a direction (``2:2``)."""
    b = draw(st.integers(1, 10))
    a = draw(st.one_of(st.integers(-b, b), st.integers(-30 * b, 30 * b),
                       st.sampled_from([0, 1000 * b, -1000 * b])))
    return a, b


@st.composite
def v2_params(draw, widths=None, max_H0=40):
    """Protocol v2 runs: any shape, any drive; small beds, small and minimal heights."""
    p = draw(small_params(widths, max_H0))
    a, b = drive = draw(drives())
    steps = p.steps
    if abs(a) > b and (steps is None or steps > 24):
        steps = draw(st.integers(0, 24))  # shallow drives take many steps to leave the bed
    return p.replace(shape=draw(st.sampled_from(list(SHAPES))), drive=drive, steps=steps)


def lockstep_settings(max_examples: int):
    """The lockstep tests' settings: no deadline (a case may compile), random
    cases each run, and a failing case printed so that it can be replayed."""
    return settings(max_examples=max_examples, deadline=None, derandomize=False, print_blob=True,
                    suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(autouse=True)
def _quiet_wrap_warning():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=WrapWarning)
        yield


@lockstep_settings(2300)
@given(small_params())
@example(Params(W=16, H0=8, D=1, seed=1, p_right=0.0))                 # all lean left
@example(Params(W=16, H0=8, D=1, seed=1, p_right=1.0))                 # all lean right
@example(Params(W=12, H0=20, D=4, seed=5))                             # W = 2D + 4
@example(Params(W=16, H0=14, D=6, seed=7, max_sweeps=1))               # W = 2D + 4, cap 1
@example(Params(W=32, H0=20, D=2, seed=3, max_sweeps=1, p_right=1.0))  # cap 1
@example(Params(W=64, H0=40, D=4, seed=1, steps=0))                    # no step at all
@example(Params(W=32, H0=20, D=2, seed=1, steps=3, max_sweeps=2))
@example(Params(W=16, H0=8, D=1, H=12, seed=1))                        # overflow at step 1
@example(Params(W=32, H0=20, D=2, H=26, seed=1))                       # overflow at step 5
@example(Params(W=8, H0=4, D=1, H=8, seed=2**32, p_right=0.0))         # smallest everything
def test_engines_agree_step_by_step(p):
    lockstep(p)


@lockstep_settings(500)
@given(v2_params())
@example(Params(W=64, H0=30, D=3, H=58, seed=1, drive=(1, 2)))             # a v2 vector
@example(Params(W=20, H0=30, D=2, H=54, seed=1, drive=(4, 1), steps=30))   # wraps around W
@example(Params(W=32, H0=20, D=2, H=26, seed=1, drive=(1, 1)))             # overflows
@example(Params(W=12, H0=20, D=4, seed=5, shape="disk", drive=(-1, 1)))    # W = 2D + 4
@example(Params(W=16, H0=14, D=6, seed=7, shape="plate", drive=(-7, 3), max_sweeps=1))
@example(Params(W=8, H0=4, D=1, H=8, seed=2, shape="plate", drive=(1000, 1), steps=20))
@example(Params(W=40, H0=20, D=5, seed=3, shape="disk", drive=(3, 10)))    # disk != diamond
def test_engines_agree_on_shapes_and_drives(p):
    lockstep(p)


@lockstep_settings(60)
@given(st.one_of(small_params(PADDED_WIDTHS, 24), v2_params(PADDED_WIDTHS, 24)))
@example(Params(W=128, H0=20, D=3, seed=1))
@example(Params(W=256, H0=12, D=2, seed=2, drive=(3, 1), shape="disk"))
def test_engines_agree_with_padded_rows(p):
    """Widths whose bitmap rows are padded past their sites."""
    lockstep(p)


def untracked_lockstep(p: Params) -> int:
    """The fast engine without ids (``tetrisdrag trace``'s) against the reference:
    after settling and after every step the same records, the same dimers (by
    row, then column), the same hash and the same generator state; a refused
    step changes nothing.  Returns the number of steps made."""
    fast = engine_class("fast")(p, np.random.default_rng(p.seed), ids=False)
    ref = engine_class("reference")(p, np.random.default_rng(p.seed))

    def same_bed(where):
        x, y, s = (np.asarray(a, dtype=np.int64) for a in ref.configuration())
        order = np.lexsort((x, y))
        got = [np.asarray(a, dtype=np.int64) for a in fast.configuration()]
        for name, a, b in zip("xys", got, (x[order], y[order], s[order])):
            assert np.array_equal(a, b), f"{where}: {name} differs"
        assert fast.n == ref.n == len(x)
        assert fast.config_sha256() == config_sha256(x, y, s), f"{where}: hash"
        assert fast.rng.bit_generator.state == ref.rng.bit_generator.state, f"{where}: rng"
        assert (fast.xc, fast.yc, fast.X, fast.Y) == (ref.xc, ref.yc, ref.X, ref.Y), where

    assert tuple(map(int, fast.settle())) == tuple(map(int, ref.settle()))
    assert fast.h_s == ref.h_s
    same_bed("after settling")
    k = 0
    while p.steps is None or k < p.steps:
        out = []
        for e in (fast, ref):
            try:
                out.append(e.step(k, p.max_sweeps))
            except LatticeOverflow as exc:
                out.append(("overflow", exc.k, exc.needed_H))
        assert out[0] == out[1], f"step {k}: fast {out[0]} vs reference {out[1]}"
        same_bed(f"after step {k}")
        if out[0][0] == "overflow" or out[0][-1]:
            break
        k += 1
    return k


@lockstep_settings(600)
@given(small_params())
@example(Params(W=16, H0=8, D=1, H=12, seed=1))                        # overflow at step 1
@example(Params(W=8, H0=4, D=1, H=8, seed=2**32, p_right=0.0))         # smallest everything
def test_engine_without_ids_agrees(p):
    untracked_lockstep(p)


@lockstep_settings(300)
@given(v2_params())
@example(Params(W=20, H0=30, D=2, H=54, seed=1, drive=(4, 1), steps=30))   # wraps around W
@example(Params(W=32, H0=20, D=2, H=26, seed=1, drive=(1, 1)))             # overflows
def test_engine_without_ids_agrees_on_shapes_and_drives(p):
    untracked_lockstep(p)


@lockstep_settings(60)
@given(st.one_of(small_params(PADDED_WIDTHS, 24), v2_params(PADDED_WIDTHS, 24)))
@example(Params(W=128, H0=20, D=3, seed=1))
def test_engine_without_ids_agrees_with_padded_rows(p):
    untracked_lockstep(p)


@pytest.mark.parametrize("ids", [True, False])
def test_tagging_list_grows(ids):
    """The list a step tags into starts short and doubles when a cluster outgrows
    it (untag, grow, tag again): from one entry, every step is still the
    reference's, and so is every bed after it."""
    p = Params(W=64, H0=40, D=4, seed=3, drive=(1, 2))
    fast = engine_class("fast")(p, np.random.default_rng(p.seed), ids=ids)
    ref = engine_class("reference")(p, np.random.default_rng(p.seed))
    fast.settle(), ref.settle()
    fast.tagged = np.empty(1, np.int64)
    for k in range(60):
        out = fast.step(k, None)
        assert out == ref.step(k, None), f"step {k}"
        assert fast.config_sha256() == config_sha256(*ref.configuration()), f"step {k}"
        if ids:
            assert np.array_equal(fast.last_cluster, np.sort(ref.last_cluster)), f"step {k}"
        if out[-1]:
            break
    assert len(fast.tagged) > 1


def test_engine_without_ids_refuses_id_reads():
    """What needs ids says so, rather than answering in another numbering."""
    p = Params(W=32, H0=20, D=2, seed=1)
    e = engine_class("fast")(p, np.random.default_rng(1), ids=False)
    e.settle()
    e.step(0)
    for read in (lambda: e.last_cluster, lambda: e.last_moved, lambda: e.occupancy(),
                 lambda: e.positions(np.arange(3))):
        with pytest.raises(RuntimeError, match="ids=False"):
            read()


def test_lockstep_sees_the_drive():
    """A drive moves the object sideways in both engines, and the run ends as the
    shared vector W64_H58_H0-30_D3_seed1_p0.5_drive1x1 says (30 steps: one row a step)."""
    s = lockstep(Params(W=64, H0=30, D=3, H=58, seed=1, drive=(1, 1)))
    assert s["finished"] and s["n_steps"] == 30


def test_lockstep_sees_overflow_and_end():
    """The harness sees both endings; the numbers are those of the shared vectors
    W16_H12_H0-8_D1_seed1_p0.5_minH (overflow at k=1, row 12 of 0..11) and
    W16_H28_H0-8_D1_seed1_p0.5 (5 steps)."""
    s = lockstep(Params(W=16, H0=8, D=1, H=12, seed=1))
    assert s["overflow"] == (1, 13) and not s["finished"]
    s = lockstep(Params(W=16, H0=8, D=1, seed=1))
    assert s["finished"] and s["overflow"] is None and s["n_steps"] == 5


@pytest.mark.parametrize("engine", ENGINES)
def test_refused_step_keeps_last_cluster(engine):
    """A step refused by LatticeOverflow changes nothing, ``last_cluster`` included.

    Minimal case: W=16, H=12, H0=8, D=1, seed=1 overflows at step 1.
    """
    p = Params(W=16, H0=8, D=1, H=12, seed=1)
    e = engine_class(engine)(p, np.random.default_rng(p.seed))
    e.settle()
    e.step(0)
    before = snapshot(e)
    with pytest.raises(LatticeOverflow):
        e.step(1)
    assert_same(snapshot(e), before, f"{engine} after the refused step")


@settings(max_examples=80, deadline=None, print_blob=True)
@given(small_params(), st.integers(0, 6), st.data())
def test_cheap_reads_agree(p, n_steps, data):
    """``positions``, ``occupancy(window)`` and ``column_tops`` (the observers' reads):
    the same on both engines, and as brute force says, after a few steps."""
    engines = [engine_class(name)(p, np.random.default_rng(p.seed)) for name in ENGINES]
    for e in engines:
        e.settle()
        for k in range(n_steps):
            try:
                e.step(k, p.max_sweeps)
            except LatticeOverflow:
                break
    fast, ref = engines
    x, y, s = ref.configuration()
    n = len(x)
    ids = np.array(data.draw(st.lists(st.integers(0, n - 1), max_size=20)), dtype=np.int64)
    for a, b, want in zip(fast.positions(ids), ref.positions(ids), (x, y, s)):
        assert np.array_equal(np.asarray(a), np.asarray(want)[ids])
        assert np.array_equal(np.asarray(b), np.asarray(want)[ids])
    x0 = data.draw(st.integers(-p.W, p.W - 1))
    x1 = data.draw(st.integers(x0 + 1, x0 + p.W))
    y0 = data.draw(st.integers(0, p.H - 1))
    y1 = data.draw(st.integers(y0 + 1, p.H))
    win = (x0, x1, y0, y1)
    full = ref.occupancy()
    want = full[y0:y1][:, np.arange(x0, x1) % p.W]
    assert np.array_equal(fast.occupancy(win), want), f"window {win}"
    assert np.array_equal(ref.occupancy(win), want), f"window {win}"
    assert np.array_equal(fast.occupancy(), full)
    cols = data.draw(st.lists(st.integers(0, p.W - 1), min_size=1, max_size=12))
    start = data.draw(st.lists(st.integers(-1, p.H - 1), min_size=len(cols),
                               max_size=len(cols)))
    occ = naive.occupancy(x, y, s, p.W, naive.diamond_sites(ref.xc, ref.yc, p.D, p.W))
    expect = [naive.column_top_below(occ, c, t) for c, t in zip(cols, start)]
    assert np.asarray(fast.column_tops(cols, start)).tolist() == expect
    assert np.asarray(ref.column_tops(cols, start)).tolist() == expect


@pytest.mark.parametrize("W,H0,D,seed,max_sweeps",
                         [(96, 40, 6, 11, None), (96, 40, 6, 12, 2), (80, 48, 3, 13, None)])
def test_engines_agree_on_a_larger_bed(W, H0, D, seed, max_sweeps):
    """Beyond what the generated cases can afford: a wide bed, a full withdrawal."""
    s = lockstep(Params(W=W, H0=H0, D=D, seed=seed, max_sweeps=max_sweeps, p_right=0.45))
    assert s["finished"] and s["n_steps"] >= H0 // 2


# -- unphysical configurations: both engines, and the kernels against brute force ----------

@st.composite
def packings(draw, max_half_W=20, max_H=30, start=False, shapes=None, widths=None):
    """A random unphysical configuration (lots of movable dimers) and the object.

    ``W`` is even, 8 to ``2 max_half_W``, or one of ``widths``.
    With ``start`` the object is at its start position (``yc = D``), else anywhere
    on its lattice (``yc - D`` even, so that its bottom vertex is a site).  Without
    ``shapes`` it is the diamond at the start column; with ``shapes`` it is one of
    them, anywhere on its sublattice (any column), and the case is returned as
    ``(shape, xc, W, H, D, yc, obj, x, y, s)``.
    """
    shape = "diamond" if shapes is None else draw(st.sampled_from(shapes))
    D = draw(st.integers(1, 4))
    W = 2 * draw(st.integers(max(4, D + 2), max_half_W)) if widths is None else \
        draw(st.sampled_from(widths))
    H = draw(st.integers(4 * D + 4, max(4 * D + 4, max_H)))
    xc0, yc0 = naive.start_xc(W), naive.start_yc(shape, D)
    if shapes is None:
        xc, yc = xc0, D if start else D + 2 * draw(st.integers(0, (H - 2 * D - 1) // 2))
    else:
        xc = xc0 if start else draw(st.integers(0, W - 1))
        lift = (xc - xc0) % 2 + 2 * draw(st.integers(0, (H - 2 * D - 3) // 2))
        yc = yc0 if start else yc0 + lift
    obj = naive.shape_sites(shape, xc, yc, D, W)
    x, y, s = naive.random_packing(W, H, obj, draw(st.integers(0, W * H)),
                                   draw(st.integers(0, 2**32)))
    return (W, H, D, yc, obj, x, y, s) if shapes is None else \
        (shape, xc, W, H, D, yc, obj, x, y, s)


def loaded(engine, W, H, D, yc, x, y, s, seed=0, shape="diamond", xc=None, drive=(0, 1),
           progress=None):
    """An engine holding the configuration ``x, y, s`` with the object at ``(xc, yc)``
    (``xc`` default: the start column), the drive's progress ``progress`` (default:
    displaced from the start by ``(xc - xc0, yc - yc0)``)."""
    p = Params(W=W, H0=2 * D + 2, D=D, H=H, seed=seed, shape=shape, drive=drive)
    e = engine_class(engine)(p, np.random.default_rng(seed), deposit=False)
    xc = p.xc if xc is None else xc
    X, Y = (xc - p.xc, yc - p.yc0) if progress is None else progress
    e.load(np.array(x, np.int32), np.array(y, np.int32), np.array(s, np.int32), xc, yc,
           X, Y, 0.0)
    return e


def internal(e):
    """The fast engine's own ``x, y, s`` arrays, in its internal dimer numbering
    (which is what ``owner`` and the candidate set speak)."""
    if hasattr(e, "dim"):  # one record per dimer
        return e.dim[:, K.X], e.dim[:, K.Y], e.dim[:, K.S]
    return e.dx, e.dy, e.ds


def candidate_bits(e):
    """``(cand, csum, rowbits)`` of the fast engine's set of dimers to look at, as
    sets: candidate lower sites ``(x // 2, y)``, non-zero words ``(word, y)``, rows."""
    cand, csum, rowbits = e.cands
    NW, NS = K.words(e.W)
    sites = {(w % NW * 64 + b, w // NW) for w in np.flatnonzero(cand) for b in range(64)
             if int(cand[w]) >> b & 1}
    sums = {(w % NS * 64 + b, w // NS) for w in np.flatnonzero(csum) for b in range(64)
            if int(csum[w]) >> b & 1}
    rows = {w * 64 + b for w in np.flatnonzero(rowbits) for b in range(64)
            if int(rowbits[w]) >> b & 1}
    return sites, sums, rows


def assert_candidates_cover_movable(e, object_sites):
    """Every movable dimer is in the fast engine's set, and the set's bits are sound.

    The set (a bit at each candidate's lower site, a summary bit per non-zero word,
    a bit per non-empty row) may hold more than the movable dimers, never fewer: a
    relaxation only looks at it.  Every bit is a dimer's lower site.
    """
    x, y, s = internal(e)
    occ = naive.occupancy(x, y, s, e.W, object_sites)  # also: nothing covered twice
    movable = np.array(naive.movable(occ, x, y, s, e.W), dtype=bool)
    sites, sums, rows = candidate_bits(e)
    lower = {(int(a) // 2, int(b)) for a, b in zip(x, y)}
    assert sites <= lower, f"candidate bits {sorted(sites - lower)} are no dimer's lower site"
    missing = [d for d in np.flatnonzero(movable) if (int(x[d]) // 2, int(y[d])) not in sites]
    assert not missing, f"movable dimers {missing} are not candidates"
    assert sums == {(xi // 64, row) for xi, row in sites}, "summary bits disagree"
    assert rows == {row for _, row in sites}, "row bits disagree"


@settings(max_examples=60, deadline=None, print_blob=True)
@given(packings(max_half_W=32, max_H=20, start=True), st.integers(0, 2**32),
       st.sampled_from([None, 1, 2]))
def test_engines_agree_on_unphysical_configurations(case, seed, cap):
    """From a random loose packing (many movable dimers, long rows): sweep by sweep,
    then a few steps, both engines agree; the fast one's candidates stay sound."""
    W, H, D, yc, obj, x, y, s = case
    unphysical_lockstep(loaded("fast", W, H, D, yc, x, y, s, seed),
                        loaded("reference", W, H, D, yc, x, y, s, seed), obj, cap)


@settings(max_examples=60, deadline=None, print_blob=True)
@given(packings(max_half_W=32, max_H=20, shapes=list(SHAPES)), st.integers(0, 2**32),
       st.sampled_from([None, 1, 2]), drives())
def test_engines_agree_on_unphysical_configurations_any_shape_and_drive(case, seed, cap, drive):
    """The same from any shape anywhere (across the periodic boundary too), any drive."""
    shape, xc, W, H, D, yc, obj, x, y, s = case
    fast, ref = (loaded(name, W, H, D, yc, x, y, s, seed, shape, xc, drive) for name in ENGINES)
    unphysical_lockstep(fast, ref, obj, cap)


@settings(max_examples=30, deadline=None, print_blob=True)
@given(packings(max_H=16, shapes=list(SHAPES), widths=PADDED_WIDTHS), st.integers(0, 2**32),
       st.sampled_from([None, 1, 2]), drives())
def test_engines_agree_on_unphysical_configurations_with_padded_rows(case, seed, cap, drive):
    """The same on widths whose bitmap rows are padded past their sites."""
    shape, xc, W, H, D, yc, obj, x, y, s = case
    fast, ref = (loaded(name, W, H, D, yc, x, y, s, seed, shape, xc, drive) for name in ENGINES)
    unphysical_lockstep(fast, ref, obj, cap)


def unphysical_lockstep(fast, ref, obj, cap):
    """Sweep by sweep, then three steps: both engines agree, the candidates stay sound."""
    p = ref.p
    for sweep in range(60):
        mf, mr = fast.relax(1), ref.relax(1)
        assert tuple(map(int, mf)) == tuple(map(int, mr)), f"sweep {sweep}: {mf} vs {mr}"
        assert_same(snapshot(fast), snapshot(ref), f"after sweep {sweep}")
        assert_candidates_cover_movable(fast, obj)
        if mf[0] == 0:
            break
    for k in range(3):
        out = []
        for e in (fast, ref):
            try:
                out.append(e.step(k, cap))
            except LatticeOverflow as exc:
                out.append(("overflow", exc.k, exc.needed_H))
        assert out[0] == out[1], f"step {k}: {out[0]} vs {out[1]}"
        if out[0][0] == "overflow":
            break
        assert_same(snapshot(fast), snapshot(ref), f"after step {k}")
        assert_candidates_cover_movable(fast, naive.shape_sites(p.shape, fast.xc, fast.yc,
                                                                p.D, p.W))


@pytest.mark.parametrize("W,s", [(64, 1), (128, -1), (100, 1), (300, -1)])
def test_engines_agree_on_a_long_movable_row(W, s):
    """A full row of dimers over empty rows: more movable dimers in one row (W/2)
    than the generated beds ever hold, spanning up to three candidate words."""
    H, D = 14, 1
    x = list(range(1, W, 2))  # row 9 (odd): the odd columns, all of them
    y = [9] * len(x)
    ss = [s] * len(x)
    fast, ref = (loaded(name, W, H, D, D, x, y, ss, seed=W) for name in ENGINES)
    for sweep in range(20):
        mf, mr = fast.relax(1), ref.relax(1)
        assert tuple(map(int, mf)) == tuple(map(int, mr)), f"sweep {sweep}: {mf} vs {mr}"
        assert_same(snapshot(fast), snapshot(ref), f"after sweep {sweep}")
        if mf[0] == 0:
            break
    assert sweep > 1


@settings(max_examples=150, deadline=None, print_blob=True)
@given(packings())
def test_first_move_and_candidates_match_brute_force(case):
    first_move_and_candidates_match_brute_force(case)


@settings(max_examples=40, deadline=None, print_blob=True)
@given(packings(max_H=20, widths=PADDED_WIDTHS))
def test_first_move_and_candidates_match_brute_force_with_padded_rows(case):
    first_move_and_candidates_match_brute_force(case)


def first_move_and_candidates_match_brute_force(case):
    W, H, D, yc, obj, x, y, s = case
    occ = naive.occupancy(x, y, s, W, obj)
    grid = kernel_site_map(K.first_move, occ, x, y, s, W, H)
    for d in range(len(x)):
        assert K.first_move(grid, x[d], y[d], s[d], W, K.row_bits(W)) == \
            naive.first_move(occ, x[d], y[d], s[d], W), f"dimer {(x[d], y[d], s[d])}"
    e = loaded("fast", W, H, D, yc, x, y, s)
    assert_candidates_cover_movable(e, obj)


def kernel_site_map(kernel, occ, x, y, s, W, H):
    """The site array ``kernel`` reads (its first argument), built from ``occ``.

    Layouts known (kernels.py's docstring), by the argument's name: ``owner``,
    int32 per site ``y * R + x // 2`` (``R = K.row_bits(W)``) holding an id, FREE
    or OBJECT; ``occ``,
    one bit per site (1: covered) in uint64 words; ``cell``, uint8 per site:
    EMPTY, LOWER_L / LOWER_R (a dimer's lower site by leaning), COVERED.
    """
    R = K.row_bits(W)
    owner = np.full(H * R, FREE, np.int32)
    for (sx, sy), o in occ.items():
        owner[sy * R + sx // 2] = OBJECT if o == naive.OBJ else o
    first = next(iter(inspect.signature(kernel.py_func).parameters))
    if first == "owner":
        return owner
    if first == "occ":
        bits = np.zeros((H * R + 63) // 64, np.uint64)
        for i in np.flatnonzero(owner != FREE):
            bits[i >> 6] |= np.uint64(1) << np.uint64(i & 63)
        return bits
    if first == "cell":
        cell = np.where(owner == FREE, K.EMPTY, K.COVERED).astype(np.uint8)
        for a, b, c in zip(x, y, s):
            cell[b * R + a // 2] = K.LOWER_R if c > 0 else K.LOWER_L
        return cell
    pytest.fail(f"{kernel.__name__} reads sites as {first!r}, a layout this test does not "
                f"know: update kernel_site_map")


@settings(max_examples=150, deadline=None, print_blob=True)
@given(packings(), st.sampled_from([1, None]))
def test_tag_matches_brute_force(case, cap):
    """Tagging from the object anywhere in a random packing: the force and the lifted
    cluster of a step are brute force's, on both engines (2 spare rows: no overflow)."""
    W, H, D, yc, obj, x, y, s = case
    want = naive.tag(naive.occupancy(x, y, s, W, obj), x, y, s, obj, W)
    for name in ENGINES:
        e = loaded(name, W, H + 2, D, yc, x, y, s)
        F = e.step(0, cap)[3]
        assert F == len(want), name
        assert np.asarray(e.last_cluster).tolist() == want, name


@settings(max_examples=200, deadline=None, print_blob=True)
@given(packings(shapes=list(SHAPES)), st.sampled_from(sorted(FIRST_PUSH)))
def test_tag_matches_brute_force_any_shape_and_push(case, push):
    """Tagging for each of the five push vectors, from any shape anywhere: brute
    force's cluster on both engines, and the object moves by the push."""
    tag_matches_brute_force_any_shape_and_push(case, push)


@settings(max_examples=40, deadline=None, print_blob=True)
@given(packings(max_H=20, shapes=list(SHAPES), widths=PADDED_WIDTHS),
       st.sampled_from(sorted(FIRST_PUSH)))
def test_tag_matches_brute_force_with_padded_rows(case, push):
    tag_matches_brute_force_any_shape_and_push(case, push)


def tag_matches_brute_force_any_shape_and_push(case, push):
    shape, xc, W, H, D, yc, obj, x, y, s = case
    want = naive.tag(naive.occupancy(x, y, s, W, obj), x, y, s, obj, W, push)
    for name in ENGINES:
        e = loaded(name, W, H + 2, D, yc, x, y, s, shape=shape, xc=xc, drive=FIRST_PUSH[push],
                   progress=(0, 0))
        assert e.step(0, 1)[3] == len(want), name
        assert np.asarray(e.last_cluster).tolist() == want, name
        assert (e.xc, e.yc) == ((xc + push[0]) % W, yc + push[1]), name


@settings(max_examples=100, deadline=None, print_blob=True)
@given(packings())
def test_settled_surface_height_matches_brute_force(case):
    """``h_s`` after settling a random packing: S / W from brute-force column tops."""
    W, H, D, yc, obj, x, y, s = case
    for name in ENGINES:
        e = loaded(name, W, H, D, yc, x, y, s)
        e.settle()
        cx, cy, cs = e.configuration()
        want = sum(naive.column_tops(cx, cy, cs, W)) / W
        assert type(e.h_s) is float and e.h_s == want, name


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(0, 200), max_size=300).filter(lambda r: len(set(r)) == len(r)),
       st.integers(1, 320))
def test_next_row_matches_brute_force(rows, start):
    H = 320
    bits = np.zeros((H + 63) // 64, np.uint64)
    for r in rows:
        bits[r >> 6] |= np.uint64(1) << np.uint64(r & 63)
    want = min((r for r in rows if r >= start), default=-1)
    assert K.next_row(bits, start, H) == (want if start < H else -1)
    assert K.next_row(bits, 0, H) == min(rows, default=-1)


@pytest.mark.parametrize("n", [0, 1, 2, 3, 17, 64])
def test_shuffle_is_models_shuffle(n):
    """The kernel's shuffle draws and swaps exactly as MODEL.md section 4 says."""
    a = np.arange(n, dtype=np.int32)
    r1, r2 = np.random.default_rng(n), np.random.default_rng(n)
    rs = pcg.load(r1)
    K.shuffle(a, n, rs)
    pcg.store(rs, r1)
    b = list(range(n))
    naive.shuffle(b, r2)
    assert a.tolist() == b
    assert r1.bit_generator.state == r2.bit_generator.state


@njit
def _draws(rs, out):
    for i in range(out.shape[0]):
        out[i] = pcg.random(rs)


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 2**64 - 1), st.integers(0, 5), st.integers(1, 3000))
def test_inline_pcg64_is_numpys(seed, skip, n):
    """The kernels' own PCG64 draws NumPy's ``Generator.random()`` values, and leaves
    the generator where NumPy's would be (other state fields kept)."""
    mine, numpys = np.random.default_rng(seed), np.random.default_rng(seed)
    mine.integers(0, 2**31, skip), numpys.integers(0, 2**31, skip)
    mine.bit_generator.state = {**mine.bit_generator.state, "has_uint32": 1, "uinteger": 7}
    numpys.bit_generator.state = {**numpys.bit_generator.state, "has_uint32": 1, "uinteger": 7}
    out = np.empty(n)
    rs = pcg.load(mine)
    _draws(rs, out)
    pcg.store(rs, mine)
    assert out.tolist() == numpys.random(n).tolist()
    assert mine.bit_generator.state == numpys.bit_generator.state
