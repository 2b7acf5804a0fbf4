"""Ensembles: ``tetrisdrag sweep`` and :mod:`tetrisdrag.sweep`."""

import os
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest

from tetrisdrag import cli
from tetrisdrag.io import read_results
from tetrisdrag.model import InvalidParameters, Params, WrapWarning
from tetrisdrag.sweep import (INDEX_COLUMNS, Sweep, SweepError, load_sweep, parse_seeds,
                              read_sweep_config, run_file_name)

BASE, GRID, SEEDS = {"W": 32, "H0": 20}, {"D": [2, 3]}, "0:12"
N_RUNS = 24
FIELDS = ("F", "z", "moves", "sweeps")


def cli_main(argv):
    """``tetrisdrag argv`` in-process (arguments as strings)."""
    return cli.main([str(a) for a in argv])


#: ``python -c CLI ARGS...`` is the tetrisdrag command.
CLI = (f"import sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); "
       f"from test_sweep import cli_main; sys.exit(cli_main(sys.argv[1:]))")


def results(out: Path) -> dict:
    """file -> (F, z, moves, sweeps, final_config_sha256) of every run of a finished sweep."""
    index = pd.read_csv(out / "index.csv")
    assert list(index.columns) == list(INDEX_COLUMNS)
    assert (index.status == "done").all() and index.error.isna().all()
    return {name: tuple(ds[v].values.tolist() for v in FIELDS) + (ds.attrs["final_config_sha256"],)
            for name, ds in zip(index.file, load_sweep(out))}


def session_processes(sid: int) -> list[int]:
    """Live (not zombie) processes of a session."""
    pids = []
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


def wait_for_files(out: Path, n: int, timeout=60.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if out.is_dir() and len(list(out.glob("W*.nc"))) >= n:
            return
        time.sleep(0.005)
    raise AssertionError(f"fewer than {n} results files in {out} after {timeout} s")


def wait_until_gone(sid: int, timeout=10.0):
    t0 = time.monotonic()
    while session_processes(sid) and time.monotonic() - t0 < timeout:
        time.sleep(0.05)
    assert session_processes(sid) == [], "the sweep's workers outlived it"


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The sweep, uninterrupted, on the local pool."""
    out = tmp_path_factory.mktemp("reference")
    Sweep(BASE, GRID, SEEDS, out).run(workers=2, progress=False)
    return out, results(out)


# -- definitions ---------------------------------------------------------------------

@pytest.mark.parametrize("text, seeds", [
    ("0:3", [0, 1, 2]), ("0 1 5", [0, 1, 5]), ("0:2 7 3:5", [0, 1, 7, 3, 4]),
    ("4,0:2,4", [4, 0, 1]), (7, [7]), (range(3), [0, 1, 2]), (["1:3", 9], [1, 2, 9])])
def test_parse_seeds(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("bad", ["", "3:1", "a:b", "-1", "1.5", "0:", [True]])
def test_parse_seeds_rejects(bad):
    with pytest.raises(SweepError):
        parse_seeds(bad)


def test_specs_names_and_order():
    sweep = Sweep({"W": 32, "D": 2}, {"H0": [20, 24], "max_sweeps": ["none", 2, None]}, "5 0",
                  "out")
    names = [path.name for _, path in sweep.specs()]
    assert len(names) == len(set(names)) == 8  # "none" and None are one value
    assert names[:3] == ["W32_H0-20_H49_D2_p0.5_ms-none_seed5.nc",
                         "W32_H0-20_H49_D2_p0.5_ms-none_seed0.nc",
                         "W32_H0-20_H49_D2_p0.5_ms-2_seed5.nc"]
    spec, path = sweep.specs()[-1]
    assert spec.params == Params(W=32, H0=24, D=2, max_sweeps=2, seed=0)
    assert path == Path("out") / run_file_name(spec.params) and "H54" in path.name


def test_invalid_combination_is_named_before_anything_runs(tmp_path):
    with pytest.raises(InvalidParameters, match=r"invalid combination W=32, H0=20, D=12: H0"):
        Sweep(BASE, {"D": [2, 12]}, "0:2", tmp_path / "out")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("argv, words", [
    (["--seeds", "0:x"], "bad seeds item '0:x'"),
    (["--seeds", "5:5"], "is empty"),
    (["--D", "2", "12"], "invalid combination W=32, H0=20, D=12"),
    (["--workers", "0"], "--workers must be >= 1"),
    (["--resume"], "sweep.toml does not exist"),
])
def test_user_errors_one_line_exit_2(tmp_path, capsys, argv, words):
    rc = cli_main(["sweep", "--W", 32, "--H0", 20, "-o", tmp_path / "out", *argv])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err, err
    assert not (tmp_path / "out").exists()


def test_config_errors_and_unwritable_output_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[sweep]\nD = [2, 3]\nseed = 3\n")
    rc = cli_main(["sweep", "--config", bad, "-o", tmp_path / "out"])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown key 'seed'" in err and "did you mean 'seeds'" in err
    bad.write_text("[sweep]\nD = [2, 'x']\n")
    assert cli_main(["sweep", "--config", bad, "-o", tmp_path / "out"]) == 2
    assert "'D' in [sweep] must be an integer or a non-empty list" in capsys.readouterr().err
    a_file = tmp_path / "file"
    a_file.write_text("")
    for out in (a_file, a_file / "sub"):
        rc = cli_main(["sweep", "--W", 32, "--H0", 20, "--D", 2, "-o", out, "-q"])
        err = capsys.readouterr().err
        assert rc == 2 and len(err.strip().splitlines()) == 1 and str(a_file) in err, err


def test_config_file_flags_override_and_resume(tmp_path, capsys):
    cfg = tmp_path / "sweep.toml"
    cfg.write_text('[sweep]\nW = 32\nH0 = 20\nD = [2, 3]\nseeds = "0:4"\nmax_sweeps = 2\n'
                   f'output = "{tmp_path / "out"}"\n')
    sweep = Sweep.from_config(read_sweep_config(cfg))
    assert len(sweep.specs()) == 8 and sweep.specs()[0][0].params.max_sweeps == 2
    rc = cli_main(["sweep", "--config", cfg, "--seeds", "0", "--workers", 1, "-q"])
    assert rc == 0, capsys.readouterr().err
    index = pd.read_csv(tmp_path / "out" / "index.csv")
    assert index.D.tolist() == [2, 3] and (index.seed == 0).all() and (index.max_sweeps == 2).all()
    capsys.readouterr()
    # --resume takes the recorded sweep (seeds 0 only); nothing is left to do
    assert cli_main(["sweep", "-o", tmp_path / "out", "--resume"]) == 0
    assert "2/2 runs in" in (text := capsys.readouterr().out) and "(0 run now)" in text
    # the directory's runs have no interface profile: asking for one is refused
    rc = cli_main(["sweep", "-o", tmp_path / "out", "--resume", "--interface"])
    assert rc == 2 and "interface=False, not True" in capsys.readouterr().err


# -- running -------------------------------------------------------------------------

def test_sweep_index_and_single_run_reproduce(reference, tmp_path, capsys):
    out, runs = reference
    index = pd.read_csv(out / "index.csv")
    assert len(index) == N_RUNS and index.finished.all() and (index.n_steps > 0).all()
    assert index.D.tolist() == [2] * 12 + [3] * 12 and index.seed.tolist() == list(range(12)) * 2
    assert (out / "sweep.toml").is_file()
    row = index.iloc[17]
    one = tmp_path / "one.nc"
    rc = cli_main(["run", "--W", row.W, "--H0", row.H0, "--D", row.D, "--seed", row.seed,
                   "-o", one, "--no-png", "-q"])
    assert rc == 0, capsys.readouterr().err
    ds = read_results(one)
    assert runs[row.file] == tuple(ds[v].values.tolist() for v in FIELDS) + (
        ds.attrs["final_config_sha256"],)


def test_rerun_skips_finished_and_redoes_bad_files(reference, tmp_path):
    ref, runs = reference
    out = tmp_path / "out"
    shutil.copytree(ref, out)
    names = sorted(runs)
    (out / names[0]).write_bytes(b"not HDF5")                        # damaged
    shutil.copy(out / names[2], out / names[1])                      # another run's file
    leftover = out / f".{names[3]}.tmp-99999-abcdef12.nc"            # from a killed run
    leftover.write_bytes(b"partial")
    sweep = Sweep(BASE, GRID, SEEDS, out)
    with pytest.warns(UserWarning) as caught:
        assert sorted(path.name for _, path in sweep.pending()) == names[:2]
    assert "cannot be read" in str(caught[0].message) and "seed=" in str(caught[1].message)
    with pytest.warns(UserWarning), ThreadPoolExecutor(1) as executor:
        result = sweep.run(executor=executor, progress=False)
    assert result.ran == 2 and not leftover.exists()
    assert results(out) == runs
    assert Sweep(BASE, GRID, SEEDS, out).run(progress=False).ran == 0


def test_kill_9_then_resume_gives_the_uninterrupted_results(reference, tmp_path):
    _, runs = reference
    out = tmp_path / "out"
    code = (f"from tetrisdrag.sweep import Sweep; "
            f"Sweep({BASE!r}, {GRID!r}, {SEEDS!r}, {str(out)!r}).run(workers=1, progress=False)")
    p = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.DEVNULL,
                         start_new_session=True)
    wait_for_files(out, 3)
    p.kill()
    p.wait()
    finished = list(out.glob("W*.nc"))
    assert 3 <= len(finished) < N_RUNS, "the sweep was not killed mid-way"
    wait_until_gone(p.pid)  # the orphaned worker notices and exits
    for path in finished:   # an existing results file is a complete one
        read_results(path)
    Sweep(BASE, GRID, SEEDS, out).run(workers=2, progress=False)
    assert not list(out.glob(".*.tmp-*"))
    assert results(out) == runs


def test_ctrl_c_cancels_cleanly(tmp_path):
    out, total = tmp_path / "out", 500
    # A test run started in the background (``cmd &`` in a script) ignores SIGINT, and
    # Python keeps it ignored: give the sweep the default disposition, as a terminal would.
    p = subprocess.Popen([sys.executable, "-c", CLI, "sweep", "--W", "32", "--H0", "20",
                          "--D", "2", "--seeds", f"0:{total}", "-o", str(out), "--workers", "2"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    wait_for_files(out, 3)
    p.send_signal(signal.SIGINT)
    stdout, err = p.communicate(timeout=30)
    assert p.returncode == 130, (stdout, err)
    n = len(list(out.glob("W*.nc")))
    assert n < total
    assert err.strip().splitlines()[-1] == (
        f"tetrisdrag sweep: interrupted: {n} runs finished, {total - n} not started; "
        f"rerun the same command to resume")
    index = pd.read_csv(out / "index.csv")
    assert (index.status == "done").sum() == n and (index.status == "pending").sum() == total - n
    wait_until_gone(p.pid)


def test_dask_cluster_results_identical_to_local_pool(reference, tmp_path, capsys):
    distributed = pytest.importorskip("dask.distributed")
    _, runs = reference
    out = tmp_path / "out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        rc = cli_main(["sweep", "--W", 32, "--H0", 20, "--D", 2, 3, "--seeds", SEEDS, "-o", out,
                       "--scheduler", cluster.scheduler_address, "-q"])
    assert rc == 0, capsys.readouterr().err
    assert results(out) == runs


def test_sweep_over_shapes_and_drives(tmp_path):
    """Shapes and drives are axes: index.csv has them (the drive as "a:b"), files are
    named after them, and sweep.toml gives the same sweep back."""
    out = tmp_path / "v2"
    with pytest.warns(WrapWarning, match="drive 2:1"):  # once per combination
        sweep = Sweep({"W": 32, "H0": 20, "D": 2, "steps": 6},
                      {"shape": ["diamond", "plate"], "drive": ["0:1", "-1:2", (2, 1)]}, "0:2",
                      out)
    with ThreadPoolExecutor(2) as ex:
        res = sweep.run(executor=ex, progress=False)
    index = pd.read_csv(out / "index.csv")
    assert (index.status == "done").all() and len(index) == 12
    assert set(zip(index["shape"], index["drive"])) == {
        (s, d) for s in ("diamond", "plate") for d in ("0:1", "-1:2", "2:1")}
    names = set(index.file)
    assert "W32_H0-20_H49_D2_p0.5_ms-none_seed1.nc" in names  # v1 runs keep v1 names
    assert "W32_H0-20_H49_D2_p0.5_ms-none_plate_drivem1x2_seed0.nc" in names
    for path in res.paths:
        ds = read_results(path)
        row = index[index.file == path.name].iloc[0]
        assert (ds.attrs["shape"], ds.attrs["drive"]) == (row["shape"], row["drive"])
    with pytest.warns(WrapWarning):
        again = Sweep.from_config(read_sweep_config(out / "sweep.toml"), out)
    assert [p for _, p in again.specs()] == [p for _, p in sweep.specs()]
    assert again.pending() == []


def test_sweep_refuses_a_bad_drive(tmp_path):
    with pytest.raises(InvalidParameters, match="drive 1:0"):
        Sweep({"W": 32, "H0": 20, "D": 2}, {"drive": ["0:1", "1:0"]}, "0:2", tmp_path)
