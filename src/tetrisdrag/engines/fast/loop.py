"""The compiled step loop: many steps of MODEL.md section 7 in one call.

A step from Python costs three kernel calls, each unboxing a dozen arrays and
the generator (tens of microseconds), which is most of a small bed's step.
:func:`run_steps` makes the steps of a batch back to back, with the same
kernels in the same order as :meth:`FastEngine.step`, so a run is the same
bit for bit whichever way it is driven.
"""

import numpy as np

from ._numba import kernel
from .kernels import lift, relax, tag, untag

#: Why :func:`run_steps` returned: the batch is made, the object has left the
#: bed (MODEL.md section 7's end), the budget of processed dimers is spent,
#: or the next step would lift material past the top row.
BATCH_DONE, LEFT_BED, BUDGET_SPENT, OVERFLOW = range(4)

#: Columns of :func:`run_steps`'s ``out``: per step, the centre before it, F, moves, sweeps.
XC, YC, F, MOVES, SWEEPS = range(5)


@kernel
def run_steps(bits, cands, track, ids, lifted, W, H, xc, yc, h_s, obj_top, obj_bot, push,
              which, edges, max_sweeps, budget, rs, buf, event, tagged, out):
    """Steps with push ``push[i]`` and object edges ``edges[2 which[i]]`` (freed),
    ``edges[2 which[i] + 1]`` (new), for ``i = 0, 1, ...``, one row of ``out`` each.

    Stops after the last push, after a step that takes the object's lowest
    row above ``h_s``, once the steps have processed (tagged plus moved)
    ``budget`` dimers, or before a step that would overflow (nothing of it
    done).  ``event`` is the id of the last relaxation; ``tagged`` is the
    cluster buffer, returned grown if a cluster needed more.

    Returns ``(steps made, why, top, xc, yc, event, n_cluster, n_moved,
    tagged)``, ``top`` the overflowing step's highest row (else -1).
    """
    processed = 0
    n_cluster = n_moved = 0
    for i in range(push.shape[0]):
        vx, vy = push[i, 0], push[i, 1]
        freed_off, new_off = edges[2 * which[i]], edges[2 * which[i] + 1]
        n, top = tag(bits, W, H, xc, yc, new_off, vx, vy, tagged)
        while n > tagged.shape[0]:  # grown as clusters grow, as FastEngine.step does
            untag(bits, W, tagged, n)
            tagged = np.empty(2 * n, np.int64)
            n, top = tag(bits, W, H, xc, yc, new_off, vx, vy, tagged)
        top = max(top, yc + obj_top + vy)
        if top >= H:
            untag(bits, W, tagged, n)
            return i, OVERFLOW, top, xc, yc, event, n_cluster, n_moved, tagged
        lift(bits, cands, track, ids, lifted, W, H, xc, yc, freed_off, new_off, vx, vy,
             tagged, n)
        out[i, XC], out[i, YC], out[i, F] = xc, yc, n
        n_cluster = n
        xc, yc = (xc + vx) % W, yc + vy
        event += 1
        moves, sweeps, n_moved = relax(bits, cands, track, ids, W, H, max_sweeps, rs, buf,
                                       event)
        out[i, MOVES], out[i, SWEEPS] = moves, sweeps
        processed += n + moves
        if yc + obj_bot > h_s:
            return i + 1, LEFT_BED, -1, xc, yc, event, n_cluster, n_moved, tagged
        if processed >= budget:
            return i + 1, BUDGET_SPENT, -1, xc, yc, event, n_cluster, n_moved, tagged
    return push.shape[0], BATCH_DONE, -1, xc, yc, event, n_cluster, n_moved, tagged
