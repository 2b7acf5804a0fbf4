"""The void the object leaves in its wake (stick-slip)."""

from __future__ import annotations

import math

import numpy as np

from ..cf import count, rows
from ..model import FREE, OBJECT
from ._path import path_coordinates, rear_extent
from .base import Observer, Option


class WakeVoid(Observer):
    """Per step, the open cavity behind the object, in its path.

    The path behind the object is the band of sites within ``D`` of the line
    through its centre in the drive's direction (``|across| <= D``, see
    :mod:`._path`), behind the centre (``along <= 0``): for the vertical drive,
    the columns ``|x - xc| <= D`` below the centre.  ``wake_void`` counts the
    free sites of that band connected to the object through free sites of the
    band (lattice neighbours ``(x±1, y±1)``).  The cavity opens as the object
    moves and collapses when the bed slips into it.  ``wake_depth`` is how far
    behind the object's rear it reaches, along the path (rounded down; rows
    below the bottom vertex for the vertical drive).

    Parameters
    ----------
    depth : int, optional
        How far behind the object's rear to look, along the path (default
        ``8 D + 16``, at most what keeps the band narrower than the lattice,
        which limits shallow drives on narrow lattices); ``wake_truncated`` says
        when the cavity reached that limit.
    """

    option = Option("wake", "record the void in the object's wake every step (stick-slip)")

    def __init__(self, depth: int | None = None):
        if depth is not None and depth < 1:
            raise ValueError(f"depth must be none or >= 1, got {depth}")
        self.depth = depth

    @classmethod
    def from_option(cls, value, sim) -> "WakeVoid":
        return cls()

    @classmethod
    def from_state(cls, state: dict) -> "WakeVoid":
        return cls(int(state["depth"]))

    def start(self, sim):
        p = sim.params
        self.D, self.W, self.drive = p.D, p.W, p.drive
        self.rear = rear_extent(p.offsets(), p.drive)
        self.reach = min(8 * self.D + 16 if self.depth is None else int(self.depth),
                         self._widest_reach())
        self.box = dx0, dx1, dy0, dy1 = self._box()
        # The band and the distances behind the centre over the box, once: they
        # move with the object.  In the box's own columns, not wrapped: the band
        # is the one behind this object, not an image of it.
        dx, dy = np.meshgrid(np.arange(dx0, dx1 + 1), np.arange(dy0, dy1 + 1))
        across, along = path_coordinates(dx, dy, 0, 0, self.drive, 1 << 40)
        self._band = (np.abs(across) <= self.D) & (along <= 0) & \
            (along >= -(self.rear + self.reach))
        self._behind = -along
        self._void, self._depth, self._cut = [], [], []

    def _widest_reach(self):
        """The largest reach whose band spans at most W columns (so that the window
        holds each site once); unlimited when pulled straight up.  (With W >= 2D + 4
        it is always >= 1.)"""
        a, b = self.drive
        ux, nx = abs(a) / np.hypot(a, b), b / np.hypot(a, b)
        room = self.W - 2 - 2 * self.D * nx  # columns left for the band's length
        return math.inf if ux == 0 else int(np.floor(room / ux - self.rear))

    def _box(self):
        """``(dx0, dx1, dy0, dy1)``: the band's bounding box from the centre, columns
        ``dx0 <= dx <= dx1`` and rows ``dy0 <= dy <= dy1`` (``dy1 = 0`` when pulled
        straight up)."""
        a, b = self.drive
        norm = np.hypot(a, b)
        ux, uy, nx, ny = a / norm, b / norm, b / norm, -a / norm  # along, across
        corners = [(t * ux + c * nx, t * uy + c * ny) for t in (0.0, -(self.rear + self.reach))
                   for c in (-self.D, self.D)]
        xs, ys = zip(*corners)
        return (int(np.floor(min(xs))), int(np.ceil(max(xs))), int(np.floor(min(ys))),
                int(np.ceil(max(ys))))

    def update(self, sim, record):
        from scipy import ndimage
        xc, yc = sim.object_center
        dx0, dx1, dy0, dy1 = self.box
        y0, y1 = max(0, yc + dy0), min(sim.params.H, yc + dy1 + 1)
        grid = sim.window(xc + dx0, xc + dx1 + 1, y0, y1)  # the band's bounding box
        rows = slice(y0 - yc - dy0, y1 - yc - dy0)  # the box's rows on the lattice
        free = (grid == FREE) & self._band[rows]
        labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
        touching = ndimage.binary_dilation(grid == OBJECT, structure=np.ones((3, 3), bool))
        ids = np.unique(labels[touching & free])
        cavity = np.isin(labels, ids[ids > 0])
        self._void.append(int(cavity.sum()))
        if not cavity.any():
            self._depth.append(0)
            self._cut.append(False)
            return
        behind = self._behind[rows][cavity]
        deepest = int(np.argmax(behind))
        self._depth.append(int(np.floor(behind[deepest] - self.rear)))
        # Reached the search limit (not the floor): the cavity may go deeper.
        row = y0 + np.nonzero(cavity)[0][deepest]
        self._cut.append(bool(behind[deepest] > self.rear + self.reach - 1 and row > 0))

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        return xr.Dataset({
            "wake_void": ("step", np.array(self._void, dtype=np.int32), count(
                "free sites in the object's path behind its centre, connected to the object")),
            "wake_depth": ("step", np.array(self._depth, dtype=np.int32), rows(
                "distance along the path from the object's rear (the bottom vertex when "
                "pulled straight up) to the cavity's deepest site, rounded down")),
            "wake_truncated": ("step", np.array(self._cut, dtype=np.int8), count(
                "1 if the cavity reached the search depth", search_depth=self.reach))})

    def state_dict(self) -> dict:
        return {"depth": np.array(self.reach), "void": np.array(self._void, dtype=np.int64),
                "wake_depth": np.array(self._depth, dtype=np.int64),
                "cut": np.array(self._cut, dtype=bool)}

    def load_state_dict(self, d: dict):
        self.reach = int(d["depth"])
        self._void = [int(v) for v in d["void"]]
        self._depth = [int(v) for v in d["wake_depth"]]
        self._cut = [bool(v) for v in d["cut"]]
