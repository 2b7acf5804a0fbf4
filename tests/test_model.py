"""Params validation and the shared geometry (MODEL.md sections 2 and 3)."""

from __future__ import annotations

import dataclasses
import itertools
import math
import re
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tetrisdrag.model import FALL_MOVES, PUSH, InvalidParameters, Params, WrapWarning, \
    default_H, diamond_offsets, drive_path, object_edges, shape_offsets
from tetrisdrag.simulation import Simulation

sys.path.insert(0, str(Path(__file__).resolve().parent))
import naive  # noqa: E402  (tests/naive.py)

GOOD = dict(W=32, H0=20, D=2, seed=1)


def invalid(name, **changes) -> str:
    """Params(GOOD + changes) must raise InvalidParameters naming ``name``."""
    with pytest.raises(InvalidParameters) as info:
        Params(**{**GOOD, **changes})
    msg = str(info.value)
    assert re.search(rf"(?<![\w]){re.escape(name)}(?![\w])", msg), \
        f"the message does not name {name!r}: {msg!r}"
    return msg


# -- each rule of section 3 --------------------------------------------------------------

@pytest.mark.parametrize("W", [33, 31, 7, 5, 3, 0, -2, -32])
def test_W_even(W):
    invalid("W", W=W)


@pytest.mark.parametrize("D", [1, 2, 3, 6, 10])
def test_W_at_least_2D_plus_4(D):
    H0 = 2 * D + 2
    Params(W=2 * D + 4, H0=H0, D=D)  # the boundary is valid
    msg = invalid("W", W=2 * D + 2, H0=H0, D=D)
    assert str(2 * D + 4) in msg  # says what the minimum is


def test_W_4_is_never_enough():
    """``W >= 4`` and ``W >= 2D + 4`` with ``D >= 1``: W = 4 is always refused."""
    invalid("W", W=4, D=1, H0=4)


@pytest.mark.parametrize("D", [0, -1, -5])
def test_D_at_least_1(D):
    invalid("D", D=D)


@pytest.mark.parametrize("D", [1, 2, 5])
def test_H0_at_least_2D_plus_2(D):
    Params(W=64, H0=2 * D + 2, D=D)
    invalid("H0", W=64, H0=2 * D + 1, D=D)
    invalid("H0", W=64, H0=0, D=D)


@pytest.mark.parametrize("H0,D", [(20, 2), (8, 1), (40, 6)])
def test_H_at_least_H0_plus_2D_plus_2(H0, D):
    Params(W=64, H0=H0, D=D, H=H0 + 2 * D + 2)
    msg = invalid("H", W=64, H0=H0, D=D, H=H0 + 2 * D + 1)
    assert str(H0 + 2 * D + 2) in msg
    invalid("H", W=64, H0=H0, D=D, H=0)


@pytest.mark.parametrize("p", [-0.1, -1e-300, 1.0000000001, 2, math.nan, math.inf, -math.inf,
                               "0.5", None, True, False, 1j])
def test_p_right_in_0_1(p):
    invalid("p_right", p_right=p)


@pytest.mark.parametrize("p", [0, 1, 0.0, 1.0, 0.5, 5e-324, np.float64(0.3), np.float32(0.25)])
def test_p_right_valid(p):
    got = Params(**GOOD, p_right=p).p_right
    assert type(got) is float and got == float(p)


@pytest.mark.parametrize("seed", [-1, -(2**40)])
def test_seed_nonnegative(seed):
    invalid("seed", seed=seed)


@pytest.mark.parametrize("seed", [0, 2**32, 2**64 + 1, np.int64(7), np.uint32(9)])
def test_seed_valid(seed):
    p = Params(**{**GOOD, "seed": seed})
    assert p.seed == int(seed) and type(p.seed) is int


@pytest.mark.parametrize("v", [0, -1, 1.0, 2.5, True, False, "3"])
def test_max_sweeps_none_or_int_at_least_1(v):
    invalid("max_sweeps", max_sweeps=v)


@pytest.mark.parametrize("v", [-1, 1.0, True, False, "3"])
def test_steps_none_or_int_at_least_0(v):
    invalid("steps", steps=v)


def test_optional_ints_at_their_boundaries():
    assert Params(**GOOD, max_sweeps=1).max_sweeps == 1
    assert Params(**GOOD, steps=0).steps == 0
    assert Params(**GOOD).max_sweeps is None and Params(**GOOD).steps is None


@pytest.mark.parametrize("name", ["W", "H0", "D", "seed", "H"])
@pytest.mark.parametrize("bad", [True, False, 32.0, 20.5, "32", None])
def test_integers_must_be_integers(name, bad):
    if name == "H" and bad is None:
        pytest.skip("H=None is the default height")
    if name == "seed" and bad is None:
        bad = 1.0
    msg = invalid(name, **{name: bad})
    assert "integer" in msg, f"the message should say an integer is needed: {msg!r}"


def test_numpy_integers_are_integers():
    p = Params(W=np.int64(32), H0=np.int32(20), D=np.int16(2), seed=np.uint8(1),
               H=np.int64(60))
    assert (p.W, p.H0, p.D, p.seed, p.H) == (32, 20, 2, 1, 60)
    assert all(type(v) is int for v in (p.W, p.H0, p.D, p.seed, p.H))


def test_invalid_parameters_is_a_value_error():
    with pytest.raises(ValueError):
        Params(W=31, H0=20, D=2)


def test_nothing_runs_with_invalid_parameters():
    """The error comes from Params, before a Simulation can exist."""
    with pytest.raises(InvalidParameters):
        Simulation(Params(W=32, H0=4, D=2))


def test_replace_validates_again():
    p = Params(**GOOD)
    with pytest.raises(InvalidParameters):
        p.replace(D=20)
    assert p.replace(seed=5).seed == 5
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.W = 64


@pytest.mark.parametrize("H0,D", [(4, 1), (20, 2), (40, 4), (100, 8), (4096, 64)])
def test_default_H_is_valid(H0, D):
    p = Params(W=max(64, 2 * D + 4), H0=H0, D=D)
    assert p.H == default_H(H0, D) >= H0 + 2 * D + 2


# -- the wrap warning --------------------------------------------------------------------

@pytest.mark.parametrize("H0,D", [(20, 2), (40, 4), (30, 6), (8, 1)])
def test_wrap_warning_at_the_boundary(H0, D):
    bound = H0 + 4 * D  # even here
    with warnings.catch_warnings():
        warnings.simplefilter("error", WrapWarning)
        assert Params(W=bound, H0=H0, D=D).warn_if_wrapping() is False
        Simulation(Params(W=bound, H0=H0, D=D))  # constructing one does not warn either
    below = Params(W=bound - 2, H0=H0, D=D)
    with pytest.warns(WrapWarning, match=str(bound)):
        assert below.warn_if_wrapping() is True
    with pytest.warns(WrapWarning):
        Simulation(below)


def test_wrap_warning_is_only_a_warning():
    with pytest.warns(WrapWarning):
        sim = Simulation(Params(W=12, H0=20, D=4, seed=5))
    sim.run()
    assert sim.finished


# -- geometry ----------------------------------------------------------------------------

@pytest.mark.parametrize("D", range(1, 13))
def test_diamond_offsets(D):
    off = diamond_offsets(D)
    assert off.shape == ((D + 1) ** 2, 2)
    pairs = {tuple(o) for o in off.tolist()}
    assert len(pairs) == (D + 1) ** 2
    assert all(abs(dx) + abs(dy) <= D for dx, dy in pairs)
    # Placed at the start position, exactly the brute-force diamond of sites.
    for W in (2 * D + 4, 2 * D + 6, 4 * D + 16):
        xc = Params(W=W, H0=2 * D + 2, D=D).xc
        placed = {((xc + dx) % W, D + dy) for dx, dy in pairs}
        assert placed == naive.diamond_sites(xc, D, D, W), f"D={D}, W={W}"
    # Vertices: bottom (0, -D), top (0, D).
    assert (0, -D) in pairs and (0, D) in pairs and (D, 0) in pairs and (-D, 0) in pairs


@pytest.mark.parametrize("W", range(8, 202, 2))
def test_xc_rule(W):
    p = Params(W=W, H0=4, D=1)
    half = W // 2
    assert p.xc == (half if half % 2 == 0 else half + 1)
    assert p.xc % 2 == 0 and p.xc in (half, half + 1)  # (xc, 0) is a site
    assert p.yc0 == p.D
    assert (p.xc + 0) % 2 == 0 and (p.xc + 2 * p.D) % 2 == 0  # both vertices are sites


@pytest.mark.parametrize("D", [1, 2, 3, 7])
def test_object_edges(D):
    off = {tuple(o) for o in diamond_offsets(D).tolist()}
    moved = {(dx + PUSH[0], dy + PUSH[1]) for dx, dy in off}
    freed, new = object_edges(diamond_offsets(D), PUSH)
    assert sorted(map(tuple, freed.tolist())) == sorted(off - moved)
    assert sorted(map(tuple, new.tolist())) == sorted(moved - off)
    assert len(new) == len(freed) == 2 * D + 1  # the two lower (upper) sides


def test_fall_moves_table():
    """MODEL.md section 2's table, in priority order."""
    for s in (1, -1):
        vectors = [(fx * s, dy) for _, fx, dy in FALL_MOVES]
        assert vectors == [(0, -2), (-s, -1), (s, -1)]
    assert [name for name, _, _ in FALL_MOVES][0] == "drop"
    assert PUSH == (0, 2)


# -- protocol v2: shapes and drives (MODEL.md sections 3 and 7) ---------------------------

@pytest.mark.parametrize("shape", ["square", "Disk", "", None, 3])
def test_shape_must_be_known(shape):
    msg = invalid("shape", shape=shape)
    assert "diamond, disk, plate" in msg


@pytest.mark.parametrize("drive", ["1:0", "-1:-1", (0, 0), (2, -1), (1001, 1), (-3001, 3),
                                   "1:2:3", "a:b", "1", (1.5, 2), (True, 1), 7, "1/2"])
def test_drive_must_be_two_integers_above_the_horizontal(drive):
    msg = invalid("drive", drive=drive)
    assert "--drive=" in msg  # says how to write one


@pytest.mark.parametrize("given,drive", [("1:2", (1, 2)), ("-1:2", (-1, 2)), ([3, 1], (3, 1)),
                                         ((1000, 1), (1000, 1)), ((-2000, 2), (-2000, 2)),
                                         ("0:2", (0, 2)), (" 5:3 ", (5, 3))])
def test_drive_forms(given, drive):
    p = Params(**GOOD, drive=given)
    assert p.drive == drive and p.drive_text == f"{drive[0]}:{drive[1]}"
    assert not p.is_v1  # 0:2 too: MODEL.md section 10 counts it as not the default


def test_defaults_are_v1():
    p = Params(**GOOD)
    assert p.shape == "diamond" and p.drive == (0, 1) and p.is_v1 and p.yc0 == p.D


def test_sideways_drive_warns():
    """``abs(a) H0 > b W/2`` warns (and names the drive and a W that avoids it)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Params(W=64, H0=30, D=3, drive=(1, 1)).warn_if_wrapping()  # 30 <= 32: quiet
        Params(W=64, H0=30, D=3, drive=(-16, 15)).warn_if_wrapping()  # 32 <= 32: quiet
    with pytest.warns(WrapWarning, match=r"drive 2:1 .*--W 120") as caught:
        assert Params(W=64, H0=30, D=3, drive=(2, 1)).warn_if_wrapping()
    assert len(caught) == 1  # W >= H0 + 4D here: only the drive's warning
    with pytest.warns(WrapWarning, match=r"drive -33:32"):
        Params(W=64, H0=32, D=3, drive=(-33, 32)).warn_if_wrapping()


@pytest.mark.parametrize("shape", ["diamond", "disk", "plate"])
@pytest.mark.parametrize("D", [1, 2, 4, 5, 6, 9])
def test_shape_offsets_are_the_brute_force_shape(shape, D):
    """Placed at the start: MODEL.md section 3's shape on the lattice, 2D + 1 columns
    wide, lowest site on row 0 at the start column."""
    p = Params(W=4 * D + 8, H0=2 * D + 2, D=D, shape=shape)
    off = p.offsets()
    placed = {((p.xc + dx) % p.W, p.yc0 + dy) for dx, dy in off.tolist()}
    assert len(placed) == len(off)
    assert placed == naive.shape_sites(shape, p.xc, p.yc0, D, p.W)
    assert len({x for x, _ in placed}) == 2 * D + 1
    assert min(y for _, y in placed) == 0 and (p.xc, 0) in placed
    assert max(y for _, y in placed) == (1 if shape == "plate" else 2 * D)


def test_shape_site_counts():
    """The counts of MODEL.md's table; the disk is the diamond up to D = 4."""
    for D in range(1, 12):
        diamond, disk, plate = (shape_offsets(s, D) for s in ("diamond", "disk", "plate"))
        assert len(diamond) == (D + 1) ** 2 and len(plate) == 2 * D + 1
        same = {tuple(o) for o in disk.tolist()} == {tuple(o) for o in diamond.tolist()}
        assert same == (D <= 4), D
        assert abs(len(disk) - math.pi * D * D / 2) < 2 * D + 2


@pytest.mark.parametrize("shape", ["diamond", "disk", "plate"])
@pytest.mark.parametrize("v", [(0, 2), (1, 1), (-1, 1), (2, 0), (-2, 0)])
def test_object_edges_any_shape_and_push(shape, v):
    off = {tuple(o) for o in shape_offsets(shape, 5).tolist()}
    moved = {(dx + v[0], dy + v[1]) for dx, dy in off}
    freed, new = object_edges(shape_offsets(shape, 5), v)
    assert sorted(map(tuple, freed.tolist())) == sorted(off - moved)
    assert sorted(map(tuple, new.tolist())) == sorted(moved - off)


def pushes(a, b, n):
    return [(vx, vy) for vx, vy, _, _ in itertools.islice(drive_path(a, b), n)]


def test_push_rule_examples():
    """MODEL.md section 7's examples."""
    assert pushes(0, 1, 5) == pushes(0, 7, 5) == [(0, 2)] * 5
    assert pushes(1, 1, 5) == [(1, 1)] * 5
    assert pushes(-1, 1, 3) == [(-1, 1)] * 3
    assert pushes(1, 2, 6) == [(1, 1), (0, 2), (1, 1)] * 2
    assert set(pushes(3, 1, 12)) == {(1, 1), (2, 0)}
    assert pushes(1000, 1, 3) == [(2, 0)] * 3


@settings(max_examples=300, deadline=None)
@given(st.integers(-50, 50), st.integers(1, 20), st.integers(1, 6))
def test_push_rule_follows_the_line(a, b, factor):
    """Integers only, the same for (ka, kb), mirrored for -a, at or above the
    horizontal, and never further from the line than one push."""
    seq = pushes(a, b, 80)
    assert pushes(factor * a, factor * b, 80) == seq
    assert pushes(-a, b, 80) == [(-vx, vy) for vx, vy in seq]
    X = Y = 0
    for vx, vy in seq:
        assert (vx, vy) in {(0, 2), (1, 1), (-1, 1), (2, 0), (-2, 0)}
        assert vx * a >= 0  # never against the drive
        X, Y = X + vx, Y + vy
        # The chosen candidate is the closer one, so the displacement stays within
        # one push (length <= 2 in each coordinate) of the line a y = b x.
        assert abs(a * Y - b * X) <= 2 * (abs(a) + b)
