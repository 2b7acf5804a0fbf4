"""The column of the bed above the object: its packing and the heave of its surface.

A mechanism for the force's dependence on the start depth is a change of
the processed column: the material the object has pushed through may be
looser than the settled bed and heaped above the original surface
(dilatancy), or denser and sunk below it (compaction).  This observer
records, per step and compactly (four numbers a step), what tells them apart.
"""

from __future__ import annotations

import numpy as np

from ..cf import count, rows
from ..model import NOT_A_SITE
from .base import Observer, Option


class ColumnProfile(Observer):
    """Per step, the sites above the object in its columns, and their surface.

    The column is the lattice columns the object spans, ``|x - xc| <= D``
    (every shape's width, wherever a drive has taken it), from the row above
    the object's top site to each column's height (1 + its highest row
    covered by a dimer, as ``h_s`` is defined in MODEL.md section 5).  After
    every step it records

    - ``column_sites``: the lattice sites of the column;
    - ``column_covered``: those covered by a dimer, so that
      ``column_covered / column_sites`` is the column's packing fraction
      (the settled bed's is the file's ``packing_fraction`` attribute);
    - ``column_surface``: the column's mean height;
    - ``column_surface0``: the mean height of the same lattice columns after
      settling, so ``column_surface - column_surface0`` is the heave above
      the object.

    Examples
    --------
    >>> from tetrisdrag.model import Params
    >>> from tetrisdrag.simulation import Simulation
    >>> sim = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
    >>> col = sim.attach(ColumnProfile())
    >>> _ = sim.run()
    >>> ds = col.to_dataset()
    >>> bool((ds.column_covered <= ds.column_sites).all())
    True
    """

    option = Option("column", "record the packing and surface heave of the column above the "
                              "object every step (dilatancy)")

    @classmethod
    def from_option(cls, value, sim) -> "ColumnProfile":
        return cls()

    @classmethod
    def from_state(cls, state: dict) -> "ColumnProfile":
        return cls()

    def start(self, sim):
        sim.settle()
        p = sim.params
        self.W, self.D, self.H = p.W, p.D, p.H
        self.top_dy = int(np.asarray(p.offsets())[:, 1].max())
        self.tops0 = sim.column_tops(np.arange(p.W), np.full(p.W, p.H - 1)).astype(np.int32)
        self._sites, self._covered, self._surface, self._surface0 = [], [], [], []

    def update(self, sim, record):
        xc, yc = sim.object_center
        cols = xc + np.arange(-self.D, self.D + 1)
        tops = sim.column_tops(cols, np.full(len(cols), self.H - 1))
        y0 = yc + self.top_dy + 1
        y1 = max(int(tops.max()), y0)
        grid = sim.window(int(cols[0]), int(cols[-1]) + 1, y0, y1)
        below = np.arange(y0, y0 + grid.shape[0])[:, None] < tops[None, :]
        site = below & (grid != NOT_A_SITE)
        self._sites.append(int(site.sum()))
        self._covered.append(int((site & (grid >= 0)).sum()))
        self._surface.append(float(tops.mean()))
        self._surface0.append(float(self.tops0[cols % self.W].mean()))

    def to_dataset(self):
        import xarray as xr  # here, not above: see base

        def counts(values, meaning):
            return ("step", np.array(values, dtype=np.int32), count(meaning))

        def heights(values, meaning):
            return ("step", np.array(values, dtype=np.float32), rows(meaning))

        return xr.Dataset({
            "column_sites": counts(self._sites, "lattice sites above the object in its "
                                                "columns |x - xc| <= D, below each column's "
                                                "height, after the step"),
            "column_covered": counts(self._covered, "of column_sites, those covered by a "
                                                    "dimer"),
            "column_surface": heights(self._surface, "mean column height over |x - xc| <= D "
                                                     "after the step"),
            "column_surface0": heights(self._surface0, "mean column height over the same "
                                                       "columns after settling")})

    def state_dict(self) -> dict:
        return {"tops0": self.tops0, "sites": np.array(self._sites, dtype=np.int64),
                "covered": np.array(self._covered, dtype=np.int64),
                "surface": np.array(self._surface, dtype=np.float64),
                "surface0": np.array(self._surface0, dtype=np.float64)}

    def load_state_dict(self, d: dict):
        self.tops0 = np.asarray(d["tops0"], dtype=np.int32)
        self._sites = [int(v) for v in d["sites"]]
        self._covered = [int(v) for v in d["covered"]]
        self._surface = [float(v) for v in d["surface"]]
        self._surface0 = [float(v) for v in d["surface0"]]
