"""Numba options, set in one place for every kernel."""

from numba import njit

#: Every kernel is compiled with these: cached on disk so a new process starts
#: computing at once, no fastmath (results must be bit-identical to the
#: reference), no bounds checks in production.
JIT_OPTIONS = dict(cache=True, nogil=True, fastmath=False, boundscheck=False)


def kernel(fn):
    """Compile ``fn``, a kernel that allocates arrays, with :data:`JIT_OPTIONS`."""
    return njit(**JIT_OPTIONS)(fn)


def nogc(fn):
    """Compile ``fn``, which allocates nothing, without numba's reference counting.

    Every array passed to a compiled call is otherwise increfed and decrefed
    (atomic operations), which costs more than the small helpers' work: the
    engine ran 3x slower with it.
    """
    return njit(_nrt=False, **JIT_OPTIONS)(fn)


def leaf(fn):
    """Like :func:`nogc`, and inlined by numba into every caller (tiny, hot helpers)."""
    return njit(_nrt=False, inline="always", **JIT_OPTIONS)(fn)
