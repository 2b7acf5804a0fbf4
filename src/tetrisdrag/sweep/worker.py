"""A worker's task: one run of a sweep to its results file, checkpointed as it goes.

A long run is the unit a killed sweep would lose, so every run in flight
writes a checkpoint every :data:`CHECKPOINT_EVERY_S` seconds into the
sweep's ``checkpoints/`` folder, and a sweep started again continues it
from there, bit for bit.  The checkpoint goes once the results file is in
place.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from .. import observables
from ..model import TetrisError, WrapWarning
from ..runner import PeriodicCheckpoint, RunSpec, run_to_file

#: Seconds of a run's wall time between its checkpoints: a sweep killed in the
#: middle of a long run loses at most this much of it.
CHECKPOINT_EVERY_S = 300.0
#: The folder of a sweep's directory that holds the checkpoints of runs in flight.
CHECKPOINTS = "checkpoints"


def checkpoint_path(path) -> Path:
    """Where a sweep keeps the checkpoint of the run whose results file is ``path``."""
    path = Path(path)
    return path.parent / CHECKPOINTS / f"{path.name}.ckpt.h5"


def run_one(spec: RunSpec, path: str, every_s: float | None = None) -> dict:
    """Run ``spec`` to ``path``, continuing from its checkpoint if one is there.

    Returns the index's fields of the run.  ``every_s`` defaults to
    :data:`CHECKPOINT_EVERY_S`.
    """
    ckpt = checkpoint_path(path)
    sim, before = resumed(spec, ckpt)
    ckpt.parent.mkdir(exist_ok=True)
    hook = PeriodicCheckpoint(ckpt, CHECKPOINT_EVERY_S if every_s is None else every_s, before)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WrapWarning)  # the sweep warned once per combination
        out = run_to_file(spec if sim is None else sim, path, [hook], before=before)
    ckpt.unlink(missing_ok=True)
    return {"n_steps": out.n_steps, "finished": out.finished, "error": out.error,
            "wall_time_s": out.wall_s, "cpu_time_s": out.cpu_s}


def resumed(spec: RunSpec, ckpt: Path):
    """The run of ``spec`` continued from ``ckpt`` and its (wall, CPU) seconds so far.

    ``(None, (0, 0))`` where there is nothing to continue.  A checkpoint that
    cannot be read, or that holds another run (other parameters, engine or
    recorded extras), is removed with a warning and the run starts afresh.
    """
    if not ckpt.is_file():
        return None, (0.0, 0.0)
    from ..checkpoint import checkpoint_attrs
    from ..simulation import Simulation
    try:
        attrs = checkpoint_attrs(ckpt)
        before = (float(attrs.get("elapsed_s", 0.0)), float(attrs.get("cpu_s", 0.0)))
        sim = Simulation.from_checkpoint(ckpt)
    except (OSError, TetrisError) as e:
        why = str(e)
    else:
        wanted = sorted(observables.registry()[key].__name__
                        for key, value in spec.recording.items() if value)
        got = sorted(type(o).__name__ for o in sim.observers)
        if sim.params == spec.params and sim.engine_name == spec.engine and wanted == got:
            return sim, before
        why = "it holds another run"
    warnings.warn(f"{ckpt}: {why}; starting the run afresh")
    ckpt.unlink(missing_ok=True)
    return None, (0.0, 0.0)

