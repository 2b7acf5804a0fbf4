"""The fast engine: numba kernels (:mod:`.kernels`) behind :class:`FastEngine`."""

from .engine import FastEngine

__all__ = ["FastEngine"]
