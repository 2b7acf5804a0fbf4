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
    engine ran 3x slower with it.  LLVM inlines the small helpers by itself.
    """
    return njit(_nrt=False, **JIT_OPTIONS)(fn)


def inline_once(fn):
    """Like :func:`nogc`, and inlined by numba where it is called: for the hot
    helpers LLVM finds too big to inline (the relaxation's move and what it
    frees: 16% of workload c).  Sparingly: numba re-types every inlined copy,
    and inlining every helper everywhere took 85 s to compile cold.
    """
    return njit(_nrt=False, inline="always", **JIT_OPTIONS)(fn)
