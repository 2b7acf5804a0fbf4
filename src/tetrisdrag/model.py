"""Parameters of the model and their validation (MODEL.md sections 1-3).

Everything a user can get wrong about a run is checked here, once, before
anything runs.  The geometry that every engine shares (the move vectors, the
drive's pushes, the object's sites from its shape in :mod:`tetrisdrag.shapes`)
lives here too, so that a reader finds each rule of MODEL.md in one place.

Examples
--------
>>> p = Params(W=64, H0=40, D=4, seed=1)
>>> p.H                     # default height: room for the object and the heave
82
>>> p.xc, p.yc0
(32, 4)
>>> Params(W=64, H0=40, D=4, shape="plate", drive=(1, 2)).drive_text
'1:2'
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import warnings
from dataclasses import dataclass

import numpy as np

from .errors import InvalidParameters, TetrisError
from .shapes import DEFAULT_SHAPE, SHAPES, shape_named

PROTOCOL = 2

__all__ = ["DEFAULT_SHAPE", "FALL_MOVES", "FREE", "InvalidParameters", "LatticeOverflow",
           "MAX_SLOPE", "NOT_A_SITE", "OBJECT", "PROTOCOL", "PUSH", "Params", "RECORD_FIELDS",
           "SHAPES", "TetrisError", "VERTICAL", "WrapWarning", "default_H", "diamond_offsets",
           "drive_path", "object_edges", "parse_drive", "push_vector", "shape_offsets"]

#: The default drive: straight up (MODEL.md section 7).
VERTICAL = (0, 1)

#: The largest ``abs(a) / b`` of a drive ``a:b`` (MODEL.md section 3).
MAX_SLOPE = 1000

#: Falling moves in priority order (MODEL.md section 2), as functions of s.
#: Each entry: (name, dx factor of s, dy).  drop is (0, -2), slide along is
#: (-s, -1), slide across is (+s, -1).
FALL_MOVES = (("drop", 0, -2), ("slide_along", -1, -1), ("slide_across", +1, -1))

#: Values of an occupancy grid that are not dimer ids (ids are >= 0).
FREE, OBJECT, NOT_A_SITE = -1, -2, -3

#: The fields of a step's record (MODEL.md section 8), in the trace's order; ``xc``
#: came with protocol 2.
RECORD_FIELDS = ("k", "xc", "yc", "z", "F", "moves", "sweeps")

#: The vertical push vector (MODEL.md section 2): one vertical lattice step.
PUSH = (0, 2)


class LatticeOverflow(TetrisError):
    """A lift would put a site at ``y >= H`` (MODEL.md sections 1 and 7).

    Attributes
    ----------
    k : int
        The step that overflowed; it changed nothing.
    needed_H : int
        The smallest ``H`` that would have held this step.
    safe_H : int or None
        An ``H`` that no later step can overflow either: lifted material rises
        by the push, 2 rows a step, and nothing else rises; and the run does
        not depend on ``H`` otherwise.
    """

    def __init__(self, k: int, H: int, needed_H: int, safe_H: int | None = None):
        self.k, self.H, self.needed_H, self.safe_H = k, H, needed_H, safe_H
        fix = (f"rerun with --H {safe_H} (enough for the whole run)" if safe_H else
               f"rerun with a taller lattice, at least --H {needed_H}")
        super().__init__(f"step {k}: the lifted material would reach row {needed_H - 1} but the "
                         f"lattice has rows 0..{H - 1}; {fix}")


class WrapWarning(UserWarning):
    """``W < H0 + 4D``: the lifted wedge may reach around the periodic boundary;
    or the drive carries the object more than ``W/2`` sideways: ``abs(a) H0 > b W/2``."""


def default_H(H0: int, D: int) -> int:
    """Default lattice height: the bed, the object's exit, and room for the heave.

    The lifted material bulges above the surface, more the deeper and wider the
    object starts; ``H0 // 4`` rows of headroom held every run we tried up to
    ``H0 = 4096`` (MODEL.md's minimum ``H0 + 2D + 2`` overflows routinely).
    """
    return H0 + 4 * D + 16 + H0 // 4


def _is_int(v) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


@dataclass(frozen=True)
class Params:
    """The parameters of one run (MODEL.md section 3).

    Parameters
    ----------
    W : int
        Lattice width (columns, periodic). Even, ``>= 4`` and ``>= 2D + 4``.
    H0 : int
        Fill rows of the deposition. ``>= 2D + 2``.
    D : int
        Size of the object (the diamond's side, the disk's radius, the plate's
        half-width), in lattice units. ``>= 1``.
    seed : int
        Seed of ``numpy.random.default_rng``. ``>= 0``.
    H : int, optional
        Lattice height. ``>= H0 + 2D + 2``; default :func:`default_H`.
    p_right : float
        Probability that a deposited dimer leans right. In ``[0, 1]``.
    max_sweeps : int or None
        Cap on sweeps per relaxation after each step (finite drive speed);
        None relaxes fully. Settling is never capped.
    steps : int or None
        Stop after this many steps at most (a step count only shortens a run).
    shape : str
        The object's shape, a name in :data:`~tetrisdrag.shapes.SHAPES`:
        ``"diamond"`` (the default), ``"disk"``, ``"plate"`` (MODEL.md section 3)
        or a registered one.
    drive : (int, int) or str
        The direction ``(a, b)`` of the object's motion, ``b >= 1`` and
        ``abs(a) <= 1000 b`` (MODEL.md section 7); ``"a:b"`` is read too.
        Kept as given: ``(0, 2)`` is the vertical drive, written otherwise.

    Raises
    ------
    InvalidParameters
        With a message that names the parameter and the fix.
    """

    W: int
    H0: int
    D: int
    seed: int = 0
    H: int | None = None
    p_right: float = 0.5
    max_sweeps: int | None = None
    steps: int | None = None
    shape: str = DEFAULT_SHAPE
    drive: tuple[int, int] = VERTICAL

    def __post_init__(self):
        for name in ("W", "H0", "D", "seed") + (() if self.H is None else ("H",)):
            if not _is_int(getattr(self, name)):
                raise InvalidParameters(f"{name} must be an integer, got {getattr(self, name)!r}")
        if self.H is None:
            object.__setattr__(self, "H", default_H(self.H0, self.D))
        for name in ("W", "H0", "D", "seed", "H"):
            object.__setattr__(self, name, int(getattr(self, name)))
        object.__setattr__(self, "drive", parse_drive(self.drive))
        self._validate()
        object.__setattr__(self, "p_right", float(self.p_right))

    def _validate(self):
        W, H, H0, D = self.W, self.H, self.H0, self.D
        if D < 1:
            raise InvalidParameters(f"D must be >= 1, got {D}")
        if W < 4 or W % 2:
            raise InvalidParameters(f"W must be an even integer >= 4, got {W}")
        if W < 2 * D + 4:
            raise InvalidParameters(f"W must be >= 2D + 4 = {2 * D + 4} for D={D}, got {W}; "
                                    f"increase --W or decrease --D")
        if H0 < 2 * D + 2:
            raise InvalidParameters(f"H0 must be >= 2D + 2 = {2 * D + 2} so the object starts "
                                    f"buried, got {H0}; increase --H0 or decrease --D")
        if H < H0 + 2 * D + 2:
            raise InvalidParameters(f"H must be >= H0 + 2D + 2 = {H0 + 2 * D + 2}, got {H}; "
                                    f"increase --H (or leave it out for the default)")
        p = self.p_right
        if isinstance(p, bool) or not isinstance(p, numbers.Real) or not 0.0 <= p <= 1.0 \
                or math.isnan(p):
            raise InvalidParameters(f"p_right must be a number in [0, 1], got {p!r}")
        if self.seed < 0:
            raise InvalidParameters(f"seed must be >= 0, got {self.seed}")
        if self.max_sweeps is not None and (not _is_int(self.max_sweeps) or self.max_sweeps < 1):
            raise InvalidParameters(f"max_sweeps must be none or an integer >= 1, "
                                    f"got {self.max_sweeps!r}")
        if self.steps is not None and (not _is_int(self.steps) or self.steps < 0):
            raise InvalidParameters(f"steps must be none or an integer >= 0, got {self.steps!r}")
        shape_named(self.shape)

    def warn_if_wrapping(self, stacklevel: int = 2) -> bool:
        """Warn (:class:`WrapWarning`) if ``W < H0 + 4D``, and if the drive travels
        further sideways than ``W/2`` (``abs(a) H0 > b W/2``); return whether it did."""
        warned = False
        if self.W < self.H0 + 4 * self.D:
            warnings.warn(
                f"W={self.W} < H0 + 4D = {self.H0 + 4 * self.D}: the lifted wedge may reach "
                f"around the periodic boundary; use --W {self.H0 + 4 * self.D} or more to avoid it",
                WrapWarning, stacklevel=stacklevel)
            warned = True
        a, b = self.drive
        if 2 * abs(a) * self.H0 > b * self.W:
            need = -(-2 * abs(a) * self.H0 // b)
            need += need % 2
            warnings.warn(
                f"drive {self.drive_text} carries the object about {abs(a) * self.H0 / b:g} "
                f"columns sideways, more than W/2 = {self.W // 2}: it may meet its own wake "
                f"across the periodic boundary; use --W {need} or more, or a steeper drive",
                WrapWarning, stacklevel=stacklevel)
            warned = True
        return warned

    @property
    def xc(self) -> int:
        """The object's column: ``W/2`` if even, else ``W/2 + 1`` (MODEL.md section 3)."""
        half = self.W // 2
        return half if half % 2 == 0 else half + 1

    @property
    def yc0(self) -> int:
        """The object's starting centre row: its lowest site on row 0 (MODEL.md section 3)."""
        return shape_named(self.shape).start_row(self.D)

    @property
    def drive_text(self) -> str:
        """The drive written ``"a:b"`` as given."""
        return f"{self.drive[0]}:{self.drive[1]}"

    @property
    def is_v1(self) -> bool:
        """Whether shape and drive are v1's, as written: ``drive = 0:2`` is not
        (MODEL.md section 10 marks it as a v2 run)."""
        return self.shape == DEFAULT_SHAPE and self.drive == VERTICAL

    @property
    def v2_tag(self) -> str:
        """What file names add for a shape or a drive that is not v1's, e.g.
        ``"_disk_drivem1x2"`` (``m`` for a minus sign); ``""`` for a v1 run."""
        a, b = self.drive
        return ("" if self.shape == DEFAULT_SHAPE else f"_{self.shape}") + \
            ("" if self.drive == VERTICAL else f"_drive{'m' * (a < 0)}{abs(a)}x{b}")

    @property
    def v2_text(self) -> str:
        """What titles add for a shape or a drive that is not v1's, e.g.
        ``" disk, drive 1:2"``; ``""`` for a v1 run."""
        return "" if self.is_v1 else f" {self.shape}, drive {self.drive_text}"

    def offsets(self) -> np.ndarray:
        """The object's site offsets from its centre (:func:`shape_offsets`)."""
        return shape_offsets(self.shape, self.D)

    def as_dict(self) -> dict:
        """Every parameter, ``None`` for the unset optional ones."""
        return dataclasses.asdict(self)

    def replace(self, **changes) -> "Params":
        """A copy with some parameters changed (validated again)."""
        return dataclasses.replace(self, **changes)


def parse_drive(drive) -> tuple[int, int]:
    """``(a, b)`` from ``"a:b"`` or a pair of integers; validated (MODEL.md section 3).

    Examples
    --------
    >>> parse_drive("-1:2"), parse_drive([3, 1])
    ((-1, 2), (3, 1))
    """
    fix = "write the drive as a:b with integers b >= 1 and abs(a) <= 1000 b, e.g. --drive=1:2"
    if isinstance(drive, str):
        parts = drive.strip().split(":")
        try:
            drive = tuple(int(p) for p in parts)
        except ValueError:
            raise InvalidParameters(f"drive {drive!r} is not two integers a:b; {fix}") from None
    if isinstance(drive, (str, bytes)) or not hasattr(drive, "__len__") or len(drive) != 2 \
            or not all(_is_int(v) for v in drive):
        raise InvalidParameters(f"drive must be two integers a:b, got {drive!r}; {fix}")
    a, b = (int(v) for v in drive)
    if b < 1 or abs(a) > MAX_SLOPE * b:
        raise InvalidParameters(f"drive {a}:{b} is not allowed (the object moves at or above "
                                f"the horizontal, never down); {fix}")
    return a, b


def push_vector(a: int, b: int, X: int, Y: int) -> tuple[int, int]:
    """The push vector of the next step of drive ``a:b`` (MODEL.md section 7).

    ``(X, Y)`` is the object's total displacement so far, ``X`` not reduced
    mod ``W``.  The digital line of slope ``b/a`` through the start: of the two
    candidates, the one that keeps the displacement closest to the line, in
    ``abs(a y - b x)``; on a tie the first (the steeper).  Integers only.

    Examples
    --------
    >>> X = Y = 0
    >>> for _ in range(3):
    ...     vx, vy = push_vector(1, 2, X, Y); X += vx; Y += vy; print((vx, vy), end=" ")
    (1, 1) (0, 2) (1, 1) 
    """
    if a == 0:
        return 0, 2
    g = 1 if a > 0 else -1
    if abs(a) <= b:
        m0x, m0y, m1x, m1y = 0, 2, g, 1
    else:
        m0x, m0y, m1x, m1y = g, 1, 2 * g, 0
    if abs(a * (Y + m1y) - b * (X + m1x)) < abs(a * (Y + m0y) - b * (X + m0x)):
        return m1x, m1y
    return m0x, m0y


def drive_path(a: int, b: int, X: int = 0, Y: int = 0):
    """The push vectors from displacement ``(X, Y)`` on, forever: ``(vx, vy, X, Y)``
    each, ``(X, Y)`` the displacement before that push."""
    while True:
        vx, vy = push_vector(a, b, X, Y)
        yield vx, vy, X, Y
        X, Y = X + vx, Y + vy


def shape_offsets(shape: str, D: int) -> np.ndarray:
    """Site offsets ``(dx, dy)`` of ``shape`` of size ``D`` (MODEL.md section 3).

    The registered shape's :meth:`~tetrisdrag.shapes.Shape.offsets`: the centre
    column is even and the lowest site is on row 0 at the start, so the
    offsets that are sites have ``dx + dy + yc0`` even.  Rows ascend, then
    columns.

    Examples
    --------
    >>> shape_offsets("plate", 2).tolist()
    [[-2, 0], [0, 0], [2, 0], [-1, 1], [1, 1]]
    >>> len(shape_offsets("disk", 5)), len(shape_offsets("diamond", 5))
    (44, 36)
    """
    return shape_named(shape).offsets(D)


def diamond_offsets(D: int) -> np.ndarray:
    """Site offsets ``(dx, dy)`` of the diamond ``|dx| + |dy| <= D`` on the lattice.

    Only offsets with ``dx + dy`` of the parity of ``D`` are sites when the centre
    column is even and the bottom vertex ``(xc, yc - D)`` is a site (MODEL.md
    section 3): the object has exactly ``(D+1)**2`` sites. Rows ascend, then columns.

    Examples
    --------
    >>> diamond_offsets(1).tolist()
    [[0, -1], [-1, 0], [1, 0], [0, 1]]
    """
    return shape_offsets("diamond", D)


def object_edges(offsets: np.ndarray, push=PUSH) -> tuple[np.ndarray, np.ndarray]:
    """Offsets of ``O \\ (O + push)`` and ``(O + push) \\ O``, from the old centre.

    The second is where tagging starts (MODEL.md 7.2); a lift frees the first
    and covers the second, and nothing else about the object changes.
    """
    have = {tuple(o) for o in offsets.tolist()}
    shifted = {(dx + push[0], dy + push[1]) for dx, dy in have}
    freed = [o for o in offsets.tolist() if tuple(o) not in shifted]
    new = [(dx + push[0], dy + push[1]) for dx, dy in offsets.tolist()
           if (dx + push[0], dy + push[1]) not in have]
    as_array = lambda a: np.array(a, dtype=np.int64).reshape(-1, 2)  # noqa: E731
    return as_array(freed), as_array(new)
