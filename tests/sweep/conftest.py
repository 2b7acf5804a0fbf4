"""Fixtures of the cluster tests: a one-node SLURM, a sweep's files compared run by run."""

import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm as harness  # noqa: E402  (tests/sweep/slurm.py)

from tetrisdrag.sweep import Sweep  # noqa: E402

#: Attributes that differ between two runs of the same parameters and seed.
WHEN = ("wall_time_s", "cpu_time_s", "created_utc", "history")


@pytest.fixture(scope="session")
def slurm(tmp_path_factory):
    """A running one-node SLURM: the one ``SLURM_CONF`` names (CI starts it), else one
    started here for the session."""
    if not harness.available():
        pytest.skip("slurm-wlm and munge are not installed (.ci/run installs them)")
    conf = os.environ.get("SLURM_CONF")
    if conf and subprocess.run(["sinfo", "-h"], capture_output=True).returncode == 0:
        cluster = harness.LocalSlurm(Path(conf).parent)
        yield cluster
        return
    cluster = harness.LocalSlurm(tmp_path_factory.mktemp("slurm")).start()
    yield cluster
    cluster.stop()


def run_files(out: Path) -> dict:
    """file -> (every dataset's values, the attributes but wall time and date) of a sweep."""
    found = {}
    for path in sorted(out.glob("W*.nc")):
        with h5py.File(path, "r") as f:
            data = {name: f[name][()].tolist() for name in f if isinstance(f[name], h5py.Dataset)}
            attrs = {k: np.asarray(v).tolist() for k, v in f.attrs.items() if k not in WHEN}
        found[path.name] = (data, attrs)
    return found


def index_text(out: Path) -> pd.DataFrame:
    """``index.csv`` as written, but for the wall times."""
    return pd.read_csv(out / "index.csv", dtype=str, keep_default_na=False).drop(
        columns=["wall_time_s", "cpu_time_s"])


def assert_same_sweep(out: Path, reference: Path):
    """``out`` holds the runs of ``reference``, bit for bit, and the same index."""
    ours, theirs = run_files(out), run_files(reference)
    assert sorted(ours) == sorted(theirs)
    for name in theirs:
        assert ours[name] == theirs[name], name
    pd.testing.assert_frame_equal(index_text(out), index_text(reference))
    assert (pd.read_csv(out / "index.csv").status == "done").all()
    assert not list(out.glob(".*.tmp-*")) and not list(out.glob("*.rejected*"))


def one_process_sweep(config: Path, out: Path) -> Path:
    """The sweep of ``config`` run by one process (the local pool) into ``out``."""
    from tetrisdrag.sweep import read_sweep_config
    Sweep.from_config(read_sweep_config(config), out).run(workers=2, progress=False)
    return out
