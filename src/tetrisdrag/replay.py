"""A run re-made from its parameters and seed, which can be rewound to any step.

A run is fixed bit for bit by its parameters and seed, so pictures of any step
need not be stored: :class:`Replay` runs the withdrawal once, keeps in-memory
checkpoints every few steps (:func:`tetrisdrag.checkpoint.saved_run`),
and reaches step ``k`` by restoring the last checkpoint before it and stepping
on. Playing forward steps the live simulation and restores nothing.

Examples
--------
>>> from tetrisdrag.model import Params
>>> replay = Replay(Params(W=64, H0=40, D=4, seed=1))
>>> frame = replay.at(10)              # the bed after 10 steps
>>> frame.state.yc, len(frame.state.last_cluster) == replay.records["F"][9]   # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .checkpoint import saved_run
from .model import LatticeOverflow, Params
from .observables import WakeVoid
from .simulation import Simulation, State

#: Steps between in-memory checkpoints: a seek steps at most this many times.
CHECKPOINT_EVERY = 25

#: A checkpoint also follows this many processed dimers (lifted + moved) since the last:
#: where steps are heavy (deep in a big bed) a seek then costs a fraction of a second.
CHECKPOINT_WORK = 3_000_000


@dataclass(frozen=True)
class Frame:
    """The bed after ``n_done`` steps, with each dimer's history so far.

    Attributes
    ----------
    n_done : int
        Steps made (0: the settled bed); ``state.last_cluster`` is step
        ``n_done - 1``'s lifted cluster.
    state : State
    n_lifted, n_moved : ndarray of uint16
        Per dimer id: in how many steps it was lifted / moved in the relaxation.
    """

    n_done: int
    state: State
    n_lifted: np.ndarray
    n_moved: np.ndarray


@dataclass(frozen=True)
class Run:
    """A replayed run as the commands show it.

    Attributes
    ----------
    replay : Replay
    tracks : tuple of ndarray or None
        ``(x, y)``, each ``(step, tracer)``: the tracer tracks its results file
        recorded, if any.
    label : str
        The parameters, for titles.
    """

    replay: "Replay"
    tracks: tuple | None
    label: str


def run_label(p: Params) -> str:
    """The parameters that name a run in titles: ``W=.. H0=.. D=.. seed=..``."""
    return f"W={p.W} H0={p.H0} D={p.D} seed={p.seed}"


class Replay:
    """Run ``params`` once and answer :meth:`at` for any number of steps.

    Parameters
    ----------
    params : Params
    every : int or None
        Keep a checkpoint every ``every`` steps, and sooner after
        :data:`CHECKPOINT_WORK` processed dimers (``None``: only the settled
        bed, for pictures taken in order, which never seek back).
    engine : {"fast", "reference"}
    progress : callable, optional
        Called with the number of steps done after each step of the first pass.

    Attributes
    ----------
    records : dict of ndarray
        The per-step records (``k, yc, z, F, moves, sweeps``) of the run.
    wake_void : ndarray
        Per step, the void in the object's wake (:class:`~tetrisdrag.observables.WakeVoid`).
    x0, y0 : ndarray
        Every dimer's lower site after settling.
    h_s : float
    error : LatticeOverflow or None
        Why the run stopped before the object left the bed, if it did.
    top : int
        One above the highest row a dimer or the object reached in the run.
    reach : int
        The largest column distance from the object of a dimer lifted in any step.
    """

    def __init__(self, params: Params, *, every: int | None = CHECKPOINT_EVERY,
                 engine: str = "fast", progress=None):
        if every is not None and every < 1:
            raise ValueError(f"every must be none or >= 1, got {every}")
        self.params, self.every, self.engine = params, every, engine
        sim = Simulation(params, engine=engine)
        self.h_s = sim.settle().h_s
        wake = sim.attach(WakeVoid())
        st = sim.state
        self.x0, self.y0 = st.x.copy(), st.y.copy()
        self._live = _Live(sim, np.zeros(st.n_dimers, np.uint16), np.zeros(st.n_dimers, np.uint16))
        self._checkpoints = {0: self._live.checkpoint()}
        # The object moves rigidly: its top stays this far above its centre.
        self._object_top = int(st.object_sites()[:, 1].max()) - st.yc
        self.top = max(int(st.y.max()) + 2, st.yc + self._object_top + 2)
        self.reach, self.error = 0, None
        since, work = 0, 0
        while not sim.finished:
            try:
                rec = self._live.step()
            except LatticeOverflow as e:
                self.error = e
                break
            self._note_extent(sim)
            since, work = since + 1, work + rec.F + rec.moves
            if every is not None and (since >= every or work >= CHECKPOINT_WORK):
                self._checkpoints[sim.k] = self._live.checkpoint()
                since, work = 0, 0
            if progress is not None:
                progress(sim.k)
        self.n_steps = sim.k
        self.records = sim.records.as_arrays()
        self.wake_void = wake.to_dataset()["wake_void"].values
        sim.observers.remove(wake)

    def _note_extent(self, sim):
        xc, yc = sim.object_center
        self.top = max(self.top, yc + self._object_top + 2)
        ids = sim.last_cluster
        if not len(ids):
            return
        x, y, _ = sim.positions(ids)
        W = self.params.W
        self.reach = max(self.reach, int(np.abs((x - xc + W // 2) % W - W // 2).max()) + 1)
        self.top = max(self.top, int(y.max()) + 2)

    def at(self, n_done: int) -> Frame:
        """The bed after ``n_done`` steps (``0 <= n_done <= n_steps``)."""
        if not 0 <= n_done <= self.n_steps:
            raise ValueError(f"n_done must be in 0..{self.n_steps}, got {n_done}")
        live = self._live
        start = max(k for k in self._checkpoints if k <= n_done)
        if not start <= live.sim.k <= n_done:
            live = self._live = _Live.restore(self._checkpoints[start])
        while live.sim.k < n_done:
            live.step()
        st = live.sim.state
        return Frame(n_done, st, live.n_lifted.copy(), live.n_moved.copy())


class _Live:
    """A simulation and the per-dimer counts of its lifts and moves so far."""

    def __init__(self, sim, n_lifted, n_moved):
        self.sim, self.n_lifted, self.n_moved = sim, n_lifted, n_moved

    def step(self):
        rec = self.sim.step()
        # uint16 counts hold 65535 steps, more than any lattice this fits in memory allows.
        self.n_lifted[self.sim.last_cluster] += 1
        self.n_moved[self.sim.last_moved] += 1
        return rec

    def checkpoint(self):
        saved = saved_run(self.sim)
        # Only the bed's own state: the replayed simulation needs no observers.
        saved = dataclasses.replace(saved, observers=[],
                                    arrays={k: _compact(v) for k, v in saved.arrays.items()})
        return saved, self.n_lifted.copy(), self.n_moved.copy()

    @classmethod
    def restore(cls, saved):
        ckpt, n_lifted, n_moved = saved
        # Not re-checked: it never left memory.
        return cls(Simulation.from_saved(ckpt, verify=False), n_lifted.copy(), n_moved.copy())


def _compact(a):
    """``a`` in the smallest integer type that holds it (checkpoints stay small in memory)."""
    a = np.asarray(a)
    if not len(a):
        return a
    for dtype in (np.int8, np.int16, np.int32):
        info = np.iinfo(dtype)
        if info.min <= a.min() and a.max() <= info.max:
            return a.astype(dtype)
    return a
