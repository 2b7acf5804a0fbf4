"""Force fluctuations: relative changes between steps and residual autocorrelation.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import relative_changes
>>> z, r = relative_changes(np.array([6.0, 4.0, 2.0]), np.array([10, 12, 6]))
>>> r
array([ 0.2, -0.5])
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from .force import MeanForce
from .runs import FLOOR_D, Z_MIN_D, by_size, select
from .stats import normal_quantile


def relative_changes(z, F):
    """``dF/F`` between consecutive steps of one run.

    Parameters
    ----------
    z, F : 1-D arrays
        Depths and forces of one run, in step order.

    Returns
    -------
    z : ndarray
        Depth ``z_k`` of the earlier step of each pair.
    dF_F : ndarray
        ``(F_{k+1} - F_k) / F_k``; NaN where ``F_k = 0``.
    """
    F = np.asarray(F, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(F[:-1] > 0, np.diff(F) / F[:-1], np.nan)
    return np.asarray(z, float)[:-1], r


class ResidualAutocorrelation:
    """Autocorrelation of force residuals against the ensemble mean, up to a lag.

    Each run's residual is ``(F_k - <F>(z_k)) / s(z_k)``, with ``<F>`` and
    the across-run standard deviation ``s`` of its size interpolated at the
    run's own depths; dividing by ``s`` keeps the deep steps, where forces
    and their fluctuations are large, from dominating. The autocorrelation
    at lag ``l`` is the mean of ``r_k r_{k+l}`` over all pairs within runs,
    over the mean of ``r_k^2``. For white noise it is about normal with
    variance ``1 / N_l``, ``N_l`` the number of pairs, hence the band
    ``+-z / sqrt(N_l)`` at the level ``level`` (``z`` = 1.96 at 95 %).

    Parameters
    ----------
    max_lag : int, default 20
    bin_width : float, default 2.0
        Bin width of the ensemble mean.
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window, see :func:`~tetrisdrag.analysis.runs.select`.
    level : float, default 0.95
        Level of the white-noise band.

    Attributes
    ----------
    lags : ndarray of int
        ``1 .. max_lag``.
    acf : ndarray
        Autocorrelation at each lag.
    band : ndarray
        Half-width ``z / sqrt(N_l)`` of the white-noise band at ``level`` (``z`` = 1.96
        at 95 %).
    n_pairs : ndarray of int
    residuals : list of ndarray
        Standardised residuals of each run (NaN where undefined).

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import ResidualAutocorrelation, Run
    >>> z, rng = 100.5 - 2.0 * np.arange(45), np.random.default_rng(0)
    >>> runs = [Run(z=z, F=rng.poisson(z**2 / 10), D=2) for _ in range(30)]
    >>> uncorrelated, p = ResidualAutocorrelation(max_lag=10).compute(runs).verdict()
    >>> uncorrelated
    True
    """

    def __init__(self, max_lag=20, bin_width=2.0, z_min_D=Z_MIN_D, floor_D=FLOOR_D, level=0.95):
        self.max_lag, self.bin_width = max_lag, bin_width
        self.z_min_D, self.floor_D, self.level = z_min_D, floor_D, level

    def compute(self, runs) -> "ResidualAutocorrelation":
        """Residuals and their pooled autocorrelation (needs >= 2 runs per size); returns self."""
        groups = by_size(select(runs, self.z_min_D, self.floor_D))
        self.residuals = []
        for D, group in groups.items():
            c = MeanForce(self.bin_width).compute(group).curves[D]
            sd = c.se * np.sqrt(c.n)
            ok = np.isfinite(sd) & (sd > 0)
            zc, mc, sc = c.z[ok], c.mean[ok], sd[ok]
            for run in group:
                inside = (run.z >= zc[0]) & (run.z <= zc[-1])
                res = (run.F - np.interp(run.z, zc, mc)) / np.interp(run.z, zc, sc)
                self.residuals.append(np.where(inside, res, np.nan))
        self.lags = np.arange(1, self.max_lag + 1)
        c0 = np.nanmean(np.concatenate(self.residuals) ** 2)
        sums, counts = np.zeros(self.max_lag), np.zeros(self.max_lag, dtype=np.int64)
        for r in self.residuals:
            for i, lag in enumerate(self.lags[self.lags < len(r)]):
                prod = r[:-lag] * r[lag:]
                sums[i] += np.nansum(prod)
                counts[i] += np.sum(~np.isnan(prod))
        with np.errstate(invalid="ignore", divide="ignore"):
            self.acf = sums / counts / c0
            self.band = normal_quantile(self.level) / np.sqrt(counts)
        self.n_pairs = counts
        return self

    def verdict(self, level=0.05):
        """Are the residuals uncorrelated?

        Under white noise each lag falls outside its 95 % band with
        probability 0.05; a one-sided binomial test of the number of lags
        outside against that rate decides. It counts exceedances, not their
        size: a correlation confined to one or two lags, however strong,
        passes when ``max_lag`` is large (with ``max_lag = 5`` it takes two
        lags out), so look at ``acf[0]`` too.

        Parameters
        ----------
        level : float, default 0.05
            Significance level of the binomial test.

        Returns
        -------
        uncorrelated : bool
            True unless the excess of lags outside the band is significant.
        p_value : float
        """
        outside = int(np.sum(np.abs(self.acf) > self.band))
        p = stats.binomtest(outside, len(self.lags), 0.05, alternative="greater").pvalue
        return bool(p >= level), float(p)
