"""The live server: what it serves, where it listens, how it starts, its user errors."""

import http.client
import os
import socket
import stat
import subprocess
import sys

import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from support import ARGS, start_view  # noqa: E402  (tests/viewer/support.py)
from tetrisdrag.cli import main  # noqa: E402


def get(url, path):
    host, port = url.split("//")[1].strip("/").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=10)
    conn.request("GET", path)  # sent as written: http.client does not normalise ".."
    resp = conn.getresponse()
    return resp.status, resp.read()


def test_serves_the_page_and_its_assets(server):
    _, url = server
    status, body = get(url, "/")
    assert status == 200 and b"bokeh" in body
    js = next(part.split('"')[0] for part in body.decode().split('src="')[1:]
              if part.startswith("http") or part.startswith("/static"))
    assert get(url, js[js.index("/static"):])[0] == 200


@pytest.mark.parametrize("path", [
    "/etc/passwd", "/../../../../etc/passwd", "/static/../../../../etc/passwd",
    "/static/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/static/..%2f..%2f..%2fetc%2fpasswd",
    "//etc/passwd", "/static//etc/passwd", "/RUN"])
def test_refuses_paths_outside_its_data(server, run_files, path):
    _, url = server
    path = path.replace("/RUN", str(run_files[0]))  # the results file itself, by its path
    status, body = get(url, path)
    assert status in (403, 404), (path, status)
    assert b"root:" not in body and b"HDF" not in body


def _listening_addresses(port):
    """Local addresses of the sockets listening on ``port`` (Linux /proc/net/tcp*)."""
    found = []
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(name):
            continue
        with open(name) as f:
            for line in f.readlines()[1:]:
                local, _, st = line.split()[1:4]
                addr, p = local.split(":")
                if int(p, 16) == port and st == "0A":  # 0A: LISTEN
                    found.append(addr)
    return found


def test_listens_on_loopback_only(server):
    _, url = server
    port = int(url.rstrip("/").rsplit(":", 1)[1])
    addrs = _listening_addresses(port)
    assert addrs == ["0100007F"]  # 127.0.0.1, nothing else
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.connect(("192.0.2.1", 9))  # no packet is sent: this only picks the outward address
        ip = s.getsockname()[0]
    if ip.startswith("127."):
        pytest.skip("this machine has no address but loopback")
    with pytest.raises(OSError):
        socket.create_connection((ip, port), timeout=2).close()


def test_opens_the_browser_unless_told_not_to(tmp_path, run_files):
    seen = tmp_path / "opened"
    fake = tmp_path / "fake-browser"
    fake.write_text(f"#!/bin/sh\necho \"$1\" > {seen}\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    env = dict(os.environ, BROWSER=str(fake))
    proc, url = start_view([str(run_files[1]), "-q"], env=env)
    try:
        for _ in range(200):
            if seen.exists() and seen.read_text().strip():
                break
            time.sleep(0.1)
        assert seen.read_text().strip() == url
    finally:
        proc.terminate()
        proc.wait(10)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "tetrisdrag.cli", *args], capture_output=True,
                          text=True, timeout=120)


def _one_line_error(r, *words):
    assert r.returncode == 2, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if "warning" not in ln]
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    for w in words:
        assert w in lines[0], lines[0]


def test_port_in_use_and_host_warning():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        r = _cli("view", *ARGS, "--port", str(port), "--no-browser")
        _one_line_error(r, f"127.0.0.1:{port}", "--port")
        # Another host warns first; the port is still taken on it (0.0.0.0 covers 127.0.0.1).
        r = _cli("view", *ARGS, "--host", "0.0.0.0", "--port", str(port), "--no-browser")
        assert "warning: --host 0.0.0.0" in r.stderr
        _one_line_error(r, "--port")


def test_mode_needs_its_data(run_files, capsys):
    assert main(["view", str(run_files[1]), "--color", "tracers", "--no-browser"]) == 2
    err = capsys.readouterr().err.strip()
    assert "no tracer tracks" in err and "--tracers" in err and "\n" not in err
    assert main(["animate", "--from", str(run_files[1]), "--color", "tracers",
                 "-o", "x.gif"]) == 2
    assert "no tracer tracks" in capsys.readouterr().err


@pytest.mark.parametrize("argv, words", [
    (["view", "--color", "rainbow", "--no-browser"], ["rainbow", "lifted"]),
    (["animate", "--color", "rainbow", "-o", "x.mp4"], ["rainbow", "lifted"]),
    (["animate", "-o", "x.avi"], [".mp4", ".gif"]),
    (["animate", "--crop", "1,2", "-o", "x.gif"], ["--crop", "x0,x1,y0,y1"]),
    (["view", "--export", "x.html", "--stride", "0"], ["--stride"]),
])
def test_bad_input_is_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and all(w in err for w in words), err
