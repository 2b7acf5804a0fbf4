"""Per-run values on a common depth axis: bins, and bands around chosen depths.

The scale study compares ensembles of different sizes and starts, whose
runs share no step grid. Each run is reduced to one value per bin of a
grid anchored at zero (so every ensemble's bins line up) or per band
``|z / z_k - 1| <= tol`` around a depth ``z_k``; the rows of the matrix
are runs, the unit the intervals resample.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis.depths import at_depths, binned
>>> z = np.array([9.5, 7.5, 5.5, 3.5])
>>> centres, M = binned([z, z + 1], [z, z], width=4.0)
>>> centres.tolist(), M.shape
([2.0, 6.0, 10.0], (2, 3))
>>> at_depths([z], [2 * z], (7.5,), tol=0.1).tolist()
[[15.0]]
"""

from __future__ import annotations

import numpy as np


def binned(zs, values, width: float, n_bins: int | None = None):
    """``(centres, M)``: each run's mean value per bin ``[k w, (k + 1) w)``, ``k >= 0``.

    ``M[i, k]`` is NaN where run ``i`` has no step in bin ``k``; ``n_bins``
    (default: the deepest run's) fixes the grid so that ensembles line up.
    """
    idx = [np.floor(np.asarray(z, float) / width).astype(np.int64) for z in zs]
    keep = [i >= 0 for i in idx]
    if n_bins is None:
        n_bins = max((int(i[k].max()) + 1 for i, k in zip(idx, keep) if k.any()), default=0)
    M = np.full((len(idx), n_bins), np.nan)
    for row, (i, k, v) in enumerate(zip(idx, keep, values)):
        i, v = i[k & (i < n_bins)], np.asarray(v, float)[k & (i < n_bins)]
        n = np.bincount(i, minlength=n_bins)
        with np.errstate(invalid="ignore", divide="ignore"):
            M[row] = np.bincount(i, weights=v, minlength=n_bins) / np.where(n, n, np.nan)
    return (np.arange(n_bins) + 0.5) * width, M


def at_depths(zs, values, depths, tol: float) -> np.ndarray:
    """``(n_runs, n_depths)``: each run's mean value over its steps with
    ``|z / depth - 1| <= tol``; NaN where it has none."""
    out = np.full((len(zs), len(depths)), np.nan)
    for row, (z, v) in enumerate(zip(zs, values)):
        z, v = np.asarray(z, float), np.asarray(v, float)
        for j, d in enumerate(depths):
            sel = np.abs(z / d - 1.0) <= tol
            if sel.any():
                out[row, j] = v[sel].mean()
    return out
