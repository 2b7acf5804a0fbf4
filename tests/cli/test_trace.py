"""``tetrisdrag trace`` and checkpoints on the command line."""

import h5py
import pytest


@pytest.mark.parametrize("engine", ["fast", "reference"])
@pytest.mark.parametrize("extra", [[], ["--max-sweeps", "1"], ["--shape", "plate", "--drive=-1:2"]])
def test_checkpoint_resume_trace_identical(tmp_path, cli, engine, extra, trace_lines):
    argv = ["trace", "--W", "32", "--H0", "20", "--D", "2", "--seed", "4", "--engine", engine,
            *extra]
    _, full, _ = cli(*argv)
    ckpt = tmp_path / "c.h5"
    rc, with_ckpt, _ = cli(*argv, "--checkpoint", str(ckpt), "--checkpoint-at", "3")
    assert rc == 0 and with_ckpt == full
    rc, resumed, _ = cli("trace", "--resume", str(ckpt))
    assert rc == 0
    full_lines = trace_lines(full)
    assert trace_lines(resumed) == full_lines[1 + 4:]  # steps k = 4.. and final
    # MODEL.md section 10: a v2 run's step lines carry xc, a v1 run's need not.
    assert all(("xc" in line) == ("--shape" in extra) for line in full_lines
               if line["kind"] == "step")
    with h5py.File(ckpt) as f:  # readable without tetrisdrag
        assert f.attrs["format"] == "tetrisdrag-checkpoint" and "x" in f


def test_resume_refuses_parameters(tmp_path, cli, small):
    ckpt = tmp_path / "c.h5"
    cli("trace", *small, "--checkpoint", str(ckpt), "--checkpoint-at", "0")
    rc, _, err = cli("trace", "--resume", str(ckpt), "--W", "64")
    assert rc == 2 and "--W" in err
