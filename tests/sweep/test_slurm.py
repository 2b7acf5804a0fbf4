"""Sweeps on a real one-node SLURM: a sharded job array, scancel and resubmission,
and dask-jobqueue's SLURMCluster (the recipes of docs/guide/cluster.md)."""

import re
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from conftest import assert_same_sweep, one_process_sweep

from tetrisdrag.sweep import Shard, Sweep, read_sweep_config

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("machine")]

DOCS = Path(__file__).resolve().parents[2] / "docs" / "guide"
JOB_SCRIPT = DOCS / "sweep-array.sbatch"


def write_config(tmp_path, seeds, name="out"):
    config = tmp_path / "sweep.toml"
    config.write_text(f'[sweep]\nW = 32\nH0 = 20\nD = [2, 3]\nseeds = "{seeds}"\n'
                      f'output = "{tmp_path / name}"\n')
    return config


@pytest.fixture(scope="module")
def env(slurm, tmp_path_factory):
    """The jobs' environment: this Python's tetrisdrag on PATH (sbatch exports it), and a
    numba cache compiled once before submitting, as the guide says."""
    cache = tmp_path_factory.mktemp("numba-cache")
    env = {**slurm.env, "NUMBA_CACHE_DIR": str(cache),
           "PATH": f"{Path(sys.executable).parent}:{slurm.env['PATH']}"}
    subprocess.run(["tetrisdrag", "trace", "--W", "32", "--H0", "20", "--D", "2",
                    "--steps", "1"], env=env, check=True, capture_output=True)
    return env


def sbatch(env, cwd, *args) -> str:
    out = subprocess.run(["sbatch", "--parsable", *args, str(JOB_SCRIPT)], cwd=cwd, env=env,
                         capture_output=True, text=True, check=True)
    return out.stdout.strip().split(";")[0]


def wait_for_job(env, job, timeout=600):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        out = subprocess.run(["squeue", "-h", "-j", job], env=env, capture_output=True,
                             text=True)
        if out.returncode == 0 and not out.stdout.strip():
            return
        time.sleep(0.5)
    raise AssertionError(f"job {job} still in the queue after {timeout} s")


def test_the_guide_shows_the_job_script_the_tests_submit():
    guide = (DOCS / "cluster.md").read_text()
    assert JOB_SCRIPT.read_text().strip() in guide


def test_job_array_fills_one_directory_like_one_process(env, tmp_path):
    config = write_config(tmp_path, "0:12")
    reference = one_process_sweep(config, tmp_path / "reference")
    job = sbatch(env, tmp_path, "--wait")
    for task in range(4):
        log = (tmp_path / f"slurm-{job}_{task}.out").read_text()
        assert f"6/6 runs of shard {task}/4" in log, log
    assert_same_sweep(tmp_path / "out", reference)


def test_scancel_mid_run_then_resubmit_completes_the_sweep(env, tmp_path):
    config = write_config(tmp_path, "0:80")
    sweep = Sweep.from_config(read_sweep_config(config))
    shard1 = [sweep.specs()[i][1] for i in Shard(1, 4).runs(len(sweep.specs()))]
    job = sbatch(env, tmp_path)
    t0 = time.monotonic()
    while sum(p.exists() for p in shard1) < 3:
        assert time.monotonic() - t0 < 300, "shard 1 wrote no results file"
        time.sleep(0.02)
    subprocess.run(["scancel", f"{job}_1"], env=env, check=True)
    wait_for_job(env, job)
    done = sum(p.exists() for p in shard1)
    assert 3 <= done < len(shard1), "shard 1 was not cancelled mid-run"
    log = (tmp_path / f"slurm-{job}_1.out").read_text()
    assert re.search(r"tetrisdrag sweep: interrupted: \d+ runs finished", log), log
    index = pd.read_csv(tmp_path / "out" / "index.csv")
    assert (index.status != "done").sum() == len(shard1) - done
    again = sbatch(env, tmp_path, "--wait")
    assert "(0 run now)" in (tmp_path / f"slurm-{again}_0.out").read_text()
    assert f"({len(shard1) - done} run now)" in (tmp_path / f"slurm-{again}_1.out").read_text()
    assert_same_sweep(tmp_path / "out", one_process_sweep(config, tmp_path / "reference"))


def test_dask_jobqueue_slurm_cluster_runs_a_sweep(env, tmp_path, monkeypatch):
    pytest.importorskip("dask_jobqueue")
    for key in ("SLURM_CONF", "PATH", "NUMBA_CACHE_DIR"):
        monkeypatch.setenv(key, env[key])
    config = write_config(tmp_path, "0:6")
    from dask.distributed import Client
    from dask_jobqueue import SLURMCluster
    # The guide's recipe.
    with SLURMCluster(cores=1, memory="1GB", walltime="00:10:00", interface="lo",
                      job_script_prologue=[f"export NUMBA_CACHE_DIR={env['NUMBA_CACHE_DIR']}"],
                      log_directory=str(tmp_path / "logs")) as cluster:
        cluster.scale(jobs=2)
        with Client(cluster) as client:
            client.wait_for_workers(2, timeout=300)
            result = Sweep.from_config(read_sweep_config(config)).run(client=client,
                                                                      progress=False)
        assert "#SBATCH" in cluster.job_script()
    assert result.ran == 12
    assert_same_sweep(tmp_path / "out", one_process_sweep(config, tmp_path / "reference"))
