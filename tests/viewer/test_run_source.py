"""Runs from results files: re-made, checked against the file, with what it recorded."""

import h5py
from PIL import Image

from tetrisdrag.cli import main


def test_animate_from_a_file_with_tracks(run_files, replay, tmp_path):
    out = tmp_path / "tracks.gif"
    assert main(["animate", "--from", str(run_files[0]), "--color", "tracers", "--stride", "10",
                 "-o", str(out), "-q"]) == 0
    assert Image.open(out).n_frames == len(range(1, replay.n_steps + 1, 10)) + 1


def test_a_file_the_rerun_does_not_reproduce_is_refused(run_files, tmp_path, capsys):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(run_files[1].read_bytes())
    with h5py.File(bad, "r+") as f:
        f["F"][0] = f["F"][0] + 1
        # As a file of older code, without a checksum, which would refuse it first.
        del f.attrs["data_sha256"]
    assert main(["view", str(bad), "--export", str(tmp_path / "v.html")]) == 2
    err = capsys.readouterr().err.strip()
    assert "does not give its records" in err and "\n" not in err


def test_an_edited_file_is_refused_by_its_checksum(run_files, tmp_path, capsys):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(run_files[1].read_bytes())
    with h5py.File(bad, "r+") as f:
        f["F"][0] = f["F"][0] + 1
    assert main(["view", str(bad), "--export", str(tmp_path / "v.html")]) == 2
    err = capsys.readouterr().err.strip()
    assert "data_sha256" in err and "\n" not in err


def test_parameters_and_a_file_do_not_mix(run_files, capsys):
    assert main(["view", str(run_files[1]), "--W", "64", "--no-browser"]) == 2
    assert "drop --W" in capsys.readouterr().err
