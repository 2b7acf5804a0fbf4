"""The free surface, column by column: how the lifted material heaves the bed."""

from __future__ import annotations

import numpy as np

from ..cf import columns, rows
from ._rows import position_dtype, stack
from .base import Observer, Option


class SurfaceProfile(Observer):
    """Per step, the height of every column: 1 + its highest row covered by a dimer.

    This is the column height that defines ``h_s`` (MODEL.md section 5), kept
    up to date after every step; ``surface_y - h_s`` is the heave.  Only the
    columns that lifted or moved dimers left or entered are rescanned, from a
    bound on how high they can now be, so a step costs about its activity
    (the observer keeps every dimer's position to know where they were).

    Also records ``surface_above_object``: the mean height of the columns the
    object spans now (``|x - xc| <= D``, every shape's width, wherever a drive
    has taken it), which gives a second depth measure, the immersion depth
    below the current surface, ``surface_above_object - y_top`` (``y_top =
    yc + D`` but for the plate, ``yc + 1``).
    """

    option = Option("surface", "record the free-surface height of every column every step (heave)")

    @classmethod
    def from_option(cls, value, sim) -> "SurfaceProfile":
        return cls()

    @classmethod
    def from_state(cls, state: dict) -> "SurfaceProfile":
        return cls()

    def start(self, sim):
        sim.settle()
        p = sim.params
        self.W, self.D, self.H = p.W, p.D, p.H
        self.dtype = position_dtype(p.W, p.H)
        self.tops = sim.column_tops(np.arange(p.W), np.full(p.W, p.H - 1))
        self.tops0 = self.tops.astype(self.dtype)
        st = sim.state
        self.pos = np.stack([st.x, st.y, st.s]).astype(np.int64)  # kept up to date below
        self._rows, self._above = [], []

    def update(self, sim, record):
        ids = np.union1d(sim.last_cluster, sim.last_moved)
        old = self.pos[:, ids]
        new = np.stack(sim.positions(ids)).astype(np.int64)
        self.pos[:, ids] = new
        self._rescan(sim, old, new)
        self._rows.append(self.tops.astype(self.dtype))
        xc, _ = sim.object_center
        span = (xc + np.arange(-self.D, self.D + 1)) % self.W
        self._above.append(float(self.tops[span].mean()))

    def _rescan(self, sim, old, new):
        """Recompute the heights of the columns the step's dimers left or entered.

        Only those dimers changed, so a column's highest covered row is now at
        most its old one or the highest site they now cover in it, whichever
        is higher; scanning down from there stops at the new height.
        """
        cols_new = np.concatenate([new[0], (new[0] + new[2]) % self.W])
        rows_new = np.concatenate([new[1], new[1] + 1])
        cols = np.unique(np.concatenate([cols_new, old[0], (old[0] + old[2]) % self.W]))
        if not len(cols):
            return
        start = self.tops.copy()
        start -= 1
        np.maximum.at(start, cols_new, rows_new)
        self.tops[cols] = sim.column_tops(cols, np.minimum(start[cols], self.H - 1))

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        x = np.arange(self.W, dtype=np.int32)
        return xr.Dataset(
            {"surface_y": (("step", "x"), stack(self._rows, self.W, self.dtype), rows(
                "column height after the step: 1 + highest row covered by a dimer")),
             "surface_y0": ("x", self.tops0, rows("column height after settling")),
             "surface_above_object": ("step", np.array(self._above, dtype=np.float64), rows(
                 "mean column height over the object's columns |x - xc| <= D, after the "
                 "step"))},
            coords={"x": ("x", x, columns("column"))})

    def state_dict(self) -> dict:
        return {"tops": self.tops, "tops0": self.tops0, "pos": self.pos,
                "rows": stack(self._rows, self.W, self.dtype),
                "above": np.array(self._above, dtype=np.float64)}

    def load_state_dict(self, d: dict):
        self.tops = np.asarray(d["tops"], dtype=np.int64)
        self.pos = np.asarray(d["pos"], dtype=np.int64)
        self.tops0 = np.asarray(d["tops0"], dtype=self.dtype)
        self._rows = list(np.asarray(d["rows"], dtype=self.dtype))
        self._above = [float(v) for v in d["above"]]
