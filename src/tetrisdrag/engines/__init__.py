"""Engines: interchangeable implementations of MODEL.md sections 5-7.

Both engines have the same interface, and the same seed gives the same run
bit for bit on either:

``Engine(params, rng)``
    places the object and deposits the bed (the fast engine also takes
    ``ids=False``: no dimer identities, so no ``last_cluster``,
    ``last_moved``, ``positions`` or ``occupancy``, and ``configuration``
    by position; it then hashes the configuration itself, ``config_sha256()``);
``settle() -> (moves, sweeps)``
    relaxes without a cap and fixes ``h_s``;
``step(k, max_sweeps) -> (xc, yc, z, F, moves, sweeps, finished)``
    one step of section 7, the push chosen by the drive's rule
    (:func:`~tetrisdrag.model.push_vector`; raises
    :class:`~tetrisdrag.model.LatticeOverflow`);
``steps(k, n, max_sweeps, budget) -> (rows, overflow)`` (the fast engine only)
    up to ``n`` such steps in one compiled call, a row each; it returns early
    when the object leaves the bed, or when the steps have processed
    ``budget`` dimers, or before a step that would overflow (``overflow``);
``n``, ``configuration() -> (x, y, s)``, ``xc``, ``yc``, ``X``, ``Y``, ``h_s``, ``last_cluster``,
``last_moved``
    the state; ``(X, Y)`` is the drive's progress, the object's total
    displacement (``X`` not reduced mod ``W``);
``load(x, y, s, xc, yc, X, Y, h_s, last_cluster=(), last_moved=())``
    replaces the configuration (checkpoints).
``occupancy(window=None) -> int32 grid``
    what covers each site, from the engine's own bookkeeping; ``window =
    (x0, x1, y0, y1)`` (columns periodic) for a part of it, at its cost;
``positions(ids) -> (x, y, s)``, ``column_tops(cols, start)``,
``lifted_positions()`` (if ``record_lifted`` is set on a fast engine)
    cheap reads for observers: a step must not cost the lattice's area.
"""

from __future__ import annotations

ENGINE_NAMES = ("fast", "reference")


def engine_class(name: str):
    """The engine class called ``name`` (``"fast"`` or ``"reference"``)."""
    if name == "reference":
        from .reference import ReferenceEngine
        return ReferenceEngine
    if name == "fast":
        from .fast import FastEngine
        return FastEngine
    raise ValueError(f"unknown engine {name!r}; choose one of {', '.join(ENGINE_NAMES)}")
