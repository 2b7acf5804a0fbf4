"""The interface section: poweroid fits to the mean interface, with bootstrap intervals."""

from __future__ import annotations

import warnings

import numpy as np

from .. import claims
from ..interface import InterfaceProfile, lambda_alpha_consistency
from ..stats import normal_quantile, percentile_interval, resample_runs
from ..study import Figure, Study
from .curves import fit_window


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


def _fit_entry(f, D, col, alt, n_runs, g, trusted, cfg):
    col = col[np.isfinite(col)]
    ci = list(percentile_interval(col, cfg.level)) if len(col) >= 10 else [np.nan, np.nan]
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


def _size(runs, g, D, trusted, cfg, rng):
    depths = [q * D for q in cfg.interface_depths_D if trusted[0] <= q * D <= trusted[1]]
    if not depths:
        return None
    prof = InterfaceProfile(depths, tolerance=cfg.interface_tolerance).compute(runs)
    fits = prof.fit(min_fraction=cfg.interface_min_fraction)
    # Sensitivity to the first fitted column (the object's corner bends the profile).
    alt = _quiet_alphas(runs, depths, cfg.interface_tolerance, r_min=D + cfg.interface_alt_r_min,
                        min_fraction=cfg.interface_min_fraction)
    boot = np.array([_quiet_alphas([runs[i] for i in rows], depths, cfg.interface_tolerance,
                                   min_fraction=cfg.interface_min_fraction)
                     for rows in resample_runs(len(runs), cfg.n_boot, rng)], float)
    entries = [_fit_entry(f, D, boot[:, j], alt[j], len(runs), g, trusted, cfg)
               for j, f in enumerate(fits)]
    # The mean profile itself, for plots and the report.
    return {"fits": entries, "r": prof.r, "z": prof.z, "z_I": prof.z_I, "se": prof.se,
            "fraction": prof.fraction}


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


def interface(ctx) -> dict | None:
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
    return out or None


def extras_design(W, H0, sizes, seeds, seed0=10_000, tracers=(128, 24)):
    """The ``extras`` sweep: more seeds at the primary fill height, with the interface,
    tracers, surface and wake recorded (seeds from ``seed0``: distinct from the primary
    sweep's, so they add runs); the tracers, heave and stick-slip read them too."""
    return [("extras", {"W": W, "H0": H0}, {"D": list(sizes)}, f"{seed0}:{seed0 + seeds}",
             {"interface": True, "tracers": tuple(tracers), "surface": True, "wake": True})]


INTERFACE = Study(
    "interface", "interface", interface, claims=(claims.ALPHA,), design=extras_design,
    figures=(Figure("interface", "interface z_I(r) with poweroid fits",
                    "tetrisdrag.plot.paper:interface_figure", "inputs"),))
