"""Frames and animations: what the pictures show, pixel by pixel."""

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from tetrisdrag.cli import main
from tetrisdrag.model import Params
from tetrisdrag.plot import frames as fr
from tetrisdrag.plot.animate import PANEL_W, Painter, frame_steps, write_animation
from tetrisdrag.plot.snapshot import _LIFTED, _MOVED, _OBJECT
from tetrisdrag.replay import Replay


@pytest.fixture(scope="module")
def replay():
    return Replay(Params(W=64, H0=40, D=4, seed=2))


def test_frame_codes_show_the_step(replay):
    for n in (1, 5, replay.n_steps):
        f = replay.at(n)
        img = fr.frame_image(f, "lifted", replay, fr.window(replay, f.state, "full"))
        # Every site is a 1 x 2 cell: a dimer covers 4 pixels, the object 2 per site.
        assert (img == _LIFTED).sum() == 4 * replay.records["F"][n - 1]
        assert (img == _MOVED).sum() == 4 * len(np.setdiff1d(f.state.last_moved,
                                                              f.state.last_cluster))
        sites = f.state.object_sites()
        assert (img == _OBJECT).sum() == 2 * len(sites)
        x, y = sites.T
        assert (img[y, x] == _OBJECT).all() and (img[y + 1, x] == _OBJECT).all()


def test_colour_modes(replay):
    settled = replay.at(0)
    win = fr.window(replay, settled.state, "full")
    disp = fr.frame_image(settled, "displacement", replay, win)
    assert set(np.unique(disp)) <= {0, _OBJECT, fr.DISP0}  # nothing has moved yet
    later = replay.at(replay.n_steps)
    assert fr.frame_image(later, "displacement", replay, win).max() > fr.DISP0
    orient = fr.frame_image(later, "orientation", replay, win)
    assert _LIFTED not in orient and _MOVED not in orient
    with pytest.raises(ValueError, match="rainbow"):
        fr.check_mode("rainbow")


def test_auto_window_follows_the_object_and_holds_the_wedge(replay):
    f = replay.at(3)
    x0, x1, y0, y1 = fr.window(replay, f.state, "auto")
    assert x0 + (x1 - x0) // 2 == f.state.xc and (y0, y1) == (0, y1)
    assert x1 - x0 >= 2 * replay.reach and y1 >= replay.top


def test_painted_frame_has_the_object_where_the_run_has_it(replay):
    painter = Painter(replay, crop="full", scale=3)
    f = replay.at(4)
    pic = painter.paint(f)
    assert pic.shape == (painter.size[1], painter.size[0], 3)
    assert painter.size[0] >= 64 * 3 + PANEL_W
    bed = pic[pic.shape[0] - painter.bed_size[1]:, :painter.bed_size[0]]
    # Image row 0 is the top; lattice pixel row j (from y0 - 1 = -1) is bed row (rows - 1 - (j + 1)).
    rows = painter.bed_size[1] // 3
    for x, y in f.state.object_sites():
        for j in (y - 1, y):
            r = (rows - 1 - (j + 1)) * 3 + 1
            assert (bed[r, x * 3 + 1] == 0).all()
    lifted = np.all(bed == fr.PALETTE[_LIFTED], axis=-1).sum()
    assert lifted == 4 * 9 * replay.records["F"][3]


def test_gif_and_mp4(replay, tmp_path):
    steps = frame_steps(replay.n_steps, 3)
    assert steps[-1] == replay.n_steps and steps[0] == 1
    n = write_animation(replay, tmp_path / "a.gif", stride=3, scale=2)
    gif = Image.open(tmp_path / "a.gif")
    assert n == len(steps) == gif.n_frames
    n = write_animation(replay, tmp_path / "a.mp4", stride=3, scale=2)
    video = iio.imread(tmp_path / "a.mp4", plugin="FFMPEG", index=None)
    assert video.shape[0] == n and video.shape[2] % 2 == 0


def test_animate_command(tmp_path, capsys):
    out = tmp_path / "run.gif"
    assert main(["animate", "--W", "64", "--H0", "40", "--D", "4", "--stride", "4",
                 "-o", str(out), "-q"]) == 0
    assert Image.open(out).n_frames == len(frame_steps(Replay(
        Params(W=64, H0=40, D=4, seed=0), every=None).n_steps, 4))
    assert main(["animate", "--W", "64", "--H0", "40", "--D", "4", "-o",
                 str(tmp_path / "none" / "x.gif")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_the_commands_list_the_colour_modes():
    from tetrisdrag.cli.replayed import COLOR_MODES
    assert COLOR_MODES.split(", ") == list(fr.MODES)
