"""Headless Chromium driven by Selenium, and what a person sees on the viewer's canvas."""

from __future__ import annotations

import io
import shutil
import time

import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"

# The bed figure's view: where its canvas is on the page and how lattice
# coordinates map to its pixels, from BokehJS's own scales.
_GEOMETRY_JS = """
const doc = Bokeh.documents[0];
const bed = doc.get_model_by_name('bed');
let view = null;
const visit = (v) => {
    if (view) return;
    if (v.model === bed) { view = v; return; }
    for (const c of (v.child_views ?? [])) visit(c);
};
for (const r of Bokeh.index.roots) visit(r);
const rect = view.canvas_view.el.getBoundingClientRect();
const f = view.frame, b = f.bbox;
return {left: rect.left + window.scrollX, top: rect.top + window.scrollY,
        frame: [b.left, b.top, b.width, b.height],
        x0: f.x_scale.compute(0), x1: f.x_scale.compute(1),
        y0: f.y_scale.compute(0), y1: f.y_scale.compute(1)};
"""

# The first element matching a CSS selector, inside BokehJS's shadow roots.
_DEEP_FIND_JS = """
const find = (root) => {
    const h = root.querySelector(arguments[0]);
    if (h) return h;
    for (const el of root.querySelectorAll('*'))
        if (el.shadowRoot) { const r = find(el.shadowRoot); if (r) return r; }
    return null;
};
return find(document);
"""


def make_driver():
    """A headless Chromium at 1 device pixel per CSS pixel, keeping the console log."""
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service
    if not (shutil.which(CHROMIUM) and shutil.which(CHROMEDRIVER)):
        pytest.skip("needs the Debian packages chromium and chromium-driver (.ci/run installs them)")
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1600,1300",
                "--force-device-scale-factor=1", "--disable-dev-shm-usage",
                "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--no-first-run"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)


def wait_for(driver, predicate, timeout=60.0, what="the page"):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            value = predicate(driver)
        except Exception:  # the page is still loading: BokehJS or the model not there yet
            value = None
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def open_page(driver, url):
    driver.get(url)
    wait_for(driver, lambda d: d.execute_script(
        "return Bokeh.documents.length && Bokeh.documents[0].get_model_by_name('bed') "
        "&& Bokeh.index.roots.length > 0"), what="BokehJS to draw the page")


def title(driver) -> str:
    return driver.execute_script("return Bokeh.documents[0].get_model_by_name('title').text")


def move_slider(driver, presses: int):
    """Press the right arrow key on the slider's handle, as a person would."""
    from selenium.webdriver.common.keys import Keys
    handle = wait_for(driver, lambda d: d.execute_script(_DEEP_FIND_JS, ".noUi-handle"),
                      what="the slider")
    handle.click()
    for _ in range(presses):
        handle.send_keys(Keys.ARROW_RIGHT)


def wait_for_step(driver, k):
    wait_for(driver, lambda d: f"after step k = {k}:" in title(d), what=f"step {k} on the page")
    time.sleep(0.5)  # the canvas repaints on the next animation frame


def bed_pixels(driver):
    """The bed's frame as an RGB array, and lattice (x, y) -> (column, row) in it."""
    from PIL import Image
    g = driver.execute_script(_GEOMETRY_JS)
    shot = np.asarray(Image.open(io.BytesIO(driver.get_screenshot_as_png())).convert("RGB"))
    fl, ft, fw, fh = (int(round(v)) for v in g["frame"])
    left, top = int(round(g["left"])) + fl, int(round(g["top"])) + ft
    frame = shot[top:top + fh, left:left + fw]

    def to_px(x, y):
        return (g["x0"] + x * (g["x1"] - g["x0"]) - fl, g["y0"] + y * (g["y1"] - g["y0"]) - ft)

    return frame, to_px, g["x1"] - g["x0"]


def console_errors(driver):
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def hover(driver, x, y):
    """Move the mouse over lattice point ``(x, y)`` of the bed (from one pixel beside it)."""
    from selenium.webdriver.common.actions.action_builder import ActionBuilder
    g = driver.execute_script(_GEOMETRY_JS)
    px = int(g["left"] + g["x0"] + x * (g["x1"] - g["x0"]))
    py = int(g["top"] + g["y0"] + y * (g["y1"] - g["y0"]))
    builder = ActionBuilder(driver)
    builder.pointer_action.move_to_location(px - 1, py)
    builder.pointer_action.move_to_location(px, py)
    builder.perform()


def model_text(driver, name) -> str:
    return driver.execute_script(f"return Bokeh.documents[0].get_model_by_name('{name}').text")


def choose(driver, value):
    """Pick ``value`` in the page's drop-down menu, as a person would."""
    from selenium.webdriver.support.select import Select
    menu = wait_for(driver, lambda d: d.execute_script(_DEEP_FIND_JS, "select"), what="the menu")
    Select(menu).select_by_value(value)
