"""The studies' sections: one function per claim row beyond the paper's figures.

Each function takes the runs (every finished run of the input, of any
family: it finds its own ensemble with :mod:`..designs`) or, for the
fluctuations, the primary sweep's runs, and returns its typed result
(:mod:`.study_results`), or ``None`` when the data hold no such ensemble. Each is declared
as a :class:`~tetrisdrag.analysis.study.Study` with its claim, figures and
the sweeps of its design. The settings are those of the analysis's
:class:`~tetrisdrag.analysis.config.AnalysisConfig`.
"""

from __future__ import annotations

import numpy as np

from .. import claims
from ..cluster import ClusterShape
from ..config import AnalysisConfig
from ..designs import (angle_sweeps, cap_sizes, drive_series, other_widths,
                       shape_groups, shape_sweeps, similar_design, similar_sweeps, speed_sweeps,
                       start_series, start_sweeps)
from ..geometry import DriveComparison, ShapeComparison
from ..grouping import runs_by_attr
from ..history import VARIABLES, StartDependence, by_start_depth_D
from ..runs import RECORDED, as_runs, by_size, floor_edge
from .fluctuations import memory, step_correlation, taller_runs
from ..scaling import size_scaling
from ..similarity import SizeSpread, start_depths_D
from ..speed import CapResponse, PairedCaps, band_means
from ..stats import bootstrap, resampled_means
from ..stepnoise import ForceDecomposition, RelativeChangeACF
from ..study import Figure, Intervals, Study
from .study_results import (AngleSection, HistoryStudySection, ShapeSection, SimilarSection,
                            SpeedSection, StepChangesSection)


def _acf_dict(a: RelativeChangeACF) -> dict:
    return {"acf": a.acf, "ci": [a.ci_low, a.ci_high], "band": a.band, "n_pairs": a.n_pairs,
            "n_runs": a.n_runs}


def step_changes(primary, cfg: AnalysisConfig, longer=None) -> StepChangesSection | None:
    """``dF/F``'s pooled autocorrelation (plain, detrended, per size), the decomposition,
    the portmanteau test and the residuals' integrated time (beside that of the runs in
    ``longer``, ``{D: runs}`` of a taller fill height).

    ``None`` when no run has two steps in the depth window; sizes whose runs
    are too short for a measure are left out of it.
    """
    runs = as_runs(primary)
    # The claim is decided on the force sweep: where the primary ensemble also holds the
    # extras sweep's runs (same parameters, other seeds, interface etc. recorded), pool
    # the runs that recorded nothing else.
    plain = [r for r in runs if not set(r.extras) - {"xc", *RECORDED}]
    pool = "every run"
    if plain and len(plain) < len(runs):
        runs, pool = plain, "runs without extras"
    kw = dict(max_lag=cfg.dff_max_lag, z_min_D=cfg.z_min_D, floor_D=cfg.floor_D,
              n_boot=cfg.n_boot, ci=cfg.level, seed=cfg.seed)
    try:
        pooled = RelativeChangeACF(**kw).compute(runs)
    except ValueError:
        return None
    out = {"lags": pooled.lags, "reference": pooled.reference, **_acf_dict(pooled), "pool": pool,
           "detrended": _acf_dict(RelativeChangeACF(detrend=True, **kw).compute(runs)),
           "per_size": {}, "decomposition": {},
           "correlation": step_correlation(runs, cfg), "memory": memory(runs, longer or {}, cfg)}
    ensembles = {D: g for D, g in by_size(runs).items() if len(g) >= 2}
    for D, group in ensembles.items():
        try:
            out["per_size"][str(D)] = _acf_dict(RelativeChangeACF(**kw).compute(group))
        except ValueError:
            continue
    fd = ForceDecomposition(cfg.slow_lags, cfg.noise_lags, cfg.noise_smooth, cfg.z_min_D,
                            cfg.floor_D, cfg.level).compute([r for g in ensembles.values() for r in g])
    for D, s in fd.sizes.items():
        out["decomposition"][str(D)] = {
            "residual_acf": s.residual_acf, "slow_fraction": s.slow_fraction,
            "xi_steps": s.xi_steps, "xi_z_D": s.xi_z_D, "noise_acf": s.noise_acf,
            "noise_band": s.noise_band, "noise_white": s.noise_white,
            "noise_excess_max": float(np.nanmax(s.noise_excess)), "n_runs": s.n_runs}
    return StepChangesSection(**out)


def _spread_dict(sp: SizeSpread) -> dict:
    return {"d0": sp.d0, "value": sp.value, "value_ci": sp.value_ci, "spread": sp.spread,
            "spread_ci": sp.spread_ci, "deviation": sp.deviation,
            "deviation_ci": sp.deviation_ci, "step": sp.step, "step_ci": sp.step_ci}


def _spread(runs, cfg, z_D):
    """The :class:`SizeSpread` of ``runs`` at the depths of ``z_D`` inside every size's
    window, and those depths; None where there are none."""
    top = min(floor_edge(r.h_s, r.D, cfg.floor_D, r.shape) / r.D for r in runs)
    q = tuple(x for x in z_D if x <= top)
    if not q:
        return None
    return SizeSpread(q, n_boot=cfg.n_boot, ci=cfg.level, seed=cfg.seed, z_min_D=cfg.z_min_D,
                      floor_D=cfg.floor_D, bin_width=cfg.bin_width).compute(runs), q


def _size_spread(runs, cfg, z_D):
    """Plain and effective-size spreads of ``runs`` at the depths inside every size's window,
    and how ``F / D^2`` scales with the size there."""
    made = _spread(runs, cfg, z_D)
    if made is None:
        return None
    sp, q = made
    out = {"sizes": sp.sizes, "z_D": q, **_spread_dict(sp),
           "fss": size_scaling(sp.sizes, sp.value, sp.samples, cfg.level)}
    try:
        sp.fit_d0()
        out["effective"] = _spread_dict(sp)
    except ValueError:
        out["effective"] = None
    return out


def similar_collapse(runs, cfg: AnalysisConfig) -> SimilarSection | None:
    """The collapse of the design ``H0 = c D``: spreads, deviations, ``D + d0``."""
    c, runs = similar_design(as_runs(runs))
    return None if c is None else similar_section(c, runs, cfg)


def similar_section(c: int, runs, cfg: AnalysisConfig) -> SimilarSection | None:
    """The collapse of ``runs``, the design ``H0 = c D`` (one run per size and seed)."""
    out = _size_spread(runs, cfg, cfg.similar_z_D)
    if out is None:
        return None
    return SimilarSection(**out, H0_over_D=c, z0_D=start_depths_D(runs),
                          n_runs={str(D): len(g) for D, g in by_size(runs).items()})


def _start_dict(sd: StartDependence) -> dict:
    return {str(D): {"H0": sd.fill_heights[D], "z0_D": sd.starts[D],
                     **{k: getattr(sd, k)[D] for k in ("value", "ratio", "slope", "mismatch")},
                     **{k + "_ci": getattr(sd, k + "_ci")[D]
                        for k in ("value", "ratio", "slope", "mismatch")}}
            for D in sd.starts}


def history_study(runs, cfg: AnalysisConfig) -> HistoryStudySection | None:
    """``<F>`` from several start depths in each depth variable, and ``f(z/D, z0/D)``."""
    return start_section(start_series(as_runs(runs)), cfg)


def start_section(series: dict, cfg: AnalysisConfig) -> HistoryStudySection | None:
    """:func:`history_study` of the series ``{D: runs}`` (each size from two starts or
    more); None if it is empty."""
    if not series:
        return None
    runs = [r for group in series.values() for r in group]
    out = {"at_D": cfg.study_at_D, "variables": {}}
    for var in VARIABLES:
        use = [r for r in runs if var != "immersion" or "surface_y" in r.extras]
        sd = StartDependence(var, **_grouped(cfg)).compute(use)
        out["variables"][var] = _start_dict(sd) or None
    scaling = {}
    for c, group in by_start_depth_D(runs).items():
        if len(by_size(group)) >= 2:
            made = _spread(group, cfg, cfg.similar_z_D)
            if made is not None:
                sp, q = made
                scaling[str(c)] = {"sizes": sp.sizes, "z_D": q, "value": sp.value,
                                   "spread": sp.spread, "spread_ci": sp.spread_ci}
    return HistoryStudySection(**out, scaling=scaling)


def _fields(obj, names) -> dict:
    return {n: getattr(obj, n) for n in names}


def _grouped(cfg: AnalysisConfig) -> dict:
    """The settings every per-group study shares: depths, bootstrap, depth window, bins."""
    return dict(at_D=cfg.study_at_D, n_boot=cfg.n_boot, ci=cfg.level, seed=cfg.seed,
                z_min_D=cfg.z_min_D, floor_D=cfg.floor_D, bin_width=cfg.bin_width,
                interval=cfg.interval)


def _cap_size(runs, cfg: AnalysisConfig) -> dict:
    """One size's response to the cap: per cap (:class:`CapResponse`) and paired by seed
    against the uncapped runs (:class:`PairedCaps`)."""
    groups = runs_by_attr(runs, "max_sweeps")
    cr = CapResponse(**_grouped(cfg)).compute(groups)
    out = _fields(cr, ("force", "force_ci", "exponent", "exponent_ci", "wake_void",
                       "wake_void_ci", "heave", "heave_ci", "capped_fraction", "sweeps_median",
                       "sweeps_p90"))
    out["caps"] = [-1 if c is None else c for c in cr.caps]
    out["n_runs"] = len(runs)
    try:
        pc = PairedCaps(**_grouped(cfg)).compute(groups)
    except ValueError:
        out["paired"] = None
        return out
    out["paired"] = {**_fields(pc, ("ratio", "ratio_ci", "step", "step_ci", "difference_ci",
                                    "law", "law_ci",
                                    "chi2", "dof", "p_fit", "n_seeds")),
                     "caps": [-1 if c is None else c for c in pc.caps], "speed": pc.speed}
    return out


def speed_study(runs, cfg: AnalysisConfig) -> SpeedSection | None:
    """The response to the relaxation cap ``max_sweeps`` at every size of the cap series
    (see :class:`~tetrisdrag.analysis.speed.CapResponse` and
    :class:`~tetrisdrag.analysis.speed.PairedCaps`)."""
    series = cap_sizes(as_runs(runs))
    if not series:
        return None
    sizes = {str(D): _cap_size(group, cfg) for D, group in series.items()}
    first = next(iter(series.values()))[0]
    caps = sorted({c for e in sizes.values() for c in e["caps"]},
                  key=lambda c: np.inf if c == -1 else c)
    return SpeedSection(caps=caps, speed=[0.0 if c == -1 else 1.0 / c for c in caps],
                        at_D=cfg.study_at_D, H0=first.H0, W=first.W,
                        n_runs=sum(e["n_runs"] for e in sizes.values()), sizes=sizes)


def angle_study(runs, cfg: AnalysisConfig) -> AngleSection | None:
    """Drives at several angles (see :class:`~tetrisdrag.analysis.geometry.DriveComparison`)."""
    runs = as_runs(runs)
    series = drive_series(runs)
    if not series:
        return None
    groups = runs_by_attr(series, "drive")
    dc = DriveComparison(**_grouped(cfg)).compute(groups)
    out = _fields(dc, ("D", "drives", "angle", "force", "force_ci", "exponent", "exponent_ci",
                       "per_row", "per_row_ci", "relative_per_row", "path_slope", "mirror",
                       "breakout", "breakout_ci", "work", "work_ci", "sideways", "fit_from"))
    return AngleSection(
        **out, at_D=cfg.study_at_D, H0=series[0].H0, n_runs=len(series),
        curves={d: {"z": z, "per_row": f} for d, (z, f) in zip(dc.drives, dc.curves)},
        cluster=_cluster(groups, cfg), width=_width_check(runs, series, dc, cfg))


def _width_check(runs, series, dc: DriveComparison, cfg: AnalysisConfig) -> dict | None:
    """Force per row risen at the series' width over that at another width, per drive.

    The ratio's interval is the widest the two drives' own intervals allow
    (lower over upper, upper over lower): conservative, and no joint resampling
    of two independent ensembles is needed.
    """
    other = other_widths(runs, series)
    if not other:
        return None
    groups = runs_by_attr(other, "drive")
    oc = DriveComparison(**_grouped(cfg)).compute(groups)
    i = {d: k for k, d in enumerate(dc.drives)}
    common = [d for d in oc.drives if d in i]
    main = np.array([dc.per_row[i[d]] for d in common])
    lo, hi = (np.array([dc.per_row_ci[s, i[d]] for d in common]) for s in (0, 1))
    ref = oc.per_row[[oc.drives.index(d) for d in common]]
    rlo, rhi = (oc.per_row_ci[s, [oc.drives.index(d) for d in common]] for s in (0, 1))
    return {"W": series[0].W, "other_W": other[0].W, "drives": common,
            "ratio": main / ref, "ratio_ci": [lo / rhi, hi / rlo],
            "n_runs": {str(d): len(groups[d]) for d in common}}


def _cluster(groups, cfg: AnalysisConfig) -> dict | None:
    """The lifted cluster's shape per drive, from the runs that recorded the interface
    (another sweep's runs of the same parameters may be in the series without it)."""
    groups = {d: kept for d, runs in groups.items()
              if (kept := [r for r in runs if "interface_y" in r.extras])}
    if not groups:
        return None
    cs = ClusterShape(**_grouped(cfg)).compute(groups)
    names = ("lead_extent", "trail_extent", "lead_slope", "trail_slope")
    # only the columns the cluster ever reaches: the rest of the lattice is empty
    used = np.flatnonzero(cs.fraction.max(axis=(0, 1)) > 0)
    cols = slice(used.min(), used.max() + 1) if len(used) else slice(0, 0)
    return {"drives": cs.drives, "r_D": cs.r[cols] / cs.D, "profile": cs.profile[..., cols],
            "fraction": cs.fraction[..., cols], "n_runs": cs.n_runs,
            **_fields(cs, names + tuple(n + "_ci" for n in names))}


def _distance_ci(ci, target):
    """The interval of ``|lambda - target|`` from ``lambda``'s interval."""
    lo, hi = ci
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return [np.nan, np.nan]
    return [0.0 if lo <= target <= hi else min(abs(lo - target), abs(hi - target)),
            max(abs(lo - target), abs(hi - target))]


def _prefactor_ratios(groups, sc: ShapeComparison, cfg: AnalysisConfig, reference: str):
    """``<F>`` of each shape over the reference shape's at each depth of ``at_D``, the
    runs paired by their rank in seed (a resample draws ranks)."""
    at = np.asarray(cfg.study_at_D, float) * sc.D
    by = {s: sorted(groups[s], key=lambda r: (r.seed is None, r.seed)) for s in sc.shapes}
    n = min(len(v) for v in by.values())
    F = np.stack([band_means(by[s][:n], at) for s in sc.shapes])      # shape, run, at
    k = sc.shapes.index(reference)

    def ratios(idx):
        m = np.stack([resampled_means(f, idx) for f in F])
        return np.moveaxis(m / m[k], 0, 1)

    value = ratios(np.arange(n)[None, :])[0]
    lo, hi = bootstrap(ratios, n, n_boot=cfg.n_boot, seed=cfg.seed, level=cfg.level,
                       method="percentile") if n >= 2 else (value * np.nan,) * 2
    return value, np.stack([lo, hi]), n


def _shape_group(runs, cfg: AnalysisConfig) -> dict:
    groups = runs_by_attr(runs, "shape")
    sc = ShapeComparison(cfg.experiment_lambda, **_grouped(cfg)).compute(groups)
    reference = "diamond" if "diamond" in sc.shapes else sc.shapes[0]
    ratio, ratio_ci, n = _prefactor_ratios(groups, sc, cfg, reference)
    out = _fields(sc, ("shapes", "force", "force_ci", "exponent", "exponent_ci", "prefactor",
                       "distance"))
    dist_ci = [_distance_ci(ci, cfg.experiment_lambda) for ci in np.asarray(sc.exponent_ci).T]
    k = int(np.argmin(sc.distance))
    others = [d for j, d in enumerate(dist_ci) if j != k]
    separated = bool(others) and all(dist_ci[k][1] < d[0] for d in others)
    out.update(reference=reference, ratio=ratio, ratio_ci=ratio_ci, n_paired=n,
               distance_ci=dist_ci, nearest=sc.shapes[k], separated=separated,
               n_runs=len(runs))
    return out


def shape_study(runs, cfg: AnalysisConfig) -> ShapeSection | None:
    """Shapes at one width, at every fill height and size run with several shapes: the
    exponent, its distance to the experiment's, and the prefactor ratios to the diamond
    (see :class:`~tetrisdrag.analysis.geometry.ShapeComparison`)."""
    series = shape_groups(as_runs(runs))
    if not series:
        return None
    groups = {f"H0={H0}, D={D}": _shape_group(g, cfg) for (H0, D), g in series.items()}
    named = {g["nearest"] for g in groups.values()}
    nearest = named.pop() if len(named) == 1 and all(g["separated"]
                                                     for g in groups.values()) else None
    first = next(iter(series.values()))[0]
    return ShapeSection(target=cfg.experiment_lambda, at_D=cfg.study_at_D, W=first.W,
                        groups=groups, nearest=nearest,
                        n_runs=sum(g["n_runs"] for g in groups.values()))


def _all(ctx):
    """Every finished run, of any family: each study finds its own ensemble in it."""
    return ctx.selection.finished


def _added_study(key, label, fn, claim, design, result, figures) -> Study:
    """The study of an ensemble added to the primary sweep: ``fn(runs, cfg)`` finds it among
    every finished run; where there is none, the analysis notes it."""
    return Study(key, label, lambda ctx: fn(_all(ctx), ctx.cfg), claims=(claim,),
                 design=design, empty_note=True, result=result, figures=figures)


def _figure(stem, caption, draw, *intervals):
    return Figure(stem, caption, f"tetrisdrag.plot.studies:{draw}", intervals=intervals)


#: The intervals the analysis forms by the percentile method whatever the config's kind.
_PERCENTILE = Intervals("error bars", method="percentile")


STEP_CHANGES = Study(
    "step_changes", "dF/F and the force decomposition",
    lambda ctx: step_changes(ctx.primary, ctx.cfg, taller_runs(ctx)),
    claims=(claims.FLUCTUATIONS,),
    empty_note=True, result=StepChangesSection,
    figures=(_figure("study_step_changes", "autocorrelation of dF/F (the paper's Fig. 4 "
                     "quantity) with the white-noise-on-a-trend reference, the {level} white-noise band "
                     "(blue) and the effect the rule calls negligible (grey); the residual's "
                     "slow part and the step noise per size", "step_changes_plot", _PERCENTILE),))

SIMILAR = _added_study(
    "similar", "collapse at H0 = c D", similar_collapse, claims.COLLAPSE, similar_sweeps,
    SimilarSection,
    figures=(_figure("study_similar_collapse", "F/D^2 at fixed z/D across sizes started at "
                     "H0 = c D, the exponent a of F ~ D^a between consecutive sizes (dotted: the "
                     "collapse rule's a = 2), and the relative spread (also in D + d0)",
                     "similar_collapse_plot", _PERCENTILE),))

HISTORY_STUDY = _added_study(
    "history_study", "start depth", history_study, claims.HISTORY, start_sweeps,
    HistoryStudySection,
    figures=(_figure("study_history", "<F> at fixed depth (one panel per z/D) against the "
                     "start depth z0/D, per size", "history_study_plot", _PERCENTILE),
             _figure("study_history_mismatch", "rms relative difference of consecutive "
                     "starts' curves in z, distance travelled and immersion depth, per size "
                     "and pair of fill heights", "history_mismatch_plot", _PERCENTILE),
             _figure("study_history_scaling", "F/D^2 against z/D at each start depth z0/D "
                     "shared by two sizes or more (markers: sizes; lines: their mean)",
                     "history_scaling_plot", "means over runs, no intervals")))

SPEED = _added_study(
    "speed", "relaxation cap", speed_study, claims.SPEED, speed_sweeps, SpeedSection,
    figures=(_figure("study_speed", "the force at each relaxation cap over the uncapped "
                     "force (paired by seed: the same beds at every cap) against the drive "
                     "speed v = 1/cap on a log axis, per size, with the fitted law 1 + A "
                     "v^beta (lines; dashed: 1, uncapped); the exponent (dashed: uncapped), "
                     "wake void and heave against v", "speed_plot",
                     Intervals("the ratios' error bars", over="seeds", method="percentile"),
                     Intervals("the exponent's", method="percentile"),
                     Intervals("the wake void's and the heave's")),))

ANGLE = _added_study(
    "angle", "drive angle", angle_study, claims.ANGLE, angle_sweeps, AngleSection,
    figures=(_figure("study_angle", "work against gravity and force per row of vertical "
                     "progress (log axes) and the exponent before the breakout against the "
                     "drive's angle; open red markers: drives with sideways pushes (2g, 0), outside "
                     "the model's applicability", "angle_plot",
                     Intervals("error bars of the work and the force"),
                     Intervals("the exponent's", method="percentile")),
             _figure("study_angle_detail", "force per row risen against depth, and the lifted "
                     "cluster's shape per drive (red: drives with sideways pushes, outside the "
                     "model's applicability)", "angle_detail_plot",
                     "means over runs, no intervals")))

SHAPE = _added_study(
    "shape", "object shape", shape_study, claims.SHAPE, shape_sweeps, ShapeSection,
    figures=(_figure("study_shape", "exponent of each shape at one width (2D + 1) per fill "
                     "height and size, beside the experiment's (dashed), and its force over the "
                     "diamond's at the comparison depths (runs paired by seed; dashed: 1)",
                     "shape_plot", Intervals("error bars", over="paired runs",
                                             method="percentile")),))
