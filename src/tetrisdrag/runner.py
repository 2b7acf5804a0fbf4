"""One run from parameters to a results file: what ``run`` and a sweep's workers do.

>>> spec = RunSpec(Params(W=32, H0=20, D=2, seed=1), interface=True)   # doctest: +SKIP
>>> outcome = run_to_file(spec, "run.nc")                             # doctest: +SKIP

Hooks (:class:`Hook`) act during a run without being recorded in its file:
a progress bar, a picture, a checkpoint (:class:`SaveCheckpoint`).  The CLI
drives ``trace`` with them too, so h5py and xarray are imported only where
a file is written.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from pathlib import Path

from . import observables
from .model import LatticeOverflow, Params
from .simulation import Simulation


@dataclass(frozen=True, init=False)
class RunSpec:
    """What to simulate and what to record besides the per-step records.

    Parameters
    ----------
    params : Params
    engine : {"fast", "reference"}
    check : bool
        Verify MODEL.md section 9 after every step.
    **recording
        One keyword per recordable extra (:func:`tetrisdrag.observables.options`):
        ``interface``, ``surface``, ``wake`` (switches), ``tracers=(nx, ny)``
        (or ``n``), ``snapshot_every=N``; left out or None means off.

    Attributes
    ----------
    recording : dict
        Every extra's value, normalised (off: False or None).

    Raises
    ------
    ValueError
        For an unknown extra or a value out of range.
    """

    params: Params
    engine: str
    check: bool
    recording: dict

    def __init__(self, params: Params, engine: str = "fast", check: bool = False, **recording):
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "engine", engine)
        object.__setattr__(self, "check", check)
        object.__setattr__(self, "recording", observables.recording(recording))


@dataclass(frozen=True)
class RunOutcome:
    """What :func:`run_to_file` did; ``simulation`` is the finished run."""

    path: Path
    n_steps: int
    finished: bool
    wall_s: float
    error: str | None = None
    simulation: Simulation | None = None
    cpu_s: float = 0.0


class Hook:
    """Something done during a run that its results file does not record.

    :func:`drive` calls :meth:`start` before the first step it makes,
    :meth:`update` after every step, and :meth:`finish` when the run has
    ended (not after a LatticeOverflow).  A hook that reads only the record
    in :meth:`update`, not the simulation's state at that step, says so with
    ``reads_state = False``: the steps can then be made in compiled batches
    (:meth:`Simulation.advance`) and the updates called after each batch.
    """

    reads_state = True

    def start(self, sim):
        """Before the first step."""

    def update(self, sim, record):
        """After every step."""

    def finish(self, sim):
        """After the last step."""


class SaveCheckpoint(Hook):
    """Write a checkpoint of the run to ``path`` after the step ``at`` (its ``k``).

    Warns if the run ends before that step.
    """

    def __init__(self, path, at: int):
        if at < 0:
            raise ValueError(f"the checkpoint step must be >= 0, got {at}")
        self.path, self.at = Path(path), at

    def update(self, sim, record):
        if record.k == self.at:
            from .checkpoint import save_checkpoint
            save_checkpoint(sim, self.path)

    def finish(self, sim):
        if sim.k <= self.at:
            warnings.warn(f"the run ended after {sim.k} steps, before step {self.at}; "
                          f"no checkpoint written", stacklevel=2)


class PeriodicCheckpoint(Hook):
    """Checkpoint the run to ``path`` every ``every_s`` seconds of wall time.

    The steps may go in compiled batches (``reads_state = False``): a
    checkpoint is written only after the last record of a batch, where the
    state is the one the records have reached.  The file's ``elapsed_s``
    and ``cpu_s`` attributes are the run's wall and CPU time up to it,
    counting ``before = (wall, cpu)`` spent before this hook started (a
    resumed run's earlier time).
    """

    reads_state = False

    def __init__(self, path, every_s: float, before: tuple[float, float] = (0.0, 0.0)):
        if not every_s > 0:
            raise ValueError(f"the checkpoint interval must be > 0 s, got {every_s}")
        self.path, self.every_s = Path(path), float(every_s)
        self.before = tuple(float(t) for t in before)

    def start(self, sim):
        self.t0, self.cpu0 = time.perf_counter(), time.process_time()
        self.last = self.t0

    def update(self, sim, record):
        now = time.perf_counter()
        if record.k == sim.k - 1 and now - self.last >= self.every_s:
            from .checkpoint import save_checkpoint
            wall, cpu = self.before
            save_checkpoint(sim, self.path, {"elapsed_s": wall + now - self.t0,
                                             "cpu_s": cpu + time.process_time() - self.cpu0})
            self.last = time.perf_counter()


def prepare(spec: RunSpec) -> Simulation:
    """A settled Simulation of ``spec`` with the observers it asks for attached."""
    sim = Simulation(spec.params, engine=spec.engine, check=spec.check)
    sim.settle()
    observables.attach_recorders(sim, spec.recording)
    return sim


def drive(sim: Simulation, hooks=(), until: int | None = None) -> LatticeOverflow | None:
    """Step ``sim`` to its end (or past step ``until``), calling ``hooks``.

    Returns
    -------
    LatticeOverflow or None
        The overflow that stopped the run, if one did (the steps before it
        are kept); hooks are then not finished.
    """
    sim.settle()
    for hook in hooks:
        hook.start(sim)
    batched = not any(hook.reads_state for hook in hooks)
    try:
        while not sim.finished and (until is None or sim.k <= until):
            left = None if until is None else until + 1 - sim.k
            for rec in sim.advance(left) if batched else [sim.step()]:
                for hook in hooks:
                    hook.update(sim, rec)
    except LatticeOverflow as e:
        return e
    for hook in hooks:
        hook.finish(sim)
    return None


def run_to_file(run: RunSpec | Simulation, path, hooks=(),
                before: tuple[float, float] = (0.0, 0.0)) -> RunOutcome:
    """Run to the end and write the results file atomically.

    Parameters
    ----------
    run : RunSpec or Simulation
        What to run, or a simulation to continue (e.g. from a checkpoint,
        with its observers).
    path : str or os.PathLike
        The results file (``.nc`` or ``.h5``).
    hooks : sequence of Hook
    before : (float, float)
        Wall and CPU seconds the run took before this call (a run resumed
        from a checkpoint), added to the ``wall_time_s`` and ``cpu_time_s``
        it records.

    A LatticeOverflow does not raise: the steps before it are written, with
    the error in the file's ``error`` attribute and ``finished = 0``.
    """
    from .io import write_results
    t0, cpu0 = time.perf_counter(), time.process_time()
    sim = run if isinstance(run, Simulation) else prepare(run)
    error = drive(sim, hooks)
    wall = before[0] + time.perf_counter() - t0
    cpu = before[1] + time.process_time() - cpu0
    write_results(path, sim, wall_time_s=wall, extras=sim.observers, error=error, cpu_time_s=cpu)
    return RunOutcome(Path(path), sim.k, sim.finished, wall,
                      None if error is None else str(error), sim, cpu)
