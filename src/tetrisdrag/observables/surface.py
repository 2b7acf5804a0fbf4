"""The free surface, column by column: how the lifted material heaves the bed."""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy import ndimage

from ._rows import position_dtype, stack


class SurfaceProfile:
    """Per step, the height of every column: 1 + its highest row covered by a dimer.

    This is the column height that defines ``h_s`` (MODEL.md section 5), kept
    up to date after every step; ``surface_y - h_s`` is the heave.  Only the
    columns that lifted or moved dimers can have touched are rescanned, from
    a bound on how high they can now be, so a step costs about its activity.

    Also records ``surface_above_object``: the mean height of the columns the
    object spans, which gives a second depth measure, the immersion depth
    below the current surface, ``surface_above_object - (yc + D)``.
    """

    def start(self, sim):
        sim.settle()
        p = sim.params
        self.W, self.D = p.W, p.D
        self.dtype = position_dtype(p.W, p.H)
        cols = np.arange(p.W)
        self.tops = sim.column_tops(cols, np.full(p.W, p.H - 1))
        self.tops0 = self.tops.astype(self.dtype)
        self._rows, self._above = [], []

    def update(self, sim, record):
        x, y, s = sim.positions(np.union1d(sim.last_cluster, sim.last_moved))
        # A dimer moves at most once a sweep, one column at most, and always
        # down; lifted ones rise 2 rows.  So its old columns are within
        # `reach` of its new ones, and no column rose above `roof`.
        reach = record.sweeps + 1
        shifts = np.arange(-reach, reach + 1)
        cols = np.unique((np.concatenate([x, x + s])[:, None] + shifts).ravel() % self.W)
        if len(cols):
            roof = ndimage.maximum_filter1d(self.tops, 2 * reach + 1, mode="wrap")[cols] + 2
            self.tops[cols] = sim.column_tops(cols, np.minimum(roof - 1, sim.params.H - 1))
        self._rows.append(self.tops.astype(self.dtype))
        xc, _ = sim.object_center
        span = (xc + np.arange(-self.D, self.D + 1)) % self.W
        self._above.append(float(self.tops[span].mean()))

    def to_dataset(self) -> xr.Dataset:
        x = np.arange(self.W, dtype=np.int32)
        rows = {"units": "lattice rows"}
        return xr.Dataset(
            {"surface_y": (("step", "x"), stack(self._rows, self.W, self.dtype), {
                "long_name": "column height after the step: 1 + highest row covered by a dimer",
                **rows}),
             "surface_y0": ("x", self.tops0, {"long_name": "column height after settling",
                                              **rows}),
             "surface_above_object": ("step", np.array(self._above, dtype=np.float64), {
                 "long_name": "mean column height over the object's columns |x - xc| <= D, "
                              "after the step", **rows})},
            coords={"x": ("x", x, {"long_name": "column", "units": "lattice columns"})})

    def state_dict(self) -> dict:
        return {"tops": self.tops, "tops0": self.tops0,
                "rows": stack(self._rows, self.W, self.dtype),
                "above": np.array(self._above, dtype=np.float64)}

    def load_state_dict(self, d: dict):
        """Restore what :meth:`state_dict` gave; call after ``sim.attach``."""
        self.tops = np.asarray(d["tops"], dtype=np.int64)
        self.tops0 = np.asarray(d["tops0"], dtype=self.dtype)
        self._rows = list(np.asarray(d["rows"], dtype=self.dtype))
        self._above = [float(v) for v in d["above"]]
