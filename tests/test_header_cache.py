"""The header cache: a kept header is the file's header, used only while the file is
unchanged; a cache that is damaged, unwritable or turned off costs only time."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from tetrisdrag import _header_cache, header
from tetrisdrag._header_cache import read_headers_kept
from tetrisdrag.header import read_header
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file

OLD_FILE = Path(__file__).resolve().parent / "data" / "results-f032d31.nc"


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """Three results files (one with extras) and the file of older code."""
    d = tmp_path_factory.mktemp("made")
    paths = [run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=s)), d / f"r{s}.nc").path
             for s in (1, 2)]
    on = {"surface": True, "wake": True, "tracers": (4, 3)}
    paths.append(run_to_file(RunSpec(Params(W=32, H0=24, D=2, seed=3, shape="disk",
                                            drive="1:2"), **on), d / "every.nc").path)
    shutil.copy(OLD_FILE, d / "old.nc")
    return [p.name for p in paths] + ["old.nc"], d


@pytest.fixture
def runs(made, tmp_path, monkeypatch):
    """:func:`made`'s files in a directory of the test's own, and a cache of its own."""
    monkeypatch.setenv("TETRISDRAG_CACHE", str(tmp_path / "cache"))
    names, source = made
    shutil.copytree(source, tmp_path / "runs")
    return [tmp_path / "runs" / name for name in names]


def _reads(monkeypatch):
    """The files read from now on (by one worker, in this process)."""
    read, real = [], header.read_header
    monkeypatch.setattr(header, "read_header", lambda p, **k: read.append(Path(p)) or real(p, **k))
    return read


def _assert_same(a, b):
    assert (a.path, a.attrs, a.variables, a.data_vars) == (b.path, b.attrs, b.variables,
                                                           b.data_vars)
    for x, y in ((a.arrays, b.arrays), (a.kept, b.kept)):
        assert list(x) == list(y)
        for k in x:
            np.testing.assert_array_equal(x[k], y[k])
            assert x[k].dtype == y[k].dtype


def test_a_kept_header_is_the_files_header_and_no_file_is_read_again(runs, monkeypatch):
    first = read_headers_kept(runs)
    read = _reads(monkeypatch)
    again = read_headers_kept(runs)
    assert read == []
    assert any(h.kept for h in again)             # the extras' small values are kept too
    for h, p in zip(again, runs):
        _assert_same(h, read_header(p))
    for a, b in zip(first, again):
        _assert_same(a, b)


@pytest.mark.parametrize("change", ["touch", "rewrite", "chmod"])
def test_a_changed_file_is_read_and_checked_again(runs, monkeypatch, change):
    read_headers_kept(runs)
    target = runs[1]
    if change == "touch":
        os.utime(target)
    elif change == "rewrite":
        run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=9)), target)
    else:
        os.chmod(target, 0o444)
    read = _reads(monkeypatch)
    out = read_headers_kept(runs)
    assert read == [target]
    _assert_same(out[1], read_header(target))
    read_headers_kept(runs)                        # kept anew: not read a third time
    assert read == [target]


def test_a_damaged_cache_is_ignored_and_replaced(runs, monkeypatch, tmp_path):
    read_headers_kept(runs)
    (kept,) = (tmp_path / "cache" / "headers").glob("*.npz")
    kept.write_bytes(b"not a zip archive")
    read = _reads(monkeypatch)
    out = read_headers_kept(runs)
    assert read == runs
    for h, p in zip(out, runs):
        _assert_same(h, read_header(p))
    read_headers_kept(runs)
    assert read == runs                            # replaced by a good one


def test_a_cache_of_another_version_is_not_used(runs, monkeypatch):
    read_headers_kept(runs)
    monkeypatch.setattr(_header_cache, "_MADE_BY", "another version")
    read = _reads(monkeypatch)
    read_headers_kept(runs)
    assert read == runs


def test_an_unwritable_or_disabled_cache_costs_only_time(runs, monkeypatch, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    for value in (str(blocker / "cache"), ""):    # cannot be made; turned off
        monkeypatch.setenv("TETRISDRAG_CACHE", value)
        read = _reads(monkeypatch)
        for _ in range(2):
            out = read_headers_kept(runs)
        assert read == runs * 2
        for h, p in zip(out, runs):
            _assert_same(h, read_header(p))
    assert not (tmp_path / "cache").exists()


def test_the_cache_directory_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.delenv("TETRISDRAG_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert _header_cache.cache_dir() == tmp_path / "tetrisdrag"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert _header_cache.cache_dir() == Path.home() / ".cache" / "tetrisdrag"
    monkeypatch.setenv("TETRISDRAG_CACHE", "")
    assert _header_cache.cache_dir() is None


def test_a_file_changed_while_its_header_is_read_is_read_again(runs, monkeypatch):
    real, target = header.read_header, runs[1]

    def read_then_touch(p, **k):
        out = real(p, **k)
        if Path(p) == target:
            os.utime(target, ns=(0, 0))            # changed after its header was read
        return out
    monkeypatch.setattr(header, "read_header", read_then_touch)
    read_headers_kept(runs)
    read = _reads(monkeypatch)
    read_headers_kept(runs)
    assert read == [target]
