"""The headers of a directory's results files kept between analyses.

A header costs one open, one checksum over every dataset and one read of
what it keeps (:func:`~tetrisdrag.header.read_header`); an analysis run again
on the same files reads them again. The headers read are kept in one file per
results directory under the cache directory (:func:`cache_dir`), and one is
used again only for a file whose identity is unchanged: the same inode, size,
modification and status-change time. The status-change time cannot be set
back by a user, so a file rewritten, copied, moved or touched in any way is
read and checked again. A cache file that is missing, damaged or written by
another version of tetrisdrag is ignored (and replaced); one that cannot be
written is not.

A cache file is a NumPy ``.npz`` archive of two byte arrays: ``index``, the
JSON text of each file's name, identity and header, with each of the header's
arrays as its type, shape and place in ``data``, which holds their bytes one
after another (one member to read, however many arrays). It holds no pickled
objects.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from . import __version__
from .header import HEADER_ARRAYS, HEADER_ATTRS, KEPT_BYTES, UNKEPT, ResultsHeader, read_headers

#: The environment variable naming the cache directory; set empty, no cache is kept.
CACHE_ENV = "TETRISDRAG_CACHE"

# What a cache file's headers were made by: another value is another header.
_MADE_BY = json.dumps([__version__, HEADER_ATTRS, HEADER_ARRAYS, KEPT_BYTES, UNKEPT])


def read_headers_kept(paths, workers: int = 1, meanwhile=None) -> list:
    """:func:`~tetrisdrag.header.read_headers` of ``paths`` (a header, or the error
    saying why a file does not read), each unchanged file's header kept from an
    earlier call, and the headers read kept for the next."""
    paths = list(paths)
    kept = cached(paths)
    missed = list(dict.fromkeys(p for p in paths if p not in kept))
    before = [_identity_or_none(p) for p in missed]    # a file changed while read is not kept
    read = dict(zip(missed, read_headers(missed, workers, meanwhile)))
    if missed:
        keep([(h, identity) for h, identity in kept.values()]
             + [(read[p], identity) for p, identity in zip(missed, before)])
    return [kept[p][0] if p in kept else read[p] for p in paths]


def cache_dir() -> Path | None:
    """``$TETRISDRAG_CACHE``, else ``$XDG_CACHE_HOME/tetrisdrag``, else
    ``~/.cache/tetrisdrag``; None if ``$TETRISDRAG_CACHE`` is set empty."""
    if CACHE_ENV in os.environ:
        return Path(os.environ[CACHE_ENV]) if os.environ[CACHE_ENV] else None
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tetrisdrag"


def identity(path) -> list:
    """What must be unchanged for a file's kept header to be its header."""
    st = os.stat(path)
    return [st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns]


def cached(paths) -> dict:
    """``{path: (header, identity)}`` for those of ``paths`` whose header is kept and
    whose file is unchanged (:func:`identity`)."""
    out = {}
    for directory, group in _by_directory(paths).items():
        kept = _load(_cache_file(directory))
        for path in group:
            entry = kept.get(Path(path).name)
            now = _identity_or_none(path)
            if entry is not None and entry[0] == now:
                out[path] = (_with_path(entry[1], path), now)
    return out


def keep(headers) -> None:
    """Write the cache files of the directories of ``headers``, pairs of a file's header
    (or the error saying why it does not read, which is not kept) and the file's
    :func:`identity` taken before it was read; each file written atomically."""
    good = {h.path: (h, identity) for h, identity in headers
            if isinstance(h, ResultsHeader) and identity is not None and _storable(h)}
    for directory, group in _by_directory(good).items():
        target = _cache_file(directory)
        if target is not None:
            _write(target, {Path(p).name: good[p] for p in group})


def _by_directory(paths) -> dict:
    out = {}
    for path in paths:
        out.setdefault(Path(path).resolve().parent, []).append(path)
    return out


def _cache_file(directory) -> Path | None:
    base = cache_dir()
    if base is None:
        return None
    return base / "headers" / (hashlib.sha256(str(directory).encode()).hexdigest() + ".npz")


def _identity_or_none(path):
    try:
        return identity(path)
    except OSError:
        return None


def _load(target) -> dict:
    """``{name: (identity, header)}`` of the cache file ``target``; empty if it is
    missing, damaged or not this version's."""
    if target is None:
        return {}
    try:
        with np.load(target, allow_pickle=False) as npz:
            index = json.loads(bytes(npz["index"]).decode())
            data = npz["data"]
        if index["made_by"] != _MADE_BY:
            return {}
        return {name: (e["identity"], _header(e, data, name))
                for name, e in index["files"].items()}
    except (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile):
        return {}


def _header(entry, data, name) -> ResultsHeader:
    def arrays(kind):
        return {k: _array(data, *where) for k, where in entry[kind].items()}
    return ResultsHeader(Path(name), entry["attrs"], arrays("arrays"),
                         {k: tuple(v) for k, v in entry["variables"].items()},
                         tuple(entry["data_vars"]), arrays("kept"))


def _array(data, dtype, shape, start) -> np.ndarray:
    dtype = np.dtype(dtype)
    n = dtype.itemsize * int(np.prod(shape, dtype=np.int64))
    return data[start:start + n].view(dtype).reshape(shape).copy()


def _with_path(header, path) -> ResultsHeader:
    return ResultsHeader(Path(path), header.attrs, header.arrays, header.variables,
                         header.data_vars, header.kept)


def _storable(header) -> bool:
    """Whether ``header`` is kept without loss: every array of a type its type's text
    names (numbers and fixed-width text; not objects, which would need pickling)."""
    return all(not a.dtype.hasobject and np.dtype(a.dtype.str) == a.dtype
               for a in (*header.arrays.values(), *header.kept.values()))


def _write(target, headers) -> None:
    """The cache file ``target`` of ``{name: (header, identity)}``, replaced atomically;
    nothing if it cannot be written (a cache only saves time)."""
    files, chunks, size = {}, [], 0

    def placed(values):
        nonlocal size
        out = {}
        for k, a in values.items():
            a = np.ascontiguousarray(a)
            out[k] = [a.dtype.str, list(a.shape), size]
            chunks.append(a.reshape(-1).view(np.uint8))
            size += a.nbytes
        return out

    for name, (h, ident) in headers.items():
        files[name] = {"identity": ident, "attrs": h.attrs, "variables": h.variables,
                       "data_vars": h.data_vars, "arrays": placed(h.arrays),
                       "kept": placed(h.kept)}
    index = json.dumps({"made_by": _MADE_BY, "files": files}).encode()
    data = np.concatenate(chunks) if chunks else np.zeros(0, np.uint8)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".", suffix=".npz")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, index=np.frombuffer(index, np.uint8), data=data)
        os.replace(tmp, target)
    except OSError:
        Path(tmp).unlink(missing_ok=True)
