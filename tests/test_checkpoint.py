"""Checkpoints: a run saved after step K and resumed is the uninterrupted run, bit for bit."""

from __future__ import annotations

import json
import warnings

import h5py
import numpy as np
import pytest

from tetrisdrag import observables
from tetrisdrag.checkpoint import CheckpointError, save_checkpoint
from tetrisdrag.model import Params, WrapWarning
from tetrisdrag.observables import (ColumnProfile, InterfaceProfile, Snapshots, SurfaceProfile,
                                   Tracers, WakeVoid)
from tetrisdrag.simulation import Simulation

ENGINES = ("fast", "reference")
P = Params(W=32, H0=20, D=2, seed=3, p_right=0.4)


@pytest.fixture(autouse=True)
def _quiet_wrap_warning():
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=WrapWarning)
        yield


def new_sim(engine, params=P, check=False):
    """A simulation with one observer of each kind attached before the first step."""
    sim = Simulation(params, engine=engine, check=check)
    sim.settle()
    sim.attach(InterfaceProfile(half_width=5))
    sim.attach(Tracers(Tracers.on_grid(sim, 4, 3)))
    sim.attach(Snapshots(3))
    sim.attach(SurfaceProfile())
    sim.attach(WakeVoid(depth=12))
    sim.attach(ColumnProfile())
    return sim


def test_new_sim_has_every_registered_observer():
    """So that the round trips below cover each observer a run can record."""
    kinds = {type(o) for o in new_sim("fast").observers}
    assert kinds == set(observables.registry().values())


def everything(sim) -> dict:
    """What must agree between a resumed and an uninterrupted run."""
    st = sim.state
    out = {"records": sim.records.as_arrays(), "x": st.x, "y": st.y, "s": st.s,
           "xc": st.xc, "yc": st.yc, "last_cluster": st.last_cluster,
           "last_moved": st.last_moved, "rng": sim.rng.bit_generator.state,
           "settled": sim.settled, "finished": sim.finished, "k": sim.k,
           "drive_progress": sim.drive_progress,
           "observers": [(type(o).__name__, o.state_dict()) for o in sim.observers]}
    return out


def assert_equal_trees(a, b, path="run"):
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{path}: keys differ"
        for k in a:
            assert_equal_trees(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), f"{path}: lengths differ"
        for i, (u, v) in enumerate(zip(a, b)):
            assert_equal_trees(u, v, f"{path}[{i}]")
    elif isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        assert a.shape == b.shape and np.array_equal(a, b), f"{path}: {a!r} != {b!r}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.fixture(scope="module", params=ENGINES)
def uninterrupted(request):
    sim = new_sim(request.param)
    sim.run()
    assert sim.k >= 8
    return request.param, everything(sim)


@pytest.mark.parametrize("K", [0, 1, 4, "last"])
def test_resume_continues_bit_for_bit(uninterrupted, K, tmp_path):
    engine, want = uninterrupted
    K = want["k"] if K == "last" else K
    sim = new_sim(engine)
    for _ in range(K):
        sim.step()
    path = save_checkpoint(sim, tmp_path / "run.ckpt.h5")
    before = everything(sim)
    del sim
    resumed = Simulation.from_checkpoint(path)
    assert resumed.engine_name == engine and resumed.params == P
    assert_equal_trees(everything(resumed), before, "right after loading")
    resumed.run()
    assert_equal_trees(everything(resumed), want, f"resumed after step {K}")


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("shape,drive,K", [("plate", (-3, 2), 5), ("disk", (5, 1), 7),
                                           ("diamond", (2, 3), 2), ("diamond", (0, 2), 3)])
def test_resume_v2_continues_bit_for_bit(engine, shape, drive, K, tmp_path):
    """Shapes and drives: the checkpoint holds the drive's progress (X, Y) and the
    object's column, so the resumed run takes the same pushes (5:1 wraps around W)."""
    params = P.replace(shape=shape, drive=drive, steps=24)
    want = Simulation(params, engine=engine)
    want.run()
    sim = Simulation(params, engine=engine)
    sim.settle()
    for _ in range(K):
        sim.step()
    resumed = Simulation.from_checkpoint(save_checkpoint(sim, tmp_path / "v2.h5"))
    assert resumed.params == params and resumed.drive_progress == sim.drive_progress
    assert_equal_trees(everything(resumed), everything(sim), "right after loading")
    resumed.run()
    assert_equal_trees(everything(resumed), everything(want), f"resumed after step {K}")
    assert len(set(want.records.xc.tolist())) > 1 or drive[0] == 0


def test_protocol_1_checkpoint_resumes(tmp_path):
    """A checkpoint written before protocol 2 (no xc, no drive progress, no xc
    records) resumes as the vertical run it was."""
    want = new_sim("fast")
    want.run()
    sim = new_sim("fast")
    for _ in range(3):
        sim.step()
    path = save_checkpoint(sim, tmp_path / "v1.h5")
    with h5py.File(path, "a") as f:
        for name in ("xc", "drive_X", "drive_Y"):
            del f.attrs[name]
        del f["records/xc"]
        f.attrs["protocol"] = 1
        params = json.loads(f.attrs["params"])
        del params["shape"], params["drive"]
        f.attrs["params"] = json.dumps(params)
    resumed = Simulation.from_checkpoint(path)
    resumed.run()
    assert_equal_trees(everything(resumed), everything(want))


def test_resume_twice_and_with_checks(tmp_path):
    """Save, load, step, save again, load: still the uninterrupted run; ``check`` kept."""
    want_sim = new_sim("fast", check=True)
    want_sim.run()
    sim = new_sim("fast", check=True)
    sim.step()
    sim = Simulation.from_checkpoint(save_checkpoint(sim, tmp_path / "a.h5"))
    assert sim.check is True
    for _ in range(3):
        sim.step()
    sim = Simulation.from_checkpoint(save_checkpoint(sim, tmp_path / "b.h5"))
    assert Simulation.from_checkpoint(tmp_path / "b.h5", check=False).check is False
    sim.run()
    assert_equal_trees(everything(sim), everything(want_sim))


def test_resume_switches_nothing_between_engines(tmp_path):
    """A checkpoint of one engine resumes with that engine; results equal the other's."""
    runs = {}
    for engine in ENGINES:
        sim = new_sim(engine)
        for _ in range(2):
            sim.step()
        sim = Simulation.from_checkpoint(save_checkpoint(sim, tmp_path / f"{engine}.h5"))
        assert sim.engine_name == engine
        sim.run()
        runs[engine] = everything(sim)
    assert_equal_trees(runs["fast"], runs["reference"])


def test_file_opens_with_plain_h5py(tmp_path):
    sim = new_sim("fast")
    for _ in range(3):
        sim.step()
    path = save_checkpoint(sim, tmp_path / "run.ckpt.h5")
    st = sim.state
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == "tetrisdrag-checkpoint"
        for name in ("x", "y", "s", "last_cluster", "last_moved"):
            assert np.array_equal(f[name][()], getattr(st, name)), name
        assert np.array_equal(f["records"]["F"][()], sim.records.F)
        assert json.loads(f.attrs["rng_state"]) == sim.rng.bit_generator.state
        assert Params(**json.loads(f.attrs["params"])) == P
        assert len(f["observers"]) == len(sim.observers)


def test_checkpoint_before_settling_is_refused(tmp_path):
    sim = Simulation(P)
    with pytest.raises(ValueError, match="settle"):
        save_checkpoint(sim, tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists()


# -- files that are not checkpoints ------------------------------------------------------

def test_missing_file(tmp_path):
    path = tmp_path / "nothing-here.h5"
    with pytest.raises(CheckpointError) as info:
        Simulation.from_checkpoint(path)
    assert str(path) in str(info.value)


def test_not_hdf5_at_all(tmp_path):
    path = tmp_path / "garbage.h5"
    path.write_bytes(b"this is not an HDF5 file\n" * 100)
    with pytest.raises(CheckpointError) as info:
        Simulation.from_checkpoint(path)
    assert str(path) in str(info.value) and "checkpoint" in str(info.value)


def test_truncated_checkpoint(tmp_path):
    sim = new_sim("fast")
    sim.step()
    good = save_checkpoint(sim, tmp_path / "good.h5").read_bytes()
    path = tmp_path / "truncated.h5"
    path.write_bytes(good[: len(good) // 2])
    with pytest.raises(CheckpointError) as info:
        Simulation.from_checkpoint(path)
    assert str(path) in str(info.value)


def test_hdf5_file_that_is_not_a_checkpoint(tmp_path):
    path = tmp_path / "other.h5"
    with h5py.File(path, "w") as f:
        f.create_dataset("x", data=np.arange(5))
        f.attrs["format"] = "something-else"
    with pytest.raises(CheckpointError) as info:
        Simulation.from_checkpoint(path)
    assert "not a tetrisdrag checkpoint" in str(info.value) and str(path) in str(info.value)


@pytest.mark.parametrize("damage", ["no_x_dataset", "no_records", "bad_rng_state",
                                    "bad_params"])
def test_damaged_checkpoint(tmp_path, damage):
    """A checkpoint with a part missing or unreadable: CheckpointError, not a KeyError."""
    sim = new_sim("fast")
    sim.step()
    path = save_checkpoint(sim, tmp_path / "damaged.h5")
    with h5py.File(path, "r+") as f:
        if damage == "no_x_dataset":
            del f["x"]
        elif damage == "no_records":
            del f["records"]
        elif damage == "bad_rng_state":
            f.attrs["rng_state"] = "{not json"
        else:
            f.attrs["params"] = json.dumps({"W": 7, "H0": 20, "D": 2})
    with pytest.raises(CheckpointError) as info:
        Simulation.from_checkpoint(path)
    assert str(path) in str(info.value)
