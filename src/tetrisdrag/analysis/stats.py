"""The statistics of the analysis, in one place: resampling over runs and its intervals.

A run is the unit of independence: every interval comes from resampling
whole runs with replacement. The resampling is
:func:`scipy.stats.bootstrap` over run indices, drawn once for every depth
(a ``(n_boot, n_runs)`` matrix from one generator call), and a statistic
is evaluated on all resamples at once. Paired resampling (groups that
share their seeds) draws one index matrix for every group. The interval
is the percentile interval (NaN samples left out) or scipy's BCa, at the
level of :class:`~.config.AnalysisConfig` (``level``, ``interval``).

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis.stats import bootstrap, resampled_means
>>> F = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, np.nan]])    # 3 runs, 2 depths
>>> lo, hi = bootstrap(lambda idx: resampled_means(F, idx), 3, n_boot=200, seed=0)
>>> bool(lo[0] < 3.0 < hi[0]), bool(lo[1] <= 3.0 <= hi[1])
(True, True)
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import stats as _stats

from .errors import AnalysisError

#: The interval methods :func:`bootstrap` knows.
METHODS = ("percentile", "BCa")


def resample_runs(n_runs: int, n_boot: int, seed) -> np.ndarray:
    """``(n_boot, n_runs)`` run indices drawn with replacement, in one draw.

    ``seed`` is an int or a :class:`numpy.random.Generator`; the draws are
    those of ``n_boot`` successive ``integers(n_runs, size=n_runs)`` calls.
    """
    rng = np.random.default_rng(seed)
    return rng.integers(n_runs, size=(n_boot, n_runs))


def counts(idx: np.ndarray, n_runs: int) -> np.ndarray:
    """How often each run is drawn in each resample: ``(n_boot, n_runs)``."""
    idx = np.atleast_2d(idx)
    rows = np.repeat(np.arange(idx.shape[0]), idx.shape[1])
    out = np.zeros((idx.shape[0], n_runs))
    np.add.at(out, (rows, idx.ravel()), 1.0)
    return out


def resampled_means(values: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Mean over the drawn runs of ``values`` (``(n_runs, m)``, NaN = no value) for each
    resample in ``idx`` (``(n_boot, n_runs)``): ``(n_boot, m)``, NaN where no drawn run
    has a value. One matrix product for every resample and column."""
    values = np.asarray(values, float)
    have = ~np.isnan(values)
    c = counts(idx, values.shape[0])
    n = c @ have
    with np.errstate(invalid="ignore", divide="ignore"):
        return (c @ np.where(have, values, 0.0)) / np.where(n > 0, n, np.nan)


def percentile_interval(samples, level: float, axis: int = 0) -> np.ndarray:
    """``(2, ...)``: the central ``level`` percentile interval of ``samples`` over ``axis``,
    NaN samples left out (NaN where every sample is NaN)."""
    q = 50 * (1 - level)
    return nan_percentiles(samples, [q, 100 - q], axis)


def nan_percentiles(samples, q, axis: int = 0) -> np.ndarray:
    """``numpy.nanpercentile(samples, q, axis)`` for a sequence ``q``, to the last bit: one
    ``numpy.percentile`` over the columns without a NaN sample (numpy's nanpercentile
    goes column by column), nanpercentile over the others."""
    samples = np.moveaxis(np.asarray(samples, float), axis, 0)
    flat = samples.reshape(len(samples), -1)
    shape = (len(q),) + samples.shape[1:]
    if not len(flat):
        return np.full(shape, np.nan)
    out = np.percentile(flat, q, axis=0)
    gaps = np.isnan(flat).any(axis=0)
    if gaps.any():
        with warnings.catch_warnings():  # depths outside a group's window: NaN in every one
            warnings.simplefilter("ignore", RuntimeWarning)
            out[:, gaps] = np.nanpercentile(flat[:, gaps], q, axis=0)
    return out.reshape(shape)


def bootstrap(statistic, n_runs: int, *, n_boot: int, seed, level: float = 0.95,
              method: str = "percentile", samples: bool = False):
    """The interval of ``statistic`` over resamples of ``n_runs`` runs.

    Parameters
    ----------
    statistic : callable
        ``statistic(idx)`` of an index array ``(k, n_runs)`` returns the
        statistic of each of the ``k`` resamples, ``(k, ...)``.
    n_runs, n_boot : int
    seed : int or Generator
    level : float
        Confidence level of the interval.
    method : {"percentile", "BCa"}
        ``percentile`` leaves NaN samples out; ``BCa`` is scipy's.
    samples : bool
        Also return the resampled statistic ``(n_boot, ...)``.

    Returns
    -------
    (lo, hi) arrays, and the samples if asked for.
    """
    if method not in METHODS:
        raise AnalysisError(f"interval method must be one of {', '.join(METHODS)}, got "
                            f"{method!r}")

    def vectorised(idx, axis=-1):
        out = np.asarray(statistic(np.atleast_2d(idx)), float)
        return np.moveaxis(out, 0, -1) if np.ndim(idx) > 1 else out[0]

    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.simplefilter("ignore")          # degenerate or NaN resamples: handled below
        res = _stats.bootstrap((np.arange(n_runs),), vectorised, n_resamples=n_boot,
                               vectorized=True, confidence_level=level,
                               method="percentile" if method == "percentile" else "BCa",
                               random_state=np.random.default_rng(seed))
    boot = np.moveaxis(np.asarray(res.bootstrap_distribution), -1, 0)
    if method == "percentile":
        lo, hi = percentile_interval(boot, level)
    else:
        lo, hi = np.asarray(res.confidence_interval.low), np.asarray(res.confidence_interval.high)
    return (lo, hi, boot) if samples else (lo, hi)


def slope(x, y) -> float:
    """The least-squares slope of ``y`` on ``x`` (``np.polyfit(x, y, 1)[0]``, equal to
    rounding, without a matrix solve: a bootstrap takes it thousands of times)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    dx = x - x.mean()
    return float(dx @ (y - y.mean()) / (dx @ dx))


def row_slopes(x, Y) -> np.ndarray:
    """The least-squares slope of each row of ``Y`` on ``x``, over the row's finite points
    (NaN with fewer than two), all rows at once: :func:`slope` of each row's points
    (``np.polyfit``'s to rounding)."""
    ok = np.isfinite(Y)
    n = ok.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        dx = np.where(ok, x - np.where(ok, x, 0.0).sum(axis=1, keepdims=True) / n, 0.0)
        dy = np.where(ok, Y - np.where(ok, Y, 0.0).sum(axis=1, keepdims=True) / n, 0.0)
        slopes = (dx * dy).sum(axis=1) / (dx * dx).sum(axis=1)
    return np.where(n[:, 0] >= 2, slopes, np.nan)


def interval_phrase(level: float, method: str = "percentile", over: str = "runs",
                    what: str = "intervals") -> str:
    """How intervals were formed, as a caption or a table states it.

    Parameters
    ----------
    level : float
        Their confidence level.
    method : {"percentile", "BCa"}
        How :func:`bootstrap` formed them.
    over : str
        What was resampled (``"runs"``, ``"seeds"``: seeds shared by every group).
    what : str
        What shows them (``"bands"``, ``"error bars"``).

    Examples
    --------
    >>> interval_phrase(0.9, "BCa", what="bands")
    'bands: 90 % BCa bootstrap over runs'
    """
    if method not in METHODS:
        raise AnalysisError(f"interval method must be one of {', '.join(METHODS)}, got "
                            f"{method!r}")
    return f"{what}: {100 * level:g} % {method} bootstrap over {over}"


def normal_quantile(level: float) -> float:
    """The two-sided standard normal quantile of ``level`` (1.96 at 95 %)."""
    return float(_stats.norm.ppf(0.5 + level / 2))


def interpolate(x, xp, yp, vp):
    """Linear interpolation of values ``yp`` with variances ``vp`` at ``x`` (``xp`` sorted)."""
    i = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, len(xp) - 2)
    t = (x - xp[i]) / (xp[i + 1] - xp[i])
    return (1 - t) * yp[i] + t * yp[i + 1], (1 - t) ** 2 * vp[i] + t**2 * vp[i + 1]


def value_at(x, xp, yp, vp=None):
    """A curve's value (and its standard error) at ``x`` by linear interpolation; NaN
    outside the curve or with fewer than two finite points."""
    xp, yp = np.asarray(xp, float), np.asarray(yp, float)
    ok = np.isfinite(xp) & np.isfinite(yp)
    xp, yp = xp[ok], yp[ok]
    if len(xp) < 2 or not (xp[0] <= x <= xp[-1]):
        return np.nan, np.nan
    vp = np.zeros(len(xp)) if vp is None else np.nan_to_num(np.asarray(vp, float)[ok], nan=0.0)
    m, v = interpolate(np.array([x]), xp, yp, vp)
    return float(m[0]), float(np.sqrt(v[0]))


def group_means(groups, n_boot: int, seed) -> list:
    """Resampled means of independent groups of runs, each drawn on its own.

    ``groups`` is a sequence of ``(n_runs_g, m)`` arrays (NaN = no value);
    returns, per group, its ``(n_boot, m)`` resampled means
    (:func:`resampled_means`), the groups' indices drawn one after another
    from one generator. Groups of different parameters share no bed, so
    their resamples are independent even where their seeds coincide.

    >>> a, b = group_means([np.ones((3, 2)), np.zeros((5, 2))], n_boot=4, seed=0)
    >>> a.shape, b.shape, float(a.mean()), float(b.mean())
    ((4, 2), (4, 2), 1.0, 0.0)
    """
    rng = np.random.default_rng(seed)
    return [resampled_means(g, resample_runs(len(g), n_boot, rng)) for g in groups]
