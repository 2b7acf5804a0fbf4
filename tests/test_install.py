"""Installs as users make them: from a clean clone, editable or not, and read-only.

A non-editable install's version names the commit it was built from; an
editable one's ``--version`` reads the checkout.  A read-only install (a
system or shared site-packages) runs ``tetrisdrag trace``: numba caches the
kernels in the user's cache directory, or in ``NUMBA_CACHE_DIR`` when set,
and where nothing is writable the run still succeeds after one warning.

Root writes through missing write bits; as root the read-only runs drop the
capabilities that allow it (``setpriv``), so the install really is read-only.
"""

import json
import os
import re
import shutil
import stat
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TRACE = ["trace", "--W", "32", "--H0", "12", "--D", "2", "--seed", "1"]
#: Capabilities that let root ignore permission bits.
NO_OVERRIDE = ["setpriv", "--bounding-set=-dac_override,-dac_read_search,-fowner"]

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not (REPO / ".git").exists() or shutil.which("git") is None,
                       reason="installs from a clone of a git checkout"),
]


def _git(repo, *args) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], capture_output=True, text=True,
                          check=True).stdout.strip()


def _pip(*args):
    # --ignore-installed: leave the running environment's own tetrisdrag installed.
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--ignore-installed",
                    "-q", *args],
                   check=True, capture_output=True, text=True)


def _set_writable(root: Path, writable: bool):
    for path in [root, *root.rglob("*")]:
        if path.is_symlink():
            continue
        mode = path.stat().st_mode
        path.chmod(mode | stat.S_IWUSR if writable else
                   mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A clean clone of this repository's HEAD (what is committed, nothing else)."""
    path = tmp_path_factory.mktemp("clone") / "tetrisdrag"
    subprocess.run(["git", "clone", "-q", str(REPO), str(path)], check=True)
    return path


@pytest.fixture(scope="module")
def read_only(clone, tmp_path_factory):
    """``pip install .`` of the clone into a prefix, then made read-only; yields its
    site-packages, its script and a read-only home."""
    root = tmp_path_factory.mktemp("ro")
    prefix, home = root / "prefix", root / "home"
    _pip("--prefix", str(prefix), str(clone))
    home.mkdir()
    rel = Path(sysconfig.get_path("purelib", vars={"base": "."})).relative_to(".")
    site = prefix / rel
    if os.geteuid() == 0 and shutil.which("setpriv") is None:
        pytest.skip("running as root without setpriv: cannot make the install read-only")
    _set_writable(prefix, False)
    _set_writable(home, False)
    yield site, prefix / "bin" / "tetrisdrag", home
    _set_writable(prefix, True)
    _set_writable(home, True)


def _run(script, site, home, argv, **env_extra):
    """``script argv`` unable to write but where ``env_extra`` says; ``(rc, out, err)``."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME", "PYTHONPATH")}
    env.update(HOME=str(home), PYTHONPATH=str(site), **env_extra)
    cmd = (NO_OVERRIDE if os.geteuid() == 0 else []) + [str(script), *argv]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
    return out.returncode, out.stdout, out.stderr


def _split(stdout):
    """The trace's JSON lines, and numba's ``[cache]`` debug lines."""
    lines = stdout.splitlines()
    return ([json.loads(s) for s in lines if s.startswith("{")],
            [s for s in lines if s.startswith("[cache]")])


def test_the_install_is_read_only(read_only):
    site, _, home = read_only
    probe = f"open({str(site / 'tetrisdrag' / 'probe')!r}, 'w')"
    cmd = (NO_OVERRIDE if os.geteuid() == 0 else []) + [sys.executable, "-c", probe]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode != 0 and "PermissionError" in out.stderr


def test_pip_install_names_the_clean_clone_s_commit(clone, read_only):
    site, script, home = read_only
    head = _git(clone, "rev-parse", "HEAD")
    rc, out, err = _run(script, site, home, ["--version"])
    assert rc == 0, err
    m = re.fullmatch(r"tetrisdrag (\S+) \(git commit ([0-9a-f]+)\)", out.strip())
    assert m, out
    version, commit = m.groups()
    assert head.startswith(commit) and len(commit) >= 7
    assert f"+g{commit}" in version and not re.search(r"\.d\d{8}", version)  # clean


def test_editable_install_names_the_checkout_s_commit(clone, tmp_path):
    _pip("--prefix", str(tmp_path / "prefix"), "-e", str(clone))
    head = _git(clone, "rev-parse", "HEAD")
    assert f"+g{head[:7]}" in (clone / "src" / "tetrisdrag" / "_version.py").read_text()
    env = {**os.environ, "PYTHONPATH": str(clone / "src")}
    out = subprocess.run([sys.executable, "-m", "tetrisdrag.cli", "--version"], env=env,
                         capture_output=True, text=True, check=True).stdout
    assert out.strip().endswith(f"(git commit {head})"), out


def _two_runs(read_only, **env):
    """Two traces with numba's cache debugging on: the second must load every kernel."""
    site, script, home = read_only
    runs = [_run(script, site, home, TRACE, NUMBA_DEBUG_CACHE="1", **env) for _ in range(2)]
    for rc, _, err in runs:
        assert rc == 0 and not err.strip(), err
    (first, _), (second, debug) = (_split(out) for _, out, _ in runs)
    assert first == second and first[-1]["kind"] == "final"
    assert any("data loaded from" in s for s in debug)
    assert not any("data saved to" in s for s in debug), debug
    return debug


def test_read_only_install_caches_in_the_user_cache_dir(read_only, tmp_path):
    debug = _two_runs(read_only, XDG_CACHE_HOME=str(tmp_path))
    assert all(str(tmp_path / "numba") in s for s in debug)
    assert list((tmp_path / "numba").rglob("*.nbi"))
    site = read_only[0]
    assert not list(site.rglob("*.nbi"))


def test_numba_cache_dir_is_honoured(read_only, tmp_path):
    cache, xdg = tmp_path / "cache", tmp_path / "xdg"
    debug = _two_runs(read_only, NUMBA_CACHE_DIR=str(cache), XDG_CACHE_HOME=str(xdg))
    assert all(str(cache) in s for s in debug)
    assert list(cache.rglob("*.nbi")) and not xdg.exists()


def test_nothing_writable_warns_once_and_still_runs(read_only):
    site, script, home = read_only
    rc, out, err = _run(script, site, home, TRACE)
    assert rc == 0, err
    assert _split(out)[0][-1]["kind"] == "final"
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tetrisdrag: warning: numba has no writable")
    assert "NUMBA_CACHE_DIR" in lines[0]
