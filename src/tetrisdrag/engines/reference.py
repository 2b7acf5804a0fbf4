"""The reference engine: MODEL.md read literally, in plain Python.

This is the oracle every other engine is tested against.  It is written to be
obviously right, not fast: each function follows one section of MODEL.md,
sites are ``(x, y)`` tuples in a dict, and every sweep looks at every row.
Keep it that way; speed belongs in :mod:`tetrisdrag.engines.fast`.
"""

from __future__ import annotations

import numpy as np

from ..model import FALL_MOVES, FREE, NOT_A_SITE, OBJECT, LatticeOverflow, Params, push_vector
from ..trace import config_sha256
from .base import Capabilities


class ReferenceEngine:
    """One bed and one object, advanced by MODEL.md sections 5-7.

    Parameters
    ----------
    params : Params
    rng : numpy.random.Generator
        The run's generator; every draw is ``rng.random()`` (MODEL.md section 4).

    The constructor places the object and deposits the bed (section 5, steps
    1-2); call :meth:`settle` next.  It implements
    :class:`~tetrisdrag.engines.base.Engine`: one step a call, dimer ids always.
    """

    name = "reference"
    capabilities = Capabilities(batches=False, untracked=False)
    tracks_ids = True

    def __init__(self, params: Params, rng: np.random.Generator, *, deposit: bool = True):
        self.p = params
        self.rng = rng
        self.W, self.H = params.W, params.H
        self.xc, self.yc = params.xc, params.yc0
        self.X = self.Y = 0  # the drive's progress: total displacement, X not mod W
        self.offsets = [tuple(o) for o in params.offsets().tolist()]
        self.occ: dict[tuple[int, int], int] = {}
        self.dimers: list[list[int]] = []  # dimer id -> [x, y, s]
        self.h_s = 0.0
        self.last_cluster: list[int] = []
        self.record_lifted = False  # keep the cluster's positions right after the lift
        self._lifted: list[list[int]] = []
        self.last_moved: list[int] = []
        for site in self.object_sites():
            self.occ[site] = OBJECT
        if deposit:
            self._deposit()

    @property
    def n(self) -> int:
        return len(self.dimers)

    # -- geometry -----------------------------------------------------------

    def object_sites(self):
        return [((self.xc + dx) % self.W, self.yc + dy) for dx, dy in self.offsets]

    def dimer_sites(self, d):
        x, y, s = self.dimers[d]
        return [(x, y), ((x + s) % self.W, y + 1)]

    def is_free(self, x, y):
        """Section 1-2: not a dimer, not the object, not the floor."""
        return y >= 0 and (x % self.W, y) not in self.occ

    # -- random numbers (section 4) ------------------------------------------

    def shuffle(self, a):
        for i in range(len(a) - 1, 0, -1):
            j = int(self.rng.random() * (i + 1))
            a[i], a[j] = a[j], a[i]

    # -- deposition (section 5) ----------------------------------------------

    def _deposit(self):
        for y in range(self.p.H0):
            row = list(range(y % 2, self.W, 2))
            self.shuffle(row)
            for x in row:
                if (x, y) in self.occ:
                    continue
                s = 1 if self.rng.random() < self.p.p_right else -1
                if self.is_free(x + s, y + 1):
                    self._add(x, y, s)

    def _add(self, x, y, s):
        d = len(self.dimers)
        self.dimers.append([x, y, s])
        for site in self.dimer_sites(d):
            self.occ[site] = d

    def settle(self):
        """Relax without a cap and fix ``h_s`` (end of section 5)."""
        moves, sweeps = self.relax(None)
        top = [0] * self.W
        for d in range(len(self.dimers)):
            for x, y in self.dimer_sites(d):
                top[x] = max(top[x], y + 1)
        self.h_s = sum(top) / self.W
        return moves, sweeps

    # -- moves (section 2) ---------------------------------------------------

    def first_allowed_move(self, d):
        """The first allowed falling move of dimer ``d``, or None."""
        x, y, s = self.dimers[d]
        own = set(self.dimer_sites(d))
        for _, fx, dy in FALL_MOVES:
            mx = fx * s
            targets = [((sx + mx) % self.W, sy + dy) for sx, sy in own]
            if all(t in own or self.is_free(*t) for t in targets):
                return mx, dy
        return None

    def apply_move(self, d, m):
        for site in self.dimer_sites(d):
            del self.occ[site]
        x, y, s = self.dimers[d]
        self.dimers[d] = [(x + m[0]) % self.W, y + m[1], s]
        for site in self.dimer_sites(d):
            self.occ[site] = d

    # -- relaxation (section 6) ----------------------------------------------

    def relax(self, max_sweeps):
        moves = sweeps = 0
        moved = set()
        while max_sweeps is None or sweeps < max_sweeps:
            applied = 0
            for y in range(self.H):
                M = sorted((d for d in range(len(self.dimers))
                            if self.dimers[d][1] == y and self.first_allowed_move(d) is not None),
                           key=lambda d: self.dimers[d][0])
                self.shuffle(M)
                for d in M:
                    m = self.first_allowed_move(d)
                    if m is not None:
                        self.apply_move(d, m)
                        moved.add(d)
                        applied += 1
            if applied == 0:
                break
            moves += applied
            sweeps += 1
        self.last_moved = sorted(moved)
        return moves, sweeps

    # -- one step (section 7) ------------------------------------------------

    def tag(self, v):
        """The lifted cluster C for push ``v``, grown from the object's newly occupied sites."""
        obj = set(self.object_sites())
        start = [((x + v[0]) % self.W, y + v[1]) for x, y in obj]
        tagged, frontier = set(), [site for site in start if site not in obj]
        while frontier:
            site = frontier.pop()
            d = self.occ.get(site)
            if d is None or d == OBJECT or d in tagged:
                continue
            tagged.add(d)
            frontier += [((x + v[0]) % self.W, y + v[1]) for x, y in self.dimer_sites(d)]
        return sorted(tagged)

    def lift(self, k, cluster, v):
        """Move the object and the cluster by ``v`` at once, or raise."""
        sites = self.object_sites() + [st for d in cluster for st in self.dimer_sites(d)]
        top = max(y for _, y in sites) + v[1]
        if top >= self.H:
            raise LatticeOverflow(k, self.H, top + 1)
        for site in sites:
            del self.occ[site]
        self.xc = (self.xc + v[0]) % self.W
        self.yc += v[1]
        self.X, self.Y = self.X + v[0], self.Y + v[1]
        for site in self.object_sites():
            self.occ[site] = OBJECT
        for d in cluster:
            x, y, s = self.dimers[d]
            self.dimers[d] = [(x + v[0]) % self.W, y + v[1], s]
            for site in self.dimer_sites(d):
                self.occ[site] = d

    def step(self, k, max_sweeps=None):
        """Section 7: returns ``(xc, yc, z, F, moves, sweeps, finished)``."""
        xc, yc = self.xc, self.yc
        z = self.h_s - max(y for _, y in self.object_sites())
        v = push_vector(*self.p.drive, self.X, self.Y)
        cluster = self.tag(v)
        self.lift(k, cluster, v)
        self.last_cluster = cluster
        if self.record_lifted:
            self._lifted = [list(self.dimers[d]) for d in cluster]
        moves, sweeps = self.relax(max_sweeps)
        finished = min(y for _, y in self.object_sites()) > self.h_s
        return xc, yc, z, len(cluster), moves, sweeps, finished

    # -- configuration -------------------------------------------------------

    def configuration(self):
        """Dimer arrays ``x, y, s`` (int32, indexed by dimer id)."""
        a = np.array(self.dimers, dtype=np.int32).reshape(-1, 3)
        return a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy()

    def config_sha256(self):
        """MODEL.md section 10's hash of the configuration, in plain Python
        (:func:`tetrisdrag.trace.config_sha256`)."""
        return config_sha256(*self.configuration())

    def lifted_positions(self):
        """``x, y, s`` of ``last_cluster`` (same order) right after the lift, before relaxing."""
        a = np.array(self._lifted, dtype=np.int32).reshape(-1, 3)
        return a[:, 0], a[:, 1], a[:, 2]

    def positions(self, ids):
        """``x, y, s`` of the dimers ``ids``."""
        a = np.array([self.dimers[d] for d in ids], dtype=np.int32).reshape(-1, 3)
        return a[:, 0], a[:, 1], a[:, 2]

    def occupancy(self, window=None):
        """Grid of what covers each site (see :mod:`tetrisdrag.model`).

        ``window = (x0, x1, y0, y1)``: columns ``x0 <= x < x1`` (periodic), rows
        ``y0 <= y < y1``; default the whole lattice.
        """
        x0, x1, y0, y1 = (0, self.W, 0, self.H) if window is None else window
        grid = np.empty((y1 - y0, x1 - x0), dtype=np.int32)
        for j, y in enumerate(range(y0, y1)):
            for i, x in enumerate(range(x0, x1)):
                grid[j, i] = NOT_A_SITE if (x + y) % 2 else self.occ.get((x % self.W, y), FREE)
        return grid

    def column_tops(self, cols, start):
        """Per column: 1 + the highest row ``<= start`` covered by a dimer (0 if none)."""
        return np.array([next((y + 1 for y in range(st, -1, -1)
                               if self.occ.get((x, y), OBJECT) >= 0), 0)
                         for x, st in zip(cols, start)], dtype=np.int64)

    def load(self, x, y, s, xc, yc, X, Y, h_s, last_cluster=(), last_moved=()):
        """Replace the configuration, the object's place and the drive's progress
        ``(X, Y)`` (checkpoints; tests that corrupt a state)."""
        self.xc, self.yc, self.X, self.Y = int(xc), int(yc), int(X), int(Y)
        self.h_s = float(h_s)
        self.dimers = [[int(a), int(b), int(c)] for a, b, c in zip(x, y, s)]
        self.occ = {site: OBJECT for site in self.object_sites()}
        for d in range(len(self.dimers)):
            for site in self.dimer_sites(d):
                self.occ[site] = d
        self.last_cluster = [int(d) for d in last_cluster]
        self.last_moved = [int(d) for d in last_moved]
