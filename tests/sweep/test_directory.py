"""A sweep's directory under damage: corrupt, truncated, empty or foreign results files,
old files without a checksum, damaged checkpoints, writes that fail midway."""

import errno
import os
import shutil
import subprocess
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import pytest
from conftest import assert_same_sweep

from tetrisdrag import cli, io
from tetrisdrag.analysis.selection import load_results
from tetrisdrag.model import Params
from tetrisdrag.simulation import Simulation
from tetrisdrag.sweep import Sweep, load_sweep

BASE, GRID, SEEDS = {"W": 32, "H0": 20}, {"D": [2, 3]}, "0:4"


def run_sweep(out, **kw):
    with ThreadPoolExecutor(2) as ex:
        return Sweep(BASE, GRID, SEEDS, out, **kw).run(executor=ex, progress=False)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference") / "out"
    run_sweep(out)
    return out


def damage(out, names):
    """Four kinds of bad file, under the names of four runs."""
    data = (out / names[0]).read_bytes()
    (out / names[0]).write_bytes(data[: len(data) // 2])                  # truncated
    (out / names[1]).write_bytes(b"")                                     # zero-length
    foreign = Sweep({"W": 32, "H0": 20, "max_sweeps": 2}, {"D": [2]}, "0", out / "foreign")
    run_sweep_on(foreign)
    shutil.copy(next((out / "foreign").glob("W*.nc")), out / names[2])    # another sweep's
    shutil.rmtree(out / "foreign")
    with h5py.File(out / names[3], "r+") as f:                            # one value edited
        f["F"][2] += 1


def run_sweep_on(sweep):
    with ThreadPoolExecutor(1) as ex:
        sweep.run(executor=ex, progress=False)


def test_resume_moves_bad_files_aside_and_reruns_them(reference, tmp_path, capsys):
    out = tmp_path / "out"
    shutil.copytree(reference, out)
    names = sorted(p.name for p in out.glob("W*.nc"))[:4]
    damage(out, names)
    rc = cli.main(["sweep", "-o", str(out), "--resume", "-q", "--workers", "1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 0, err
    warned = [line for line in err if "warning" in line]
    assert len(warned) == 4 and all(n in w for n, w in zip(names, warned)), err
    assert "cannot be read" in warned[0] and "cannot be read" in warned[1]
    assert "its attributes say" in warned[2] and "data_sha256" in warned[3]
    assert sorted(p.name for p in out.glob("*.rejected")) == [n + ".rejected" for n in names]
    for path in out.glob("*.rejected"):
        path.unlink()
    assert_same_sweep(out, reference)


def test_analysis_skips_a_damaged_file_with_a_named_warning(reference, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(reference, out)
    names = sorted(p.name for p in out.glob("W*.nc"))
    damage(out, names[:4])
    with pytest.warns(UserWarning) as caught:
        runs = load_sweep(out)
    assert len(runs) == len(names) - 4
    assert [n for n in names[:4] if any(n in str(w.message) for w in caught)] == names[:4]
    with pytest.warns(UserWarning, match=names[3]):
        assert len(load_results(out)) == len(names) - 4


def test_a_file_without_checksum_is_an_older_format_accepted_quietly(reference, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(reference, out)
    for path in out.glob("W*.nc"):
        with h5py.File(path, "r+") as f:
            del f.attrs[io.CHECKSUM_ATTR]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Sweep(BASE, GRID, SEEDS, out).pending() == []
        assert len(load_sweep(out)) == 8


@pytest.fixture
def checkpoint(tmp_path, capsys):
    path = tmp_path / "c.h5"
    assert cli.main(["run", "--W", "32", "--H0", "20", "--D", "2", "--checkpoint", str(path),
                     "--checkpoint-at", "2", "-o", str(tmp_path / "r.nc"), "--no-png", "-q"]) == 0
    capsys.readouterr()
    return path


@pytest.mark.parametrize("how", ["truncated", "dataset", "attribute"])
def test_a_damaged_checkpoint_is_one_clear_error(checkpoint, tmp_path, capsys, how):
    if how == "truncated":
        checkpoint.write_bytes(checkpoint.read_bytes()[:4096])
    else:
        with h5py.File(checkpoint, "r+") as f:
            if how == "dataset":
                f["x"][0] += 1
            else:
                f.attrs["yc"] = int(f.attrs["yc"]) - 1
    rc = cli.main(["run", "--resume", str(checkpoint), "-o", str(tmp_path / "again.nc"),
                   "--no-png", "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and str(checkpoint) in err[0], err
    assert not (tmp_path / "again.nc").exists()


@pytest.fixture(scope="module")
def sim():
    s = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
    s.run()
    return s


def test_a_write_failing_midway_leaves_no_file(sim, tmp_path, monkeypatch):
    def half_then_full(self, data):
        with open(self, "wb") as f:
            f.write(bytes(data)[: len(data) // 2])
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    monkeypatch.setattr(Path, "write_bytes", half_then_full)
    with pytest.raises(OSError, match="No space left"):
        io.write_results(tmp_path / "run.nc", sim, wall_time_s=0.1)
    assert os.listdir(tmp_path) == []


def test_the_directory_is_fsynced_after_the_rename(sim, tmp_path, monkeypatch):
    calls = []
    real_replace, real_fsync = os.replace, os.fsync
    monkeypatch.setattr(os, "replace", lambda a, b: (calls.append(("replace", b)),
                                                     real_replace(a, b))[1])
    monkeypatch.setattr(os, "fsync", lambda fd: (calls.append(("fsync", os.readlink(
        f"/proc/self/fd/{fd}"))), real_fsync(fd))[1])
    path = io.write_results(tmp_path / "run.nc", sim, wall_time_s=0.1)
    assert calls[-2:] == [("replace", path), ("fsync", str(tmp_path))]


@pytest.fixture
def small_disk(tmp_path):
    """A 1 MiB tmpfs, mounted for the test (needs root, as in CI)."""
    mount = tmp_path / "disk"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)],
                      capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    yield mount
    subprocess.run(["umount", str(mount)], check=True)


def test_a_full_disk_leaves_no_partial_file(tmp_path, small_disk, capsys):
    filler = small_disk / "filler"
    with open(filler, "wb") as f:
        f.write(b"\0" * (1024 * 1024 - 8192))  # nearly full
    out = small_disk / "run.nc"
    rc = cli.main(["run", "--W", "64", "--H0", "40", "--D", "4", "--snapshot-every", "1",
                   "-o", str(out), "--no-png", "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "No space left" in err[0], err
    assert sorted(os.listdir(small_disk)) == ["filler"]
