"""Snapshot pictures: files, colours, crops, the periodic unwrap, big beds."""

import dataclasses
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from tetrisdrag.model import Params  # noqa: E402
from tetrisdrag.plot import COLORS, RASTER_THRESHOLD, draw_bed, save_snapshot  # noqa: E402
from tetrisdrag.simulation import Simulation, State  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import naive  # noqa: E402  (tests/naive.py)


@pytest.fixture(scope="module")
def state():
    """A real bed after two steps: it has lifted, moved and plain dimers, and voids."""
    sim = Simulation(Params(W=64, H0=40, D=4, seed=1), engine="reference")
    sim.settle()
    sim.step()
    sim.step()
    return sim.state


def shifted(state, dx):
    """The same bed translated by ``dx`` columns (periodically)."""
    return dataclasses.replace(state, x=((state.x + dx) % state.W).astype(np.int32),
                               xc=(state.xc + dx) % state.W)


def packed_state(W, H, D, xc, yc, last_cluster=(), last_moved=()):
    """A valid fake bed: right-leaning dimers on every other row, the object cut out."""
    y, x = np.mgrid[0:H - 1:2, 0:W:2]
    x, y = x.ravel().astype(np.int32), y.ravel().astype(np.int32)

    def in_object(x, y):
        return np.abs((x - xc + W // 2) % W - W // 2) + np.abs(y - yc) <= D

    keep = ~(in_object(x, y) | in_object((x + 1) % W, y + 1))
    x, y = x[keep], y[keep]
    return State(x, y, np.ones_like(x), xc, yc, D, W, H, np.asarray(last_cluster, dtype=np.int64),
                 np.asarray(last_moved, dtype=np.int64))


def new_ax(dpi=120):
    fig = Figure(figsize=(9, 7), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig.add_subplot()


def rendered(ax):
    """The figure's pixels as an (h, w, 3) float array in [0, 1]."""
    ax.figure.canvas.draw()
    return np.asarray(ax.figure.canvas.buffer_rgba())[..., :3] / 255.0


def pixel(img, ax, x, y):
    px, py = ax.transData.transform((x, y))
    return img[img.shape[0] - 1 - int(round(py)), int(round(px))]


def bar_segments(ax):
    (bars,) = [c for c in ax.collections if isinstance(c, LineCollection)]
    return np.array(bars.get_segments())


def ids(state):
    """Dimer ids of each colour class in the fixture state."""
    cluster, moved = set(state.last_cluster.tolist()), set(state.last_moved.tolist())
    plain = [d for d in range(state.n_dimers) if d not in cluster and d not in moved]
    return {
        "lifted": sorted(cluster)[0],
        "moved": sorted(moved - cluster)[0],
        "left": next(d for d in plain if state.s[d] == -1),
        "right": next(d for d in plain if state.s[d] == +1),
    }


# -- files ---------------------------------------------------------------------------

@pytest.mark.parametrize("mode", ["vector", "raster", "auto"])
def test_each_mode_writes_a_png(state, tmp_path, mode):
    path = tmp_path / f"bed_{mode}.png"
    save_snapshot(state, path, mode=mode, title=mode)
    data = path.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 5000
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temp file left


def test_pdf_by_suffix_and_replaces_existing(state, tmp_path):
    path = tmp_path / "bed.pdf"
    path.write_bytes(b"old")
    save_snapshot(state, path, mode="vector")
    assert path.read_bytes().startswith(b"%PDF")
    assert [p.name for p in tmp_path.iterdir()] == ["bed.pdf"]


def test_draw_bed_without_ax_makes_a_pyplot_figure(state):
    import matplotlib.pyplot as plt
    ax = draw_bed(state)
    try:
        assert ax.get_xlabel() == "x (column)" and ax.get_ylabel() == "y (row)"
        assert ax.get_aspect() == 1.0
    finally:
        plt.close(ax.figure)


def test_bad_arguments_raise(state):
    with pytest.raises(ValueError):
        draw_bed(state, new_ax(), mode="svg")
    with pytest.raises(ValueError):
        draw_bed(state, new_ax(), crop="centre")
    with pytest.raises(ValueError):
        draw_bed(state, new_ax(), crop=(0, state.W + 2, 0, 10))


# -- colours -------------------------------------------------------------------------

def _site_of(state, d):
    return float(state.x[d]), float(state.y[d])


def _bar_middle(state, d):
    return state.x[d] + state.s[d] / 2, state.y[d] + 0.5


def test_palette_follows_the_paper():
    r, g, b = to_rgb(COLORS["lifted"])
    assert g > r and g > b
    r, g, b = to_rgb(COLORS["left"])
    assert r > g and r > b
    r, g, b = to_rgb(COLORS["right"])
    assert b > r and b > g
    assert to_rgb(COLORS["object"]) == (0, 0, 0) and to_rgb(COLORS["free"]) == (1, 1, 1)


@pytest.mark.parametrize("mode", ["raster", "vector"])
def test_colours(state, mode):
    ax = draw_bed(state, new_ax(), crop=None, mode=mode)
    assert bool(ax.images) == (mode == "raster")
    img = rendered(ax)
    where = _site_of if mode == "raster" else _bar_middle
    for name, d in ids(state).items():
        assert pixel(img, ax, *where(state, d)) == pytest.approx(to_rgb(COLORS[name]), abs=0.02), \
            name
    assert pixel(img, ax, state.xc, state.yc) == pytest.approx((0, 0, 0), abs=0.02)
    # A site well above the bed is free; free is white in both modes.
    free = (state.xc, state.H - 3) if (state.xc + state.H) % 2 else (state.xc + 1, state.H - 3)
    assert pixel(img, ax, *free) == pytest.approx((1, 1, 1), abs=0.02)


def test_a_void_below_the_surface_is_visible(state):
    grid = state.occupancy()
    free_y, free_x = np.nonzero(grid == -1)
    below = [(x, y) for x, y in zip(free_x, free_y) if (grid[y + 1:, x] >= 0).any()]
    x, y = below[0]
    ax = draw_bed(state, new_ax(), crop=None, mode="raster")
    assert pixel(rendered(ax), ax, x, y) == pytest.approx((1, 1, 1), abs=0.02)
    ax = draw_bed(state, new_ax(), crop=None, mode="vector")
    assert pixel(rendered(ax), ax, x, y) == pytest.approx(to_rgb(COLORS["void"]), abs=0.05)


def test_lifted_wins_over_moved_and_can_be_hidden(state):
    d = ids(state)["lifted"]
    both = dataclasses.replace(state, last_moved=np.union1d(state.last_moved, [d]))
    ax = draw_bed(both, new_ax(), crop=None, mode="raster")
    assert pixel(rendered(ax), ax, *_site_of(state, d)) == pytest.approx(
        to_rgb(COLORS["lifted"]), abs=0.02)
    ax = draw_bed(both, new_ax(), crop=None, mode="raster", show_lifted=False)
    assert pixel(rendered(ax), ax, *_site_of(state, d)) == pytest.approx(
        to_rgb(COLORS["moved"]), abs=0.02)


# -- crops and the periodic unwrap ---------------------------------------------------

@pytest.mark.parametrize("xc", [512, 2, 1020])
def test_auto_crop_centres_on_the_object(xc):
    st = packed_state(W=1024, H=100, D=4, xc=xc, yc=30)
    ax = draw_bed(st, new_ax(), mode="vector")
    x0, x1 = ax.get_xlim()
    assert (x0 + x1) / 2 == pytest.approx(xc - 0.5, abs=1)   # columns xc-60 .. xc+59
    assert x1 - x0 == 120
    y0, y1 = ax.get_ylim()
    assert y0 < 0 and st.y.max() + 1 < y1 < st.y.max() + 12
    segs = bar_segments(ax)
    assert segs[..., 0].min() >= x0 - 1 and segs[..., 0].max() <= x1 + 1


def test_auto_crop_holds_the_lifted_cluster():
    st = packed_state(W=1024, H=100, D=4, xc=512, yc=30)
    far = np.nonzero((st.x == 512 + 200) & (st.y == 40))[0]
    st = dataclasses.replace(st, last_cluster=far)
    x0, x1 = draw_bed(st, new_ax(), mode="vector").get_xlim()
    assert x0 < 312 and x1 > 712


def test_shifted_bed_draws_the_same_picture(state):
    moved = shifted(state, state.W // 2)   # the object at column 0: the seam runs through it
    a = draw_bed(state, new_ax(), mode="raster").images[0].get_array()
    b = draw_bed(moved, new_ax(), mode="raster").images[0].get_array()
    assert np.array_equal(a, b)
    dx = moved.xc - state.xc
    key = lambda s: sorted(map(tuple, np.round(s.reshape(len(s), 4), 6).tolist()))  # noqa: E731
    sa = bar_segments(draw_bed(state, new_ax(), mode="vector"))
    sb = bar_segments(draw_bed(moved, new_ax(), mode="vector"))
    assert key(sb) == key(sa + [dx, 0])


@pytest.mark.parametrize("crop", ["auto", None, (-20, 20, 0, 50), (40, 104, 0, 60)])
@pytest.mark.parametrize("dx", [0, 32, 61])
def test_no_bar_longer_than_a_link(state, crop, dx):
    st = shifted(state, dx)
    segs = bar_segments(draw_bed(st, new_ax(), mode="vector", crop=crop))
    length = np.hypot(*(segs[:, 1] - segs[:, 0]).T)
    assert length.max() <= math.sqrt(2) + 1e-9


def test_whole_lattice_draws_every_dimer_and_both_halves_at_the_seam(state):
    st = shifted(state, 5)
    segs = bar_segments(draw_bed(st, new_ax(), mode="vector", crop=None))
    drawn = {(int(x) % st.W, int(y), int(round(x2 - x))) for (x, y), (x2, _) in segs}
    assert drawn == set(zip(st.x.tolist(), st.y.tolist(), st.s.tolist()))
    edge = np.nonzero((st.x == st.W - 1) & (st.s == 1))[0][0]
    y = st.y[edge]
    starts = {(x, yy) for (x, yy), _ in segs.tolist()}
    assert {(st.W - 1, y), (-1, y)} <= starts


def test_legend_does_not_cover_the_object(state):
    ax = draw_bed(state, new_ax(), mode="vector")
    ax.figure.canvas.draw()
    box = ax.get_legend().get_window_extent()
    for x, y in state.object_sites():
        px, py = ax.transData.transform((x, y))
        assert not box.contains(px, py)


# -- big beds ------------------------------------------------------------------------

def test_big_bed_draws_as_raster():
    st = packed_state(W=4096, H=2100, D=64, xc=2048, yc=1000,
                      last_cluster=np.arange(10_000, 20_000), last_moved=np.arange(0, 5000))
    assert st.n_dimers > 2_000_000
    t = time.perf_counter()
    ax = draw_bed(st, new_ax(), crop=None)
    ax.figure.canvas.draw()
    assert time.perf_counter() - t < 30
    (image,) = ax.images
    assert image.get_array().shape == (st.H + 1, st.W, 3)
    assert not any(isinstance(c, LineCollection) for c in ax.collections)
    assert st.n_dimers > RASTER_THRESHOLD


def test_big_bed_snapshot(tmp_path):
    st = packed_state(W=4096, H=2100, D=64, xc=2048, yc=1000)
    t = time.perf_counter()
    save_snapshot(st, tmp_path / "big.png")
    assert time.perf_counter() - t < 30
    assert (tmp_path / "big.png").stat().st_size > 1000


# -- shapes and drives (protocol v2) ---------------------------------------------------

@pytest.mark.filterwarnings("ignore::tetrisdrag.model.WrapWarning")
@pytest.mark.parametrize("shape", ["diamond", "disk", "plate"])
def test_each_shape_is_drawn_where_it_is_across_the_seam(shape):
    """A slanted run's object, moved onto the periodic boundary: every one of its
    sites is black in both halves of the whole-lattice picture, and the sites just
    outside its shape are not."""
    sim = Simulation(Params(W=64, H0=40, D=6, seed=2, shape=shape, drive=(1, 2), steps=6))
    sim.run()
    st = shifted(sim.state, -sim.state.xc + 1)  # xc = 1: the object spans the seam
    ax = draw_bed(st, new_ax(dpi=200), crop=None, mode="vector")
    img = rendered(ax)
    sites = {tuple(v) for v in st.object_sites().tolist()}
    assert {x for x, _ in sites} >= {st.W - 1, 0, 1, 2}
    for x, y in sites:
        assert pixel(img, ax, x, y) == pytest.approx((0, 0, 0), abs=0.02), (x, y)
    # Sites two columns out, and clear of the shape grown by one (the drawing's
    # outline lies half a bar beyond the outermost sites).
    ring = {((x + dx) % st.W, y) for x, y in sites for dx in (2, -2)} - sites
    clear = [(x, y) for x, y in ring if not naive.SHAPES[shape](
        naive.periodic_distance(x, st.xc, st.W), y - st.yc, st.D + 1)]
    assert clear
    for x, y in clear:
        assert not np.allclose(pixel(img, ax, x, y), 0, atol=0.02), (x, y)
