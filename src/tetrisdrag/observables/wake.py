"""The void the object leaves in its wake (stick-slip)."""

from __future__ import annotations

import numpy as np

from ..model import FREE, OBJECT
from .base import Observer, Option


class WakeVoid(Observer):
    """Per step, the open cavity under the object, in its path.

    ``wake_void`` counts the free sites in the object's path (columns
    ``|x - xc| <= D``), below its centre, that are connected to the object
    through free sites of the path (lattice neighbours ``(x±1, y±1)``).  The
    cavity opens as the object rises and collapses when the bed slips into it.
    ``wake_depth`` is how far below the object's bottom vertex it reaches.

    Parameters
    ----------
    depth : int, optional
        How many rows below the bottom vertex to look (default ``8 D + 16``);
        ``wake_truncated`` says when the cavity reached that limit.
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
        self.D = sim.params.D
        self.reach = 8 * self.D + 16 if self.depth is None else int(self.depth)
        self._void, self._depth, self._cut = [], [], []

    def update(self, sim, record):
        from scipy import ndimage
        xc, yc = sim.object_center
        D = self.D
        y_bot = yc - D
        y0 = max(0, y_bot - self.reach)
        grid = sim.window(xc - D, xc + D + 1, y0, yc + 1)  # rows y0..yc, the path's columns
        free = grid == FREE
        labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
        touching = ndimage.binary_dilation(grid == OBJECT, structure=np.ones((3, 3), bool))
        ids = np.unique(labels[touching & free])
        cavity = np.isin(labels, ids[ids > 0])
        rows = np.nonzero(cavity.any(axis=1))[0]
        self._void.append(int(cavity.sum()))
        self._depth.append(int(y_bot - (y0 + rows[0])) if len(rows) else 0)
        self._cut.append(bool(len(rows) and rows[0] == 0 and y0 > 0))

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        rows = {"units": "lattice rows"}
        return xr.Dataset({
            "wake_void": ("step", np.array(self._void, dtype=np.int32), {
                "long_name": "free sites in the object's path below its centre, connected "
                             "to the object", "units": "sites"}),
            "wake_depth": ("step", np.array(self._depth, dtype=np.int32), {
                "long_name": "rows from the object's bottom vertex down to the cavity's "
                             "lowest site", **rows}),
            "wake_truncated": ("step", np.array(self._cut, dtype=np.int8), {
                "long_name": "1 if the cavity reached the search depth",
                "search_depth": self.reach})})

    def state_dict(self) -> dict:
        return {"depth": np.array(self.reach), "void": np.array(self._void, dtype=np.int64),
                "wake_depth": np.array(self._depth, dtype=np.int64),
                "cut": np.array(self._cut, dtype=bool)}

    def load_state_dict(self, d: dict):
        self.reach = int(d["depth"])
        self._void = [int(v) for v in d["void"]]
        self._depth = [int(v) for v in d["wake_depth"]]
        self._cut = [bool(v) for v in d["cut"]]
