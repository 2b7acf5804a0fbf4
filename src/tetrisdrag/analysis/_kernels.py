"""Compiled kernels of the analysis's hot loops, behind the validating wrappers of
:mod:`.collapse`.

The collapse quality is evaluated thousands of times per fit (Nelder-Mead
over ``(a, b)`` for every bootstrap resample), each time interpolating every
pair of sizes' curves onto the union of their abscissae. The kernel does the
same arithmetic in the same order as the NumPy expression it replaces
(:func:`~tetrisdrag.analysis.stats.interpolate` on ``numpy.union1d``, then
``numpy.sum``'s pairwise sums), so that a fit takes the same path and finds
the same minimum to the last bit.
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
    ``[lo, hi]`` into ``out``; returns how many. Each range is merged from its first value
    in ``[lo, hi]`` to its last, found by bisection."""
    i = lo1 + np.searchsorted(x[lo1:hi1], lo)
    j = lo2 + np.searchsorted(x[lo2:hi2], lo)
    end1 = lo1 + np.searchsorted(x[lo1:hi1], hi, side="right")
    end2 = lo2 + np.searchsorted(x[lo2:hi2], hi, side="right")
    m = 0
    while i < end1 or j < end2:
        if j >= end2 or (i < end1 and x[i] <= x[j]):
            val = x[i]
            i += 1
        else:
            val = x[j]
            j += 1
        if m == 0 or val != out[m - 1]:
            out[m] = val
            m += 1
    return m


@kernel
def _interpolated(grid, m, x, f, v, lo, n, fi, wi):
    """Linear interpolation of ``f`` (variances ``v``) over ``x[lo:lo + n]`` at the sorted
    ``grid[:m]`` into ``fi, wi``, as :func:`~tetrisdrag.analysis.stats.interpolate`
    computes it: the segment of each point is ``searchsorted(side="right") - 1``, clipped
    to the ends, found by walking on from the previous point's."""
    left = lo
    for k in range(m):
        q = grid[k]
        while left < lo + n and x[left] <= q:
            left += 1
        i = min(max(left - lo - 1, 0), n - 2) + lo
        t = (q - x[i]) / (x[i + 1] - x[i])
        u = 1 - t
        fi[k] = u * f[i] + t * f[i + 1]
        wi[k] = u * u * v[i] + t * t * v[i + 1]


@kernel
def _block_sum(a, lo, n):
    """The sum of at most 128 values ``a[lo:lo + n]`` as ``numpy.sum`` adds them."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    for i in range(lo + 8, lo + n - n % 8, 8):
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for i in range(lo + n - n % 8, lo + n):
        res += a[i]
    return res


@kernel
def pairwise_sum(a, lo, n):
    """The sum of ``a[lo:lo + n]`` as ``numpy.sum`` adds a contiguous float64 array: blocks
    of at most 128 summed in eight interleaved partial sums (:func:`_block_sum`), a
    longer run halved at a multiple of eight and its halves' sums added, left + right.

    The halving is walked with a stack (numba's cache does not hold recursive kernels).
    """
    if n <= 128:
        return _block_sum(a, lo, n)
    runs = np.empty((128, 3), np.int64)       # (start, length, halves summed yet)
    sums = np.empty(128)
    runs[0, 0], runs[0, 1], runs[0, 2] = lo, n, 0
    top, held = 1, 0
    while top:
        top -= 1
        start, length, done = runs[top, 0], runs[top, 1], runs[top, 2]
        if length <= 128:
            sums[held] = _block_sum(a, start, length)
            held += 1
        elif done:
            held -= 1
            sums[held - 1] = sums[held - 1] + sums[held]
        else:
            half = length // 2
            half -= half % 8
            runs[top, 2] = 1
            runs[top + 1, 0], runs[top + 1, 1], runs[top + 1, 2] = start + half, length - half, 0
            runs[top + 2, 0], runs[top + 2, 1], runs[top + 2, 2] = start, half, 0
            top += 3
    return sums[0]


@kernel
def collapse_chi2(z, y, se, start, sizes, a, b, d0, min_overlap, pair):
    """The chi-square per point of the curves ``z[start[k]:start[k+1]]`` (means ``y``,
    errors ``se``) of the sizes ``sizes`` rescaled by ``(D + d0)^(a, b)``: over all
    pairs' points (NaN if no pair overlaps), and of each pair into ``pair`` (pairs in
    order; NaN where a pair overlaps in fewer than ``min_overlap`` points).

    Each pair's points are summed as ``numpy.sum`` sums them (:func:`pairwise_sum`) and
    the pairs' sums added in order, as the NumPy expressions of the definition do.
    """
    x, f, v = np.empty_like(z), np.empty_like(z), np.empty_like(z)
    _rescale(z, y, se, start, sizes, a, b, d0, x, f, v)
    n = len(sizes)
    work = np.empty((6, len(z)))
    grid, f1, w1, f2, w2, chi2 = work[0], work[1], work[2], work[3], work[4], work[5]
    total, count, p = 0.0, 0, 0
    for k1 in range(n):
        for k2 in range(k1 + 1, n):
            lo1, hi1, lo2, hi2 = start[k1], start[k1 + 1], start[k2], start[k2 + 1]
            pair[p] = np.nan
            p += 1
            if hi1 - lo1 < 2 or hi2 - lo2 < 2:
                continue
            lo, hi = max(x[lo1], x[lo2]), min(x[hi1 - 1], x[hi2 - 1])
            m = _union(x, lo1, hi1, lo2, hi2, lo, hi, grid)
            if m < min_overlap:
                continue
            _interpolated(grid, m, x, f, v, lo1, hi1 - lo1, f1, w1)
            _interpolated(grid, m, x, f, v, lo2, hi2 - lo2, f2, w2)
            for i in range(m):
                d = f1[i] - f2[i]
                chi2[i] = d * d / (w1[i] + w2[i])
            s = pairwise_sum(chi2, 0, m)
            pair[p - 1] = s / m
            total, count = total + s, count + m
    return total / count if count else np.nan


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


@kernel
def interp(x, xp, fp, left, right, out):
    """``numpy.interp(x, xp, fp, left, right)`` into ``out`` (``xp`` increasing, two points
    or more), with numpy's arithmetic: each point's segment found by bisection, the
    segments' slopes computed first where there are no more of them than points."""
    n = len(xp)
    pre = n <= len(x)
    slopes = np.empty(n - 1)
    if pre:
        for i in range(n - 1):
            slopes[i] = (fp[i + 1] - fp[i]) / (xp[i + 1] - xp[i])
    for i in range(len(x)):
        q = x[i]
        if np.isnan(q):
            out[i] = q
        elif q > xp[n - 1]:
            out[i] = right
        elif q < xp[0]:
            out[i] = left
        else:
            j = np.searchsorted(xp, q, side="right") - 1
            if j == n - 1 or xp[j] == q:
                out[i] = fp[j]
            else:
                s = slopes[j] if pre else (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
                r = s * (q - xp[j]) + fp[j]
                if np.isnan(r):
                    r = s * (q - xp[j + 1]) + fp[j + 1]
                    if np.isnan(r) and fp[j] == fp[j + 1]:
                        r = fp[j]
                out[i] = r


@kernel
def _mismatch(z1, f1, z2, f2):
    """:func:`~tetrisdrag.analysis.history._mismatch` of two curves, the same arithmetic."""
    lo, hi = max(z1[0], z2[0]), min(z1[-1], z2[-1])
    grid = np.empty(len(z1) + len(z2))
    m = _union(np.concatenate((z1, z2)), 0, len(z1), len(z1), len(z1) + len(z2), lo, hi, grid)
    if m < 3:
        return np.nan
    v = grid[:m]
    a, b = np.empty(m), np.empty(m)
    interp(v, z1, f1, f1[0], f1[-1], a)
    interp(v, z2, f2, f2[0], f2[-1], b)
    rel = np.empty(m)
    k = 0
    for i in range(m):
        s = a[i] + b[i]
        if s > 0:
            d = 2 * (a[i] - b[i]) / s
            rel[k] = d * d
            k += 1
    return np.sqrt(pairwise_sum(rel, 0, k) / k) if k else np.nan


@kernel
def start_measures(F, z, n_runs, n_bins, idx, v, val, mis):
    """Per resample ``b`` (``idx[b, s, :n_runs[s]]`` the runs drawn of each start ``s``):
    each start's mean force at the depths ``v`` into ``val[b, :, s]`` and each pair of
    consecutive starts' mismatch into ``mis[b, s]``, as
    :meth:`~tetrisdrag.analysis.history.StartDependence` measures one resample with
    NumPy. Start ``s``'s binned forces are ``F[s, :n_runs[s], :n_bins[s]]`` at the bins'
    depths ``z[s, :n_bins[s]]``."""
    n_starts = len(n_runs)
    for b in range(idx.shape[0]):
        zs, fs = [], []
        for s in range(n_starts):
            n, mean, _ = binned_curve(F[s, :n_runs[s], :n_bins[s]], idx[b, s, :n_runs[s]])
            keep = n > 0
            zc, fc = z[s, :n_bins[s]][keep], mean[keep]
            ok = np.isfinite(fc)
            if ok.sum() < 2:
                val[b, :, s] = np.nan
            else:
                interp(v, zc[ok], fc[ok], np.nan, np.nan, val[b, :, s])
            zs.append(zc)
            fs.append(fc)
        for s in range(n_starts - 1):
            mis[b, s] = _mismatch(zs[s], fs[s], zs[s + 1], fs[s + 1])
