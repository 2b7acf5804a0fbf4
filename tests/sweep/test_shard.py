"""Shards: which runs each takes, their errors, and four of them filling one directory at
once as separate processes (no batch system needed)."""

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import assert_same_sweep, one_process_sweep

from tetrisdrag import cli
from tetrisdrag.sweep import Shard, SweepError


def test_shards_partition_the_runs():
    shards = [Shard(i, 4).runs(10) for i in range(4)]
    assert sorted(sum(shards, [])) == list(range(10))
    assert shards[1] == [1, 5, 9] and str(Shard(1, 4)) == "1/4"


@pytest.mark.parametrize("text, shard", [("0/1", (0, 1)), ("3/4", (3, 4)), (" 2 / 5 ", (2, 5))])
def test_parse(text, shard):
    assert Shard.parse(text) == Shard(*shard)


@pytest.mark.parametrize("text", ["4/4", "1/0", "-1/4", "a/b", "1", "1/2/3", "", "½/2"])
def test_parse_refuses(text):
    with pytest.raises(SweepError, match="shard"):
        Shard.parse(text)


def test_from_a_slurm_array():
    env = {"SLURM_ARRAY_TASK_ID": "7", "SLURM_ARRAY_TASK_MIN": "5",
           "SLURM_ARRAY_TASK_COUNT": "4"}
    assert Shard.parse("slurm", env) == Shard(2, 4)
    with pytest.raises(SweepError, match="SLURM_ARRAY_TASK_ID is not set"):
        Shard.parse("slurm", {})


def test_cli_errors_are_one_line(tmp_path, capsys, monkeypatch):
    for var in ("SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT"):
        monkeypatch.delenv(var, raising=False)
    for shard, words in (("5/4", "0 <= I < N"), ("slurm", "inside a job array")):
        rc = cli.main(["sweep", "--W", "32", "--H0", "20", "--D", "2", "-o",
                       str(tmp_path / "out"), "--shard", shard])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and words in err[0], err


def test_four_shards_at_once_equal_one_process(tmp_path):
    config = tmp_path / "sweep.toml"
    config.write_text(f'[sweep]\nW = 32\nH0 = 20\nD = [2, 3]\nseeds = "0:10"\n'
                      f'output = "{tmp_path / "out"}"\n')
    tetrisdrag = Path(sys.executable).parent / "tetrisdrag"
    shards = [subprocess.Popen([tetrisdrag, "sweep", "--config", config, "--shard", f"{i}/4",
                                "--workers", "1", "-q"], stderr=subprocess.PIPE, text=True)
              for i in range(4)]
    for i, p in enumerate(shards):
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0 and f"5/5 runs of shard {i}/4" in err, err
    assert_same_sweep(tmp_path / "out", one_process_sweep(config, tmp_path / "reference"))
