"""Sweeps through a live Dask scheduler and two workers, each its own process on 127.0.0.1:
results identical to the local pool's, a worker killed mid-sweep, the scheduler killed."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from conftest import assert_same_sweep, one_process_sweep
from live import LiveCluster

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("machine")]
pytest.importorskip("dask.distributed")

CONFIG = '[sweep]\nW = 32\nH0 = 20\nD = [2, 3]\nseeds = "{seeds}"\n'


@pytest.fixture
def live():
    cluster = LiveCluster()
    yield cluster
    cluster.close()


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("reference")
    config = d / "sweep.toml"
    config.write_text(CONFIG.format(seeds="0:40"))
    return config, one_process_sweep(config, d / "out")


def sweep(config, out, address):
    return subprocess.Popen(
        [Path(sys.executable).parent / "tetrisdrag", "sweep", "--config", config, "-o", out,
         "--scheduler", address, "-q"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True)


def wait_for_files(out: Path, n: int, timeout=120.0):
    t0 = time.monotonic()
    while len(list(out.glob("W*.nc"))) < n:
        assert time.monotonic() - t0 < timeout, f"fewer than {n} results files in {out}"
        time.sleep(0.01)


def test_live_scheduler_sweep_is_the_local_pools(live, reference, tmp_path):
    config, ref = reference
    p = sweep(config, tmp_path / "out", live.address)
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    assert err.strip() == f"80/80 runs in {tmp_path / 'out'} (80 run now); index: " \
                          f"{tmp_path / 'out' / 'index.csv'}"
    assert_same_sweep(tmp_path / "out", ref)


def test_a_worker_killed_mid_sweep_loses_nothing(live, reference, tmp_path):
    config, ref = reference
    p = sweep(config, tmp_path / "out", live.address)
    wait_for_files(tmp_path / "out", 5)
    live.workers[0].send_signal(signal.SIGKILL)
    out, err = p.communicate(timeout=600)
    assert live.workers[0].wait() == -signal.SIGKILL
    assert p.returncode == 0, err
    assert len(err.strip().splitlines()) == 1, err
    assert_same_sweep(tmp_path / "out", ref)
    index = pd.read_csv(tmp_path / "out" / "index.csv")
    assert index.file.is_unique and len(index) == 80


def test_scheduler_killed_one_clear_error_then_resume(live, reference, tmp_path):
    config, ref = reference
    out_dir = tmp_path / "out"
    p = sweep(config, out_dir, live.address)
    wait_for_files(out_dir, 5)
    live.scheduler.send_signal(signal.SIGKILL)
    out, err = p.communicate(timeout=300)
    assert p.returncode == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "lost the cluster" in lines[0] and "--resume" in lines[0], err
    done = len(list(out_dir.glob("W*.nc")))
    assert 5 <= done < 80, "the scheduler was not killed mid-sweep"
    index = pd.read_csv(out_dir / "index.csv")
    assert (index.status == "done").sum() <= done
    again = LiveCluster()
    try:
        p = subprocess.run([Path(sys.executable).parent / "tetrisdrag", "sweep", "-o", out_dir,
                            "--resume", "--scheduler", again.address, "-q"],
                           capture_output=True, text=True, timeout=600)
    finally:
        again.close()
    assert p.returncode == 0, p.stderr
    assert_same_sweep(out_dir, ref)
