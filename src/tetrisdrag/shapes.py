"""The object's shapes (MODEL.md section 3), one registered :class:`Shape` each.

A shape is its geometry (which offsets from the centre are inside, for a
size ``D``), its start row and its outline for drawing; everything else is
derived from those: the site offsets (:meth:`Shape.offsets`), the
parameter's valid names, the CLI's ``--shape`` and the config files'
``shape``, the snapshots' drawing.  A new shape is one :func:`register` call.

Every engine takes the object as its table of site offsets
(:meth:`~tetrisdrag.model.Params.offsets`), the fast engine's kernels
included, so a registered shape runs on both engines without a kernel change.
A shape registered in one process is unknown to others: register it in a
module that every process of a run imports (a sweep's workers are
processes of their own).

Examples
--------
>>> list(SHAPES)
['diamond', 'disk', 'plate']
>>> SHAPES["plate"].offsets(2).tolist()
[[-2, 0], [0, 0], [2, 0], [-1, 1], [1, 1]]

A plate with a roof, two full rows and then narrowing to a point
(``register(roof)`` would add it):

>>> roof = Shape("roof", rule="abs(dx) <= D and 0 <= dy and abs(dx) + dy <= D + 1",
...              inside=lambda dx, dy, D: abs(dx) <= D and 0 <= dy and abs(dx) + dy <= D + 1,
...              start_row=lambda D: 0,
...              outline=lambda D, pad: [(-D - pad, -pad), (D + pad, -pad), (D + pad, 1 + pad),
...                                      (0, D + 1 + 2 * pad), (-D - pad, 1 + pad)])
>>> len(roof.offsets(4)), _misfit(roof, 4) == ""
(15, True)
"""

from __future__ import annotations

import types
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from .errors import InvalidParameters, TetrisError

#: The default shape, protocol v1's.
DEFAULT_SHAPE = "diamond"

#: Sizes :func:`register` checks a shape's geometry at.
CHECKED_SIZES = range(1, 9)


class ShapeError(TetrisError, ValueError):
    """A shape that breaks MODEL.md section 3's rules, or a name registered twice."""


@dataclass(frozen=True)
class Shape:
    """One shape of the object.

    Parameters
    ----------
    name : str
        The value of the ``shape`` parameter.
    rule : str
        The geometry in words, for the docs and messages
        (``"abs(dx) + abs(dy) <= D"``).
    inside : callable
        ``inside(dx, dy, D) -> bool``: whether the offset ``(dx, dy)`` from the
        centre (``dx`` the signed periodic distance) is inside the shape of size
        ``D``.  Every shape is ``2D + 1`` columns wide and at most ``2D + 1``
        rows high.
    start_row : callable
        ``start_row(D) -> int``: the centre's row ``yc`` at the start, which
        puts the shape's lowest site on row 0, in the centre column.
    outline : callable
        ``outline(D, pad) -> vertices``: a polygon around the shape's sites
        ``pad`` beyond the outermost ones, as offsets ``(dx, dy)`` from the
        centre (the snapshots draw it).
    """

    name: str
    rule: str
    inside: Callable[[int, int, int], bool]
    start_row: Callable[[int], int]
    outline: Callable[[int, float], Sequence[tuple[float, float]]]

    def offsets(self, D: int) -> np.ndarray:
        """The site offsets ``(dx, dy)`` of size ``D``, rows ascending, then columns.

        The centre column is even and the lowest site is on row 0 at the
        start, so the offsets that are sites have ``dx + dy + start_row(D)`` even.
        """
        yc0 = self.start_row(D)
        out = [(dx, dy) for dy in range(-yc0, 2 * D + 1 - yc0) for dx in range(-D, D + 1)
               if (dx + dy + yc0) % 2 == 0 and self.inside(dx, dy, D)]
        return np.array(out, dtype=np.int64).reshape(-1, 2)

    def outline_at(self, xc: float, yc: float, D: int, pad: float) -> np.ndarray:
        """:attr:`outline`'s polygon around the centre ``(xc, yc)``, as ``(n, 2)`` points."""
        return np.asarray(self.outline(D, pad), dtype=float) + (xc, yc)


_REGISTRY: dict[str, Shape] = {}

#: Every registered shape by name, the default first (a read-only view: :func:`register` adds).
SHAPES = types.MappingProxyType(_REGISTRY)


def register(shape: Shape) -> Shape:
    """Add ``shape`` to :data:`SHAPES`, once its geometry is checked; returns it.

    Raises
    ------
    ShapeError
        If the name is taken, or if at some size in :data:`CHECKED_SIZES` the
        shape is not ``2D + 1`` columns wide, reaches beyond ``2D + 1`` rows, or
        does not start with its lowest site on row 0 in the centre column.
    """
    if shape.name in _REGISTRY:
        raise ShapeError(f"a shape called {shape.name!r} is registered already")
    for D in CHECKED_SIZES:
        problem = _misfit(shape, D)
        if problem:
            raise ShapeError(f"shape {shape.name!r} at D={D}: {problem} (MODEL.md section 3)")
    _REGISTRY[shape.name] = shape
    return shape


def _misfit(shape: Shape, D: int) -> str:
    """What is wrong with ``shape`` at size ``D`` ("" if nothing)."""
    off = shape.offsets(D)
    yc0 = shape.start_row(D)
    if not len(off) or (0, -yc0) not in set(map(tuple, off.tolist())):
        return f"its start row {yc0} does not put a site of it on row 0 in the centre column"
    if off[:, 1].min() != -yc0:
        return f"it has sites below row 0 at its start row {yc0}"
    if set(off[:, 0].tolist()) != set(range(-D, D + 1)):
        return "it is not 2D + 1 columns wide"
    box = {(dx, dy) for dx in range(-D, D + 1) for dy in range(-yc0, 2 * D + 1 - yc0)}
    beyond = [(dx, dy) for dx in range(-D - 2, D + 3) for dy in range(-yc0 - 2, 2 * D + 3 - yc0)
              if (dx, dy) not in box and shape.inside(dx, dy, D)]
    return f"it reaches beyond 2D + 1 columns or rows, to {beyond[0]}" if beyond else ""


def _circle(r: float, n: int = 128) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def _builtin(shape: Shape) -> None:
    """Add one of MODEL.md's shapes to :data:`SHAPES` as it is: the tests make
    :func:`register`'s checks on these (``tests/test_shapes.py``), not every import."""
    _REGISTRY[shape.name] = shape


_builtin(Shape("diamond", rule="abs(dx) + abs(dy) <= D",
               inside=lambda dx, dy, D: abs(dx) + abs(dy) <= D,
               start_row=lambda D: D,
               outline=lambda D, pad: [(-D - pad, 0), (0, -D - pad), (D + pad, 0), (0, D + pad)]))
_builtin(Shape("disk", rule="dx^2 + dy^2 <= D^2",
               inside=lambda dx, dy, D: dx * dx + dy * dy <= D * D,
               start_row=lambda D: D,
               outline=lambda D, pad: _circle(D + pad)))
# One site thick: a zigzag of 2D + 1 sites between rows yc and yc + 1, which no dimer passes.
_builtin(Shape("plate", rule="abs(dx) <= D and 0 <= dy <= 1",
               inside=lambda dx, dy, D: abs(dx) <= D and 0 <= dy <= 1,
               start_row=lambda D: 0,
               outline=lambda D, pad: [(-D - pad, -pad), (D + pad, -pad), (D + pad, 1 + pad),
                                       (-D - pad, 1 + pad)]))


def shape_named(name) -> Shape:
    """The registered shape called ``name``.

    Raises
    ------
    InvalidParameters
        Naming the registered shapes and the default.
    """
    if not isinstance(name, str) or name not in _REGISTRY:
        raise InvalidParameters(f"shape must be one of {', '.join(_REGISTRY)}, got {name!r}; "
                                f"pass --shape {DEFAULT_SHAPE} (the default)")
    return _REGISTRY[name]
