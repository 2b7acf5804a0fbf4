"""Tracks of chosen dimers (the paper's Fig. 6)."""

from __future__ import annotations

import numpy as np

from ..cf import columns, count, rows
from ._rows import position_dtype, stack
from .base import Observer, Option, is_int, is_positive_int


def _grid(value) -> tuple[int, int]:
    """``(nx, ny)`` from ``n`` (n by n) or a pair; ValueError unless both are >= 1."""
    parts = [value, value] if is_int(value) else list(value)
    if len(parts) != 2 or not all(map(is_positive_int, parts)):
        raise ValueError(f"the tracer grid needs nx, ny >= 1, got {value}")
    return int(parts[0]), int(parts[1])


def _parse_grid(text: str) -> tuple[int, int]:
    try:
        parts = [int(p) for p in text.lower().split("x")]
    except ValueError:
        parts = []
    if len(parts) not in (1, 2) or min(parts) < 1:
        raise ValueError(f"expected N or NXxNY (e.g. 8x6), got {text!r}")
    return (parts[0], parts[-1])


def _toml_grid(v) -> bool:
    return is_positive_int(v) or (isinstance(v, list) and len(v) == 2
                                  and all(map(is_positive_int, v)))


class Tracers(Observer):
    """Positions ``(x, y)`` of a set of dimers after settling and after every step.

    Dimer ids are stable indices into ``state.x``, ``state.y``, ``state.s``.
    ``x`` is the lower site's column in ``0..W-1``: a track that crosses the
    periodic boundary jumps by ``W``.

    Parameters
    ----------
    ids : sequence of int
        The dimers to follow, e.g. from :meth:`on_grid`.
    """

    option = Option("tracers", "record tracks of dimers picked on an NX by NY grid",
                    metavar="NXxNY", parse=_parse_grid,
                    toml=("a positive integer or a list of two of them", _toml_grid, "[8, 6]"),
                    normalise=_grid)

    def __init__(self, ids):
        self.ids = np.asarray(ids, dtype=np.int64).reshape(-1)
        if len(np.unique(self.ids)) != len(self.ids):
            raise ValueError("tracer ids must be distinct")
        self._x: list = []
        self._y: list = []

    @classmethod
    def from_option(cls, value, sim) -> "Tracers":
        return cls(cls.on_grid(sim, *value))

    @classmethod
    def from_state(cls, state: dict) -> "Tracers":
        return cls(state["ids"])

    @staticmethod
    def on_grid(sim, nx: int, ny: int) -> np.ndarray:
        """Ids of the dimers nearest an ``nx`` by ``ny`` grid over the settled bed.

        The grid points are the centres of ``nx * ny`` equal cells covering
        columns ``0..W`` and rows ``0..h_s``; each picks the dimer whose centre
        is nearest (periodic in ``x``).  A dimer nearest two points is listed once.
        Settles ``sim`` if it has not settled.
        """
        if nx < 1 or ny < 1:
            raise ValueError(f"the tracer grid needs nx, ny >= 1, got {nx}, {ny}")
        from scipy.spatial import cKDTree
        sim.settle()
        st, W = sim.state, sim.params.W
        cx, cy = st.x + st.s / 2, st.y + 0.5
        gx, gy = np.meshgrid((np.arange(nx) + 0.5) * W / nx, (np.arange(ny) + 0.5) * sim.h_s / ny)
        gx, gy = gx.ravel(), gy.ravel()
        # A periodic k-d tree finds candidates; the exact distances below pick among
        # them, ties going to the lowest id (the centres lie on a half-integer grid).
        k = min(8, len(cx))
        tree = cKDTree(np.column_stack([cx % W, cy]), boxsize=[W, 4.0 * sim.params.H + 4])
        _, cand = tree.query(np.column_stack([gx, gy]), k=k)
        cand = np.sort(cand.reshape(len(gx), k), axis=1)
        dx = (cx[cand] - gx[:, None] + W / 2) % W - W / 2
        d2 = dx * dx + (cy[cand] - gy[:, None]) ** 2
        ids = cand[np.arange(len(gx)), np.argmin(d2, axis=1)]
        return np.array(list(dict.fromkeys(ids.tolist())), dtype=np.int64)

    def start(self, sim):
        sim.settle()
        st = sim.state
        if len(self.ids) and not (0 <= self.ids.min() and self.ids.max() < st.n_dimers):
            raise ValueError(f"tracer ids must be in 0..{st.n_dimers - 1}")
        self.dtype = position_dtype(sim.params.W, sim.params.H)
        self.x0, self.y0 = st.x[self.ids].astype(self.dtype), st.y[self.ids].astype(self.dtype)
        self._x, self._y = [], []

    def update(self, sim, record):
        x, y, _ = sim.positions(self.ids)
        self._x.append(x)
        self._y.append(y)

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        n = len(self.ids)
        return xr.Dataset({
            "tracer_id": ("tracer", self.ids.astype(np.int32), count("dimer id")),
            "tracer_x0": ("tracer", self.x0, columns("lower site's column after settling")),
            "tracer_y0": ("tracer", self.y0, rows("row after settling")),
            "tracer_x": (("step", "tracer"), stack(self._x, n, self.dtype),
                         columns("lower site's column after the step")),
            "tracer_y": (("step", "tracer"), stack(self._y, n, self.dtype),
                         rows("row after the step")),
        })

    def state_dict(self) -> dict:
        n = len(self.ids)
        return {"ids": self.ids, "x0": self.x0, "y0": self.y0,
                "x": stack(self._x, n, self.dtype), "y": stack(self._y, n, self.dtype)}

    def load_state_dict(self, d: dict):
        if not np.array_equal(d["ids"], self.ids):
            raise ValueError("the saved tracers follow other dimer ids")
        self.x0 = np.asarray(d["x0"], dtype=self.dtype)
        self.y0 = np.asarray(d["y0"], dtype=self.dtype)
        self._x = list(np.asarray(d["x"], dtype=self.dtype))
        self._y = list(np.asarray(d["y"], dtype=self.dtype))
