"""Params validation and the shared geometry (MODEL.md sections 2 and 3)."""

from __future__ import annotations

import dataclasses
import math
import re
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from tetrisdrag.model import FALL_MOVES, PUSH, InvalidParameters, Params, WrapWarning, \
    default_H, diamond_offsets, object_edges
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
