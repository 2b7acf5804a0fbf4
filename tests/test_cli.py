"""The ``tetrisdrag`` command as a user meets it."""

import json
import subprocess
import sys

import h5py
import pytest
import xarray as xr

from tetrisdrag.cli import main

SMALL = ["--W", "64", "--H0", "40", "--D", "4", "--seed", "3"]


def run_cli(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def trace_lines(text):
    return [json.loads(line) for line in text.splitlines() if line.strip()]


def test_run_writes_results_and_picture(tmp_path, capsys):
    rc, out, err = run_cli(capsys, "run", *SMALL, "-o", str(tmp_path), "--interface",
                           "--tracers", "3x2", "--snapshot-every", "5")
    assert rc == 0, err
    nc = tmp_path / "run_W64_H0-40_D4_seed3.nc"
    assert nc.is_file() and nc.with_suffix(".png").stat().st_size > 10_000
    assert "packing fraction" in out and "log-log slope" in out
    ds = xr.open_dataset(nc)
    assert ds.attrs["W"] == 64 and ds.attrs["seed"] == 3 and ds.attrs["protocol"] == 1
    assert ds.sizes["step"] == ds.attrs["n_steps"] > 0
    assert {"interface_y", "tracer_x", "snapshot_x"} <= set(ds.data_vars)
    ds.close()
    with h5py.File(nc) as f:
        assert f["F"].shape == (int(f.attrs["n_steps"][0]),)


def test_run_results_equal_trace(tmp_path, capsys):
    rc, _, _ = run_cli(capsys, "run", *SMALL, "-o", str(tmp_path / "r.h5"), "--no-png", "-q")
    assert rc == 0
    rc, out, _ = run_cli(capsys, "trace", *SMALL)
    steps = [line for line in trace_lines(out) if line["kind"] == "step"]
    ds = xr.load_dataset(tmp_path / "r.h5")
    assert ds.F.values.tolist() == [s["F"] for s in steps]
    assert ds.z.values.tolist() == [s["z"] for s in steps]
    assert not (tmp_path / "r.png").exists()


def test_config_file_and_override(tmp_path, capsys):
    cfg = tmp_path / "run.toml"
    cfg.write_text("[run]\nW = 48\nH0 = 30\nD = 3\nseed = 2\nmax_sweeps = 2\n")
    rc, out, err = run_cli(capsys, "run", "--config", str(cfg), "--seed", "5", "-o",
                           str(tmp_path / "c.nc"), "--no-png")
    assert rc == 0, err
    ds = xr.load_dataset(tmp_path / "c.nc")
    assert (ds.attrs["W"], ds.attrs["seed"], ds.attrs["max_sweeps"]) == (48, 5, 2)


@pytest.mark.parametrize("argv, words", [
    (["run", "--W", "7"], "W must be an even integer"),
    (["run", "--W", "64", "--H0", "40", "--D", "4", "--H", "45"], "H must be >="),
    (["trace", "--W", "64"], "missing parameters"),
    (["run", "--p-right", "1.5"], "p_right"),
    (["run", "--config", "/nonexistent/run.toml"], "cannot read"),
    (["trace", "--resume", "/nonexistent.h5"], "checkpoint"),
    (["trace", *SMALL, "--checkpoint", "x.h5"], "--checkpoint-at"),
    (["run", "-o", "/nonexistent-dir/x.nc"], "does not exist"),
    (["trace", *SMALL, "--shape", "square"], "shape must be one of diamond, disk, plate"),
    (["trace", *SMALL, "--drive=1:0"], "drive 1:0 is not allowed"),
    (["trace", *SMALL, "--drive", "up"], "--drive=1:2"),
])
def test_user_errors_one_line_exit_2(argv, words, capsys):
    rc, out, err = run_cli(capsys, *argv)
    assert rc == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_unknown_config_key_suggests(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("W = 64\nH0 = 40\nD = 4\nsed = 3\n")
    rc, _, err = run_cli(capsys, "run", "--config", str(cfg))
    assert rc == 2 and "'sed'" in err and "seed" in err


def test_console_script_errors_have_no_traceback(tmp_path):
    bad = tmp_path / "corrupt.h5"
    bad.write_bytes(b"not an hdf5 file at all")
    for argv in (["trace", "--W", "7", "--H0", "8", "--D", "1"], ["trace", "--resume", str(bad)],
                 ["run", "--bogus"]):
        p = subprocess.run([sys.executable, "-m", "tetrisdrag.cli", *argv],
                           capture_output=True, text=True, cwd=tmp_path)
        assert p.returncode == 2, p.stderr
        assert "Traceback" not in p.stderr and p.stdout == ""
        assert len(p.stderr.strip().splitlines()) == 1


OVERFLOWS = ["--W", "64", "--H0", "40", "--D", "4", "--seed", "0", "--H", "50"]
#: The shared vector W32_H26_H0-20_D2_seed1_p0.5_drive1x1_minH: one row a step.
OVERFLOWS_V2 = ["--W", "32", "--H0", "20", "--D", "2", "--seed", "1", "--drive=1:1",
                "--H", "26"]


@pytest.mark.parametrize("OVERFLOWS", [OVERFLOWS, OVERFLOWS_V2])
def test_overflow_exit_3_says_how_tall(tmp_path, capsys, OVERFLOWS):
    rc, out, err = run_cli(capsys, "trace", *OVERFLOWS)
    assert rc == 3
    last = trace_lines(out)[-1]
    assert last["kind"] == "error" and last["error"] == "LatticeOverflow"
    needed = int(last["message"].split("--H ")[1].split()[0])
    rc, out, _ = run_cli(capsys, "trace", *OVERFLOWS[:-1], str(needed))
    assert rc == 0 and trace_lines(out)[-1]["kind"] == "final"
    # the run keeps what it did: the steps before the overflow are in the file
    rc, _, err = run_cli(capsys, "run", *OVERFLOWS, "-o", str(tmp_path / "o.nc"),
                         "--no-png", "-q")
    assert rc == 3 and "--H" in err
    ds = xr.load_dataset(tmp_path / "o.nc")
    assert ds.attrs["finished"] == 0 and "LatticeOverflow" in ds.attrs["error"]
    assert ds.sizes["step"] == last["k"]


@pytest.mark.parametrize("engine", ["fast", "reference"])
@pytest.mark.parametrize("extra", [[], ["--max-sweeps", "1"], ["--shape", "plate", "--drive=-1:2"]])
def test_checkpoint_resume_trace_identical(tmp_path, capsys, engine, extra):
    argv = ["trace", "--W", "32", "--H0", "20", "--D", "2", "--seed", "4", "--engine", engine,
            *extra]
    _, full, _ = run_cli(capsys, *argv)
    ckpt = tmp_path / "c.h5"
    rc, with_ckpt, _ = run_cli(capsys, *argv, "--checkpoint", str(ckpt), "--checkpoint-at", "3")
    assert rc == 0 and with_ckpt == full
    rc, resumed, _ = run_cli(capsys, "trace", "--resume", str(ckpt))
    assert rc == 0
    full_lines = trace_lines(full)
    assert trace_lines(resumed) == full_lines[1 + 4:]  # steps k = 4.. and final
    with h5py.File(ckpt) as f:  # readable without tetrisdrag
        assert f.attrs["format"] == "tetrisdrag-checkpoint" and "x" in f


def test_resume_refuses_parameters(tmp_path, capsys):
    ckpt = tmp_path / "c.h5"
    run_cli(capsys, "trace", *SMALL, "--checkpoint", str(ckpt), "--checkpoint-at", "0")
    rc, _, err = run_cli(capsys, "trace", "--resume", str(ckpt), "--W", "64")
    assert rc == 2 and "--W" in err


def test_snapshot_command(tmp_path, capsys):
    png = tmp_path / "s.png"
    rc, out, err = run_cli(capsys, "snapshot", *SMALL, "--at-step", "4", "-o", str(png))
    assert rc == 0, err
    assert png.stat().st_size > 10_000 and "after step 4" in out
    rc, _, err = run_cli(capsys, "snapshot", *SMALL, "-o", str(tmp_path / "s.jpg"))
    assert rc == 2 and ".png or .pdf" in err
