"""Engines: interchangeable implementations of MODEL.md sections 5-7.

Every engine implements :class:`~tetrisdrag.engines.base.Engine`, and the
same seed gives the same run bit for bit on either.  What only some engines
do is stated by their class's :class:`~tetrisdrag.engines.base.Capabilities`:

- ``fast`` (:mod:`tetrisdrag.engines.fast`): numba kernels; it makes many
  steps in one compiled call (``batches``, :class:`~.base.Batching`) and
  runs without dimer ids (``untracked``, ``ids=False``: what ``tetrisdrag
  trace`` reads needs none).
- ``reference`` (:mod:`tetrisdrag.engines.reference`): MODEL.md read
  literally in plain Python, the oracle; one step per call, always with ids.

Both take the object as its table of site offsets
(:meth:`~tetrisdrag.model.Params.offsets`), so every registered shape
(:mod:`tetrisdrag.shapes`) runs on both.
"""

from __future__ import annotations

from .base import Batching, Capabilities, Engine

ENGINE_NAMES = ("fast", "reference")

__all__ = ["ENGINE_NAMES", "Batching", "Capabilities", "Engine", "engine_class"]


def engine_class(name: str) -> type[Engine]:
    """The engine class called ``name`` (``"fast"`` or ``"reference"``)."""
    if name == "reference":
        from .reference import ReferenceEngine
        return ReferenceEngine
    if name == "fast":
        from .fast import FastEngine
        return FastEngine
    raise ValueError(f"unknown engine {name!r}; choose one of {', '.join(ENGINE_NAMES)}")
