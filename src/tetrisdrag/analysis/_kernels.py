"""Compiled kernels of the analysis's hot loops, behind the validating wrappers of
:mod:`.collapse`.

The collapse quality is evaluated thousands of times per fit (Nelder-Mead
over ``(a, b)`` for every bootstrap resample), each time interpolating every
pair of sizes' curves onto the union of their abscissae. The kernel does the
same arithmetic in the same order as the NumPy expression it replaces
(:func:`~tetrisdrag.analysis.stats.interpolate` on ``numpy.union1d``) and
leaves the sums to NumPy, so that a fit takes the same path and finds the
same minimum to the last bit.
"""

import numpy as np

from ..engines.fast._numba import kernel

@kernel
def _rescale(z, y, se, start, sizes, a, b, d0, x, f, v):
    for k in range(len(sizes)):
        s = sizes[k] + d0
        sb, sa = s ** b, s ** a
        for i in range(start[k], start[k + 1]):
            x[i] = z[i] / sb
            f[i] = y[i] / sa
            t = se[i] / sa
            v[i] = t * t


@kernel
def _union(x, lo1, hi1, lo2, hi2, lo, hi, out):
    """The sorted distinct values of ``x[lo1:hi1]`` and ``x[lo2:hi2]`` (each sorted) in
    ``[lo, hi]`` into ``out``; returns how many."""
    i, j, m = lo1, lo2, 0
    while i < hi1 or j < hi2:
        if j >= hi2 or (i < hi1 and x[i] <= x[j]):
            val = x[i]
            i += 1
        else:
            val = x[j]
            j += 1
        if lo <= val <= hi and (m == 0 or val != out[m - 1]):
            out[m] = val
            m += 1
    return m


@kernel
def _at(q, x, f, v, lo, n):
    """Linear interpolation of ``f`` (variances ``v``) over ``x[lo:lo + n]`` at ``q``, as
    :func:`~tetrisdrag.analysis.stats.interpolate` computes it."""
    left, right = lo, lo + n                  # searchsorted(side="right")
    while left < right:
        mid = (left + right) // 2
        if x[mid] <= q:
            left = mid + 1
        else:
            right = mid
    i = min(max(left - lo - 1, 0), n - 2) + lo
    t = (q - x[i]) / (x[i + 1] - x[i])
    u = 1 - t
    return u * f[i] + t * f[i + 1], u * u * v[i] + t * t * v[i + 1]


@kernel
def collapse_chi2(z, y, se, start, sizes, a, b, d0, min_overlap):
    """The chi-square of each point of each pair of the curves ``z[start[k]:start[k+1]]``
    (means ``y``, errors ``se``) of the sizes ``sizes`` rescaled by ``(D + d0)^(a, b)``.

    Returns ``(chi2, bounds)``: pair ``p``'s points are ``chi2[bounds[p]:bounds[p + 1]]``,
    none where the pair overlaps in fewer than ``min_overlap`` points; pairs in order.
    """
    x, f, v = np.empty_like(z), np.empty_like(z), np.empty_like(z)
    _rescale(z, y, se, start, sizes, a, b, d0, x, f, v)
    n = len(sizes)
    grid = np.empty(len(z))
    chi2 = np.empty(max(n - 1, 0) * len(z))
    bounds = np.zeros(n * (n - 1) // 2 + 1, np.int64)
    p, o = 0, 0
    for k1 in range(n):
        for k2 in range(k1 + 1, n):
            lo1, hi1, lo2, hi2 = start[k1], start[k1 + 1], start[k2], start[k2 + 1]
            p += 1
            bounds[p] = o
            if hi1 - lo1 < 2 or hi2 - lo2 < 2:
                continue
            lo, hi = max(x[lo1], x[lo2]), min(x[hi1 - 1], x[hi2 - 1])
            m = _union(x, lo1, hi1, lo2, hi2, lo, hi, grid)
            if m < min_overlap:
                continue
            for i in range(m):
                f1, w1 = _at(grid[i], x, f, v, lo1, hi1 - lo1)
                f2, w2 = _at(grid[i], x, f, v, lo2, hi2 - lo2)
                d = f1 - f2
                chi2[o + i] = d * d / (w1 + w2)
            o += m
            bounds[p] = o
    return chi2, bounds


@kernel
def binned_curve(F, rows):
    """Per column of ``F[rows]`` (NaN: no value): the count, the mean and the standard error
    ``std(ddof=1) / sqrt(n)`` (NaN where ``n < 2``), as
    :meth:`~tetrisdrag.analysis.force.BinnedRuns.curve` computes them with NumPy (sums
    over the rows in their order)."""
    nb = F.shape[1]
    n = np.zeros(nb, np.int64)
    total = np.zeros(nb)
    for i in rows:
        for j in range(nb):
            if not np.isnan(F[i, j]):
                n[j] += 1
                total[j] += F[i, j]
    mean = np.full(nb, np.nan)
    for j in range(nb):
        if n[j]:
            mean[j] = total[j] / n[j]
    squares = np.zeros(nb)
    for i in rows:
        for j in range(nb):
            if not np.isnan(F[i, j]):
                d = F[i, j] - mean[j]
                squares[j] += d * d
    se = np.full(nb, np.nan)
    for j in range(nb):
        if n[j] > 1:
            var = squares[j] / n[j] * n[j] / (n[j] - 1)
            se[j] = np.sqrt(var / n[j])
    return n, mean, se


@kernel
def turned_back(y, min_rows, out):
    """Per column of ``y`` (points, paths), into ``out``: whether the path rose
    ``min_rows`` above its lowest point so far and then fell ``min_rows`` below its
    highest point after that, or the same with falls and rises swapped.

    One pass over the rows, each path's running extremes held per column (the rows
    are contiguous); :func:`~tetrisdrag.analysis.circulation.turned_back` is the wrapper.
    """
    n, m = y.shape
    out[:] = False
    if n == 0:
        return
    lo_up, hi_dn = y[0].copy(), y[0].copy()      # the extremes before each turn
    hi_up, lo_dn = np.empty(m), np.empty(m)      # and after it
    up, dn = np.zeros(m, np.bool_), np.zeros(m, np.bool_)
    for i in range(n):
        for j in range(m):
            if out[j]:
                continue
            z = y[i, j]
            if not up[j]:
                lo_up[j] = min(lo_up[j], z)
                if z - lo_up[j] >= min_rows:
                    up[j], hi_up[j] = True, z
            else:
                hi_up[j] = max(hi_up[j], z)
                out[j] = hi_up[j] - z >= min_rows
            if not dn[j]:
                hi_dn[j] = max(hi_dn[j], z)
                if hi_dn[j] - z >= min_rows:
                    dn[j], lo_dn[j] = True, z
            elif not out[j]:
                lo_dn[j] = min(lo_dn[j], z)
                out[j] = z - lo_dn[j] >= min_rows
