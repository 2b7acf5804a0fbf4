"""``tetrisdrag snapshot``."""


def test_snapshot_command(tmp_path, cli, small):
    png = tmp_path / "s.png"
    rc, out, err = cli("snapshot", *small, "--at-step", "4", "-o", str(png))
    assert rc == 0, err
    assert png.stat().st_size > 10_000 and "after step 4" in out
    rc, _, err = cli("snapshot", *small, "-o", str(tmp_path / "s.jpg"))
    assert rc == 2 and ".png or .pdf" in err


def test_snapshot_writes_the_checkpoint_asked_for(tmp_path, cli, small, trace_lines):
    ckpt = tmp_path / "c.h5"
    rc, _, err = cli("snapshot", *small, "--at-step", "4", "-o", str(tmp_path / "s.png"),
                     "--checkpoint", str(ckpt), "--checkpoint-at", "2")
    assert rc == 0, err
    _, full, _ = cli("trace", *small)
    rc, resumed, _ = cli("trace", "--resume", str(ckpt))
    assert rc == 0 and trace_lines(resumed) == trace_lines(full)[1 + 3:]
