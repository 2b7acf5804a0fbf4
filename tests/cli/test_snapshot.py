"""``tetrisdrag snapshot``."""


def test_snapshot_command(tmp_path, cli, small):
    png = tmp_path / "s.png"
    rc, out, err = cli("snapshot", *small, "--at-step", "4", "-o", str(png))
    assert rc == 0, err
    assert png.stat().st_size > 10_000 and "after step 4" in out
    rc, _, err = cli("snapshot", *small, "-o", str(tmp_path / "s.jpg"))
    assert rc == 2 and ".png or .pdf" in err
