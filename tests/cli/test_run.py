"""``tetrisdrag run`` as a user meets it."""

import h5py
import numpy as np
import pytest
import xarray as xr


def test_run_writes_results_and_picture(tmp_path, cli, small):
    rc, out, err = cli("run", *small, "-o", str(tmp_path), "--interface",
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


def test_run_results_equal_trace(tmp_path, cli, small, trace_lines):
    rc, _, _ = cli("run", *small, "-o", str(tmp_path / "r.h5"), "--no-png", "-q")
    assert rc == 0
    rc, out, _ = cli("trace", *small)
    steps = [line for line in trace_lines(out) if line["kind"] == "step"]
    ds = xr.load_dataset(tmp_path / "r.h5")
    assert ds.F.values.tolist() == [s["F"] for s in steps]
    assert ds.z.values.tolist() == [s["z"] for s in steps]
    assert not (tmp_path / "r.png").exists()


def test_config_file_and_override(tmp_path, cli):
    cfg = tmp_path / "run.toml"
    cfg.write_text("[run]\nW = 48\nH0 = 30\nD = 3\nseed = 2\nmax_sweeps = 2\n")
    rc, out, err = cli("run", "--config", str(cfg), "--seed", "5", "-o",
                           str(tmp_path / "c.nc"), "--no-png")
    assert rc == 0, err
    ds = xr.load_dataset(tmp_path / "c.nc")
    assert (ds.attrs["W"], ds.attrs["seed"], ds.attrs["max_sweeps"]) == (48, 5, 2)


def test_unknown_config_key_suggests(tmp_path, cli):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("W = 64\nH0 = 40\nD = 4\nsed = 3\n")
    rc, _, err = cli("run", "--config", str(cfg))
    assert rc == 2 and "'sed'" in err and "seed" in err


OVERFLOWS = ["--W", "64", "--H0", "40", "--D", "4", "--seed", "0", "--H", "50"]
#: The shared vector W32_H26_H0-20_D2_seed1_p0.5_drive1x1_minH: one row a step.
OVERFLOWS_V2 = ["--W", "32", "--H0", "20", "--D", "2", "--seed", "1", "--drive=1:1",
                "--H", "26"]


@pytest.mark.parametrize("OVERFLOWS", [OVERFLOWS, OVERFLOWS_V2])
def test_overflow_exit_3_says_how_tall(tmp_path, cli, trace_lines, OVERFLOWS):
    rc, out, err = cli("trace", *OVERFLOWS)
    assert rc == 3
    last = trace_lines(out)[-1]
    assert last["kind"] == "error" and last["error"] == "LatticeOverflow"
    needed = int(last["message"].split("--H ")[1].split()[0])
    rc, out, _ = cli("trace", *OVERFLOWS[:-1], str(needed))
    assert rc == 0 and trace_lines(out)[-1]["kind"] == "final"
    # the run keeps what it did: the steps before the overflow are in the file
    rc, _, err = cli("run", *OVERFLOWS, "-o", str(tmp_path / "o.nc"),
                         "--no-png", "-q")
    assert rc == 3 and "--H" in err
    ds = xr.load_dataset(tmp_path / "o.nc")
    assert ds.attrs["finished"] == 0 and "LatticeOverflow" in ds.attrs["error"]
    assert ds.sizes["step"] == last["k"]


def test_resume_continues_the_run_and_its_extras(tmp_path, cli, small):
    whole, part = tmp_path / "whole.nc", tmp_path / "part.nc"
    ckpt = tmp_path / "c.h5"
    rc, _, err = cli("run", *small, "--interface", "--wake", "-o", str(whole), "--no-png", "-q")
    assert rc == 0, err
    rc, _, err = cli("run", *small, "--interface", "--wake", "-o", str(tmp_path / "x.nc"),
                     "--no-png", "-q", "--checkpoint", str(ckpt), "--checkpoint-at", "5")
    assert rc == 0 and ckpt.is_file(), err
    rc, _, err = cli("run", "--resume", str(ckpt), "-o", str(part), "--no-png", "-q")
    assert rc == 0, err
    a, b = xr.load_dataset(whole), xr.load_dataset(part)
    for name in ("F", "z", "moves", "interface_y", "wake_void"):  # interface_y: NaN = missing
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    assert a.attrs["final_config_sha256"] == b.attrs["final_config_sha256"]


def test_resume_refuses_what_it_would_ignore(tmp_path, cli, small):
    ckpt = tmp_path / "c.h5"
    cli("run", *small, "-o", str(tmp_path), "--no-png", "-q", "--checkpoint", str(ckpt),
        "--checkpoint-at", "0")
    cfg = tmp_path / "run.toml"
    cfg.write_text("D = 4\nsurface = true\n")
    for extra, named in ((["--tracers", "3x2"], "--tracers"), (["--surface"], "--surface"),
                         (["--config", str(cfg)], f"D (in {cfg})")):
        rc, out, err = cli("run", "--resume", str(ckpt), *extra, "-o", str(tmp_path / "r.nc"))
        assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
        assert named in err and "checkpoint" in err
