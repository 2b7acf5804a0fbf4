"""Checkpoints: the whole state of a Simulation in one HDF5 file, no pickles.

A checkpoint holds the parameters, the configuration, the per-step records,
the settling summary, the observers' states and the generator's state (as
JSON), so that a resumed run continues bit for bit.  The file opens with
plain ``h5py``.

Examples
--------
>>> sim = Simulation(Params(W=32, H0=20, D=2, seed=1)); sim.settle(); sim.step()
... # doctest: +SKIP
>>> save_checkpoint(sim, "run.ckpt.h5")                        # doctest: +SKIP
>>> sim2 = Simulation.from_checkpoint("run.ckpt.h5")           # doctest: +SKIP
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .io import atomic_write
from .model import PROTOCOL, Params, TetrisError
from .rng import rng_state_json

FORMAT = "tetrisdrag-checkpoint"
VERSION = 1


class CheckpointError(TetrisError):
    """A path is not a readable tetrisdrag checkpoint."""


def save_checkpoint(sim, path, attrs: dict | None = None) -> Path:
    """Write ``sim``'s whole state to ``path`` (HDF5), atomically.

    ``attrs`` are stored beside the state as file attributes (a sweep keeps
    the run's wall time so far there); :func:`checkpoint_attrs` reads them.
    """
    path = Path(path)
    saved = saved_run(sim)
    with atomic_write(path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update(attrs or {})
        f.attrs.update(format=FORMAT, version=VERSION, protocol=PROTOCOL,
                       params=json.dumps(saved.params.as_dict()), engine=saved.engine,
                       check=saved.check, rng_state=saved.rng_state, xc=saved.xc, yc=saved.yc,
                       drive_X=saved.drive_progress[0], drive_Y=saved.drive_progress[1],
                       finished=saved.finished, settled=json.dumps(saved.settled))
        for name, arr in saved.arrays.items():
            f.create_dataset(name, data=arr, compression="gzip")
        rec = f.create_group("records")
        for name, arr in saved.records.items():
            rec.create_dataset(name, data=arr)
        obs = f.create_group("observers")
        for i, (name, state) in enumerate(saved.observers):
            g = obs.create_group(f"{i}")
            g.attrs["class"] = name
            for key, value in state.items():
                g.create_dataset(key, data=np.asarray(value))
    return path


def saved_run(sim) -> "SavedRun":
    """What :func:`save_checkpoint` writes, in memory.

    :meth:`Simulation.from_saved <tetrisdrag.simulation.Simulation.from_saved>`
    continues it bit for bit (a viewer seeks with these, without the disk).
    """
    if sim.settled is None:
        raise ValueError("checkpoint a settled simulation: call settle() first")
    st = sim.state
    return SavedRun(
        params=sim.params, engine=sim.engine_name, check=sim.check,
        rng_state=rng_state_json(sim.rng), xc=st.xc, yc=st.yc,
        drive_progress=sim.drive_progress, finished=sim.finished,
        settled=dict(sim.settled.__dict__),
        arrays={name: getattr(st, name) for name in ("x", "y", "s", "last_cluster", "last_moved")},
        records=sim.records.as_arrays(),
        observers=[(type(o).__name__, o.state_dict()) for o in sim.observers])


@dataclass(frozen=True)
class SavedRun:
    """What a checkpoint holds, read back: :meth:`Simulation.from_checkpoint` rebuilds it.

    ``arrays`` has ``x, y, s, last_cluster, last_moved``; ``records`` the
    per-step columns; ``observers`` ``(class name, state_dict)`` pairs in
    the order they were attached.  ``xc, yc`` is the object's centre and
    ``drive_progress`` its total displacement ``(X, Y)`` (MODEL.md section 7).
    """

    params: Params
    engine: str
    check: bool
    rng_state: str
    xc: int
    yc: int
    drive_progress: tuple[int, int]
    finished: bool
    settled: dict
    arrays: dict
    records: dict
    observers: list


def damaged(path, e: Exception) -> CheckpointError:
    """The error for a checkpoint that opened but cannot be restored."""
    return CheckpointError(f"{path}: a damaged checkpoint ({e.__class__.__name__}: "
                           f"{str(e)[:120]}); write it again with --checkpoint")


def read_checkpoint(path) -> SavedRun:
    """Read the checkpoint at ``path``; :meth:`Simulation.from_checkpoint` restores it.

    Raises
    ------
    CheckpointError
        If the file is missing, not a checkpoint, of another protocol, or damaged.
    """
    path = Path(path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise CheckpointError(f"{path}: cannot open as a checkpoint ({e.__class__.__name__}); "
                              f"pass a file written by --checkpoint") from None
    with f:
        if f.attrs.get("format") != FORMAT:
            raise CheckpointError(f"{path}: not a tetrisdrag checkpoint; pass a file "
                                  f"written by --checkpoint")
        if not 1 <= int(f.attrs["protocol"]) <= PROTOCOL:
            raise CheckpointError(f"{path}: protocol {f.attrs['protocol']}, this "
                                  f"tetrisdrag runs protocol {PROTOCOL}")
        try:
            return _read(f)
        except (KeyError, ValueError, TypeError, IndexError) as e:
            raise damaged(path, e) from None


def checkpoint_attrs(path) -> dict:
    """The file attributes of the checkpoint at ``path`` (see :func:`save_checkpoint`)."""
    with h5py.File(path, "r") as f:
        return {k: np.asarray(v).item() if np.ndim(v) == 0 else v for k, v in f.attrs.items()}


def _read(f) -> SavedRun:
    attrs = f.attrs
    groups = [f["observers"][k] for k in sorted(f["observers"], key=int)]
    params, yc = Params(**json.loads(attrs["params"])), int(attrs["yc"])
    # A protocol-1 checkpoint moved straight up from the start column.
    xc, X, Y = (int(attrs.get(k, v)) for k, v in
                (("xc", params.xc), ("drive_X", 0), ("drive_Y", yc - params.yc0)))
    records = {k: f["records"][k][()] for k in f["records"]}
    records.setdefault("xc", np.full(len(records["k"]), params.xc, dtype=np.int64))
    return SavedRun(
        params=params, engine=str(attrs["engine"]), check=bool(attrs["check"]),
        rng_state=str(attrs["rng_state"]), xc=xc, yc=yc, drive_progress=(X, Y),
        finished=bool(attrs["finished"]), settled=json.loads(attrs["settled"]),
        arrays={k: f[k][()] for k in ("x", "y", "s", "last_cluster", "last_moved")},
        records=records,
        observers=[(str(g.attrs["class"]), {k: g[k][()] for k in g}) for g in groups])
