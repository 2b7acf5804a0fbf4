"""Numba options, set in one place for every kernel."""

from numba import njit

#: Every kernel is compiled with these: cached on disk so a new process starts
#: computing at once, no fastmath (results must be bit-identical to the
#: reference), no bounds checks in production.
JIT_OPTIONS = dict(cache=True, nogil=True, fastmath=False, boundscheck=False)


def kernel(fn):
    """Compile ``fn`` as a kernel with :data:`JIT_OPTIONS`."""
    return njit(**JIT_OPTIONS)(fn)
