"""A small version of the load test (tests/sweep/load.py): 200 tiny runs through the local
pool, a live scheduler and a 4-task job array, none lost, none counted twice."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import load  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("machine")]


def test_two_hundred_runs_three_ways_nothing_lost(slurm, tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba-cache"))
    subprocess.run([load.BIN / "tetrisdrag", "trace", "--W", "32", "--H0", "20", "--D", "2",
                    "--steps", "1"], check=True, capture_output=True, env=os.environ)
    rates = load.measure(tmp_path, 200, slurm)
    assert set(rates) == {"local", "scheduler", "array"}
    assert all(r["runs_per_s"] > 0 for r in rates.values())
