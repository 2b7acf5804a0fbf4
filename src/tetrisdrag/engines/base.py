"""What an engine is: the interface a :class:`~tetrisdrag.simulation.Simulation` drives.

Every engine implements :class:`Engine`; what only some can do is said by
its class's :class:`Capabilities`, which the simulation reads instead of
probing for methods.  The same seed gives the same run, bit for bit, on
every engine.

Examples
--------
>>> from tetrisdrag.engines import engine_class
>>> engine_class("fast").capabilities
Capabilities(batches=True, untracked=True)
>>> engine_class("reference").capabilities
Capabilities(batches=False, untracked=False)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from ..model import LatticeOverflow

#: ``(xc, yc, z, F, moves, sweeps, finished)``: one step's row (MODEL.md section 8,
#: the object's centre before the move, and whether the object has left the bed).
Row = tuple[int, int, float, int, int, int, bool]

#: ``x, y, s`` arrays of dimers.
Positions = tuple[np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True)
class Capabilities:
    """What an engine can do beyond :class:`Engine`.

    Attributes
    ----------
    batches : bool
        It implements :class:`Batching`: many steps in one call.
    untracked : bool
        Its constructor takes ``ids=False``: no persistent dimer ids, so no
        ``last_cluster``, ``last_moved``, ``positions`` or ``occupancy``,
        and ``configuration()`` lists the dimers by row, then column.
    """

    batches: bool
    untracked: bool


@runtime_checkable
class Engine(Protocol):
    """One bed and one object, advanced by MODEL.md sections 5-7.

    ``Engine(params, rng, *, deposit=True)`` places the object and, with
    ``deposit``, deposits the bed (section 5, steps 1-2); without it,
    :meth:`load` gives the configuration.  Every random draw is
    ``rng.random()`` on the run's generator (section 4).

    Attributes
    ----------
    name : str
        The engine's name, as :func:`~tetrisdrag.engines.engine_class` takes it.
    capabilities : Capabilities
    tracks_ids : bool
        Whether this engine keeps persistent dimer ids (observers, states and
        checkpoints read them).
    record_lifted : bool
        Set to keep, every step, the lifted cluster's positions right after
        the lift for :meth:`lifted_positions` (it costs a copy of the cluster).
    n : int
        The number of dimers.
    xc, yc : int
        The object's centre.
    X, Y : int
        The drive's progress: the object's total displacement, ``X`` not
        reduced mod ``W``.
    h_s : float
        The settled surface height (0 before :meth:`settle`).
    last_cluster, last_moved : array of int
        Persistent ids of the dimers lifted in the last step and moved in the
        last relaxation.
    """

    name: ClassVar[str]
    capabilities: ClassVar[Capabilities]
    tracks_ids: bool
    record_lifted: bool
    xc: int
    yc: int
    X: int
    Y: int
    h_s: float

    @property
    def n(self) -> int: ...

    @property
    def last_cluster(self) -> np.ndarray: ...

    @property
    def last_moved(self) -> np.ndarray: ...

    def settle(self) -> tuple[int, int]:
        """Relax without a cap and fix ``h_s``; ``(moves, sweeps)``."""

    def step(self, k: int, max_sweeps: int | None = None) -> Row:
        """Step ``k`` of section 7, the push chosen by the drive's rule
        (:func:`~tetrisdrag.model.push_vector`); raises
        :class:`~tetrisdrag.model.LatticeOverflow`, having changed nothing."""

    def configuration(self) -> Positions:
        """``x, y, s`` (int32) by persistent id."""

    def config_sha256(self) -> str:
        """MODEL.md section 10's ``config_sha256`` of the configuration now."""

    def lifted_positions(self) -> Positions:
        """``x, y, s`` of ``last_cluster`` (same order) right after the last lift,
        before the relaxation; kept while ``record_lifted`` is set."""

    def positions(self, ids: np.ndarray) -> Positions:
        """``x, y, s`` of the dimers ``ids``."""

    def occupancy(self, window: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """The int32 grid of what covers each site, from the engine's own
        bookkeeping; ``window = (x0, x1, y0, y1)`` (columns periodic) for a part,
        at its cost."""

    def column_tops(self, cols: np.ndarray, start: np.ndarray) -> np.ndarray:
        """Per column: 1 + its highest row ``<= start`` covered by a dimer (0 if none)."""

    def load(self, x, y, s, xc: int, yc: int, X: int, Y: int, h_s: float,
             last_cluster=(), last_moved=()) -> None:
        """Replace the configuration, the object's place and the drive's progress
        (checkpoints)."""


@runtime_checkable
class Batching(Protocol):
    """An engine with ``capabilities.batches``: many steps in one call."""

    def steps(self, k: int, n: int, max_sweeps: int | None,
              budget: int) -> tuple[list[Row], LatticeOverflow | None]:
        """Up to ``n`` steps from step ``k``, the same as ``n`` calls of
        :meth:`Engine.step`; it returns early when the object leaves the bed,
        once the steps have processed ``budget`` dimers (tagged plus moved),
        or before a step that would overflow.  ``(rows, overflow)``:
        ``overflow`` is the :class:`~tetrisdrag.model.LatticeOverflow` of the
        step after the last row, or None."""
