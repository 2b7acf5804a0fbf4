"""Run-time checks of MODEL.md section 9, independent of any engine.

The checker reads the dimer arrays and the engine's own occupancy grid and
recomputes everything with NumPy, so a bug in an engine's bookkeeping cannot
hide itself.  ``Simulation(check=True)`` calls :func:`check` after settling
and after every step.
"""

from __future__ import annotations

import numpy as np

from .model import FALL_MOVES, FREE, OBJECT, TetrisError, object_edges, shape_offsets


class InvariantViolation(TetrisError, AssertionError):
    """An invariant of MODEL.md section 9 does not hold; ``.invariant`` names it."""

    def __init__(self, invariant: str, detail: str):
        self.invariant = invariant
        super().__init__(f"invariant violated: {invariant}: {detail}")


SITE_COVERED_TWICE = "no site is covered twice"
DIMER_COUNT = "the dimer count never changes after deposition"
MOVABLE_LEFT = "after an uncapped relaxation no dimer is movable"
OBJECT_SHAPE = "the object is exactly its shape at its current (xc, yc)"
FORCE = "F >= 0, and F = 0 whenever the object's newly occupied sites are all free"


def check(state, grid=None, n_dimers=None, uncapped=True, F=None, newly_free=None):
    """Raise :class:`InvariantViolation` unless every invariant holds.

    Parameters
    ----------
    state : tetrisdrag.state.State
    grid : ndarray, optional
        The engine's own ``(H, W)`` occupancy grid (``engine.occupancy()``),
        checked against the dimer arrays; default ``state.occupancy()``.
    n_dimers : int, optional
        The count after deposition.
    uncapped : bool
        Whether the last relaxation ran without a sweep cap.
    F : int, optional
        The force of the step just made.
    newly_free : bool, optional
        Whether the object's newly occupied sites were all free before that step.
    """
    W = state.W
    if n_dimers is not None and state.n_dimers != n_dimers:
        raise InvariantViolation(DIMER_COUNT, f"{state.n_dimers} dimers, {n_dimers} after deposition")
    _check_sites(state)
    grid = state.occupancy() if grid is None else grid
    _check_grid(state, grid)
    if uncapped:
        movable = movable_mask(state.x, state.y, state.s, grid, W)
        if movable.any():
            d = int(np.flatnonzero(movable)[0])
            raise InvariantViolation(MOVABLE_LEFT, f"{int(movable.sum())} movable, e.g. dimer {d} "
                                     f"at ({state.x[d]}, {state.y[d]}, s={state.s[d]})")
    if F is not None and (F < 0 or (newly_free and F != 0)):
        raise InvariantViolation(FORCE, f"F = {F}, newly occupied sites all free: {newly_free}")


def _check_sites(state):
    W, H = state.W, state.H
    x, y, s = (np.asarray(a, dtype=np.int64) for a in (state.x, state.y, state.s))
    obj = state.object_sites()
    sx = np.concatenate([x, (x + s) % W, obj[:, 0]])
    sy = np.concatenate([y, y + 1, obj[:, 1]])
    bad = (sx < 0) | (sx >= W) | (sy < 0) | (sy >= H) | ((sx + sy) % 2 != 0)
    if np.any((s != 1) & (s != -1)):
        raise InvariantViolation(SITE_COVERED_TWICE, "a dimer has s not in {-1, +1}")
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InvariantViolation(SITE_COVERED_TWICE, f"({sx[i]}, {sy[i]}) is not a site of the lattice")
    flat = sy * W + sx
    uniq, counts = np.unique(flat, return_counts=True)
    if (counts > 1).any():
        site = int(uniq[counts > 1][0])
        raise InvariantViolation(SITE_COVERED_TWICE, f"site ({site % W}, {site // W}) is covered "
                                 f"{int(counts.max())} times")


def _check_grid(state, grid):
    W = state.W
    obj = state.object_sites()
    want = np.zeros(grid.shape, dtype=bool)
    want[obj[:, 1], obj[:, 0]] = True
    have = grid == OBJECT
    if not np.array_equal(want, have):
        ys, xs = np.nonzero(want != have)
        raise InvariantViolation(OBJECT_SHAPE, f"object sites differ from the {state.shape} at "
                                 f"(xc, yc) = ({state.xc}, {state.yc}) at ({xs[0]}, {ys[0]})")
    ids = np.arange(state.n_dimers)
    ok = (grid[state.y, state.x] == ids) & (grid[state.y + 1, (state.x + state.s) % W] == ids)
    n_cells = int((grid >= 0).sum())
    if not ok.all() or n_cells != 2 * state.n_dimers:
        raise InvariantViolation(SITE_COVERED_TWICE, "the engine's occupancy grid disagrees with "
                                 "the dimer arrays")


def movable_mask(x, y, s, grid, W):
    """Boolean array: which dimers have an allowed falling move (MODEL.md section 2)."""
    x, y, s = (np.asarray(a, dtype=np.int64) for a in (x, y, s))

    def free(px, py):
        ok = py >= 0
        out = np.zeros(len(px), dtype=bool)
        out[ok] = grid[py[ok], px[ok] % W] == FREE
        return out

    movable = np.zeros(len(x), dtype=bool)
    for _, fx, dy in FALL_MOVES:
        m = fx * s
        # The target of one site may be the dimer's own other site, which counts as free.
        lo_x, lo_y = x + m, y + dy
        up_x, up_y = x + s + m, y + 1 + dy
        lo_own = ((lo_x - x) % W == 0) & (lo_y == y) | ((lo_x - x - s) % W == 0) & (lo_y == y + 1)
        up_own = ((up_x - x) % W == 0) & (up_y == y) | ((up_x - x - s) % W == 0) & (up_y == y + 1)
        movable |= (lo_own | free(lo_x, lo_y)) & (up_own | free(up_x, up_y))
    return movable


def newly_occupied_all_free(state, grid, v) -> bool:
    """Whether the sites ``(O + v) \\ O`` are all free in ``grid`` (the force invariant)."""
    new = object_edges(shape_offsets(state.shape, state.D), v)[1]
    x, y = (state.xc + new[:, 0]) % state.W, state.yc + new[:, 1]
    return bool(np.all(y < state.H) and np.all(grid[y, x] == FREE))
