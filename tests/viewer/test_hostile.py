"""The live server under hostile input: malformed and oversized websocket messages, and
16 headless Chromium sessions seeking at once, each page showing its own step."""

import asyncio
import json
import signal
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import browser as b  # noqa: E402  (tests/viewer/browser.py)
from support import start_view  # noqa: E402
from test_browser import check_canvas  # noqa: E402
from test_server import get  # noqa: E402

from tetrisdrag.viewer.server import MAX_MESSAGE_BYTES  # noqa: E402

pytestmark = pytest.mark.slow
SESSIONS = 16


@pytest.fixture(scope="module")
def served(run_files):
    """One server for every test here; its log is checked when they are over."""
    proc, url = start_view([str(run_files[0]), "--no-browser", "-q"])
    yield proc, url
    assert proc.poll() is None, "the server died"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    log = [line for line in err.splitlines() if line.strip()]
    # The server's log: one line when it stops, no error, no traceback.
    assert log == ["tetrisdrag view: stopped"], err


def header(msgtype, msgid="1"):
    return json.dumps({"msgid": msgid, "msgtype": msgtype})


HOSTILE = [
    ["not json at all"],
    [b"\x00\xff" * 100],
    [header("PATCH-DOC"), "{}", "{}"],                        # no document to patch
    [header("PULL-DOC-REQ"), "[1, 2", "{}"],                   # truncated JSON
    [header("NO-SUCH-TYPE"), "{}", "{}"],
    [json.dumps({"msgid": 1}), "{}", "{}"],                    # no msgtype
    [header("PATCH-DOC"), "{}", json.dumps({"events": [{"kind": "ModelChanged", "model": {
        "id": "nope"}, "attr": "value", "new": 1e308}]})],
    ["[" * 100000 + "]" * 100000],                            # nesting deep enough to hurt
    ["x" * (MAX_MESSAGE_BYTES + 1)],                          # over the limit
]


async def send_hostile(url, messages):
    from bokeh.util.token import generate_jwt_token, generate_session_id
    from tornado.websocket import websocket_connect
    token = generate_jwt_token(generate_session_id())
    ws = await websocket_connect(url.replace("http", "ws") + "ws", subprotocols=["bokeh", token],
                                 max_message_size=1 << 26)
    try:
        await asyncio.wait_for(ws.read_message(), 30)  # the server's ACK
        for message in messages:
            await ws.write_message(message, binary=isinstance(message, bytes))
        # A server that ignores the message keeps the connection open: 5 s tells.
        return await asyncio.wait_for(_drain(ws), 5)
    finally:
        ws.close()


async def _drain(ws):
    """Read until the server closes the connection (or stops answering)."""
    while True:
        reply = await ws.read_message()
        if reply is None:
            return ws.close_code


@pytest.mark.parametrize("messages", HOSTILE, ids=range(len(HOSTILE)))
def test_malformed_or_oversized_websocket_messages(served, messages, driver, replay):
    _, url = served
    from tornado.websocket import WebSocketClosedError
    try:
        asyncio.run(send_hostile(url, messages))
    except WebSocketClosedError:
        pass  # the server closed the connection mid-message: what it does over the limit
    except (asyncio.TimeoutError, OSError):
        pass  # the server kept the connection open, ignoring the message; also fine
    assert get(url, "/")[0] == 200
    b.open_page(driver, url)
    b.move_slider(driver, 3)
    b.wait_for_step(driver, 3)
    check_canvas(driver, replay, 3)


@pytest.mark.xdist_group("machine")
def test_sixteen_browsers_seeking_at_once(served, replay):
    _, url = served
    drivers = []
    with ThreadPoolExecutor(SESSIONS) as pool:
        try:
            # Started and opened one by one: chromedrivers started at once can race for
            # one free port, and 16 page loads at once can time out.
            for _ in range(SESSIONS):
                drivers.append(b.make_driver())
                b.open_page(drivers[-1], url)
            barrier, replaying = threading.Barrier(SESSIONS), threading.Lock()

            def seek(i):
                d, k = drivers[i], 1 + i % 12
                barrier.wait(timeout=120)
                b.move_slider(d, k)
                b.wait_for_step(d, k)
                with replaying:  # the replay is one simulation, stepped to k: one at a time
                    check_canvas(d, replay, k)
                return b.console_errors(d)

            assert list(pool.map(seek, range(SESSIONS))) == [[]] * SESSIONS
        finally:
            list(pool.map(lambda d: d.quit(), drivers))
