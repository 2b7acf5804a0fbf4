"""Force fluctuations as the paper measures them, and the force's decomposition.

The paper's Fig. 4 shows ``dF/F = (F_{k+1} - F_k) / F_k`` between consecutive
upward moves and calls its correlation function "essentially trivial".
:class:`RelativeChangeACF` measures that function, pooled over runs.

A differenced series cannot see a slowly varying part of the force, so
:class:`ForceDecomposition` writes each run as

    ``F_k = <F>(z_k) + s_k + e_k``,

the ensemble mean at the run's depth, a slow per-run deviation ``s`` and a
step-to-step noise ``e``. The slow part's correlation length comes from
the autocorrelation of the residual ``F - <F>`` at lags >= 1, fitted by
``A exp(-l / xi)``: for a white ``e`` independent of ``s`` that is exact,
with ``A`` the slow part's share of the residual variance. The noise is
the residual minus its centred running mean over ``smooth`` steps; its
autocorrelation is compared with the one white noise has after the same
filter (not zero: the running mean takes ``1/smooth`` of each value
away), within the 95 % band of ``N`` pairs.

Uncorrelated step noise on a smooth trend gives ``dF`` an autocorrelation
of exactly ``-1/2`` at lag 1 and 0 beyond (differencing white noise);
:func:`white_difference_acf` returns that reference.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.stepnoise import RelativeChangeACF
>>> rng = np.random.default_rng(1)
>>> z = 200.5 - 2.0 * np.arange(90)
>>> runs = [Run(z=z, F=rng.poisson(z**2 / 4), D=4) for _ in range(100)]
>>> plain = RelativeChangeACF(max_lag=5).compute(runs)
>>> bool(np.all(plain.acf[1:] > 0.1))      # the trend of dF/F's mean correlates every lag
True
>>> acf = RelativeChangeACF(max_lag=5, detrend=True).compute(runs)
>>> bool(abs(acf.acf[0] + 0.5) < 0.05), bool(np.all(np.abs(acf.acf[1:]) < 0.05))
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from .errors import AnalysisError
from .fluctuations import ResidualAutocorrelation, relative_changes
from .force import MeanForce
from .runs import FLOOR_D, Z_MIN_D, as_runs, by_size, select
from .stats import normal_quantile, percentile_interval, resample_runs


def white_difference_acf(max_lag: int) -> np.ndarray:
    """Autocorrelation at lags ``1..max_lag`` of the differences of white noise.

    ``-1/2`` at lag 1, 0 beyond.
    """
    out = np.zeros(max_lag)
    out[0] = -0.5
    return out


def _lag_sums(x: np.ndarray, max_lag: int) -> np.ndarray:
    """Per lag ``l``: sums ``[x_k x_{k+l}, x_k, x_{k+l}, count]`` over the pairs with no NaN."""
    out = np.zeros((max_lag, 4))
    for i, lag in enumerate(range(1, min(max_lag, len(x) - 1) + 1)):
        a, b = x[:-lag], x[lag:]
        ok = ~(np.isnan(a) | np.isnan(b))
        a, b = a[ok], b[ok]
        out[i] = (np.sum(a * b), np.sum(a), np.sum(b), len(a))
    return out


@dataclass(frozen=True)
class _Pool:
    """A series' moments and per-lag sums, additive over runs (so runs resample cheaply)."""

    moments: np.ndarray  # (n_runs, 3): sum x, sum x^2, count
    lags: np.ndarray     # (n_runs, max_lag, 4), see _lag_sums

    @classmethod
    def of(cls, series, max_lag):
        mom = np.array([[np.nansum(x), np.nansum(x * x), np.sum(~np.isnan(x))] for x in series])
        return cls(mom.reshape(-1, 3), np.array([_lag_sums(x, max_lag) for x in series]))

    def acf(self, rows=None):
        """Autocorrelation about the pool's mean, and the pairs per lag, of the runs ``rows``
        (indices; a ``(k, n)`` array of them gives each row's, ``(k, max_lag)`` each)."""
        m = self.moments if rows is None else self.moments[rows]
        g = self.lags if rows is None else self.lags[rows]
        s, s2, n = np.moveaxis(m.sum(axis=-2), -1, 0)[..., None]
        mu = s / n
        c0 = s2 / n - mu * mu
        p, a, b, cnt = np.moveaxis(g.sum(axis=-3), -1, 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            cov = (p - mu * (a + b) + cnt * mu * mu) / cnt
            return cov / c0, cnt.astype(np.int64)


def _bootstrap(pool: _Pool, n_boot: int, ci: float, seed: int):
    """The pool's autocorrelation's interval over resamples of its runs, all at once."""
    with np.errstate(invalid="ignore", divide="ignore"):  # a lag no resampled run reaches
        samples = pool.acf(resample_runs(len(pool.moments), n_boot, seed))[0]
    return percentile_interval(samples, ci)


class RelativeChangeACF:
    """Pooled autocorrelation of ``dF/F`` at lags ``1..max_lag``, over runs.

    Each run keeps its steps with ``z_min_D D <= z <= h_s - (2 + floor_D) D``
    (:func:`~tetrisdrag.analysis.runs.select`); its ``dF/F`` is taken
    between consecutive kept steps with ``F_k > 0``. The pool's mean is
    removed, and products are summed over the pairs within runs only.

    Parameters
    ----------
    max_lag : int, default 10
    z_min_D, floor_D : float, default 2.0, 2.0
    n_boot : int, default 200
        Resamples of runs for the percentile intervals.
    ci : float, default 0.95
    seed : int, default 0
    detrend : bool, default False
        Subtract from each ``dF/F`` the relative change of the size's
        ensemble mean between the same two depths, ``(<F>(z_{k+1}) -
        <F>(z_k)) / <F>(z_k)``. ``dF/F`` has a mean that depends on depth
        (about ``-2 lambda / z`` for ``F ~ z^lambda``); removing one pooled
        mean leaves that trend in, and it correlates every lag.

    Attributes
    ----------
    lags : ndarray of int
    acf : ndarray
    ci_low, ci_high : ndarray
        Bootstrap interval of ``acf`` over runs.
    band : ndarray
        ``z / sqrt(N_l)``: the white-noise band of ``N_l`` pairs at the level ``ci``
        (``z`` = 1.96 at 95 %).
    n_pairs : ndarray of int
    n_runs : int
    reference : ndarray
        :func:`white_difference_acf`, what white step noise on a smooth
        trend gives.
    """

    def __init__(self, max_lag=10, z_min_D=Z_MIN_D, floor_D=FLOOR_D, n_boot=200, ci=0.95,
                 seed=0, detrend=False):
        if max_lag < 1:
            raise AnalysisError("max_lag must be >= 1")
        self.max_lag, self.z_min_D, self.floor_D = max_lag, z_min_D, floor_D
        self.n_boot, self.ci, self.seed = n_boot, ci, seed
        self.detrend = detrend

    def compute(self, runs) -> "RelativeChangeACF":
        """The pooled autocorrelation and its intervals; returns self."""
        series = change_series(runs, self.z_min_D, self.floor_D, self.detrend)
        if not series:
            raise AnalysisError("no run has two steps in the depth window")
        pool = _Pool.of(series, self.max_lag)
        self.lags = np.arange(1, self.max_lag + 1)
        self.acf, self.n_pairs = pool.acf()
        with np.errstate(divide="ignore"):
            self.band = normal_quantile(self.ci) / np.sqrt(self.n_pairs)
        self.ci_low, self.ci_high = _bootstrap(pool, self.n_boot, self.ci, self.seed)
        self.n_runs = len(series)
        self.reference = white_difference_acf(self.max_lag)
        return self


def change_series(runs, z_min_D=Z_MIN_D, floor_D=FLOOR_D, detrend=False) -> list:
    """Each run's ``dF/F`` in its depth window (as :class:`RelativeChangeACF` pools them),
    less the relative change of its size's ensemble mean if ``detrend``."""
    series = []
    for group in by_size(select(runs, z_min_D, floor_D)).values():
        group = [r for r in group if len(r.z) > 1]
        trend = _mean_curve(group) if detrend and len(group) > 1 else None
        for r in group:
            d = relative_changes(r.z, r.F)[1]
            if trend is not None:
                m = trend(r.z)
                with np.errstate(invalid="ignore", divide="ignore"):
                    d = d - np.diff(m) / m[:-1]
            series.append(d)
    return series


def _mean_curve(runs):
    """``<F>`` of ``runs`` as a function of depth (NaN outside the binned range)."""
    c = MeanForce(2.0).compute(runs).curves[runs[0].D]
    return lambda z: np.interp(z, c.z, c.mean, left=np.nan, right=np.nan)


def moving_average(x: np.ndarray, width: int) -> np.ndarray:
    """Centred running mean over ``width`` (odd) steps, the window shrunk at the ends."""
    if width < 1 or width % 2 == 0:
        raise AnalysisError(f"width must be odd and >= 1, got {width}")
    h = width // 2
    c = np.concatenate([[0.0], np.cumsum(x)])
    i = np.arange(len(x))
    lo, hi = np.maximum(i - h, 0), np.minimum(i + h + 1, len(x))
    return (c[hi] - c[lo]) / (hi - lo)


def filtered_white_acf(width: int, max_lag: int) -> np.ndarray:
    """Autocorrelation at lags ``1..max_lag`` of ``e - moving_average(e, width)``, ``e`` white.

    That of the filter's kernel ``delta - box / width`` (away from a run's
    ends): negative up to lag ``width // 2``, positive up to ``width - 1``,
    0 beyond.
    """
    h = -np.ones(width) / width
    h[width // 2] += 1.0
    full = np.correlate(h, h, mode="full")[width - 1:]
    out = np.zeros(max_lag)
    n = min(max_lag, width - 1)
    out[:n] = full[1:n + 1] / full[0]
    return out


def _exp_fit(lags, acf, n_pairs):
    """``A``, ``xi`` of ``acf ~ A exp(-lag / xi)``, weighted by the pairs behind each lag.

    ``(0, nan)`` when the first lag is not positive.
    """
    ok = np.isfinite(acf) & (n_pairs > 0)
    if ok.sum() < 2 or acf[ok][0] <= 0:
        return 0.0, np.nan  # no positive correlation: no slow part to measure
    w = np.sqrt(n_pairs[ok])

    def resid(p):
        return w * (p[0] * np.exp(-lags[ok] / p[1]) - acf[ok])

    fit = optimize.least_squares(resid, [acf[ok][0], 5.0], bounds=([0, 1e-3], [1.5, 1e6]))
    return float(fit.x[0]), float(fit.x[1])


@dataclass(frozen=True)
class SizeDecomposition:
    """The decomposition of one size's runs, see :class:`ForceDecomposition`.

    Attributes
    ----------
    residual_acf : ndarray
        Autocorrelation of the standardised residual at lags ``1..max_lag``.
    slow_fraction : float
        ``A``: the slow part's share of the residual variance (the noise
        has ``1 - A``).
    xi_steps, xi_z_D : float
        Correlation length of the slow part, in steps and in ``z / D`` (a
        step moves the object 2 rows).
    noise_acf, noise_band : ndarray
        Autocorrelation of ``e`` at lags ``1..noise_lags`` and its 95 %
        white-noise band.
    noise_white : ndarray
        :func:`filtered_white_acf`: what white noise gives after the filter.
    n_runs : int
    """

    residual_acf: np.ndarray
    slow_fraction: float
    xi_steps: float
    xi_z_D: float
    noise_acf: np.ndarray
    noise_band: np.ndarray
    noise_white: np.ndarray
    n_runs: int

    @property
    def noise_excess(self) -> np.ndarray:
        """``|noise_acf - noise_white|``: the noise's correlation beyond the filter's."""
        return np.abs(self.noise_acf - self.noise_white)


class ForceDecomposition:
    """``F_k = <F>(z_k) + s_k + e_k`` per size: the slow per-run deviation and the step noise.

    The residuals are :class:`ResidualAutocorrelation`'s, ``F - <F>`` over
    the across-run standard deviation at the same depth, in the same depth
    window.

    Parameters
    ----------
    max_lag : int, default 60
        Lags of the residual autocorrelation fitted for the slow part.
    noise_lags : int, default 10
        Lags of the noise's autocorrelation.
    smooth : int, default 9
        Width (steps, odd) of the running mean that estimates ``s_k``.
    z_min_D, floor_D : float, default 2.0, 2.0

    Attributes
    ----------
    lags : ndarray of int
        ``1..max_lag``.
    sizes : dict of int to SizeDecomposition
        The sizes with a run longer than ``smooth`` steps in the window.
    skipped : list of int
        The other sizes.
    """

    def __init__(self, max_lag=60, noise_lags=10, smooth=9, z_min_D=Z_MIN_D, floor_D=FLOOR_D,
                 level=0.95):
        self.max_lag, self.noise_lags, self.smooth = max_lag, noise_lags, smooth
        self.z_min_D, self.floor_D, self.level = z_min_D, floor_D, level

    def compute(self, runs) -> "ForceDecomposition":
        """Fit the slow part and measure the noise of each size; returns self."""
        self.lags = np.arange(1, self.max_lag + 1)
        parts = {D: self._one(D, group) for D, group in by_size(as_runs(runs)).items()}
        self.sizes = {D: p for D, p in parts.items() if p is not None}
        self.skipped = [D for D, p in parts.items() if p is None]
        return self

    def _one(self, D, group) -> SizeDecomposition | None:
        ra = ResidualAutocorrelation(self.max_lag, z_min_D=self.z_min_D, floor_D=self.floor_D,
                                     level=self.level).compute(group)
        slow, xi = _exp_fit(ra.lags, ra.acf, ra.n_pairs)
        noise = []
        for r in ra.residuals:
            x = r[~np.isnan(r)]  # the window is contiguous in steps
            if len(x) > self.smooth:
                noise.append(x - moving_average(x, self.smooth))
        if not noise:
            return None
        acf, n = _Pool.of(noise, self.noise_lags).acf()
        with np.errstate(divide="ignore"):
            band = normal_quantile(self.level) / np.sqrt(n)
        return SizeDecomposition(ra.acf, slow, xi, 2.0 * xi / D, acf, band,
                                 filtered_white_acf(self.smooth, self.noise_lags), len(group))
