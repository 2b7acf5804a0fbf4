"""The Python API: a :class:`Simulation` owns one bed, one object and one RNG.

Examples
--------
>>> from tetrisdrag import Params, Simulation
>>> sim = Simulation(Params(W=64, H0=40, D=4, seed=1))
>>> settled = sim.settle()
>>> record = sim.step()              # one step of MODEL.md section 7
>>> records = sim.run()              # the rest of the withdrawal
>>> records.F[:3], records.z[:3]     # doctest: +SKIP
(array([..]), array([..]))
>>> sim.state.x, sim.state.y, sim.state.s   # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from . import _html, invariants
from .engines import Engine, engine_class
from .model import LatticeOverflow, Params, drive_path, push_vector
from .rng import make_rng, rng_from_state_json
from .state import Settled, State, StepRecord, StepRecords

__all__ = ["Settled", "Simulation", "State", "StepRecord", "StepRecords"]


class Simulation:
    """One withdrawal of an object from a bed (MODEL.md sections 5-7).

    Parameters
    ----------
    params : Params
        Validated parameters; ``W < H0 + 4D`` warns (:class:`~tetrisdrag.model.WrapWarning`).
    engine : {"fast", "reference"}
        Both give identical runs; ``"reference"`` is slow and literal.
    check : bool
        Verify the invariants of MODEL.md section 9 after settling and after
        every step; raise :class:`~tetrisdrag.invariants.InvariantViolation`.
    ids : bool
        Keep every dimer's persistent id (the default).  Without them the fast
        engine relaxes on its bitmaps alone and is faster, but only the
        records, :meth:`config_sha256`, ``h_s`` and the column tops can be read:
        no :attr:`state`, no observers, no checkpoints (``tetrisdrag trace``
        runs so).  The run itself is the same.  An engine that always keeps
        the ids (the reference: not
        :attr:`~tetrisdrag.engines.base.Capabilities.untracked`) keeps them.

    Notes
    -----
    Construction deposits the bed (MODEL.md section 5); :meth:`settle` must
    come before the first :meth:`step` (:meth:`run` settles if needed).
    Observers attached with :meth:`attach` are called after every step.
    :meth:`from_checkpoint` continues a saved run.
    """

    def __init__(self, params: Params, engine: str = "fast", check: bool = False,
                 ids: bool = True):
        if check and not ids:
            raise ValueError("check=True reads the dimers' ids: it needs ids=True")
        params.warn_if_wrapping(stacklevel=3)
        self._setup(params, engine, check)
        self.rng = make_rng(params.seed)
        cls = engine_class(engine)
        # An engine that always keeps ids makes the same run without being asked.
        extra = {"ids": False} if not ids and cls.capabilities.untracked else {}
        self._engine: Engine = cls(params, self.rng, **extra)
        self.settled: Settled | None = None
        self.records = StepRecords()
        self.finished = params.steps == 0

    def _repr_html_(self) -> str:
        """The parameters and where the run stands, as a table (a notebook's display)."""
        p = self.params
        pairs = [("W x H", f"{p.W} x {p.H}"), ("H0", p.H0), ("D", p.D), ("shape", p.shape),
                 ("drive", p.drive_text), ("p_right", p.p_right), ("seed", p.seed),
                 ("max_sweeps", "none" if p.max_sweeps is None else p.max_sweeps),
                 ("engine", self.engine_name)]
        if self.settled is not None:
            pairs += [("h_s", f"{self.settled.h_s:g}"), ("dimers", self.settled.n_dimers)]
        pairs.append(("steps done", f"{self.k}" + (" (finished)" if self.finished else "")))
        if len(self.records):
            last = self.records[len(self.records) - 1]
            pairs.append(("last step", f"k={last.k}: z={last.z:g}, F={last.F}"))
        return _html.fields(pairs, caption="tetrisdrag Simulation")

    def _setup(self, params: Params, engine: str, check: bool):
        self.params = params
        self.engine_name = engine
        self.check = check
        self.observers: list = []
        self._lifted_from: int | None = None  # the step from which lifted positions are kept

    @classmethod
    def from_checkpoint(cls, path, check: bool | None = None) -> "Simulation":
        """The run saved by :func:`~tetrisdrag.checkpoint.save_checkpoint`, observers included.

        It continues bit for bit.  The configuration is checked (MODEL.md
        section 9, but for movable dimers, which a capped relaxation may
        leave) before it is returned.

        Parameters
        ----------
        path : str or os.PathLike
        check : bool, optional
            Override the saved ``check`` setting.

        Raises
        ------
        tetrisdrag.checkpoint.CheckpointError
            If the file is missing, not a checkpoint, or damaged.
        """
        from . import checkpoint  # h5py: only when resuming
        saved = checkpoint.read_checkpoint(path)
        try:
            return cls.from_saved(saved, check)
        except (KeyError, ValueError, TypeError, IndexError, invariants.InvariantViolation) as e:
            raise checkpoint.damaged(path, e) from None

    @classmethod
    def from_saved(cls, saved, check: bool | None = None, *, verify: bool = True) -> "Simulation":
        """The run a :class:`~tetrisdrag.checkpoint.SavedRun` holds, observers included.

        Parameters
        ----------
        saved : tetrisdrag.checkpoint.SavedRun
            From :func:`~tetrisdrag.checkpoint.read_checkpoint`, or from
            :func:`~tetrisdrag.checkpoint.saved_run` in memory.
        check : bool, optional
            Override the saved ``check`` setting.
        verify : bool
            Check the configuration (MODEL.md section 9, but for movable
            dimers); skip it only for a ``saved_run`` that never left memory.
        """
        from . import checkpoint, observables  # xarray: only when resuming
        sim = cls.__new__(cls)
        sim._setup(saved.params, saved.engine, saved.check if check is None else check)
        sim.rng = rng_from_state_json(saved.rng_state)
        sim._engine = engine_class(saved.engine)(saved.params, sim.rng, deposit=False)
        a = saved.arrays
        sim.settled = Settled(**saved.settled)
        sim._engine.load(a["x"], a["y"], a["s"], saved.xc, saved.yc, *saved.drive_progress,
                         sim.settled.h_s, a["last_cluster"], a["last_moved"])
        sim.records = StepRecords.from_arrays(saved.records)
        sim.finished = saved.finished
        for name, state in saved.observers:
            kind = observables.base.by_class_name(name)
            if kind is None:
                raise checkpoint.CheckpointError(
                    f"the checkpoint has an observer of unknown class {name!r}")
            sim.attach(kind.from_state(state)).load_state_dict(state)
        if verify:
            invariants.check(sim.state, grid=sim._engine.occupancy(),
                             n_dimers=sim.settled.n_dimers, uncapped=False)
        return sim

    # -- driving -------------------------------------------------------------

    def settle(self) -> Settled:
        """Relax the deposited bed fully and fix ``h_s`` (MODEL.md section 5)."""
        if self.settled is not None:
            return self.settled
        moves, sweeps = self._engine.settle()
        self.settled = Settled(self._engine.h_s, self._engine.n, moves, sweeps)
        if self.check:
            self.check_invariants(uncapped=True)
        return self.settled

    @property
    def k(self) -> int:
        """The index of the next step."""
        return len(self.records)

    #: A batch of :meth:`advance`: at most this many steps, and it returns once its
    #: steps have processed this many dimers (about 0.3 s of work), so that a
    #: caller still hears of the run (and of Ctrl-C) several times a second.
    BATCH_STEPS, BATCH_DIMERS = 256, 1 << 22

    def step(self) -> StepRecord:
        """One step of MODEL.md section 7; raise LatticeOverflow or if finished."""
        k = self._before_steps()
        free_before = invariants.newly_occupied_all_free(
            self.state, self._engine.occupancy(), self.next_push()) if self.check else None
        try:
            row = self._engine.step(k, self.params.max_sweeps)
        except LatticeOverflow as e:
            raise self._overflow(e) from None
        rec = self._record(k, row)
        if self.check:
            self.check_invariants(uncapped=self.params.max_sweeps is None, F=rec.F,
                                  newly_free=free_before)
        for obs in self.observers:
            obs.update(self, rec)
        return rec

    def advance(self, max_steps: int | None = None) -> list[StepRecord]:
        """The next steps, as many as one batch makes (at most ``max_steps``, >= 1); their records.

        An engine that batches (the fast one:
        :attr:`~tetrisdrag.engines.base.Capabilities.batches`) makes a batch
        in one compiled call, with no Python between the steps, when nothing
        reads the run between them: no observers, no ``check``.  Otherwise,
        and on the reference engine, a batch is one :meth:`step`.  The run is
        the same either way, bit for bit.

        Raises
        ------
        LatticeOverflow
            If the next step would overflow (steps made before it are returned
            first; the next call raises).
        """
        if max_steps is not None and max_steps < 1:
            raise ValueError(f"max_steps must be at least 1, got {max_steps}")
        if self.observers or self.check or self._lifted_from is not None \
                or not self._engine.capabilities.batches:
            return [self.step()]
        k = self._before_steps()
        left = None if self.params.steps is None else self.params.steps - k
        n = min(v for v in (self.BATCH_STEPS, max_steps, left) if v is not None)
        rows, overflow = self._engine.steps(k, n, self.params.max_sweeps, self.BATCH_DIMERS)
        if overflow is not None and not rows:
            raise self._overflow(overflow)
        return [self._record(k + i, row) for i, row in enumerate(rows)]

    def _before_steps(self) -> int:
        """The next step's index, once it is known that there is one."""
        if self.settled is None:
            raise RuntimeError("call settle() before step()")
        if self.finished:
            raise RuntimeError("the run has ended; nothing more to step")
        return self.k

    def _record(self, k: int, row) -> StepRecord:
        """Keep step ``k``'s engine row ``(xc, yc, z, F, moves, sweeps, done)``."""
        *fields, done = row
        rec = StepRecord(k, *fields)
        self.records.append(rec)
        steps = self.params.steps
        self.finished = done or (steps is not None and self.k >= steps)
        return rec

    def _overflow(self, e: LatticeOverflow) -> LatticeOverflow:
        """``e`` with the height that holds the whole run (:meth:`_safe_H`)."""
        return LatticeOverflow(e.k, e.H, e.needed_H, self._safe_H(e.k, e.needed_H))

    def next_push(self) -> tuple[int, int]:
        """The push vector of the next step (MODEL.md section 7)."""
        return push_vector(*self.params.drive, self._engine.X, self._engine.Y)

    @property
    def drive_progress(self) -> tuple[int, int]:
        """The object's total displacement ``(X, Y)`` so far, ``X`` not reduced mod ``W``."""
        return int(self._engine.X), int(self._engine.Y)

    def _remaining_path(self, k: int):
        """``(vy, y_bot)`` of steps ``k, k+1, ...`` to the run's end: each push's rise
        and the object's lowest row after it (MODEL.md section 7's end rule)."""
        p, e = self.params, self._engine
        bot0 = p.yc0 + int(p.offsets()[:, 1].min())  # y_bot at the start
        for i, (_, vy, _, Y) in enumerate(drive_path(*p.drive, e.X, e.Y)):
            if p.steps is not None and k + i >= p.steps:
                return
            yield vy, bot0 + Y + vy
            if bot0 + Y + vy > self.h_s:
                return

    def _safe_H(self, k: int, needed_H: int) -> int:
        """A height no step of this run can overflow (see LatticeOverflow.safe_H):
        lifted material rises by each push's ``v_y``, nothing else rises."""
        # Step k's own rise is in needed_H.
        later = sum(vy for vy, _ in itertools.islice(self._remaining_path(k), 1, None))
        return max(needed_H, self.params.H) + later

    def run(self, on_step=None) -> StepRecords:
        """Settle if needed, then step until the run ends (MODEL.md section 7).

        Parameters
        ----------
        on_step : callable, optional
            Called as ``on_step(sim, record)`` after every step.
        """
        self.settle()
        while not self.finished:
            if on_step is None:
                self.advance()
            else:
                on_step(self, self.step())
        return self.records

    def attach(self, observer):
        """Call ``observer.update(sim, record)`` after every step; returns it."""
        if not self._engine.tracks_ids:
            raise ValueError("observers read the dimers' ids: make the Simulation with ids=True")
        self.observers.append(observer)
        if getattr(observer, "needs_lifted_positions", False):
            self.keep_lifted_positions()
        if hasattr(observer, "start"):
            observer.start(self)
        return observer

    # -- reading -------------------------------------------------------------

    @property
    def state(self) -> State:
        x, y, s = self._engine.configuration()
        e = self._engine
        return State(x, y, s, int(e.xc), int(e.yc), self.params.D, self.params.W,
                     self.params.H, np.asarray(e.last_cluster, dtype=np.int64),
                     np.asarray(e.last_moved, dtype=np.int64), self.params.shape)

    def to_xarray(self):
        """The run so far as an :class:`xarray.Dataset`: the one its results file holds.

        The records over the coordinate ``step`` (with ``z`` along it), the
        attached observers' extras, the parameters and the provenance as
        attributes (:func:`tetrisdrag.io.results_dataset`; ``wall_time_s`` is
        NaN: the run was not timed).  Needs a settled simulation.

        >>> sim = Simulation(Params(W=32, H0=12, D=2, seed=1))
        >>> _ = sim.run()
        >>> ds = sim.to_xarray()
        >>> ds.F.sel(step=0).item() == int(sim.records.F[0])
        True
        """
        from .io import results_dataset  # xarray: only when asked
        return results_dataset(self, extras=self.observers)

    def config_sha256(self) -> str:
        """MODEL.md section 10's ``config_sha256`` of the configuration now."""
        return self._engine.config_sha256()

    # Cheap reads for observers: each costs what it returns, not the lattice.

    @property
    def last_cluster(self) -> np.ndarray:
        """Sorted ids of the dimers lifted in the last step."""
        return np.asarray(self._engine.last_cluster, dtype=np.int64)

    @property
    def last_moved(self) -> np.ndarray:
        """Sorted ids of the dimers moved in the last relaxation."""
        return np.asarray(self._engine.last_moved, dtype=np.int64)

    @property
    def object_center(self) -> tuple[int, int]:
        return int(self._engine.xc), int(self._engine.yc)

    def keep_lifted_positions(self):
        """Keep, from the next step on, where each step lifted its cluster, for
        :meth:`lifted_positions` and :meth:`lifted_state`.

        It costs a copy of the cluster a step, and the steps are made one at a
        time (:meth:`advance`).  Attaching an observer that declares
        ``needs_lifted_positions`` calls it.
        """
        if self._lifted_from is None:
            self._lifted_from = self.k
            self._engine.record_lifted = True

    def lifted_positions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``x, y, s`` of :attr:`last_cluster` (same order) as lifted, before the relaxation.

        Raises
        ------
        RuntimeError
            Unless :meth:`keep_lifted_positions` was called before the last step.
        """
        if self._lifted_from is None or self.k <= self._lifted_from:
            raise RuntimeError("the lifted positions of a step are kept only after "
                               "sim.keep_lifted_positions(): call it before the step")
        return self._engine.lifted_positions()

    def lifted_state(self, before: State) -> State:
        """The bed right after the last step's lift, before its relaxation.

        MODEL.md section 7 moves the object and exactly the lifted cluster
        before relaxing, so that bed is ``before`` with :attr:`last_cluster`
        at :meth:`lifted_positions` and the object at :attr:`object_center`;
        its ``last_cluster`` is the cluster, its ``last_moved`` empty.

        Parameters
        ----------
        before : State
            :attr:`state` taken just before the last step.

        Examples
        --------
        >>> sim = Simulation(Params(W=32, H0=12, D=2, seed=1))
        >>> _ = sim.settle(); sim.keep_lifted_positions()
        >>> before = sim.state; rec = sim.step()
        >>> lifted = sim.lifted_state(before)
        >>> len(lifted.last_cluster) == rec.F and lifted.yc == before.yc + 2
        True
        """
        if before.n_dimers != self.settled.n_dimers:
            raise ValueError(f"before has {before.n_dimers} dimers, this run "
                             f"{self.settled.n_dimers}: pass sim.state from before the step")
        C = self.last_cluster
        x, y, s = (np.array(a, copy=True) for a in (before.x, before.y, before.s))
        x[C], y[C], s[C] = self.lifted_positions()
        xc, yc = self.object_center
        return dataclasses.replace(before, x=x, y=y, s=s, xc=xc, yc=yc, last_cluster=C,
                                   last_moved=np.zeros(0, dtype=np.int64))

    def positions(self, ids) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``x, y, s`` of the dimers ``ids`` now."""
        return self._engine.positions(np.asarray(ids, dtype=np.int64))

    def window(self, x0: int, x1: int, y0: int, y1: int) -> np.ndarray:
        """The occupancy of columns ``x0 <= x < x1`` (periodic) and rows ``y0 <= y < y1``."""
        y0, y1 = max(y0, 0), min(y1, self.params.H)
        return self._engine.occupancy((x0, x1, y0, y1))

    def column_tops(self, cols, start) -> np.ndarray:
        """Per column: 1 + its highest row ``<= start`` covered by a dimer (0 if none)."""
        cols = np.asarray(cols, dtype=np.int64) % self.params.W
        start = np.clip(np.asarray(start, dtype=np.int64), -1, self.params.H - 1)
        return self._engine.column_tops(cols, start)

    @property
    def h_s(self) -> float:
        return self.settled.h_s

    @property
    def packing_fraction(self) -> float:
        """Covered sites over lattice sites below ``h_s``, the object's excluded.

        ``2 n_dimers / (W h_s / 2 - n_object)``, after settling (``n_object``
        is ``(D + 1)**2`` for the diamond).
        """
        s = self.settle() if self.settled is None else self.settled
        return 2 * s.n_dimers / (self.params.W * s.h_s / 2 - len(self.params.offsets()))

    def expected_steps(self) -> int:
        """Steps until the object leaves the bed (for progress bars)."""
        return self.k + sum(1 for _ in self._remaining_path(self.k))

    def check_invariants(self, uncapped: bool = True, F: int | None = None,
                         newly_free: bool | None = None):
        """Raise InvariantViolation unless MODEL.md section 9 holds now.

        ``F`` and ``newly_free`` (were the object's newly occupied sites all free
        before the step) check the force invariant of the step just made.
        """
        invariants.check(self.state, grid=self._engine.occupancy(),
                         n_dimers=self.settled.n_dimers if self.settled else None,
                         uncapped=uncapped, F=F, newly_free=newly_free)
