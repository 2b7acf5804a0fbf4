"""The viewer as a person sees it: headless Chromium on the exported page and the live server."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser as b  # noqa: E402  (tests/viewer/browser.py)
from tetrisdrag.cli import main  # noqa: E402
from tetrisdrag.plot.frames import PALETTE  # noqa: E402
from tetrisdrag.plot.snapshot import _LIFTED  # noqa: E402

GREEN = PALETTE[_LIFTED]


def check_canvas(driver, replay, k):
    """The object black where the run has it after step k, and F green dimers."""
    frame, to_px, s = b.bed_pixels(driver)
    assert s == int(s) and s >= 1  # whole pixels per lattice unit: counts are exact
    st = replay.at(k + 1).state
    F = int(replay.records["F"][k])
    assert len(st.last_cluster) == F
    # A dimer covers 4 lattice cells of s x s pixels; a site 2.
    assert np.all(frame == GREEN, axis=-1).sum() == 4 * s * s * F
    inner = frame[1:-1, 1:-1]  # the frame's edge carries the axis lines
    sites = st.object_sites()
    assert np.all(inner == 0, axis=-1).sum() == 2 * s * s * len(sites)
    for x, y in sites:
        for dy in (-0.5, 0.5):  # a site's cell spans rows y - 1 .. y + 1
            px, py = to_px(x, y + dy)
            assert (frame[int(py), int(px)] == 0).all(), f"object site {(x, y)} not black"


def test_exported_page_shows_the_run(run_files, replay, driver, tmp_path):
    page = tmp_path / "view.html"
    assert main(["view", str(run_files[0]), "--export", str(page), "--stride", "2",
                 "--color", "lifted", "-q"]) == 0
    html = page.read_text()
    assert "cdn.bokeh.org" not in html and "<script src=" not in html  # self-contained
    b.open_page(driver, page.as_uri())
    b.wait_for_step(driver, 0)
    check_canvas(driver, replay, 0)
    b.move_slider(driver, 3)  # the page holds every 2nd step
    b.wait_for_step(driver, 6)
    check_canvas(driver, replay, 6)
    assert b.console_errors(driver) == []


def test_live_server_shows_the_run(server, replay, driver):
    _, url = server
    b.open_page(driver, url)
    b.move_slider(driver, 7)
    b.wait_for_step(driver, 7)
    check_canvas(driver, replay, 7)
    st = replay.at(8).state
    x, y = st.xc + 2 * st.D, st.yc  # beside the object, in the bed
    b.hover(driver, x, y + 0.5)
    grid = st.occupancy()
    owner = grid[y, x % st.W] if grid[y, x % st.W] >= 0 else grid[y + 1, (x + 1) % st.W]
    text = b.wait_for(driver, lambda d: "dimer" in b.model_text(d, "info") and
                      b.model_text(d, "info"), what="the hover text")
    assert f"dimer {owner}:" in text and f"({st.x[owner]}, {st.y[owner]})" in text
    b.choose(driver, "tracers")  # the file has tracks: black lines over pale dimers
    b.wait_for(driver, lambda d: not np.all(b.bed_pixels(d)[0] == GREEN, axis=-1).any(),
               what="the tracers mode")
    frame, _, s = b.bed_pixels(driver)
    assert np.all(frame[1:-1, 1:-1] == 0, axis=-1).sum() > 2 * s * s * len(st.object_sites())
    assert b.console_errors(driver) == []
