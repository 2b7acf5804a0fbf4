"""Data collapse ``F / D^a`` versus ``z / D^b`` and its quality.

The quality of a collapse is a chi-square per point between curves: for
each pair of sizes, both curves are linearly interpolated (with error
propagation) onto the union of their abscissae inside their common range,
and ``(y1 - y2)^2 / (se1^2 + se2^2)`` is averaged over all pairs' points.
About 1 means the curves agree within their errors; much larger means
they do not collapse.

Note that a pure power law ``F = c z^lambda`` collapses for every
``a = lambda * b``: only a scaling function that is not a power law (such
as ``c1 D z + c2 z^2``) pins ``(a, b)`` down, and the confidence
intervals of :meth:`Collapse.fit_exponents` then show that degeneracy.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Collapse, Run
>>> rng = np.random.default_rng(0)
>>> def run(D):
...     z = 20.0 * D - 2.0 * np.arange(10 * D)
...     return Run(z=z, F=rng.poisson(D * z + 0.1 * z**2), D=D)
>>> col = Collapse(a=2, b=1).compute([run(D) for D in (2, 4, 8) for _ in range(10)])
>>> bool(col.quality < 2)
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from .force import ForceCurve, MeanForce
from .runs import FLOOR_D, Z_MIN_D, select
from ._kernels import collapse_chi2
from .stats import percentile_interval, resample_runs

_NM = {"xatol": 1e-5, "fatol": 1e-7}


def _packed(curves: dict[int, ForceCurve]) -> tuple:
    """The curves' points with an error, end to end: ``(z, mean, se, start, sizes)``, size
    ``k``'s points at ``start[k]:start[k + 1]`` (what :func:`collapse_chi2` reads)."""
    parts = []
    for c in curves.values():
        ok = np.isfinite(c.se) & (c.se > 0)
        parts.append((c.z[ok], c.mean[ok], c.se[ok]))
    start = np.cumsum([0] + [len(p[0]) for p in parts])
    z, y, se = (np.concatenate([p[i] for p in parts]).astype(np.float64) if parts
                else np.empty(0) for i in range(3))
    return z, y, se, start.astype(np.int64), np.array(list(curves), dtype=np.float64)


def _quality(packed, a, b, d0, min_overlap=3):
    """:func:`collapse_quality` of curves already :func:`_packed`: ``(quality, per pair)``,
    the pairs in order of ``curves``, NaN where a pair does not overlap."""
    n = len(packed[4])
    pair = np.empty(n * (n - 1) // 2)
    q = collapse_chi2(*packed, float(a), float(b), float(d0), int(min_overlap), pair)
    return q, pair


def collapse_quality(curves: dict[int, ForceCurve], a=2.0, b=1.0, d0=0.0, min_overlap=3):
    """Chi-square per point of the collapse of ``curves`` (see module docstring).

    Parameters
    ----------
    curves : dict of int to ForceCurve
        Binned mean force per size, e.g. :attr:`MeanForce.curves`.
    a, b : float
        Exponents of the rescaling ``F / (D + d0)^a`` versus ``z / (D + d0)^b``.
    d0 : float
        Shift of the effective size.
    min_overlap : int
        Pairs with fewer common points are left out.

    Returns
    -------
    quality : float
        Pooled chi-square per point, NaN if no pair overlaps.
    pairs : dict of (int, int) to float
        Chi-square per point of each overlapping pair.
    """
    q, per_pair = _quality(_packed(curves), a, b, d0, min_overlap)
    sizes = list(curves)
    keys = [(D1, D2) for i, D1 in enumerate(sizes) for D2 in sizes[i + 1:]]
    return float(q), {k: float(c) for k, c in zip(keys, per_pair) if not np.isnan(c)}


@dataclass(frozen=True)
class ExponentFit:
    """Best collapse exponents with bootstrap percentile intervals.

    Attributes
    ----------
    a, b : float
        Exponents minimising the collapse quality.
    a_ci, b_ci : tuple of float
        Percentile confidence intervals over bootstrap resamples of runs.
    quality : float
        Collapse quality at ``(a, b)``.
    samples : ndarray, shape (n_boot, 2)
        Bootstrap estimates of ``(a, b)``.
    """

    a: float
    b: float
    a_ci: tuple
    b_ci: tuple
    quality: float
    samples: np.ndarray = field(repr=False)


class Collapse:
    """Rescale ``F / (D + d0)^a`` versus ``z / (D + d0)^b`` and measure the collapse.

    Parameters
    ----------
    a, b : float, default 2, 1
        Rescaling exponents (volume ``D^2`` and length ``D``).
    d0 : float, default 0
        Shift of the effective size ``D + d0``.
    bin_width : float, default 2.0
        Depth bin width of the underlying :class:`MeanForce`.
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window, see :func:`~tetrisdrag.analysis.runs.select`.
    n_boot : int, default 200
        Bootstrap resamples of runs (within each size) for the intervals.
    ci : float, default 0.95
        Confidence level of the intervals.
    seed : int, default 0
        Seed of the bootstrap.

    Attributes
    ----------
    sizes : list of int
    curves : dict of int to ForceCurve
        Unscaled binned curves inside the depth window.
    x, y, se : dict of int to ndarray
        Rescaled depth, force and force error per size.
    quality : float
        Chi-square per point of the collapse (about 1 when it holds).
    pair_quality : dict of (int, int) to float
        The same for each pair of sizes.
    """

    def __init__(self, a=2.0, b=1.0, d0=0.0, bin_width=2.0, z_min_D=Z_MIN_D,
                 floor_D=FLOOR_D, n_boot=200, ci=0.95, seed=0):
        self.a, self.b, self.d0 = float(a), float(b), float(d0)
        self.bin_width, self.z_min_D, self.floor_D = bin_width, z_min_D, floor_D
        self.n_boot, self.ci, self.seed = n_boot, ci, seed

    def compute(self, runs) -> "Collapse":
        """Bin the runs inside the depth window and rescale them; returns self."""
        self._mf = MeanForce(self.bin_width).compute(select(runs, self.z_min_D, self.floor_D))
        self.curves = self._mf.curves
        self.sizes = self._mf.sizes
        self._evaluate()
        return self

    def _evaluate(self):
        s = {D: float(D) + self.d0 for D in self.sizes}
        self.x = {D: c.z / s[D] ** self.b for D, c in self.curves.items()}
        self.y = {D: c.mean / s[D] ** self.a for D, c in self.curves.items()}
        self.se = {D: c.se / s[D] ** self.a for D, c in self.curves.items()}
        self.quality, self.pair_quality = collapse_quality(self.curves, self.a, self.b, self.d0)

    def _resamples(self):
        """Yield bootstrap replicates of ``curves``, resampling runs within each size."""
        rng = np.random.default_rng(self.seed)
        for _ in range(self.n_boot):
            yield {D: b.curve(resample_runs(len(b.F), 1, rng)[0])
                   for D, b in self._mf.binned.items()}

    def _interval(self, samples):
        """Percentile interval(s) of bootstrap samples, as tuples of floats."""
        lo, hi = percentile_interval(samples, self.ci)
        return (float(lo), float(hi)) if np.ndim(lo) == 0 else list(zip(lo.tolist(), hi.tolist()))

    def fit_exponents(self) -> ExponentFit:
        """Find ``(a, b)`` minimising the quality, with bootstrap intervals.

        The minimum is found by Nelder-Mead from the current ``(a, b)``,
        restarted until it stops improving. The interval is the percentile
        interval of the minimisers over ``n_boot`` resamples of runs (with
        replacement, within each size), which keeps the correlations the
        interpolation induces between points, unlike a chi-square-profile
        criterion. It needs a few tens of runs per size: on synthetic data
        its 95 % interval covered the truth in 20 of 20 trials with 36 runs
        per size, but in only about 3 of 4 with 12 (small-sample
        bootstraps underestimate the spread).

        Returns
        -------
        ExponentFit
        """
        def fit(curves, start):
            packed = _packed(curves)

            def f(p):
                return _quality(packed, p[0], p[1], self.d0)[0]

            best = optimize.minimize(f, start, method="Nelder-Mead", options=_NM)
            # The valley along a = lambda * b is narrow and Nelder-Mead stalls in
            # it; restarting with a fresh simplex from the last point walks on.
            for _ in range(10):
                res = optimize.minimize(f, best.x, method="Nelder-Mead", options=_NM)
                if best.fun - res.fun < 1e-6:
                    break
                best = res
            return best.x, best.fun

        best, q = fit(self.curves, [self.a, self.b])
        samples = np.array([fit(c, best)[0] for c in self._resamples()])
        a_ci, b_ci = self._interval(samples)
        return ExponentFit(float(best[0]), float(best[1]), a_ci, b_ci, float(q), samples)

    def onset(self, threshold: float = 2.0):
        """Smallest ``D`` from which on the collapse holds.

        Sizes are dropped from the smallest up, one at a time, until the
        quality of the remaining ones (at least two) is at most ``threshold``.

        Parameters
        ----------
        threshold : float, default 2.0
            Largest acceptable chi-square per point.

        Returns
        -------
        D_onset : int or None
            The smallest size kept when the collapse first holds, ``None``
            if it never does.
        qualities : dict of int to float
            Quality of the sizes ``>= D`` for each candidate smallest ``D``.
        """
        qualities = {}
        for i, D in enumerate(self.sizes[:-1]):
            sub = {d: self.curves[d] for d in self.sizes[i:]}
            qualities[D] = collapse_quality(sub, self.a, self.b, self.d0)[0]
        onset = next((D for D, q in qualities.items() if q <= threshold), None)
        return onset, qualities


class EffectiveSizeCollapse(Collapse):
    """Collapse in the effective size ``D + d0`` with ``d0`` fitted at fixed ``(a, b)``.

    Parameters
    ----------
    d0_bounds : tuple of float, optional
        Search range of ``d0``; by default ``(-0.9 * min(D), max(D))``, so
        every effective size stays positive.
    **kwargs
        As for :class:`Collapse` (``d0`` is the fit's result, not a parameter).

    Attributes
    ----------
    d0 : float
        Fitted shift; the rescaled ``x, y, se`` and ``quality`` use it.
    d0_ci : tuple of float
        Bootstrap percentile interval of ``d0``.

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import EffectiveSizeCollapse, Run
    >>> rng = np.random.default_rng(1)
    >>> def run(D, d0=1.0):
    ...     z = 20.0 * D - 2.0 * np.arange(10 * D)
    ...     return Run(z=z, F=rng.poisson((D + d0) * z + 0.1 * z**2), D=D)
    >>> col = EffectiveSizeCollapse(n_boot=20).compute(
    ...     [run(D) for D in (2, 4, 8) for _ in range(10)])
    >>> bool(col.d0_ci[0] < 1.0 < col.d0_ci[1])
    True
    """

    def __init__(self, d0_bounds=None, **kwargs):
        super().__init__(**kwargs)
        self.d0_bounds = d0_bounds

    def compute(self, runs) -> "EffectiveSizeCollapse":
        """Bin the runs, fit ``d0`` and its interval, rescale; returns self."""
        self.d0 = 0.0
        super().compute(runs)
        bounds = self.d0_bounds or (-0.9 * min(self.sizes), float(max(self.sizes)))

        def fit(curves):
            packed = _packed(curves)
            return optimize.minimize_scalar(lambda d: _quality(packed, self.a, self.b, d)[0],
                                            bounds=bounds, method="bounded").x

        self.d0 = float(fit(self.curves))
        self.d0_ci = self._interval(np.array([fit(c) for c in self._resamples()]))
        self._evaluate()
        return self
