"""Shape of the interface between lifted and resting material, and the poweroid fit.

The per-step extra ``interface_y(step, r)`` holds, for each column offset
``r`` from the object's axis (the extra ``r``; ``0, 1, ...`` if absent),
the lowest row of a lifted dimer, ``-1`` if none. Its depth below the
initial surface is ``z_I = h_s - interface_y``. A poweroid
``z_I(r) = z0 - A r^alpha`` encloses a lifted area ``~ z^(1 + 1/alpha)``,
so ``lambda = 1 + 1/alpha``.

Examples
--------
>>> from tetrisdrag.analysis import lambda_alpha_consistency
>>> c = lambda_alpha_consistency(2.05, 0.03, 0.95, 0.04)
>>> round(c.lambda_pred, 3), c.consistent
(2.053, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

from .errors import AnalysisError
from .runs import as_runs, by_size


@dataclass(frozen=True)
class PoweroidFit:
    """Fit of ``z_I(r) = z0 - A r^alpha`` at one depth.

    Attributes
    ----------
    depth : float
        Target depth of the profile.
    z0, A, alpha : float
    alpha_se : float
        Standard error of ``alpha`` (standard errors of ``z_I`` taken as
        absolute weights).
    alpha_ci : tuple of float
        Normal interval at the requested level.
    cov : ndarray, shape (3, 3)
        Covariance of ``(z0, A, alpha)``.
    r_range : tuple of float
        Smallest and largest ``r`` fitted.
    """

    depth: float
    z0: float
    A: float
    alpha: float
    alpha_se: float
    alpha_ci: tuple
    cov: np.ndarray
    r_range: tuple


class InterfaceProfile:
    """Mean interface depth ``z_I(|r|)`` at fixed object depths, for one size.

    Each run contributes the mean over its steps with ``|z - depth| <=
    tolerance`` and over both sides ``+-r``; ``z_I`` and its standard error
    are the mean and ``std(ddof=1)/sqrt(n)`` over runs. Columns without a
    lifted dimer are left out of the mean and counted in ``fraction``.

    Parameters
    ----------
    depths : sequence of float
        Object depths ``z`` at which to take profiles.
    tolerance : float, default 1.0
        Half-width of the depth window; 1 takes one step per run.

    Attributes
    ----------
    D : int
    r : ndarray, shape (n_r,)
        Distinct ``|r|``.
    z : ndarray, shape (n_depths,)
        Mean depth of the steps used at each target depth.
    z_I, se : ndarray, shape (n_depths, n_r)
        Mean interface depth and its standard error (NaN where ``n < 2``).
    n : ndarray of int, shape (n_depths, n_r)
        Runs contributing.
    fraction : ndarray, shape (n_depths, n_r)
        Fraction of (step, side) columns with a lifted dimer.
    """

    def __init__(self, depths, tolerance: float = 1.0):
        self.depths = np.atleast_1d(np.asarray(depths, float))
        self.tolerance = tolerance

    def compute(self, runs) -> "InterfaceProfile":
        """Average the interfaces of the runs (one size, with ``interface_y``); returns self."""
        groups = by_size(as_runs(runs))
        if len(groups) != 1:
            raise AnalysisError(f"InterfaceProfile takes runs of one size, got D = {list(groups)}")
        (self.D, group), = groups.items()
        self._parts = self._run_parts(group)
        return self._combine(np.arange(len(group)))

    def resampled(self, rows) -> "InterfaceProfile":
        """The profile of the runs ``rows`` (indices, with repeats, into those this one
        was computed of), from each run's part as computed: the profile
        :meth:`compute` makes of those runs, in that order."""
        out = InterfaceProfile(self.depths, self.tolerance)
        out.D, out.r, out._parts = self.D, self.r, self._parts
        return out._combine(np.asarray(rows))

    def _run_parts(self, group) -> dict:
        """Each run's contribution at each depth: its mean interface per ``|r|``, its
        lifted and all (step, side) columns, the sum and count of its steps' depths."""
        first = group[0].extras
        r_abs = np.abs(np.asarray(first["r"] if "r" in first
                                  else np.arange(first["interface_y"].shape[1])))
        self.r, col = np.unique(r_abs, return_inverse=True)
        shape = (len(group), len(self.depths), len(self.r))
        parts = {"z_I": np.full(shape, np.nan), "lifted": np.zeros(shape),
                 "total": np.zeros(shape), "zsum": np.zeros(shape[:2]),
                 "zcnt": np.zeros(shape[:2])}
        for i, run in enumerate(group):         # one run's interface in memory at a time
            y = np.asarray(run.extras["interface_y"], float)
            zi = np.where(y >= 0, run.h_s - y, np.nan)
            for j, d in enumerate(self.depths):
                steps = np.abs(run.z - d) <= self.tolerance
                if not steps.any():
                    continue
                parts["zsum"][i, j] = run.z[steps].sum()
                parts["zcnt"][i, j] = steps.sum()
                block = zi[steps]
                cnt = np.bincount(col, (~np.isnan(block)).sum(0), shape[2])
                parts["lifted"][i, j] = cnt
                parts["total"][i, j] = np.bincount(col, np.full(len(col), steps.sum()),
                                                   shape[2])
                with np.errstate(invalid="ignore", divide="ignore"):
                    parts["z_I"][i, j] = np.bincount(col, np.nansum(block, 0), shape[2]) / cnt
        return parts

    def _combine(self, rows) -> "InterfaceProfile":
        """The profile of the runs ``rows``, from their parts (sums over runs in order)."""
        parts = self._parts
        per_run = parts["z_I"][rows]
        lifted, total = parts["lifted"][rows].sum(0), parts["total"][rows].sum(0)
        self.n = np.sum(~np.isnan(per_run), axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            self.z = parts["zsum"][rows].sum(0) / parts["zcnt"][rows].sum(0)
            self.z_I = np.nansum(per_run, 0) / self.n
            var = np.nansum((per_run - self.z_I) ** 2, 0) / (self.n - 1)
            self.se = np.where(self.n > 1, np.sqrt(var / self.n), np.nan)
            self.fraction = lifted / total
        return self

    def fit(self, r_min=None, r_max=None, min_fraction=0.9, ci=0.95,
            start=None) -> list[PoweroidFit]:
        """Fit the poweroid at each depth (scipy ``curve_fit``).

        Parameters
        ----------
        r_min : float, optional
            Smallest ``|r|`` fitted; default ``D + 1``, the first column
            beside the object, whose own top edge shapes ``z_I`` above it.
        r_max : float, optional
            Largest ``|r|`` fitted; default: no limit.
        min_fraction : float, default 0.9
            Columns lifted in fewer steps are left out: near the wedge's edge
            the mean over the lifted steps only is censored, biased deep,
            which flattens the profile (with half the steps lifted, alpha
            comes out ~0.05 low in a test with interface noise of 2 rows).
        ci : float, default 0.95
        start : list of PoweroidFit, optional
            Fits to start from, one per depth (a resample's from the whole
            sample's, whose optimum is near); where one failed, or without
            ``start``, the fit starts from the line through the end columns
            and ``alpha = 1``.

        Returns
        -------
        list of PoweroidFit
            One per depth; ``alpha`` is NaN where fewer than 4 columns qualify.
        """
        zq = stats.norm.ppf(0.5 + ci / 2)
        fits = []
        for j, d in enumerate(self.depths):
            ok = self._columns(j, r_min, r_max, min_fraction)
            r, zi, se = self.r[ok], self.z_I[j, ok], self.se[j, ok]
            nan3 = np.full((3, 3), np.nan)
            failed = PoweroidFit(d, np.nan, np.nan, np.nan, np.nan, (np.nan, np.nan), nan3,
                                 (np.nan, np.nan))
            if len(r) < 4:
                fits.append(failed)
                continue
            try:
                p, cov = _fit_poweroid(r, zi, se, _start(r, zi, start, j), start is not None)
            except RuntimeError:  # no convergence at this depth: report it as NaN
                fits.append(failed)
                continue
            s = float(np.sqrt(cov[2, 2]))
            fits.append(PoweroidFit(d, *map(float, p), s, (p[2] - zq * s, p[2] + zq * s), cov,
                                    (float(r[0]), float(r[-1]))))
        return fits

    def _columns(self, j, r_min=None, r_max=None, min_fraction=0.9):
        """The columns :meth:`fit` fits at depth ``j``."""
        r_min = self.D + 1 if r_min is None else r_min
        r_max = np.inf if r_max is None else r_max
        return ((self.r >= r_min) & (self.r <= r_max) & (self.fraction[j] >= min_fraction)
                & np.isfinite(self.se[j]) & (self.se[j] > 0))


def _start(r, zi, start, j):
    """Where :meth:`InterfaceProfile.fit` starts at depth ``j``: ``start``'s fit there, or
    the line through the end columns and ``alpha = 1``."""
    if start is not None and np.isfinite(start[j].alpha):
        return start[j].z0, start[j].A, start[j].alpha
    slope = max((zi[0] - zi[-1]) / (r[-1] - r[0]), 1e-3)
    return zi[0] + slope * r[0], slope, 1.0


def resampled_alphas(profiles, start, min_fraction=0.9) -> np.ndarray:
    """``alpha`` of each profile's :meth:`~InterfaceProfile.fit` from ``start`` (the whole
    sample's fits) at each depth, ``(len(profiles), n_depths)``, NaN where it fails.

    The profiles (resamples of one profile: the same columns) are fitted together at
    each depth: Gauss-Newton from where :meth:`~InterfaceProfile.fit` starts, all at
    once (:func:`_gauss_newton`); a fit that does not converge there, or leaves
    :data:`_BOUNDS`, is fitted as :meth:`~InterfaceProfile.fit` fits it.
    """
    out = np.full((len(profiles), len(start)), np.nan)
    r = profiles[0].r.astype(float)
    for j in range(len(start)):
        ok = np.array([p._columns(j, min_fraction=min_fraction) for p in profiles])
        rows = np.flatnonzero(ok.sum(axis=1) >= 4)
        if not len(rows):
            continue
        cols = ok[rows].any(axis=0)
        zi = np.array([profiles[i].z_I[j, cols] for i in rows])
        se = np.array([profiles[i].se[j, cols] for i in rows])
        m = ok[rows][:, cols]
        p0 = np.array([_start(r[cols][k], zi[n, k], start, j) for n, k in enumerate(m)])
        p, converged = _gauss_newton(r[cols], zi, se, m, p0)
        out[rows[converged], j] = p[converged, 2]
        for n in np.flatnonzero(~converged):
            k = m[n]
            try:
                out[rows[n], j] = _fit_poweroid(r[cols][k], zi[n, k], se[n, k], p0[n],
                                                True)[0][2]
            except (RuntimeError, ValueError):  # no fit of this resample: NaN, as before
                pass
    return out


def _gauss_newton(r, zi, se, ok, p0, steps=40, rtol=1e-10):
    """Poweroid fits of the rows of ``zi`` (errors ``se``, the columns ``ok`` of each row)
    at the columns ``r``, from ``p0`` (one row each), by Gauss-Newton steps: ``(params
    (k, 3), converged (k,))``. A row has converged when a step moves no parameter by
    more than ``rtol`` of its size, with the parameters inside :data:`_BOUNDS`: the
    optimum Levenberg-Marquardt finds from there (to that method's tolerance)."""
    w = np.where(ok, 1.0 / np.where(ok, se, 1.0), 0.0)
    y = np.where(ok, zi, 0.0) * w
    lr = np.log(np.where(r > 0, r, 1.0))       # r = 0 is never fitted (ok is False there)
    p = np.array(p0, float)
    converged = np.zeros(len(zi), bool)
    with np.errstate(all="ignore"):
        for _ in range(steps):
            ra = r ** p[:, 2:3]
            jac = np.stack([w, -ra * w, -(p[:, 1:2] * ra * lr) * w], axis=2)
            step = _solve(jac, y - (p[:, 0:1] - p[:, 1:2] * ra) * w)
            p = p + step
            converged = np.all(np.abs(step) <= rtol * np.abs(p), axis=1)
            if np.all(converged | ~np.isfinite(p).all(axis=1)):
                break
    inside = np.all((p >= _BOUNDS[0]) & (p <= _BOUNDS[1]), axis=1)
    return p, converged & inside


def _solve(jac, res):
    """The least-squares step of each row, ``jac (k, n, 3)``, ``res (k, n)``: by QR, NaN
    for a rank-deficient row (it falls back)."""
    q, rr = np.linalg.qr(jac)
    b = np.einsum("kni,kn->ki", q, res)
    diag = np.abs(np.diagonal(rr, axis1=1, axis2=2))
    good = diag.min(axis=1) > 1e-12 * diag.max(axis=1)
    out = np.full(b.shape, np.nan)
    out[good] = np.linalg.solve(rr[good], b[good][..., None])[..., 0]
    return out


#: The free poweroid's bounds on ``(z0, A, alpha)``.
_BOUNDS = ([-np.inf, 0, 0.05], [np.inf, np.inf, 20])
#: The alphas the bounded fit compares before refining the best one: geometric, from
#: bound to bound, fine enough that a minimum's basin holds one of them.
_ALPHA_GRID = np.geomspace(_BOUNDS[0][2], _BOUNDS[1][2], 121)


def _fit_poweroid(r, zi, se, p0, near):
    """The poweroid's least-squares fit within :data:`_BOUNDS`: ``(params, cov)``.

    ``near``: ``p0`` is a nearby optimum (a resample's start at the whole sample's), so
    the fit first tries Levenberg-Marquardt without bounds (``curve_fit``) and keeps
    it where it stays inside them; otherwise the bounded fit
    (:func:`_fit_poweroid_bounded`).
    """
    if near:
        try:
            p, cov = optimize.curve_fit(_poweroid, r, zi, p0=p0, sigma=se, absolute_sigma=True,
                                        method="lm", jac=_poweroid_jacobian)
            if np.all(p >= _BOUNDS[0]) and np.all(p <= _BOUNDS[1]):
                return p, cov
        except RuntimeError:
            pass
    return _fit_poweroid_bounded(r, zi, se)


def _linear_part(r, zi, w, alphas):
    """For each of ``alphas``, the best ``(z0, A >= 0)`` of the poweroid (a weighted straight
    line in ``r^alpha``, weights ``w``) and its chi-square: ``(chi2, z0, A)``, arrays."""
    x = r[None, :] ** np.asarray(alphas, float)[:, None]
    sw = w.sum()
    xm, ym = (x * w).sum(1) / sw, (zi * w).sum() / sw
    dx = x - xm[:, None]
    A = np.maximum(-(dx * w * (zi - ym)).sum(1) / (dx * dx * w).sum(1), 0.0)
    z0 = ym + A * xm
    chi2 = (w * (zi - z0[:, None] + A[:, None] * x) ** 2).sum(1)
    return chi2, z0, A


def _fit_poweroid_bounded(r, zi, se):
    """The bounded fit by variable projection: ``z0`` and ``A`` are linear given ``alpha``
    (:func:`_linear_part`), so the fit is a one-dimensional search over ``alpha``: the
    best of :data:`_ALPHA_GRID`, refined by bounded Brent between its neighbours. The
    covariance is ``curve_fit``'s: the pseudo-inverse of ``J^T J``, ``J`` the weighted
    residuals' Jacobian at the optimum."""
    w = se ** -2.0
    grid = _ALPHA_GRID
    i = int(np.argmin(_linear_part(r, zi, w, grid)[0]))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    res = optimize.minimize_scalar(lambda a: _linear_part(r, zi, w, [a])[0][0],
                                   bounds=(lo, hi), method="bounded",
                                   options={"xatol": 1e-12})
    alphas = np.array([res.x, lo, hi])       # Brent only approaches a minimum on a bound
    chi2, z0, A = _linear_part(r, zi, w, alphas)
    k = int(np.argmin(chi2))
    p = _polished(r, zi, se, np.array([z0[k], A[k], alphas[k]]))
    return p, _covariance(_poweroid_jacobian(r, *p) / se[:, None])


def _polished(r, zi, se, p, steps=3):
    """``p`` after Gauss-Newton steps that stay within :data:`_BOUNDS` and lower the
    chi-square: Brent finds ``alpha`` to ``sqrt(eps)``, where the chi-square is flat."""
    def chi2(q):
        return float((((zi - _poweroid(r, *q)) / se) ** 2).sum())

    best = chi2(p)
    for _ in range(steps):
        jac = _poweroid_jacobian(r, *p) / se[:, None]
        q = p + np.linalg.lstsq(jac, (zi - _poweroid(r, *p)) / se, rcond=None)[0]
        if not (np.all(q >= _BOUNDS[0]) and np.all(q <= _BOUNDS[1])) or chi2(q) > best:
            break
        p, best = q, chi2(q)
    return p


def _covariance(jac):
    """``curve_fit``'s covariance of the parameters from the weighted residuals' Jacobian."""
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    keep = s > np.finfo(float).eps * max(jac.shape) * s[0]
    s, vt = s[keep], vt[keep]
    return (vt.T / s**2) @ vt


def _poweroid(r, z0, A, alpha):
    return z0 - A * r**alpha


def _poweroid_jacobian(r, z0, A, alpha):
    """The poweroid's derivatives in ``(z0, A, alpha)`` at each ``r > 0``."""
    ra = r**alpha
    return np.stack([np.ones_like(r), -ra, -A * ra * np.log(r)], axis=1)


@dataclass(frozen=True)
class Consistency:
    """Comparison of a force exponent with ``1 + 1/alpha``.

    The paper's relation between the withdrawal exponent and the interface's
    shape, tested within the errors of both.

    Attributes
    ----------
    lambda_pred, lambda_pred_se : float
        ``1 + 1/alpha`` and its propagated error ``alpha_se / alpha^2``.
    zscore : float
        ``(lambda - lambda_pred) / sqrt(lambda_se^2 + lambda_pred_se^2)``.
    consistent : bool
        ``|zscore| <= n_sigma``.
    """

    lambda_pred: float
    lambda_pred_se: float
    zscore: float
    consistent: bool


def lambda_alpha_consistency(lambda_, lambda_se, alpha, alpha_se, n_sigma=2.0) -> Consistency:
    """Check ``lambda = 1 + 1/alpha`` within the errors.

    Parameters
    ----------
    lambda_, lambda_se : float
        Force exponent and its standard error (from a 95 % interval
        ``(lo, hi)``, ``(hi - lo) / 3.92``).
    alpha, alpha_se : float
        Poweroid exponent and its standard error.
    n_sigma : float, default 2.0

    Returns
    -------
    Consistency
    """
    pred, pred_se = 1 + 1 / alpha, alpha_se / alpha**2
    zs = (lambda_ - pred) / np.hypot(lambda_se, pred_se)
    return Consistency(float(pred), float(pred_se), float(zs), bool(abs(zs) <= n_sigma))
