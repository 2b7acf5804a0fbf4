"""The studies of one analysis computed side by side, in worker processes.

Every study reads the same immutable context and seeds its own resampling
from the config, so computing them in any order, in any process, gives the
same sections; what each adds to the notes is handed back and merged in
registry order. Where the platform forks, the workers are forked: they
share the parent's runs instead of receiving a copy (the analysis's
kernels use no numba threading layer, which is what a fork would break);
elsewhere they are spawned and receive the context once each.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing

_CONTEXT = None


def _receive(ctx):
    global _CONTEXT
    _CONTEXT = ctx


def _compute_one(key: str):
    from .registry import study
    ctx = _CONTEXT
    before = len(ctx.notes)
    section = study(key).compute(ctx)
    return section, ctx.notes[before:]


def can_share(studies, workers: int) -> bool:
    """Whether ``studies`` can be computed in ``workers`` processes: more than one worker,
    every study the registry's own (a worker finds it by its key), and this process
    allowed children (a daemonic pool worker is not)."""
    from .registry import STUDIES
    registered = {s.key: s for s in STUDIES}
    return (workers > 1 and not multiprocessing.current_process().daemon
            and all(registered.get(s.key) is s for s in studies))


def compute_shared(ctx, studies, workers: int, say) -> dict:
    """``{key: (section, notes added)}`` of ``studies`` computed by ``workers`` processes."""
    forks = "fork" in multiprocessing.get_all_start_methods()
    if forks:
        _receive(ctx)
    pool = cf.ProcessPoolExecutor(min(workers, len(studies)),
                                  mp_context=multiprocessing.get_context(
                                      "fork" if forks else "spawn"),
                                  initializer=None if forks else _receive,
                                  initargs=() if forks else (ctx,))
    with pool:
        futures = {s.key: pool.submit(_compute_one, s.key) for s in studies}
        for s in studies:
            say(s.label)
        try:
            return {key: f.result() for key, f in futures.items()}
        finally:
            _receive(None)
