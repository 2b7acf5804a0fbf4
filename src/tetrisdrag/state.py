"""What a run holds and reports: the settled bed, the step records, the state.

:class:`Settled` and :class:`StepRecord` are MODEL.md section 8's reports,
:class:`StepRecords` the records of a run as columns, :class:`State` a copy
of the configuration.  A :class:`~tetrisdrag.simulation.Simulation` makes
them; they read nothing from an engine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _html
from .model import DEFAULT_SHAPE, FREE, NOT_A_SITE, OBJECT, RECORD_FIELDS, shape_offsets


@dataclass(frozen=True)
class Settled:
    """The bed after settling (MODEL.md section 5)."""

    h_s: float
    n_dimers: int
    settle_moves: int
    settle_sweeps: int


@dataclass(frozen=True)
class StepRecord:
    """What MODEL.md section 8 reports for one step."""

    k: int
    xc: int
    yc: int
    z: float
    F: int
    moves: int
    sweeps: int


class StepRecords:
    """Per-step records, one growing column per field, read as NumPy arrays.

    ``records.F`` (and ``k, yc, z, moves, sweeps``) is an array over the steps
    so far; ``records[i]`` is step ``i``'s :class:`StepRecord`.  ``xc`` and
    ``yc`` are the object's centre before the step's move.
    """

    def __init__(self):
        self._columns = {name: [] for name in RECORD_FIELDS}

    def append(self, r: StepRecord):
        for name in RECORD_FIELDS:
            self._columns[name].append(getattr(r, name))

    def __len__(self):
        return len(self._columns["k"])

    def __getitem__(self, i) -> StepRecord:
        return StepRecord(*(self._columns[name][i] for name in RECORD_FIELDS))

    def __getattr__(self, name):
        if name in RECORD_FIELDS:
            return np.array(self._columns[name], dtype=np.float64 if name == "z" else np.int64)
        raise AttributeError(name)

    def as_arrays(self) -> dict[str, np.ndarray]:
        """``{"k": ..., "xc": ..., "yc": ..., "z": ..., "F": ..., "moves": ..., "sweeps": ...}``."""
        return {name: getattr(self, name) for name in RECORD_FIELDS}

    def _repr_html_(self) -> str:
        """The first and last steps as a table (a notebook's display)."""
        n = len(self)
        shown = list(range(n)) if n <= 6 else [0, 1, 2, None, n - 3, n - 2, n - 1]
        rows = [("...",) * len(RECORD_FIELDS) if i is None else
                tuple(self._columns[name][i] for name in RECORD_FIELDS) for i in shown]
        return _html.table(rows, header=RECORD_FIELDS, caption=f"StepRecords: {n} steps")

    @classmethod
    def from_arrays(cls, arrays: dict) -> "StepRecords":
        out = cls()
        for name in RECORD_FIELDS:
            out._columns[name] = [v.item() for v in np.asarray(arrays[name])]
        return out


@dataclass(frozen=True)
class State:
    """A snapshot of the configuration: copies, unaffected by later steps.

    Attributes
    ----------
    x, y, s : ndarray of int32
        Dimer lower sites and leanings, indexed by persistent dimer id.
    xc, yc : int
        The object's centre.
    D, W, H : int
    shape : str
        The object's shape (MODEL.md section 3).
    last_cluster : ndarray of int
        Ids of the dimers lifted in the last step.
    last_moved : ndarray of int
        Ids of the dimers moved in the last relaxation (settling, before step 0).
    """

    x: np.ndarray
    y: np.ndarray
    s: np.ndarray
    xc: int
    yc: int
    D: int
    W: int
    H: int
    last_cluster: np.ndarray
    last_moved: np.ndarray
    shape: str = DEFAULT_SHAPE

    @property
    def n_dimers(self) -> int:
        return len(self.x)

    def object_sites(self) -> np.ndarray:
        """``(n, 2)`` array of the object's sites ``(x, y)``."""
        off = shape_offsets(self.shape, self.D)
        return np.stack([(self.xc + off[:, 0]) % self.W, self.yc + off[:, 1]], axis=1)

    def occupancy(self) -> np.ndarray:
        """``(H, W)`` int32 grid of what covers each site, from these arrays.

        Values: dimer id, ``FREE`` (-1), ``OBJECT`` (-2), ``NOT_A_SITE`` (-3)
        (constants in :mod:`tetrisdrag.model`).
        """
        grid = np.full((self.H, self.W), FREE, dtype=np.int32)
        grid[0::2, 1::2] = NOT_A_SITE
        grid[1::2, 0::2] = NOT_A_SITE
        ids = np.arange(self.n_dimers, dtype=np.int32)
        grid[self.y, self.x] = ids
        grid[self.y + 1, (self.x + self.s) % self.W] = ids
        o = self.object_sites()
        grid[o[:, 1], o[:, 0]] = OBJECT
        return grid
