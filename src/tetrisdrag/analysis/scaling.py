"""Finite-size scaling of the force: ``F / D^2 = y(z/D) (1 + b(z/D) D^-omega)``.

The paper's collapse states that ``F / D^2`` is a function of ``z / D``
alone.  At finite sizes it is not exactly: the leading correction is a
power of the size.  :func:`fit_corrections` fits the form above to curves
of several sizes sampled at common ``x = z / D``: one ``y`` and one ``b``
per ``x``, one ``omega`` for all.  For a fixed ``omega`` the form is linear
in ``y`` and ``c = y b`` at each ``x``, so ``omega`` is found by profiling:
the weighted least squares of every ``x`` is solved exactly for each trial
``omega``.  :func:`size_exponents` gives the local exponent ``a`` of
``F ~ D^a`` at fixed ``x`` between consecutive sizes: the collapse holds
where it is 2, and converges where it tends to 2 as ``D`` grows.

Examples
--------
>>> D = np.array([4, 8, 16, 32])
>>> x = np.linspace(2, 20, 10)
>>> y = x[None, :] ** 2 * (1 + 0.8 * D[:, None] ** -0.7)
>>> fit = fit_corrections(D, y, np.full_like(y, 0.01))
>>> round(fit.omega, 3)
0.7
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

#: The range of ``omega`` searched.
OMEGA_RANGE = (0.02, 4.0)


@dataclass(frozen=True)
class CorrectionFit:
    """What :func:`fit_corrections` found.

    Attributes
    ----------
    omega : float
        The correction exponent.
    y : ndarray
        The limit ``D -> infinity`` of ``F / D^2`` at each ``x``.
    b : ndarray
        The correction's amplitude at each ``x`` (``F / D^2 = y (1 + b D^-omega)``).
    chi2 : float
        Weighted residual sum of squares at ``omega``.
    dof : int
        Points less parameters (two per ``x`` and ``omega``).
    """

    omega: float
    y: np.ndarray
    b: np.ndarray
    chi2: float
    dof: int

    omega_range: tuple = OMEGA_RANGE

    @property
    def chi2_per_dof(self) -> float:
        return self.chi2 / self.dof if self.dof > 0 else float("nan")

    @property
    def at_bound(self) -> bool:
        """Whether ``omega`` sits at an end of its range: the data do not fix it there."""
        lo, hi = self.omega_range
        return not lo * 1.01 < self.omega < hi * 0.99

    def correction(self, D) -> np.ndarray:
        """The relative correction ``b D^-omega`` at size(s) ``D``, per ``x``.

        Where the collapse is exact the fit may put ``omega`` anywhere and
        ``b`` anything; this product, the correction at the sizes measured,
        is what the data fix.
        """
        return self.b[None, :] * np.asarray(D, dtype=float).reshape(-1, 1) ** -self.omega


def _solve(omega, D, y, w):
    """Per column, the weighted least squares of ``y = Y + C D^-omega``; ``(Y, C, chi2)``."""
    u = D[:, None] ** -omega * np.ones_like(y)
    sw, su, suu = w.sum(0), (w * u).sum(0), (w * u * u).sum(0)
    sy, suy = (w * y).sum(0), (w * u * y).sum(0)
    det = sw * suu - su**2
    with np.errstate(invalid="ignore", divide="ignore"):
        Y = (suu * sy - su * suy) / det
        C = (sw * suy - su * sy) / det
    r = np.where(w > 0, y - Y - C * u, 0.0)
    return Y, C, float(np.nansum(w * r * r))


def fit_corrections(D, y, se, omega_range=OMEGA_RANGE) -> CorrectionFit:
    """Fit ``y[i, j] = Y_j (1 + b_j D_i^-omega)`` by weighted least squares.

    Parameters
    ----------
    D : 1-D array of the sizes, length ``n``
    y : ndarray, shape (n, m)
        ``F / D^2`` of each size at ``m`` common values of ``z / D``; NaN
        where a size does not reach.
    se : ndarray, shape (n, m)
        Standard errors of ``y`` (weights ``1 / se^2``).
    omega_range : (float, float)

    Raises
    ------
    ValueError
        With fewer than three sizes at every ``x`` (two sizes fix ``Y`` and
        ``C`` exactly and leave ``omega`` free).
    """
    D = np.asarray(D, dtype=float)
    y, se = np.asarray(y, dtype=float), np.asarray(se, dtype=float)
    ok = np.isfinite(y) & np.isfinite(se) & (se > 0)
    cols = ok.sum(0) >= 3
    if not cols.any():
        raise ValueError("a correction exponent needs three sizes or more at one z/D at least")
    y, ok = np.where(ok, y, 0.0)[:, cols], ok[:, cols]
    w = np.where(ok, 1.0 / np.where(ok, se[:, cols], 1.0) ** 2, 0.0)
    best = optimize.minimize_scalar(lambda om: _solve(om, D, y, w)[2], bounds=omega_range,
                                    method="bounded", options={"xatol": 1e-6})
    omega = float(best.x)
    Y, C, chi2 = _solve(omega, D, y, w)
    b_all = np.full(len(cols), np.nan)
    y_all = np.full(len(cols), np.nan)
    y_all[cols], b_all[cols] = Y, C / Y
    return CorrectionFit(omega, y_all, b_all, chi2, int(ok.sum()) - 2 * int(cols.sum()) - 1,
                         tuple(omega_range))


def size_exponents(D, F) -> np.ndarray:
    """The local exponent of ``F ~ D^a`` between consecutive sizes, at each ``z / D``.

    Parameters
    ----------
    D : 1-D array of the sizes, increasing, length ``n``
    F : ndarray, shape (n, m)
        The force of each size at ``m`` common values of ``z / D``.

    Returns
    -------
    ndarray, shape (n - 1, m)
        ``log(F[i+1] / F[i]) / log(D[i+1] / D[i])``; 2 where ``F / D^2`` collapses.

    Examples
    --------
    >>> size_exponents([2, 4, 8], np.array([[4.0], [16.0], [64.0]])).ravel()
    array([2., 2.])
    """
    D = np.asarray(D, dtype=float)
    F = np.asarray(F, dtype=float)
    if np.any(np.diff(D) <= 0):
        raise ValueError("the sizes must increase")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.diff(np.log(F), axis=0) / np.diff(np.log(D))[:, None]


def _omega(D, y, se):
    """The one-omega fit of ``y`` (sizes x depths), or None where it cannot be made."""
    try:
        return fit_corrections(D, y, se)
    except ValueError:
        return None


def size_scaling(D, y, samples, level: float) -> dict:
    """``F ~ D^a`` between consecutive sizes and the one-omega fit, with intervals over runs.

    Parameters
    ----------
    D : 1-D array of the sizes, increasing, length ``n``
    y : ndarray, shape (m, n)
        ``F / D^2`` at ``m`` values of ``z / D`` (as :class:`~.similarity.SizeSpread`'s
        ``value``).
    samples : ndarray, shape (n_boot, m, n)
        The same from resampled runs (each size resampled on its own).
    level : float
        Level of the percentile intervals.

    Returns
    -------
    dict
        ``a`` and ``a_ci`` ``(m, n - 1)`` (``(2, m, n - 1)``): the exponent between
        consecutive sizes (2 where ``F / D^2`` collapses); ``drift_change`` and its
        interval ``(m,)``: ``|a - 2|`` of the largest pair less that of the pair
        below (negative where the drift shrinks as ``D`` grows; NaN with fewer than
        three sizes); ``omega``, ``omega_ci``, ``chi2``, ``dof``, ``p_value``,
        ``at_bound``, ``y_inf`` of :func:`fit_corrections` on ``y`` weighted by the
        samples' spread (None where it cannot be made).

    Examples
    --------
    >>> D = np.array([4.0, 8, 16, 32])
    >>> y = np.ones((2, 4))
    >>> boot = y + np.random.default_rng(0).normal(0, 0.01, (100, 2, 4))
    >>> s = size_scaling(D, y, boot, 0.95)
    >>> s["a"].round(6).tolist()
    [[2.0, 2.0, 2.0], [2.0, 2.0, 2.0]]
    """
    from scipy import stats as _st

    from .stats import percentile_interval
    D = np.asarray(D, dtype=float)
    y, samples = np.asarray(y, dtype=float), np.asarray(samples, dtype=float)

    def exps(v):
        return 2.0 + size_exponents(D, v.T).T            # (m, n - 1)

    def change(a):
        if a.shape[-1] < 2:
            return np.full(a.shape[:-1], np.nan)
        return np.abs(a[..., -1] - 2) - np.abs(a[..., -2] - 2)

    a = exps(y)
    a_boot = np.array([exps(s) for s in samples])
    out = {"sizes": D, "a": a, "a_ci": percentile_interval(a_boot, level),
           "drift_change": change(a),
           "drift_change_ci": percentile_interval(change(a_boot), level)}
    se = np.nanstd(samples, axis=0, ddof=1).T
    fit = _omega(D, y.T, se)
    if fit is None:
        return dict(out, omega=None)
    boot = [_omega(D, s.T, se) for s in samples]
    om = np.array([f.omega for f in boot if f is not None])
    p = float(_st.chi2.sf(fit.chi2, fit.dof)) if fit.dof > 0 else float("nan")
    return dict(out, omega=fit.omega, omega_ci=percentile_interval(om, level),
                chi2=fit.chi2, dof=fit.dof, p_value=p, at_bound=fit.at_bound, y_inf=fit.y,
                b=fit.b)
