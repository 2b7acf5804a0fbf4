"""The viewer in a notebook: refused outside a kernel, and embedded for real from one.

The slow test starts a real Jupyter kernel, calls ``show`` in it as a notebook
cell would, puts the cell's output on a page served from 127.0.0.1, and
drives that page in headless Chromium: BokehJS loads the session from the
server inside the kernel, the bed is drawn, the slider moves the run.
"""

import functools
import http.server
import sys
import threading
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser  # noqa: E402  (tests/viewer/browser.py)
from tetrisdrag import Params, Simulation  # noqa: E402
from tetrisdrag.replay import Run  # noqa: E402
from tetrisdrag.viewer import show  # noqa: E402
from tetrisdrag.viewer.notebook import NotebookError, as_run  # noqa: E402

PARAMS = Params(W=64, H0=40, D=4, seed=3)


def test_show_outside_a_kernel_is_refused():
    with pytest.raises(NotebookError, match="tetrisdrag view"):
        show(PARAMS)


def test_a_bad_colour_mode_is_refused_before_anything_runs():
    with pytest.raises(ValueError, match="mode"):
        show(PARAMS, mode="rainbow")


def test_as_run_takes_params_a_simulation_and_a_replay():
    run = as_run(PARAMS, every=5)
    assert isinstance(run, Run) and run.label == "W=64 H0=40 D=4 seed=3"
    assert as_run(run) is run
    sim = Simulation(PARAMS)
    records = sim.run()
    again = as_run(sim)
    assert list(again.replay.records["F"]) == list(records.F)
    assert as_run(run.replay).replay is run.replay
    with pytest.raises(TypeError, match="Params"):
        as_run("run.nc")


def _cell_outputs(kc, code, timeout=300):
    """Execute ``code`` in the kernel; its display outputs' data and any error."""
    msg_id = kc.execute(code)
    outputs, error = [], None
    while True:
        msg = kc.get_iopub_msg(timeout=timeout)
        if msg["parent_header"].get("msg_id") != msg_id:
            continue
        kind = msg["msg_type"]
        if kind in ("display_data", "execute_result"):
            outputs.append(msg["content"]["data"])
        elif kind == "error":
            error = f"{msg['content']['ename']}: {msg['content']['evalue']}"
        elif kind == "status" and msg["content"]["execution_state"] == "idle":
            return outputs, error


@pytest.fixture
def kernel():
    manager = pytest.importorskip("jupyter_client.manager")
    pytest.importorskip("ipykernel")
    km = manager.KernelManager(kernel_name="python3")
    km.start_kernel(extra_arguments=["--HistoryManager.enabled=False"])
    kc = km.client()
    kc.start_channels()
    try:
        kc.wait_for_ready(timeout=120)
        yield kc
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


@pytest.fixture
def page_server(tmp_path):
    """A static server of ``tmp_path`` on 127.0.0.1: the notebook page's origin."""
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(tmp_path))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield tmp_path, f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


@pytest.mark.slow
def test_show_embeds_the_live_viewer_from_the_kernel(kernel, page_server):
    root, origin = page_server
    code = ("from tetrisdrag import Params\nfrom tetrisdrag.viewer import show\n"
            f"run = show(Params(W=64, H0=40, D=4, seed=3), notebook_url={origin!r})\n"
            "print(run.replay.n_steps)")
    outputs, error = _cell_outputs(kernel, code)
    assert error is None, error
    cell = next(o["text/html"] for o in outputs if "autoload.js" in o.get("text/html", ""))
    viewer = cell.split('xhr.open(\'GET\', "')[1].split("/autoload.js")[0]
    assert viewer.startswith("http://127.0.0.1:")
    bokehjs = "".join(f'<script src="{viewer}/static/js/{name}.min.js"></script>'
                      for name in ("bokeh", "bokeh-widgets", "bokeh-tables"))
    icon = '<link rel="icon" href="data:,">'  # no favicon request to fail
    (root / "cell.html").write_text(f"<!doctype html><html><head>{icon}{bokehjs}</head>"
                                    f"<body>{cell}</body></html>")
    driver = browser.make_driver()
    try:
        browser.open_page(driver, f"{origin}/cell.html")
        browser.wait_for_step(driver, 0)
        frame = browser.bed_pixels(driver)[0]
        assert (frame.sum(axis=2) == 0).sum() > 0, "the object's black cells are drawn"
        browser.move_slider(driver, 3)
        browser.wait_for_step(driver, 3)
        assert browser.console_errors(driver) == []
    finally:
        driver.quit()
