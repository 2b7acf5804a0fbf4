"""A long run in a sweep is checkpointed and continued from its checkpoint, bit for bit."""

import warnings

import h5py
import numpy as np
import pytest

from tetrisdrag import sweep as sw
from tetrisdrag.checkpoint import checkpoint_attrs
from tetrisdrag.io import read_results
from tetrisdrag.model import Params
from tetrisdrag.runner import PeriodicCheckpoint, RunSpec, SaveCheckpoint, drive, prepare, \
    run_to_file

PARAMS = Params(W=64, H0=48, D=3, seed=5)
PER_STEP = ("k", "xc", "yc", "z", "F", "moves", "sweeps")


def _same_run(a, b):
    for name in PER_STEP:
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert a.attrs["final_config_sha256"] == b.attrs["final_config_sha256"]


@pytest.fixture
def uninterrupted(tmp_path):
    spec = RunSpec(PARAMS, column=True)
    path = tmp_path / "whole" / sw.run_file_name(PARAMS)
    path.parent.mkdir()
    run_to_file(spec, path)
    return spec, read_results(path)


def _checkpoint_at(spec, ckpt, k, attrs=None):
    sim = prepare(spec)
    drive(sim, [SaveCheckpoint(ckpt, k)], until=k)
    if attrs:
        with h5py.File(ckpt, "a") as f:
            f.attrs.update(attrs)


def test_a_run_continues_from_its_checkpoint_bit_for_bit(uninterrupted, tmp_path):
    spec, whole = uninterrupted
    path = tmp_path / "sweep" / sw.run_file_name(PARAMS)
    ckpt = sw.checkpoint_path(path)
    ckpt.parent.mkdir(parents=True)
    _checkpoint_at(spec, ckpt, 10, {"elapsed_s": 1000.0, "cpu_s": 900.0})
    row = sw._run_one(spec, str(path))
    resumed = read_results(path)
    _same_run(resumed, whole)
    np.testing.assert_array_equal(resumed.column_covered.values, whole.column_covered.values)
    assert not ckpt.exists()
    # The time before the checkpoint counts: the run did not start over.
    assert row["wall_time_s"] >= 1000.0 and row["cpu_time_s"] >= 900.0
    assert resumed.attrs["wall_time_s"] >= 1000.0 and resumed.attrs["cpu_time_s"] >= 900.0


@pytest.mark.parametrize("damage", ["truncated", "other_run"])
def test_a_bad_checkpoint_is_dropped_with_a_warning(uninterrupted, tmp_path, damage):
    spec, whole = uninterrupted
    path = tmp_path / "sweep" / sw.run_file_name(PARAMS)
    ckpt = sw.checkpoint_path(path)
    ckpt.parent.mkdir(parents=True)
    if damage == "truncated":
        _checkpoint_at(spec, ckpt, 10)
        ckpt.write_bytes(ckpt.read_bytes()[:2000])
    else:
        _checkpoint_at(RunSpec(PARAMS.replace(seed=6), column=True), ckpt, 10)
    with pytest.warns(UserWarning, match="starting the run afresh"):
        sw._run_one(spec, str(path))
    _same_run(read_results(path), whole)
    assert not ckpt.exists()


def test_a_checkpoint_without_the_runs_extras_is_another_run(uninterrupted, tmp_path):
    spec, whole = uninterrupted
    path = tmp_path / "sweep" / sw.run_file_name(PARAMS)
    ckpt = sw.checkpoint_path(path)
    ckpt.parent.mkdir(parents=True)
    _checkpoint_at(RunSpec(PARAMS), ckpt, 10)
    with pytest.warns(UserWarning, match="holds another run"):
        sw._run_one(spec, str(path))
    _same_run(read_results(path), whole)


@pytest.mark.parametrize("recording", [{}, {"column": True}])
def test_periodic_checkpoints_are_written_between_batches_and_continue(tmp_path, recording):
    """Without extras the steps go in compiled batches; the checkpoint is still consistent."""
    spec = RunSpec(PARAMS, **recording)
    ckpt = tmp_path / "run.ckpt.h5"
    sim = prepare(spec)
    hook = PeriodicCheckpoint(ckpt, 1e-9, before=(5.0, 4.0))
    assert not hook.reads_state
    drive(sim, [hook], until=20)
    attrs = checkpoint_attrs(ckpt)
    assert attrs["elapsed_s"] >= 5.0 and attrs["cpu_s"] >= 4.0
    from tetrisdrag.simulation import Simulation
    resumed = Simulation.from_checkpoint(ckpt)
    assert resumed.k == sim.k
    resumed.run()
    whole = prepare(spec)
    whole.run()
    np.testing.assert_array_equal(resumed.records.F, whole.records.F)
    assert resumed.config_sha256() == whole.config_sha256()


def test_periodic_checkpoint_refuses_a_bad_interval():
    with pytest.raises(ValueError, match="> 0 s"):
        PeriodicCheckpoint("x.h5", 0)


def test_a_sweep_killed_mid_run_resumes_from_the_checkpoint(tmp_path, monkeypatch):
    """The sweep passes its checkpoint interval to its workers and finds the checkpoint."""
    sweep = sw.Sweep({"W": 64, "H0": 48, "D": 3}, {}, "5:6", tmp_path / "s", column=True)
    (spec, path), = sweep.specs()
    ckpt = sw.checkpoint_path(path)
    ckpt.parent.mkdir(parents=True)
    _checkpoint_at(spec, ckpt, 12, {"elapsed_s": 50.0, "cpu_s": 40.0})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = sweep.run(workers=1, progress=False)
    assert result.ran == 1 and not ckpt.exists()
    assert result.index.wall_time_s.iloc[0] >= 50.0 and result.index.cpu_time_s.iloc[0] >= 40.0
