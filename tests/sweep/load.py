"""Load held: one sweep of many tiny runs through the local pool, a live Dask scheduler
with two workers, and a 4-task SLURM job array; runs per second, and nothing lost.

``python tests/sweep/load.py N DIR`` measures it with N runs (docs/guide/cluster.md
has what it printed); :mod:`test_load` runs a small version in CI.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))
import slurm as harness  # noqa: E402
from live import LiveCluster  # noqa: E402

BIN = Path(sys.executable).parent
JOB_SCRIPT = Path(__file__).resolve().parents[2] / "docs" / "guide" / "sweep-array.sbatch"


def config(root: Path, n: int, name: str) -> Path:
    """A sweep of ``n`` tiny runs (W 32, H0 20, D 2, 3 steps) into ``root/name``."""
    path = root / f"{name}.toml"
    path.write_text(f'[sweep]\nW = 32\nH0 = 20\nD = 2\nsteps = 3\nseeds = "0:{n}"\n'
                    f'output = "{root / name}"\n')
    return path


def check(out: Path, n: int):
    """Every run there once, done, and its file present; no temporaries left."""
    index = pd.read_csv(out / "index.csv")
    files = sorted(p.name for p in out.glob("W*.nc"))
    assert len(index) == n and index.file.is_unique, "runs missing or counted twice"
    assert (index.status == "done").all(), index.status.value_counts().to_dict()
    assert sorted(index.file) == files, "the index and the files disagree"
    assert not list(out.glob(".*.tmp-*")), "temporaries left"


def timed(argv, env=None) -> float:
    t0 = time.monotonic()
    subprocess.run(argv, check=True, env=env, capture_output=True)
    return time.monotonic() - t0


def local_pool(root, n):
    cfg = config(root, n, "local")
    return timed([BIN / "tetrisdrag", "sweep", "--config", cfg, "--workers", "2", "-q"])


def scheduler(root, n):
    cfg, cluster = config(root, n, "scheduler"), LiveCluster(2)
    try:
        return timed([BIN / "tetrisdrag", "sweep", "--config", cfg, "--scheduler",
                      cluster.address, "-q"])
    finally:
        cluster.close()


def job_array(root, n, slurm):
    cfg = config(root, n, "array")
    (root / "sweep.toml").write_text(cfg.read_text())
    env = {**os.environ, "SLURM_CONF": str(slurm.conf), "PATH": f"{BIN}:{os.environ['PATH']}"}
    return timed(["sbatch", "--wait", "--chdir", str(root), str(JOB_SCRIPT)], env=env)


def measure(root: Path, n: int, slurm) -> dict:
    """Seconds and runs per second of each way, after checking that nothing was lost."""
    out = {}
    for name, way in (("local", local_pool), ("scheduler", scheduler),
                      ("array", lambda r, k: job_array(r, k, slurm))):
        seconds = way(root, n)
        check(root / name, n)
        out[name] = {"seconds": round(seconds, 1), "runs_per_s": round(n / seconds, 2)}
    return out


def main(n: int, root: Path):
    root.mkdir(parents=True, exist_ok=True)
    slurm = harness.LocalSlurm(root / "slurm").start()
    try:
        # One compilation for every process (the job script's NUMBA_CACHE_DIR).
        os.environ.setdefault("NUMBA_CACHE_DIR", str(root / "numba-cache"))
        subprocess.run([BIN / "tetrisdrag", "trace", "--W", "32", "--H0", "20", "--D", "2",
                        "--steps", "1"], check=True, capture_output=True)
        print(json.dumps({"runs": n, **measure(root, n, slurm)}))
    finally:
        slurm.stop()


if __name__ == "__main__":
    main(int(sys.argv[1]), Path(sys.argv[2]).resolve())
