"""The lower boundary of the lifted material, column by column."""

from __future__ import annotations

import numbers

import numpy as np

from ..cf import columns, rows
from ._rows import position_dtype, stack
from .base import Observer, Option


#: ``interface_y`` where no lifted dimer covers the column: its ``_FillValue``.
MISSING = -1


class InterfaceProfile(Observer):
    """Per step, the lowest row covered by a lifted dimer in each column near the axis.

    For each column offset ``r = -R..R`` from the object's axis ``xc``
    (periodic distance), ``interface_y[step, r]`` is the lowest row ``y`` of a
    site covered, in that column, by a dimer of ``state.last_cluster``: a
    dimer's lower site counts at its row ``y``, its upper site at ``y + 1``.
    Positions are those right after the lift, before the relaxation (during
    which lifted dimers beside the object can slide into its wake, which is
    not the interface); :data:`MISSING` where no lifted dimer covers the column,
    declared as the variable's ``_FillValue`` (a results file read with xarray
    shows NaN there).

    ``xc`` is the object's column after the lift: with a slanted drive the
    profile follows the object sideways, still column by column (vertical
    distances under the object's current place, not distances across its path).

    Parameters
    ----------
    half_width : int, optional
        ``R``; default ``W // 2 - 1``, the most that keeps the ``2R + 1``
        columns distinct.
    """

    def __init__(self, half_width: int | None = None):
        if half_width is not None and (not isinstance(half_width, numbers.Integral)
                                       or isinstance(half_width, bool) or half_width < 0):
            raise ValueError(f"half_width must be none or an integer >= 0, got {half_width!r}")
        self.half_width = half_width
        self.R: int | None = None
        self._rows: list = []

    option = Option("interface", "record the lifted cluster's interface profile every step")
    needs_lifted_positions = True

    @classmethod
    def from_option(cls, value, sim) -> "InterfaceProfile":
        return cls()

    @classmethod
    def from_state(cls, state: dict) -> "InterfaceProfile":
        return cls(half_width=int(state["half_width"]))

    def start(self, sim):
        W = sim.params.W
        R = W // 2 - 1 if self.half_width is None else int(self.half_width)
        if R > W // 2 - 1:
            raise ValueError(f"half_width={R} would wrap around the lattice of width {W}; "
                             f"use at most W // 2 - 1 = {W // 2 - 1}")
        self.R, self.W = R, W
        self.dtype = position_dtype(W, sim.params.H)
        self._rows = []

    def update(self, sim, record):
        x, y, s = sim.lifted_positions()
        self._rows.append(self._profile(x, y, s, sim.object_center[0]))

    def profile(self, state) -> np.ndarray:
        """The profile of ``state.last_cluster`` where those dimers are in ``state``."""
        ids = state.last_cluster
        return self._profile(state.x[ids], state.y[ids], state.s[ids], state.xc)

    def _profile(self, x, y, s, xc) -> np.ndarray:
        cols = np.concatenate([x, (x + s) % self.W]).astype(np.int64)
        ys = np.concatenate([y, y + 1]).astype(np.int64)
        r = (cols - xc + self.W // 2) % self.W - self.W // 2
        near = np.abs(r) <= self.R
        lowest = np.full(2 * self.R + 1, np.iinfo(np.int64).max)
        np.minimum.at(lowest, r[near] + self.R, ys[near])
        lowest[lowest == np.iinfo(np.int64).max] = MISSING
        return lowest.astype(self.dtype)

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        if self.R is None:
            raise RuntimeError("attach the InterfaceProfile to a Simulation first")
        r = np.arange(-self.R, self.R + 1, dtype=np.int32)
        data = stack(self._rows, len(r), self.dtype)
        return xr.Dataset(
            {"interface_y": (("step", "r"), data, rows(
                "lowest row covered by a lifted dimer in column xc + r, right after the "
                "step's lift", _FillValue=data.dtype.type(MISSING),
                comment="missing (the fill value) where no lifted dimer covers the column"))},
            coords={"r": ("r", r, columns("column offset from the object's axis xc "
                                          "(periodic)"))})

    def state_dict(self) -> dict:
        return {"half_width": np.array(self.R), "interface_y":
                stack(self._rows, 2 * self.R + 1, self.dtype)}

    def load_state_dict(self, d: dict):
        if int(d["half_width"]) != self.R:
            raise ValueError(f"the saved profile has half_width {int(d['half_width'])}, "
                             f"this one {self.R}")
        self._rows = list(np.asarray(d["interface_y"], dtype=self.dtype))
