"""NumPy's PCG64, stepped inside the kernels (MODEL.md section 4's ``rng.random()``),
and the model's shuffle.

Numba's ``Generator.random()`` calls NumPy's C function through a pointer on
every draw, which keeps the draw (a 128-bit multiply and add, a rotation)
out of the kernel's code and its registers.  Here the kernels step the same
generator themselves: its state lives in ``rs``, four ``uint64`` words
(state high, state low, increment high, increment low), loaded from the
``numpy.random.Generator`` before a kernel runs and stored back after it
(:func:`load`, :func:`store`), so the Generator stays the one source of
truth that checkpoints and the reference engine read.  The draws are NumPy's
bit for bit: ``random() = (next64() >> 11) * 2**-53`` after the LCG step
``state = state * MULT + inc`` and the XSL-RR output of the new state.
"""

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from ._numba import inner

#: PCG's default 128-bit multiplier, as NumPy's ``pcg64.h`` has it.
MULT_HI = np.uint64(0x2360ED051FC65DA4)
MULT_LO = np.uint64(0x4385DF649FCCF645)
SH, SL, IH, IL = range(4)
MASK64 = (1 << 64) - 1


@intrinsic
def _mulhi(typingctx, a, b):
    """The high 64 bits of the 128-bit product of two ``uint64``: one instruction
    (x86-64's ``mul``), where numba has no 128-bit integers."""
    if a != types.uint64 or b != types.uint64:
        return None

    def codegen(context, builder, sig, args):
        wide = ir.IntType(128)
        p = builder.mul(builder.zext(args[0], wide), builder.zext(args[1], wide))
        return builder.trunc(builder.lshr(p, ir.Constant(wide, 64)), ir.IntType(64))

    return types.uint64(types.uint64, types.uint64), codegen


@inner
def advance(sh, sl, ih, il):
    """One draw from the state ``(sh, sl)`` with increment ``(ih, il)``: the new state
    and the ``Generator.random()`` it gives, ``(sh, sl, u)``."""
    lo = sl * MULT_LO
    hi = _mulhi(sl, MULT_LO) + sl * MULT_HI + sh * MULT_LO
    nl = lo + il
    nh = hi + ih + (np.uint64(1) if nl < lo else np.uint64(0))
    v = nh ^ nl
    r = nh >> np.uint64(58)
    out = v >> r | v << ((np.uint64(64) - r) & np.uint64(63))
    return nh, nl, np.float64(out >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@inner
def random(rs):
    """The next ``Generator.random()`` of the generator whose state is ``rs``."""
    rs[SH], rs[SL], u = advance(rs[SH], rs[SL], rs[IH], rs[IL])
    return u


def load(rng: np.random.Generator, rs: np.ndarray | None = None) -> np.ndarray:
    """``rng``'s PCG64 state as the kernels' four words (into ``rs`` if given)."""
    st = rng.bit_generator.state
    if st["bit_generator"] != "PCG64":
        raise ValueError(f"the fast engine needs a PCG64 generator, got {st['bit_generator']!r}")
    s, inc = st["state"]["state"], st["state"]["inc"]
    rs = np.empty(4, np.uint64) if rs is None else rs
    rs[:] = (s >> 64, s & MASK64, inc >> 64, inc & MASK64)
    return rs


def store(rs: np.ndarray, rng: np.random.Generator) -> None:
    """Give ``rng`` the state ``rs`` that a kernel advanced (its other fields kept)."""
    st = rng.bit_generator.state
    st["state"]["state"] = int(rs[SH]) << 64 | int(rs[SL])
    rng.bit_generator.state = st


@inner
def shuffled(a, n, sh, sl, ih, il):
    """MODEL.md section 4's shuffle of ``a[:n]``, drawing from the state ``(sh, sl)``
    (increment ``(ih, il)``), held in locals; returns the new state ``(sh, sl)``."""
    for i in range(n - 1, 0, -1):
        sh, sl, u = advance(sh, sl, ih, il)
        j = int(u * (i + 1))
        t = a[i]
        a[i] = a[j]
        a[j] = t
    return sh, sl


@inner
def shuffle(a, n, rs):
    """MODEL.md section 4's shuffle of ``a[:n]``, drawing from the PCG64 state ``rs``.

    The state is held in locals while it runs (``rs`` could alias ``a`` as far as
    the compiler knows, so it would load and store it around every swap)."""
    if n > 1:
        rs[SH], rs[SL] = shuffled(a, n, rs[SH], rs[SL], rs[IH], rs[IL])
