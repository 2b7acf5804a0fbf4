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
>>> sim2 = load_checkpoint("run.ckpt.h5")                      # doctest: +SKIP
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from . import invariants, observables
from .engines import engine_class
from .invariants import InvariantViolation
from .io import atomic_write
from .model import PROTOCOL, Params, TetrisError
from .rng import rng_from_state_json, rng_state_json
from .simulation import Settled, Simulation, StepRecords

FORMAT = "tetrisdrag-checkpoint"
VERSION = 1


class CheckpointError(TetrisError):
    """A path is not a readable tetrisdrag checkpoint."""


def save_checkpoint(sim: Simulation, path) -> Path:
    """Write ``sim``'s whole state to ``path`` (HDF5), atomically."""
    path = Path(path)
    if sim.settled is None:
        raise ValueError("checkpoint a settled simulation: call settle() first")
    st = sim.state
    X, Y = sim.drive_progress
    with atomic_write(path) as tmp, h5py.File(tmp, "w") as f:
        f.attrs.update(format=FORMAT, version=VERSION, protocol=PROTOCOL,
                       params=json.dumps(sim.params.as_dict()), engine=sim.engine_name,
                       check=sim.check, rng_state=rng_state_json(sim.rng), xc=st.xc, yc=st.yc,
                       drive_X=X, drive_Y=Y, finished=sim.finished,
                       settled=json.dumps(sim.settled.__dict__))
        for name in ("x", "y", "s", "last_cluster", "last_moved"):
            f.create_dataset(name, data=getattr(st, name), compression="gzip")
        rec = f.create_group("records")
        for name, arr in sim.records.as_arrays().items():
            rec.create_dataset(name, data=arr)
        obs = f.create_group("observers")
        for i, o in enumerate(sim.observers):
            g = obs.create_group(f"{i}")
            g.attrs["class"] = type(o).__name__
            for key, value in o.state_dict().items():
                g.create_dataset(key, data=np.asarray(value))
    return path


def _rebuild_observer(name: str, state: dict):
    """A fresh observer of class ``name`` configured as the saved one was."""
    if name == "InterfaceProfile":
        return observables.InterfaceProfile(half_width=int(state["half_width"]))
    if name == "Tracers":
        return observables.Tracers(state["ids"])
    if name == "Snapshots":
        return observables.Snapshots(int(state["every"]))
    if name == "SurfaceProfile":
        return observables.SurfaceProfile()
    if name == "WakeVoid":
        return observables.WakeVoid(int(state["depth"]))
    raise CheckpointError(f"the checkpoint has an observer of unknown class {name!r}")


def load_checkpoint(path, check: bool | None = None) -> Simulation:
    """Rebuild the Simulation saved in ``path``, its observers included.

    The configuration is checked (MODEL.md section 9, but for movable dimers,
    which a capped relaxation may leave) before it is returned.

    Parameters
    ----------
    check : bool, optional
        Override the saved ``check`` setting.

    Raises
    ------
    CheckpointError
        If the file is missing, not a checkpoint, or damaged.
    """
    path = Path(path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise CheckpointError(f"{path}: cannot open as a checkpoint ({e.__class__.__name__}); "
                              f"pass a file written by --checkpoint") from None
    try:
        with f:
            if f.attrs.get("format") != FORMAT:
                raise CheckpointError(f"{path}: not a tetrisdrag checkpoint; pass a file "
                                      f"written by --checkpoint")
            if not 1 <= int(f.attrs["protocol"]) <= PROTOCOL:
                raise CheckpointError(f"{path}: protocol {f.attrs['protocol']}, this "
                                      f"tetrisdrag runs protocol {PROTOCOL}")
            saved = _read(f)
        sim = _rebuild(*saved, check)
        invariants.check(sim.state, grid=sim._engine.occupancy(),
                         n_dimers=sim.settled.n_dimers, uncapped=False)
    except (KeyError, ValueError, TypeError, IndexError, InvariantViolation) as e:
        raise CheckpointError(f"{path}: a damaged checkpoint ({e.__class__.__name__}: "
                              f"{str(e)[:120]}); write it again with --checkpoint") from None
    return sim


def _read(f):
    data = {k: f[k][()] for k in ("x", "y", "s", "last_cluster", "last_moved")}
    records = {k: f["records"][k][()] for k in f["records"]}
    groups = [f["observers"][k] for k in sorted(f["observers"], key=int)]
    observers = [(str(g.attrs["class"]), {k: g[k][()] for k in g}) for g in groups]
    return dict(f.attrs), data, records, observers


def _rebuild(attrs, data, records, observers, check):
    params = Params(**json.loads(attrs["params"]))
    settled = Settled(**json.loads(attrs["settled"]))

    def restore(sim):
        sim.rng = rng_from_state_json(attrs["rng_state"])
        sim._engine = engine_class(str(attrs["engine"]))(params, sim.rng, deposit=False)
        yc = int(attrs["yc"])
        # A protocol-1 checkpoint moved straight up from the start.
        xc, X, Y = (int(attrs.get(k, v)) for k, v in
                    (("xc", params.xc), ("drive_X", 0), ("drive_Y", yc - params.yc0)))
        sim._engine.load(data["x"], data["y"], data["s"], xc, yc, X, Y, settled.h_s,
                         data["last_cluster"], data["last_moved"])
        sim.settled = settled
        records.setdefault("xc", np.full(len(records["k"]), params.xc, dtype=np.int64))
        sim.records = StepRecords.from_arrays(records)
        sim.finished = bool(attrs["finished"])

    sim = Simulation(params, engine=str(attrs["engine"]),
                     check=bool(attrs["check"]) if check is None else check, _restore=restore)
    for name, state in observers:
        sim.attach(_rebuild_observer(name, state)).load_state_dict(state)
    return sim
