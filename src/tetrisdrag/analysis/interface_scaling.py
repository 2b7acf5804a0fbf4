"""The interface's shape across depths: self-similarity, and alpha with its apex tied.

The paper's poweroid ``z_I(r) = z - A r^alpha`` has its apex at the
object: the lifted wedge rests on it.  Fitted with a free apex ``z0``, the
offset trades against ``alpha`` (a lower apex and a larger ``alpha``
describe the same points), so here the apex is tied to the depth of the
object's top, known from its shape, and only ``A`` and ``alpha`` are
fitted, from ``r >= r_min`` (the object's own columns are not interface).

A wedge that keeps its shape as the object rises has ``z_I(r; z) / z`` a
function of ``r / z`` alone; its lifted area then grows as ``z^2``
whatever the curve, so self-similarity alone gives ``lambda = 2``.
:func:`rescaled_profiles` puts the profiles of several depths on the common
axis ``r / z`` for that test.

Examples
--------
>>> r = np.arange(4.0, 60.0)
>>> fit = fit_tied_poweroid(r, 100 - 0.5 * r ** 1.3, np.full(r.size, 0.1), apex=100.0)
>>> round(fit.alpha, 3), round(fit.A, 3)
(1.3, 0.5)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize


@dataclass(frozen=True)
class TiedPoweroid:
    """``z_I(r) = apex - A r^alpha`` fitted for ``r >= r_min`` with the apex given.

    Attributes
    ----------
    apex, r_min : float
    A, alpha : float
    alpha_se : float
        From the fit's covariance (the standard errors of ``z_I`` as
        absolute weights); an interval over runs comes from resampling.
    n_points : int
    """

    apex: float
    r_min: float
    A: float
    alpha: float
    alpha_se: float
    n_points: int


def fit_tied_poweroid(r, z_I, se, apex: float, r_min: float = 0.0) -> TiedPoweroid:
    """Fit ``A`` and ``alpha`` of ``z_I(r) = apex - A r^alpha`` to the points with ``r >= r_min``.

    Parameters
    ----------
    r, z_I, se : 1-D arrays
        Distances from the path, interface depths and their standard errors;
        non-finite points and ``r <= 0`` are left out.
    apex : float
        The interface's depth at ``r = 0``: the depth of the object's top.
    r_min : float

    Raises
    ------
    ValueError
        With fewer than three points to fit, or none below the apex.
    """
    r, z_I, se = (np.asarray(a, dtype=float) for a in (r, z_I, se))
    drop = apex - z_I
    ok = np.isfinite(r) & np.isfinite(z_I) & np.isfinite(se) & (se > 0) & (r > 0) & \
        (r >= r_min) & (drop > 0)
    if ok.sum() < 3:
        raise ValueError(f"a tied poweroid needs three points below the apex with r >= {r_min}; "
                         f"got {int(ok.sum())}")
    r, drop, se = r[ok], drop[ok], se[ok]
    # A start from the straight line of log drop against log r.
    slope, icpt = np.polyfit(np.log(r), np.log(drop), 1)
    (A, alpha), cov = optimize.curve_fit(lambda x, a, al: a * x**al, r, drop,
                                         p0=(np.exp(icpt), slope), sigma=se,
                                         absolute_sigma=True, maxfev=10_000)
    return TiedPoweroid(float(apex), float(r_min), float(A), float(alpha),
                        float(np.sqrt(cov[1, 1])), int(ok.sum()))


def alpha_against_r_min(r, z_I, se, apex: float, r_mins) -> list[TiedPoweroid]:
    """The tied fit for each lower cut in ``r_mins`` (those with three points or more)."""
    out = []
    for r_min in r_mins:
        try:
            out.append(fit_tied_poweroid(r, z_I, se, apex, r_min))
        except ValueError:
            continue
    return out


def rescaled_profiles(depths, r, z_I, grid) -> np.ndarray:
    """Profiles of several depths as ``z_I / z`` at common ``u = r / z``.

    Parameters
    ----------
    depths : 1-D array, length ``n`` (the object's depth ``z`` of each profile)
    r : 1-D array of distances (shared by the profiles)
    z_I : ndarray, shape (n, len(r))
    grid : 1-D array of ``u`` at which to compare

    Returns
    -------
    ndarray, shape (n, len(grid))
        Linear interpolation of each profile in ``r / z``; NaN outside the
        ``u`` it covers.
    """
    depths, r = np.asarray(depths, dtype=float), np.asarray(r, dtype=float)
    z_I = np.asarray(z_I, dtype=float)
    out = np.full((len(depths), len(grid)), np.nan)
    for i, z in enumerate(depths):
        ok = np.isfinite(z_I[i])
        if ok.sum() < 2:
            continue
        u, v = r[ok] / z, z_I[i, ok] / z
        inside = (grid >= u.min()) & (grid <= u.max())
        out[i, inside] = np.interp(np.asarray(grid)[inside], u, v)
    return out
