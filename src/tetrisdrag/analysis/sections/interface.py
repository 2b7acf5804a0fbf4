"""The interface section: poweroid fits to the mean interface, with bootstrap intervals."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .. import claims
from ..interface import InterfaceProfile, lambda_alpha_consistency, resampled_alphas
from ..interface_scaling import fit_tied_poweroid, rescaled_profiles
from ..section import BySize
from ..stats import normal_quantile, percentile_interval, resample_runs
from ..study import Intervals, Study, paper_figure
from .curves import fit_window


def _columns(prof, j, cfg, r_min):
    """The columns fitted at depth ``j``: lifted in enough steps, with an error, r >= r_min."""
    return ((prof.r >= r_min) & (prof.fraction[j] >= cfg.interface_min_fraction)
            & np.isfinite(prof.se[j]) & (prof.se[j] > 0))


def _tied_alpha(prof, j, cfg, r_min):
    """The paper's poweroid ``z - A r^alpha`` at depth ``j`` from ``r_min`` (its apex the
    object's depth ``z``, the steps' mean), or None."""
    ok = _columns(prof, j, cfg, r_min)
    try:
        return fit_tied_poweroid(prof.r[ok], prof.z_I[j, ok], prof.se[j, ok],
                                 apex=prof.z[j], r_min=r_min)
    except (ValueError, RuntimeError):
        return None


def _grids(prof, cfg, n=20):
    """Per consecutive pair of depths, the ``u = r / z`` both profiles cover (or None)."""
    out = []
    for j in range(len(prof.depths) - 1):
        us = []
        for k in (j, j + 1):
            ok = _columns(prof, k, cfg, prof.D + 1)
            us.append(prof.r[ok] / prof.z[k] if ok.sum() >= 2 else np.array([]))
        lo, hi = (max(u.min() for u in us), min(u.max() for u in us)) if all(
            len(u) for u in us) else (np.nan, np.nan)
        out.append(np.linspace(lo, hi, n) if hi > lo else None)
    return out


def _offsets(prof, grids, cfg):
    """Per pair of consecutive depths, the mean of ``z_I / z`` of the deeper less the
    shallower over their common ``r / z``: 0 where the interface is self-similar."""
    z_I = np.array([np.where(_columns(prof, j, cfg, prof.D + 1), prof.z_I[j], np.nan)
                    for j in range(len(prof.depths))])
    out = []
    for j, grid in enumerate(grids):
        if grid is None:
            out.append(np.nan)
            continue
        v = rescaled_profiles(prof.z[j:j + 2], prof.r, z_I[j:j + 2], grid)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            out.append(float(np.nanmean(v[1] - v[0])))
    return out


def _measures(prof, cfg, grids):
    """Tied alphas at each depth and the self-similarity offsets of the profile ``prof``;
    NaN where a fit fails."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tied = [_tied_alpha(prof, j, cfg, prof.D + cfg.interface_r_mins[0])
                for j in range(len(prof.depths))]
        return [np.nan if t is None else t.alpha for t in tied], _offsets(prof, grids, cfg)


def _quiet_alphas(runs, depths, tolerance, **fit_kw):
    """The fitted alpha at each depth; NaN where the fit fails."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            prof = InterfaceProfile(depths, tolerance).compute(runs)
            return [f.alpha for f in prof.fit(**fit_kw)]
        except (RuntimeError, ValueError):
            return [np.nan] * len(depths)


def _consistency(f, se, g, window, cfg):
    """lambda in a window around the fit's depth against lambda = 1 + 1/alpha."""
    lw = fit_window(g, window, cfg) if window[1] > window[0] else None
    if lw is None or not np.isfinite(f.alpha) or not np.isfinite(se):
        return None
    half = normal_quantile(cfg.level)
    c = lambda_alpha_consistency(lw["lambda"], (lw["ci"][1] - lw["ci"][0]) / (2 * half), f.alpha,
                                 se)
    return {"lambda": lw["lambda"], "lambda_ci": lw["ci"], "lambda_window_z": lw["window_z"],
            "lambda_pred": c.lambda_pred, "lambda_pred_se": c.lambda_pred_se,
            "zscore": c.zscore, "consistent": c.consistent}


def _interval(samples, cfg):
    samples = samples[np.isfinite(samples)]
    if len(samples) < 10:
        return [np.nan, np.nan]
    return [float(v) for v in percentile_interval(samples, cfg.level)]


def _fit_entry(f, D, col, alt, n_runs, g, trusted, cfg):
    ci = _interval(col, cfg)
    col = col[np.isfinite(col)]
    se = float(np.std(col, ddof=1)) if len(col) >= 10 else np.nan
    ncol = int(f.r_range[1] - f.r_range[0] + 1) if np.isfinite(f.r_range[0]) else 0
    e = {"depth": f.depth, "depth_D": f.depth / D, "alpha": f.alpha,
         "alpha_ci": ci, "alpha_se": se, "alpha_ci_fit": list(f.alpha_ci),
         "alpha_alt_r_min": alt, "alt_r_min": D + cfg.interface_alt_r_min,
         "z0": f.z0, "A": f.A, "r_range": list(f.r_range),
         "n_runs": n_runs, "n_columns": ncol,
         "usable": bool(ncol >= cfg.min_interface_columns and np.isfinite(ci[0]))}
    x = cfg.interface_lambda_factor
    window = (max(trusted[0], f.depth / x), min(trusted[1], f.depth * x))
    cons = _consistency(f, se, g, window, cfg)
    if cons is not None:
        e["consistency"] = cons
    return e


def _tied_entry(prof, j, col, cfg):
    """The tied poweroid at depth ``j``: alpha, its interval over runs, alpha against r_min."""
    fits = {x: _tied_alpha(prof, j, cfg, prof.D + x) for x in cfg.interface_r_mins}
    first = fits[cfg.interface_r_mins[0]]
    ci = _interval(col, cfg)
    by_r_min = {f"{prof.D + x:g}": (None if t is None else t.alpha) for x, t in fits.items()}
    moved = [a for a in by_r_min.values() if a is not None and not ci[0] <= a <= ci[1]]
    return {"alpha": None if first is None else first.alpha, "alpha_ci": ci,
            "apex": float(prof.z[j]), "A": None if first is None else first.A,
            "n_columns": 0 if first is None else first.n_points, "alpha_by_r_min": by_r_min,
            "moves_with_r_min": bool(moved),
            "usable": bool(first is not None and first.n_points >= cfg.min_interface_columns
                           and np.isfinite(ci[0]))}


def _similarity(prof, grids, boot, cfg):
    """Each consecutive pair of depths' offset of ``z_I / z`` at common ``r / z``."""
    full = _offsets(prof, grids, cfg)
    return [{"z_D": [float(prof.z[j] / prof.D), float(prof.z[j + 1] / prof.D)],
             "offset": full[j], "offset_ci": _interval(boot[:, j], cfg),
             "u_range": None if g is None else [float(g[0]), float(g[-1])]}
            for j, g in enumerate(grids)]


def _size(runs, g, D, trusted, cfg, rng):
    depths = [q * D for q in cfg.interface_depths_D if trusted[0] <= q * D <= trusted[1]]
    if not depths:
        return None
    prof = InterfaceProfile(depths, tolerance=cfg.interface_tolerance).compute(runs)
    fits = prof.fit(min_fraction=cfg.interface_min_fraction)
    # Sensitivity to the first fitted column (the object's corner bends the profile).
    alt = _quiet_alphas(runs, depths, cfg.interface_tolerance, r_min=D + cfg.interface_alt_r_min,
                        min_fraction=cfg.interface_min_fraction)
    grids = _grids(prof, cfg)
    profiles = [prof.resampled(rows) for rows in resample_runs(len(runs), cfg.n_boot, rng)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        free = resampled_alphas(profiles, fits, cfg.interface_min_fraction)
    boot = [_measures(p, cfg, grids) for p in profiles]
    tied, offsets = (np.array([b[k] for b in boot], float).reshape(len(boot), -1)
                     for k in range(2))
    entries = [dict(_fit_entry(f, D, free[:, j], alt[j], len(runs), g, trusted, cfg),
                    tied=_tied_entry(prof, j, tied[:, j], cfg))
               for j, f in enumerate(fits)]
    # The mean profile itself, for plots and the report.
    return {"fits": entries, "r": prof.r, "z": prof.z, "z_I": prof.z_I, "se": prof.se,
            "fraction": prof.fraction, "self_similarity": _similarity(prof, grids, offsets, cfg)}


def interface_fits(groups, windows, cfg) -> dict:
    """``{str(D): profile and fits}`` of the runs of each size with ``interface_y``,
    in ``windows[D]``."""
    out = {}
    rng = np.random.default_rng(cfg.seed)
    for D, g in groups.items():
        runs = [r for r in g if "interface_y" in r.extras]
        if len(runs) < 3 or windows[D] is None:
            continue
        e = _size(runs, g, D, windows[D], cfg, rng)
        if e is not None:
            out[str(D)] = e
    return out


@dataclass(frozen=True, kw_only=True)
class InterfaceSection(BySize):
    """Per size with an interface: each entry's poweroid ``fits`` per depth, the mean
    profile (``r, z, z_I, se``) and its ``self_similarity`` between consecutive depths."""


def interface(ctx) -> InterfaceSection | None:
    """The primary runs' interface, then the tallest runs' where the primary has none.

    The interface's shape is a property of each step's cluster, so where no
    deep window exists the tallest runs are fitted in their default window,
    flagged as history-dependent.
    """
    out = interface_fits(ctx.groups, ctx.trusted, ctx.cfg)
    if not out:
        ctx.notes.append("interface: no size has interface_y in three or more primary runs")
    comp = ctx.compared
    deep = interface_fits({D: e["runs"] for D, e in comp.items()},
                          {D: e["window"] or e["default_window"] for D, e in comp.items()},
                          ctx.cfg)
    for D, e in deep.items():
        e["H0"] = comp[int(D)]["H0"][1]
        for f in e["fits"]:
            f["H0"], f["history_free"] = e["H0"], comp[int(D)]["window"] is not None
    # After the primary profiles, which win for a size with both.
    out.update({D: e for D, e in deep.items() if D not in out})
    return InterfaceSection(sizes=out) if out else None


def extras_design(W, H0, sizes, seeds, seed0=10_000, tracers=(128, 24)):
    """The ``extras`` sweep: more seeds at the primary fill height, with the interface,
    tracers, surface and wake recorded (seeds from ``seed0``: distinct from the primary
    sweep's, so they add runs); the tracers, heave and stick-slip read them too."""
    return [("extras", {"W": W, "H0": H0}, {"D": list(sizes)}, f"{seed0}:{seed0 + seeds}",
             {"interface": True, "tracers": tuple(tracers), "surface": True, "wake": True})]


INTERFACE = Study(
    "interface", "interface", interface, claims=(claims.ALPHA,), design=extras_design,
    result=InterfaceSection,
    figures=(paper_figure(
        "interface", "interface z_I(r) with poweroid fits (dashed: the object's side vertex "
        "r = D)", "interface_figure",
        ("points and bands: +-1 standard error of the mean over runs",
         Intervals("alpha's intervals (legend)", method="percentile"))),))
