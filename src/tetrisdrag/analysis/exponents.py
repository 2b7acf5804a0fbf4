"""Force exponents: local slope ``dlog<F>/dlog z``, two-term fit, windowed power law.

All fits leave out the surface layer and the start at the floor (see
:func:`~tetrisdrag.analysis.runs.select`): by default steps with
``z < 2 D`` and steps whose object bottom is less than ``2 D`` above the
floor (``z > h_s - 4 D``). Intervals are bootstrap intervals over runs.

Examples
--------
>>> import numpy as np
>>> from tetrisdrag.analysis import windowed_power_law
>>> rng = np.random.default_rng(2)
>>> z = 100.5 - 2.0 * np.arange(50)
>>> F_runs = [rng.poisson(0.3 * z**2) for _ in range(20)]
>>> fit = windowed_power_law(z, F_runs, window=(10, 90), n_boot=100)
>>> bool(fit.ci[0] < 2 < fit.ci[1])
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import AnalysisError
from .force import BinnedRuns, MeanForce
from .runs import FLOOR_D, Z_MIN_D, as_runs, by_size, floor_edge, select
from .stats import percentile_interval, resample_runs, resampled_means, row_slopes


def _log_slope(z, m):
    """``dlog m / dlog z`` along the last axis by second-order finite differences; NaN
    where ``m <= 0``."""
    with np.errstate(invalid="ignore", divide="ignore"):
        lm = np.where(m > 0, np.log(m), np.nan)
    return np.gradient(lm, np.log(z), axis=-1) if len(z) > 1 else np.full(np.shape(m), np.nan)


class LocalExponent:
    """Effective exponent ``lambda_eff = dlog<F>/dlog z`` versus ``z / D``, per size.

    Parameters
    ----------
    bin_width : float, default 4.0
        Depth bin width of ``<F>``; wider bins trade resolution for less
        noise in the finite differences.
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window, see :func:`~tetrisdrag.analysis.runs.select`.
    n_boot : int, default 200
        Bootstrap resamples of runs for the band.
    ci : float, default 0.68
        Confidence level of the band (one standard error by default).
    seed : int, default 0

    Attributes
    ----------
    x, lambda_eff, lower, upper : dict of int to ndarray
        Per size: ``z / D`` of the bins, the local exponent, and its band.

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import LocalExponent, Run
    >>> z = 80.5 - 2.0 * np.arange(40)
    >>> runs = [Run(z=z, F=np.round(z**2).astype(int), D=4) for _ in range(3)]
    >>> le = LocalExponent(n_boot=10).compute(runs)
    >>> bool(np.allclose(le.lambda_eff[4], 2, atol=0.05))
    True
    """

    def __init__(self, bin_width=4.0, z_min_D=Z_MIN_D, floor_D=FLOOR_D, n_boot=200,
                 ci=0.68, seed=0):
        self.bin_width, self.z_min_D, self.floor_D = bin_width, z_min_D, floor_D
        self.n_boot, self.ci, self.seed = n_boot, ci, seed

    def compute(self, runs) -> "LocalExponent":
        """Compute the local exponent and its band; returns self."""
        rng = np.random.default_rng(self.seed)
        mf = MeanForce(self.bin_width).compute(select(runs, self.z_min_D, self.floor_D))
        # one draw of run indices per size, every depth of every resample at once
        self.x, self.lambda_eff, self.lower, self.upper = {}, {}, {}, {}
        for D, b in mf.binned.items():
            c = b.curve(drop_empty=False)
            ok = c.n > 0
            self.x[D] = c.z[ok] / D
            self.lambda_eff[D] = _log_slope(c.z[ok], c.mean[ok])
            means = resampled_means(b.F, resample_runs(len(b.F), self.n_boot, rng))
            boot = _log_slope(c.z[ok], means[:, ok])
            self.lower[D], self.upper[D] = percentile_interval(boot, self.ci)
        return self


@dataclass(frozen=True)
class TwoTermResult:
    """Weighted least-squares fit of ``F = c1 D z + c2 z^2``.

    Attributes
    ----------
    c1, c2 : float
    cov : ndarray, shape (2, 2)
        Covariance of ``(c1, c2)`` from the standard errors as absolute
        weights (not rescaled by ``chi2_red``).
    chi2_red : float
        Chi-square per degree of freedom; well above 1 means the form or
        the errors are off.
    n_points : int
    """

    c1: float
    c2: float
    cov: np.ndarray
    chi2_red: float
    n_points: int


def fit_two_term(runs, bin_width=2.0, z_min_D=Z_MIN_D, floor_D=FLOOR_D) -> TwoTermResult:
    """Fit ``<F> = c1 D z + c2 z^2`` to the binned means of all sizes together.

    Parameters
    ----------
    runs : Run, Dataset or sequence of them
    bin_width : float, default 2.0
    z_min_D, floor_D : float, default 2.0, 2.0
        Depth window, see :func:`~tetrisdrag.analysis.runs.select`.

    Returns
    -------
    TwoTermResult

    Examples
    --------
    >>> import numpy as np
    >>> from tetrisdrag.analysis import Run, fit_two_term
    >>> rng = np.random.default_rng(2)
    >>> z = 60.5 - 2.0 * np.arange(30)
    >>> fit = fit_two_term([Run(z=z, F=rng.poisson(3 * z + 0.2 * z**2), D=3)
    ...                     for _ in range(20)])
    >>> round(fit.c2, 1)
    0.2
    """
    mf = MeanForce(bin_width).compute(select(runs, z_min_D, floor_D))
    cols, y, s = [], [], []
    for D, c in mf.curves.items():
        ok = np.isfinite(c.se) & (c.se > 0)
        cols.append(np.column_stack([D * c.z[ok], c.z[ok] ** 2]))
        y.append(c.mean[ok])
        s.append(c.se[ok])
    A, y, s = np.vstack(cols), np.concatenate(y), np.concatenate(s)
    Aw, yw = A / s[:, None], y / s
    p, *_ = np.linalg.lstsq(Aw, yw, rcond=None)
    cov = np.linalg.inv(Aw.T @ Aw)
    chi2 = float(np.sum((yw - Aw @ p) ** 2))
    return TwoTermResult(float(p[0]), float(p[1]), cov, chi2 / max(len(y) - 2, 1), len(y))


@dataclass(frozen=True)
class PowerLawFit:
    """Fit of ``log <F> = log c + lambda log z`` inside a depth window.

    Attributes
    ----------
    lambda_ : float
    prefactor : float
        ``c``.
    ci : tuple of float
        Bootstrap percentile interval of ``lambda_`` over runs.
    window : tuple of float
        The depth window ``(zmin, zmax)`` used.
    n_points, n_runs : int
        Number of depth bins fitted and of runs.
    samples : ndarray
        Bootstrap estimates of ``lambda_``.
    """

    lambda_: float
    prefactor: float
    ci: tuple
    window: tuple
    n_points: int
    n_runs: int
    samples: np.ndarray = field(repr=False)


def windowed_power_law(z, F_runs, window, bin_width=2.0, n_boot=500, ci=0.95, seed=0):
    """Fit ``<F> ~ z^lambda`` in a depth window, with a bootstrap over runs.

    ``<F>`` is first binned in depth (one value per bin, averaged over
    runs), so the fit is of the log of the mean, not of the mean of logs
    (which fluctuations bias and zero forces break); the bins are then
    fitted by ordinary least squares in log-log.

    Parameters
    ----------
    z : 1-D array or sequence of 1-D arrays
        Depths, shared by all runs or one array per run.
    F_runs : sequence of 1-D arrays
        Forces of each run.
    window : tuple of float
        ``(zmin, zmax)``: bins whose mean depth lies inside are fitted.
    bin_width : float, default 2.0
    n_boot : int, default 500
        Resamples of runs, with replacement.
    ci : float, default 0.95
    seed : int, default 0

    Returns
    -------
    PowerLawFit
    """
    zs = [z] * len(F_runs) if np.ndim(z[0]) == 0 else z
    b = BinnedRuns(zs, F_runs, bin_width)
    c = b.curve(drop_empty=False)
    sel = (c.z >= window[0]) & (c.z <= window[1]) & (c.mean > 0)
    if sel.sum() < 2:
        raise AnalysisError(f"fewer than two depth bins with F > 0 in window {window}")

    def fit(curve):
        lz, lm = np.log(curve.z[sel]), np.log(curve.mean[sel])
        ok = np.isfinite(lz) & np.isfinite(lm)
        return np.polyfit(lz[ok], lm[ok], 1) if ok.sum() >= 2 else (np.nan, np.nan)

    lam, logc = fit(c)
    means = resampled_means(b.F[:, sel], resample_runs(len(zs), n_boot, seed))
    with np.errstate(invalid="ignore", divide="ignore"):
        samples = row_slopes(np.log(c.z[sel]), np.log(means))
    lo, hi = percentile_interval(samples, ci)
    return PowerLawFit(float(lam), float(np.exp(logc)), (float(lo), float(hi)),
                       tuple(window), int(sel.sum()), len(zs), samples)


class WindowedPowerLaw:
    """:func:`windowed_power_law` per size, in the default depth window.

    Parameters
    ----------
    z_min_D, floor_D : float, default 2.0, 2.0
        The window is ``z_min_D * D <= z <= h_s - (2 + floor_D) * D``
        (``h_s`` the largest of the runs'), see
        :func:`~tetrisdrag.analysis.runs.select`.
    bin_width, n_boot, ci, seed
        As for :func:`windowed_power_law`.

    Attributes
    ----------
    fits : dict of int to PowerLawFit
    """

    def __init__(self, z_min_D=Z_MIN_D, floor_D=FLOOR_D, bin_width=2.0, n_boot=500,
                 ci=0.95, seed=0):
        self.z_min_D, self.floor_D = z_min_D, floor_D
        self.bin_width, self.n_boot, self.ci, self.seed = bin_width, n_boot, ci, seed

    def compute(self, runs) -> "WindowedPowerLaw":
        """Fit each size; returns self."""
        self.fits = {}
        for D, group in by_size(as_runs(runs)).items():
            window = (self.z_min_D * D,
                      max(floor_edge(r.h_s, D, self.floor_D, r.shape) for r in group))
            self.fits[D] = windowed_power_law(
                [r.z for r in group], [r.F for r in group], window,
                self.bin_width, self.n_boot, self.ci, self.seed)
        return self
