"""Numba options, set in one place for every kernel.

Compiled kernels are cached on disk where numba finds a writable place:
``NUMBA_CACHE_DIR`` if it is set, else the ``__pycache__`` beside the
sources, else the user's cache directory (``$XDG_CACHE_HOME/numba`` or
``~/.cache/numba``), which is where a read-only install (a system or shared
site-packages) caches.  Where none is writable the kernels are compiled
without a cache, in every process, after one warning saying to set
``NUMBA_CACHE_DIR``, instead of failing.  The helpers that only compiled code
calls (:func:`inner`, :func:`inline_once`) have no cache of their own: each
caller's holds their code.
"""

import functools
import warnings

from numba import njit

#: Every kernel is compiled with these: cached on disk so a new process starts
#: computing at once, no fastmath (results must be bit-identical to the
#: reference), no bounds checks in production.
JIT_OPTIONS = dict(cache=True, nogil=True, fastmath=False, boundscheck=False)

#: Numba's error when no cache directory is writable.
_NO_LOCATOR = "no locator available"


class NoCacheWarning(UserWarning):
    """Numba found no writable cache directory: kernels compile in every process."""


def _jit(fn, **extra):
    """``njit`` of ``fn`` with :data:`JIT_OPTIONS`, ``extra`` over them; uncached where
    nothing can hold the cache."""
    try:
        return njit(**{**JIT_OPTIONS, **extra})(fn)
    except RuntimeError as e:
        if _NO_LOCATOR not in str(e):
            raise
    _warn_no_cache()
    return njit(**{**JIT_OPTIONS, "cache": False}, **extra)(fn)


@functools.cache
def _warn_no_cache():
    warnings.warn("numba has no writable cache directory (the install is read-only and so is "
                  "~/.cache): the kernels are compiled afresh in every process; set "
                  "NUMBA_CACHE_DIR to a writable directory to keep them", NoCacheWarning)


def kernel(fn):
    """Compile ``fn``, a kernel that allocates arrays, with :data:`JIT_OPTIONS`."""
    return _jit(fn)


def nogc(fn):
    """Compile ``fn``, which allocates nothing, without numba's reference counting.

    Every array passed to a compiled call is otherwise increfed and decrefed
    (atomic operations), which costs more than the small helpers' work: the
    engine ran 3x slower with it.  LLVM inlines the small helpers by itself.
    """
    return _jit(fn, _nrt=False)


def inner(fn):
    """Like :func:`nogc`, for a function that only compiled code calls: without a
    disk cache of its own, which its callers' caches make useless (each holds the
    code it calls), and whose set-up costs every process at import.
    """
    return _jit(fn, _nrt=False, cache=False)


def inline_once(fn):
    """Like :func:`inner`, and inlined by numba where it is called: for the hot
    helpers LLVM finds too big to inline (the relaxation's move and what it
    frees: 16% of workload c).  Sparingly: numba re-types every inlined copy,
    and inlining every helper everywhere took 85 s to compile cold.
    """
    return _jit(fn, _nrt=False, inline="always", cache=False)
