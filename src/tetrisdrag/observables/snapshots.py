"""The full configuration, every so many steps."""

from __future__ import annotations

import numbers

import numpy as np

from ..cf import columns, count, rows
from ._rows import position_dtype, stack
from .base import Observer, Option, is_positive_int, parse_int, positive_int


class Snapshots(Observer):
    """Every dimer's position after settling (step -1) and after every ``every``-th step.

    Step ``k`` is kept when ``(k + 1) % every == 0``: with ``every=10``, steps
    9, 19, 29, ...  The leanings ``s`` never change and are stored once.

    Parameters
    ----------
    every : int
        ``>= 1``.
    """

    option = Option("snapshot_every", "store the full configuration every N steps", metavar="N",
                    parse=parse_int, toml=("a positive integer", is_positive_int, "10"),
                    normalise=positive_int("snapshot_every"))

    def __init__(self, every: int):
        if not isinstance(every, numbers.Integral) or isinstance(every, bool) or every < 1:
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        self.every = int(every)
        self._step: list = []
        self._x: list = []
        self._y: list = []
        self._xc: list = []
        self._yc: list = []

    @classmethod
    def from_option(cls, value, sim) -> "Snapshots":
        return cls(value)

    @classmethod
    def from_state(cls, state: dict) -> "Snapshots":
        return cls(int(state["every"]))

    def start(self, sim):
        sim.settle()
        self.dtype = position_dtype(sim.params.W, sim.params.H)
        self.s = sim.state.s.astype(np.int8)
        self._step, self._x, self._y, self._xc, self._yc = [], [], [], [], []
        self._keep(-1, sim.state)

    def update(self, sim, record):
        if (record.k + 1) % self.every == 0:
            self._keep(record.k, sim.state)

    def _keep(self, k, st):
        self._step.append(k)
        self._x.append(st.x)
        self._y.append(st.y)
        self._xc.append(st.xc)
        self._yc.append(st.yc)

    def state_dict(self) -> dict:
        n = len(self.s)
        return {"every": np.array(self.every), "s": self.s,
                "step": np.array(self._step, dtype=np.int32),
                "x": stack(self._x, n, self.dtype), "y": stack(self._y, n, self.dtype),
                "xc": np.array(self._xc, dtype=self.dtype),
                "yc": np.array(self._yc, dtype=self.dtype)}

    def load_state_dict(self, d: dict):
        if int(d["every"]) != self.every:
            raise ValueError(f"the saved snapshots were taken every {int(d['every'])} "
                             f"steps, these every {self.every}")
        self.s = np.asarray(d["s"], dtype=np.int8)
        self._step = [int(k) for k in d["step"]]
        self._x = list(np.asarray(d["x"], dtype=self.dtype))
        self._y = list(np.asarray(d["y"], dtype=self.dtype))
        self._xc = [int(v) for v in d["xc"]]
        self._yc = [int(v) for v in d["yc"]]

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        d = self.state_dict()
        after = {"comment": "after the step; step -1 is the settled bed"}
        return xr.Dataset(
            {"snapshot_step": ("snapshot", d["step"], count("step index", every=self.every,
                                                            **after)),
             "snapshot_x": (("snapshot", "dimer"), d["x"],
                            columns("column of each dimer's lower site", **after)),
             "snapshot_y": (("snapshot", "dimer"), d["y"],
                            rows("row of each dimer's lower site", **after)),
             "snapshot_xc": ("snapshot", d["xc"], columns("object's centre column", **after)),
             "snapshot_yc": ("snapshot", d["yc"], rows("object's centre row", **after)),
             "dimer_s": ("dimer", d["s"], count("leaning: +1 right, -1 left "
                                                "(upper site at x + s, y + 1)"))})
