"""One run from parameters to a results file: what ``run`` and a sweep's workers do.

>>> spec = RunSpec(Params(W=32, H0=20, D=2, seed=1), interface=True)   # doctest: +SKIP
>>> outcome = run_to_file(spec, "run.nc")                             # doctest: +SKIP
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from . import observables
from .io import write_results
from .model import LatticeOverflow, Params
from .simulation import Simulation


@dataclass(frozen=True)
class RunSpec:
    """What to simulate and what to record besides the per-step records.

    Parameters
    ----------
    params : Params
    engine : {"fast", "reference"}
    check : bool
        Verify MODEL.md section 9 after every step.
    interface : bool
        Record :class:`~tetrisdrag.observables.InterfaceProfile`.
    tracers : (nx, ny) or None
        Record :class:`~tetrisdrag.observables.Tracers` on an ``nx`` by ``ny`` grid.
    snapshot_every : int or None
        Record :class:`~tetrisdrag.observables.Snapshots` every N steps.
    surface : bool
        Record :class:`~tetrisdrag.observables.SurfaceProfile` (the heave).
    wake : bool
        Record :class:`~tetrisdrag.observables.WakeVoid` (stick-slip).
    """

    params: Params
    engine: str = "fast"
    check: bool = False
    interface: bool = False
    tracers: tuple[int, int] | None = None
    snapshot_every: int | None = None
    surface: bool = False
    wake: bool = False

    def __post_init__(self):
        if self.snapshot_every is not None and self.snapshot_every < 1:
            raise ValueError(f"snapshot_every must be >= 1, got {self.snapshot_every}")
        if self.tracers is not None and min(self.tracers) < 1:
            raise ValueError(f"the tracer grid needs nx, ny >= 1, got {self.tracers}")


@dataclass(frozen=True)
class RunOutcome:
    path: Path
    n_steps: int
    finished: bool
    wall_s: float
    error: str | None = None


def attach_observers(sim: Simulation, spec: RunSpec):
    """Attach the observers ``spec`` asks for (settles ``sim`` if tracers need it)."""
    if spec.interface:
        sim.attach(observables.InterfaceProfile())
    if spec.tracers:
        sim.attach(observables.Tracers(observables.Tracers.on_grid(sim, *spec.tracers)))
    if spec.snapshot_every:
        sim.attach(observables.Snapshots(spec.snapshot_every))
    if spec.surface:
        sim.attach(observables.SurfaceProfile())
    if spec.wake:
        sim.attach(observables.WakeVoid())


def run_to_file(spec: RunSpec, path, on_step=None) -> RunOutcome:
    """Run ``spec`` to its end and write its results file atomically.

    A LatticeOverflow does not raise: the steps before it are written, with
    the error in the file's ``error`` attribute and ``finished = 0``.
    """
    t0 = time.perf_counter()
    sim = Simulation(spec.params, engine=spec.engine, check=spec.check)
    sim.settle()
    attach_observers(sim, spec)
    error = None
    try:
        sim.run(on_step=on_step)
    except LatticeOverflow as e:
        error = e
    wall = time.perf_counter() - t0
    write_results(path, sim, wall_time_s=wall, extras=sim.observers, error=error)
    return RunOutcome(Path(path), sim.k, sim.finished, wall, None if error is None else str(error))
