"""The studies of issue 8 as JSON-able sections: one function per claim row.

Each function takes the results files (all of them; it finds its own
ensemble with :mod:`.designs`) or, for the fluctuations, the primary
sweep's runs, and returns a dict of plain values, or ``None`` when the
data hold no such ensemble. The settings are those of a
:class:`StudyConfig`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .designs import cap_series, drive_series, shape_series, similar_design, start_series
from .geometry import DriveComparison, ShapeComparison
from .grouping import runs_by_attr
from .history import VARIABLES, StartDependence, by_start_depth_D
from .runs import FLOOR_D, Z_MIN_D, Run, as_runs, by_size
from .similarity import SizeSpread, start_depths_D
from .speed import CapResponse
from .stepnoise import ForceDecomposition, RelativeChangeACF


@dataclass(frozen=True)
class StudyConfig:
    """The settings of the studies.

    Attributes
    ----------
    n_boot, seed : int
        Bootstrap resamples of runs, and their seed.
    z_min_D, floor_D, bin_width : float
        The depth window of every run and the depth bins.
    dff_max_lag : int
        Lags ``1..L`` of the ``dF/F`` autocorrelation.
    slow_lags, noise_lags, noise_smooth : int
        The decomposition's lags and running-mean width (steps).
    similar_z_D : tuple of float
        Depths ``z/D`` of the similar-design collapse (those beyond a size's
        window are dropped).
    study_at_D : tuple of float
        Depths ``z/D`` of the history, speed and geometry comparisons.
    experiment_lambda : float
        The experiment's withdrawal exponent the shapes are compared with.
    """

    n_boot: int = 200
    seed: int = 0
    z_min_D: float = Z_MIN_D
    floor_D: float = FLOOR_D
    bin_width: float = 2.0
    dff_max_lag: int = 10
    slow_lags: int = 60
    noise_lags: int = 10
    noise_smooth: int = 9
    similar_z_D: tuple = (5.0, 10.0, 20.0, 40.0)
    study_at_D: tuple = (10.0, 20.0, 40.0)
    experiment_lambda: float = 1.6


def _acf_dict(a: RelativeChangeACF) -> dict:
    return {"acf": a.acf, "ci": [a.ci_low, a.ci_high], "band": a.band, "n_pairs": a.n_pairs,
            "n_runs": a.n_runs}


def step_changes(primary, cfg: StudyConfig) -> dict | None:
    """``dF/F``'s pooled autocorrelation (plain, detrended, per size) and the decomposition."""
    runs = as_runs(primary)
    if len(runs) < 2:
        return None
    kw = dict(max_lag=cfg.dff_max_lag, z_min_D=cfg.z_min_D, floor_D=cfg.floor_D,
              n_boot=cfg.n_boot, seed=cfg.seed)
    pooled = RelativeChangeACF(**kw).compute(runs)
    out = {"lags": pooled.lags, "reference": pooled.reference, **_acf_dict(pooled),
           "detrended": _acf_dict(RelativeChangeACF(detrend=True, **kw).compute(runs)),
           "per_size": {}, "decomposition": {}}
    ensembles = {D: g for D, g in by_size(runs).items() if len(g) >= 2}
    for D, group in ensembles.items():
        out["per_size"][str(D)] = _acf_dict(RelativeChangeACF(**kw).compute(group))
    fd = ForceDecomposition(cfg.slow_lags, cfg.noise_lags, cfg.noise_smooth, cfg.z_min_D,
                            cfg.floor_D).compute([r for g in ensembles.values() for r in g])
    for D, s in fd.sizes.items():
        out["decomposition"][str(D)] = {
            "residual_acf": s.residual_acf, "slow_fraction": s.slow_fraction,
            "xi_steps": s.xi_steps, "xi_z_D": s.xi_z_D, "noise_acf": s.noise_acf,
            "noise_band": s.noise_band, "noise_white": s.noise_white,
            "noise_excess_max": float(np.nanmax(s.noise_excess)), "n_runs": s.n_runs}
    return out


def _spread_dict(sp: SizeSpread) -> dict:
    return {"d0": sp.d0, "value": sp.value, "value_ci": sp.value_ci, "spread": sp.spread,
            "spread_ci": sp.spread_ci, "deviation": sp.deviation,
            "deviation_ci": sp.deviation_ci, "step": sp.step, "step_ci": sp.step_ci}


def _size_spread(runs, cfg, z_D):
    """Plain and effective-size spreads of ``runs`` at the depths inside every size's window."""
    top = min(r.h_s / r.D for r in runs) - 2 - cfg.floor_D
    q = tuple(x for x in z_D if x <= top)
    if not q:
        return None
    sp = SizeSpread(q, n_boot=cfg.n_boot, seed=cfg.seed, z_min_D=cfg.z_min_D,
                    floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(runs)
    out = {"sizes": sp.sizes, "z_D": q, **_spread_dict(sp)}
    try:
        sp.fit_d0()
        out["effective"] = _spread_dict(sp)
    except ValueError:
        out["effective"] = None
    return out


def similar_collapse(datasets, cfg: StudyConfig) -> dict | None:
    """The collapse of the design ``H0 = c D``: spreads, deviations, ``D + d0``."""
    c, dss = similar_design(datasets)
    if c is None:
        return None
    runs = [Run.from_dataset(ds) for ds in dss]
    out = _size_spread(runs, cfg, cfg.similar_z_D)
    if out is None:
        return None
    out.update(H0_over_D=c, z0_D=start_depths_D(runs),
               n_runs={str(D): len(g) for D, g in by_size(runs).items()})
    return out


def _start_dict(sd: StartDependence) -> dict:
    return {str(D): {"H0": sd.fill_heights[D], "z0_D": sd.starts[D],
                     **{k: getattr(sd, k)[D] for k in ("value", "ratio", "slope", "mismatch")},
                     **{k + "_ci": getattr(sd, k + "_ci")[D]
                        for k in ("value", "ratio", "slope", "mismatch")}}
            for D in sd.starts}


def history_study(datasets, cfg: StudyConfig) -> dict | None:
    """``<F>`` from several start depths in each depth variable, and ``f(z/D, z0/D)``."""
    series = start_series(datasets)
    if not series:
        return None
    runs = [Run.from_dataset(ds) for dss in series.values() for ds in dss]
    out = {"at_D": cfg.study_at_D, "variables": {}}
    for var in VARIABLES:
        use = [r for r in runs if var != "immersion" or "surface_y" in r.extras]
        sd = StartDependence(var, cfg.study_at_D, cfg.n_boot, seed=cfg.seed, z_min_D=cfg.z_min_D,
                             floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(use)
        out["variables"][var] = _start_dict(sd) or None
    scaling = {}
    for c, group in by_start_depth_D(runs).items():
        if len(by_size(group)) >= 2:
            sp = _size_spread(group, cfg, cfg.similar_z_D)
            if sp is not None:
                scaling[str(c)] = {k: sp[k] for k in ("sizes", "z_D", "value", "spread",
                                                       "spread_ci")}
    out["scaling"] = scaling
    return out


def _fields(obj, names) -> dict:
    return {n: getattr(obj, n) for n in names}


def speed_study(datasets, cfg: StudyConfig) -> dict | None:
    """The response to the relaxation cap ``max_sweeps`` (see :class:`~.speed.CapResponse`)."""
    dss = cap_series(datasets)
    if not dss:
        return None
    cr = CapResponse(cfg.study_at_D, cfg.n_boot, seed=cfg.seed, z_min_D=cfg.z_min_D,
                     floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(
        runs_by_attr(dss, "max_sweeps"))
    out = _fields(cr, ("D", "speed", "force", "force_ci", "relative_force", "relative_force_ci",
                       "exponent", "exponent_ci", "wake_void", "wake_void_ci", "heave",
                       "heave_ci", "capped_fraction", "sweeps_median", "sweeps_p90"))
    out.update(caps=[-1 if c is None else c for c in cr.caps], at_D=cfg.study_at_D,
               H0=int(dss[0].attrs["H0"]), n_runs=len(dss))
    return out


def angle_study(datasets, cfg: StudyConfig) -> dict | None:
    """Drives at several angles (see :class:`~.geometry.DriveComparison`)."""
    dss = drive_series(datasets)
    if not dss:
        return None
    dc = DriveComparison(cfg.study_at_D, cfg.n_boot, seed=cfg.seed, z_min_D=cfg.z_min_D,
                         floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(
        runs_by_attr(dss, "drive", "0:1"))
    out = _fields(dc, ("D", "drives", "angle", "force", "force_ci", "exponent", "exponent_ci",
                       "per_row", "per_row_ci", "relative_per_row", "path_slope", "mirror"))
    out.update(at_D=cfg.study_at_D, H0=int(dss[0].attrs["H0"]), n_runs=len(dss))
    return out


def shape_study(datasets, cfg: StudyConfig) -> dict | None:
    """Shapes at one width (see :class:`~.geometry.ShapeComparison`)."""
    dss = shape_series(datasets)
    if not dss:
        return None
    sc = ShapeComparison(cfg.experiment_lambda, at_D=cfg.study_at_D, n_boot=cfg.n_boot, seed=cfg.seed, z_min_D=cfg.z_min_D,
                         floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(
        runs_by_attr(dss, "shape", "diamond"))
    out = _fields(sc, ("D", "shapes", "force", "force_ci", "exponent", "exponent_ci",
                       "prefactor", "distance", "nearest", "separated", "target"))
    out.update(at_D=cfg.study_at_D, H0=int(dss[0].attrs["H0"]), n_runs=len(dss))
    return out
