"""Correlations in time within an ensemble of runs: pooled ACF, a portmanteau test, tau_int.

Several runs give several short series of one process.  Their
autocorrelation is pooled: each series is centred (and, for the ACF of a
statement about shapes, scaled) on its own, the lagged products are summed
over every series and divided by the summed squares, so no product spans
two runs.

Two statements about the force are tested with these:

- *no correlation between consecutive changes*: :func:`portmanteau`, a
  Box-Pierce statistic on the pooled ACF at chosen lags, each lag weighted
  by its own resolution (its number of pairs), against chi-squared;
- *no long-term memory*: :func:`integrated_time`, the integrated
  autocorrelation time with Sokal's self-consistent window; a memory that
  grows with the length of the runs shows as a ``tau`` that grows with it.

Examples
--------
>>> rng = np.random.default_rng(0)
>>> white = [rng.normal(size=400) for _ in range(20)]
>>> bool(portmanteau(white, lags=range(2, 11)).p_value > 0.01)
True
>>> round(integrated_time(white).tau, 1)
1.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats


def _prepared(series, scale: bool, center: bool = True) -> list[np.ndarray]:
    """The finite part of each series, centred if ``center`` (and scaled to unit variance
    if ``scale``)."""
    out = []
    for s in series:
        s = np.asarray(s, dtype=float)
        s = s[np.isfinite(s)]
        if len(s) < 2:
            continue
        if center:
            s = s - s.mean()
        sd = s.std()
        if scale:
            if sd == 0:
                continue
            s = s / sd
        out.append(s)
    return out


def pooled_acf(series, max_lag: int, scale: bool = True,
               center: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The autocorrelation of several series pooled, and the pairs behind each lag.

    Parameters
    ----------
    series : iterable of 1-D arrays
        One per run; non-finite entries are dropped (the series then closes
        up: drop them only where they are rare).
    max_lag : int
    scale : bool
        Scale each series to unit variance first (each run weighs by its
        length, not its variance).
    center : bool
        Remove each series' own mean first. Leave it off for residuals
        against an ensemble mean: they have mean zero already, and a run's
        own mean is part of its memory (removing it biases ``rho`` low by
        about ``tau / n`` at every lag of a run of ``n`` steps).

    Returns
    -------
    rho : ndarray, shape (max_lag + 1,)
        ``rho[0] = 1``; ``rho[l] = sum x_k x_{k+l} / sum x_k^2`` over all
        pairs within series.
    pairs : ndarray of int, shape (max_lag + 1,)
        The number of pairs at each lag (``pairs[0]`` is the number of points).

    Examples
    --------
    >>> rho, pairs = pooled_acf([np.array([1.0, -1, 1, -1]), np.array([2.0, -2])], 2)
    >>> rho.round(3), pairs
    (array([ 1.   , -0.667,  0.333]), array([6, 4, 2]))
    """
    if max_lag < 0:
        raise ValueError(f"max_lag must be >= 0, got {max_lag}")
    xs = _prepared(series, scale, center)
    num = np.zeros(max_lag + 1)
    pairs = np.zeros(max_lag + 1, dtype=np.int64)
    for x in xs:
        n = len(x)
        for lag in range(min(max_lag, n - 1) + 1):
            num[lag] += x[: n - lag] @ x[lag:]
            pairs[lag] += n - lag
    with np.errstate(invalid="ignore", divide="ignore"):
        return num / num[0], pairs


@dataclass(frozen=True)
class Portmanteau:
    """A Box-Pierce test of the pooled ACF at ``lags`` against white noise.

    Attributes
    ----------
    lags : tuple of int
    rho : ndarray
        The pooled ACF at ``lags``.
    resolution : ndarray
        Its standard deviation for white noise at each lag,
        ``sqrt(pairs_l) / n`` (``n`` points in all).
    statistic : float
        ``Q = sum (rho_l / resolution_l)^2``, chi-squared with ``len(lags)``
        degrees of freedom for white noise.
    p_value : float
    effect : float
        The largest ``|rho_l|``: how large a correlation is, whatever its
        significance.
    """

    lags: tuple
    rho: np.ndarray
    resolution: np.ndarray
    statistic: float
    p_value: float
    effect: float

    @property
    def dof(self) -> int:
        return len(self.lags)


def portmanteau(series, lags=range(2, 11), scale: bool = True) -> Portmanteau:
    """Test that the pooled ACF of ``series`` vanishes at ``lags``.

    Each lag is weighed by its own resolution: with ``n`` points and
    ``pairs_l`` pairs at lag ``l``, a white series gives ``rho_l`` of mean
    about 0 and variance ``pairs_l / n^2`` (for one long series this is
    Box and Pierce's ``1 / n``; Ljung and Box's small-sample factor
    ``(n + 2) / (n - l)`` is of the same order).

    Parameters
    ----------
    series : iterable of 1-D arrays
    lags : iterable of int
        Lags >= 1 to test (the changes of a white force correlate at lag 1
        by construction, so a statement about changes tests lags >= 2).
    scale : bool
        See :func:`pooled_acf`.
    """
    lags = tuple(int(lag) for lag in lags)
    if not lags or min(lags) < 1:
        raise ValueError(f"lags must be >= 1, got {lags}")
    rho, pairs = pooled_acf(series, max(lags), scale)
    r = rho[list(lags)]
    res = np.sqrt(pairs[list(lags)]) / pairs[0]
    q = float(np.nansum((r / res) ** 2))
    return Portmanteau(lags, r, res, q, float(stats.chi2.sf(q, len(lags))),
                       float(np.nanmax(np.abs(r))))


#: Sokal's window factor: the window ``M`` is the smallest with ``M >= SOKAL_C tau(M)``.
SOKAL_C = 5.0


@dataclass(frozen=True)
class IntegratedTime:
    """The integrated autocorrelation time of an ensemble of series.

    Attributes
    ----------
    tau : float
        ``1 + 2 sum_{l=1}^{window} rho_l``, in steps.
    window : int
        Sokal's self-consistent window: the smallest ``M >= c tau(M)``.
    converged : bool
        False if no window up to the longest lag satisfied it; ``tau`` is
        then the value at the longest lag, a lower bound where ``rho`` stays
        positive.
    """

    tau: float
    window: int
    converged: bool


def integrated_time(series, c: float = SOKAL_C, max_lag: int | None = None,
                    scale: bool = False, center: bool = True) -> IntegratedTime:
    """Integrated autocorrelation time with Sokal's window (as emcee's ``integrated_time``).

    Parameters
    ----------
    series : iterable of 1-D arrays
        One per run, e.g. a run's force residual ``F - <F>(z)``.
    c : float
        Window factor: the window ``M`` is the smallest with ``M >= c tau(M)``.
    max_lag : int, optional
        Longest lag (default: a quarter of the longest series).
    scale : bool
        See :func:`pooled_acf`; off by default, so each series counts with
        its variance, as the pooled estimator of an ensemble of chains does.
    center : bool
        See :func:`pooled_acf`.
    """
    if not c > 0:
        raise ValueError(f"c must be > 0, got {c}")
    lengths = [len(np.asarray(s)) for s in series]
    if max_lag is None:
        max_lag = max(1, max(lengths, default=4) // 4)
    rho, _ = pooled_acf(series, max_lag, scale, center)
    taus = 2.0 * np.cumsum(rho) - 1.0
    ok = np.arange(len(taus)) >= c * taus
    if ok.any():
        m = int(np.argmax(ok))
        return IntegratedTime(float(taus[m]), m, True)
    return IntegratedTime(float(taus[-1]), max_lag, False)
