"""The force sections: ``<F>(z)``, ``<F>`` against the immersion depth, the heave."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exponents import windowed_power_law
from ..force import BinnedRuns, MeanForce
from ..runs import by_size
from ..section import BySize, Section
from ..stats import value_at
from ..study import Figure, Study, paper_figure
from .curves import curve_dict


@dataclass(frozen=True, kw_only=True)
class ForceSection(Section):
    """The mean force of the primary runs.

    Attributes
    ----------
    bin_width : float
        The depth bins' width (rows).
    curves : dict
        ``{str(D): {z, mean, se, n}}``: ``<F>(z)`` per size.
    F_over_D2 : dict
        ``{str(D): {str(z/D): [value, se]}}`` at the table's depths.
    """

    bin_width: float
    curves: dict
    F_over_D2: dict


def force(ctx) -> ForceSection:
    """``<F>(z)`` per size, and ``F/D^2`` at the table's depths."""
    cfg = ctx.cfg
    curves, f_d2 = {}, {}
    for D, c in ctx.curves.items():
        curves[str(D)] = curve_dict(c)
        f_d2[str(D)] = {str(x): list(value_at(x * D, c.z, c.mean / D**2, (c.se / D**2) ** 2))
                        for x in cfg.table_depths_D}
    return ForceSection(bin_width=cfg.bin_width, curves=curves, F_over_D2=f_d2)


def _offset(runs_D, D, depths_D, tolerance):
    """Immersion minus z: how much deeper the object is below the heaved surface,
    averaged over the steps within ``tolerance`` rows of each depth."""
    dz = np.concatenate([r.extras["surface_y"] - r.h_s for r in runs_D])
    zz = np.concatenate([r.z for r in runs_D])
    return {str(q): float(np.mean(dz[np.abs(zz - q * D) <= tolerance]))
            if np.any(np.abs(zz - q * D) <= tolerance) else None for q in depths_D}


def _immersion_fit(runs_D, window, cfg):
    di = [r.z + r.extras["surface_y"] - r.h_s for r in runs_D]
    F = [r.F for r in runs_D]
    try:
        fi = windowed_power_law(di, F, window, n_boot=cfg.n_boot, ci=cfg.level, seed=cfg.seed)
        fz = windowed_power_law([r.z for r in runs_D], F, window, n_boot=cfg.n_boot,
                                ci=cfg.level, seed=cfg.seed)
    except ValueError:
        return None
    return {"window": list(window), "lambda_immersion": fi.lambda_, "ci_immersion": list(fi.ci),
            "lambda_z": fz.lambda_, "ci_z": list(fz.ci), "n_runs": len(runs_D)}


@dataclass(frozen=True, kw_only=True)
class ImmersionSection(Section):
    """``<F>`` against the depth below the heaved surface, per size.

    Attributes
    ----------
    curves : dict
        ``{str(D): curve}`` against the immersion depth.
    fits : dict
        ``{str(D): {window, lambda_immersion, ci_immersion, lambda_z, ci_z, n_runs}}``:
        the power law in the trusted window against either depth.
    offset : dict
        ``{str(D): {str(z/D): mean immersion - z}}``.
    curves_z : dict
        ``{str(D): curve}`` of the same runs against ``z``.
    """

    curves: dict
    fits: dict
    offset: dict
    curves_z: dict


def immersion(ctx) -> ImmersionSection | None:
    """``<F>`` against the depth below the current (heaved) surface, beside ``<F>(z)``."""
    cfg = ctx.cfg
    with_surf = [r for r in ctx.primary if "surface_y" in r.extras]
    if not with_surf:
        return None
    out = {"curves": {}, "fits": {}, "offset": {}, "curves_z": {}}
    mfi = MeanForce(cfg.bin_width, depth="immersion").compute(with_surf)
    mfz = MeanForce(cfg.bin_width).compute(with_surf)
    for D, c in mfi.curves.items():
        out["curves"][str(D)] = curve_dict(c)
        runs_D = [r for r in with_surf if r.D == D]
        out["offset"][str(D)] = _offset(runs_D, D, cfg.table_depths_D, cfg.immersion_tolerance)
        if len(runs_D) >= 2 and ctx.trusted[D] is not None:
            fit = _immersion_fit(runs_D, ctx.trusted[D], cfg)
            if fit is not None:
                out["fits"][str(D)] = fit
        out["curves_z"][str(D)] = curve_dict(mfz.curves[D])
    return ImmersionSection(**out)


HEAVE_DEFINITION = ("max_heave: max over columns of surface_y - h_s after each step, "
                    "against the depth of the object's top after the step (z - 2), mean "
                    "over runs; baseline: the same for the settled bed (its roughness); "
                    "max_rise: max over columns of surface_y - surface_y0; "
                    "heave_above_object: surface_above_object - h_s")


def _heave_of(runs, D, bin_width, depths_D):
    zs, hs, ha, hr, base = [], [], [], [], []
    for run in runs:
        h_s = run.h_s
        s = np.asarray(run.variable("surface_y"), float)
        s0 = np.asarray(run.variable("surface_y0"), float)
        # After step k the object's top is at depth z_k - 2.
        zs.append(run.z - 2.0)
        hs.append(s.max(axis=1) - h_s)
        hr.append((s - s0).max(axis=1))
        ha.append(np.asarray(run.variable("surface_above_object"), float) - h_s)
        base.append(s0.max() - h_s)
    b_max = BinnedRuns(zs, hs, bin_width).curve()
    b_rel = BinnedRuns(zs, hr, bin_width).curve()
    b_above = BinnedRuns(zs, ha, bin_width).curve()
    keep = b_max.z >= 0
    return {"z": b_max.z[keep], "max_heave": b_max.mean[keep], "max_heave_se": b_max.se[keep],
            "max_rise": b_rel.mean[keep], "max_rise_se": b_rel.se[keep],
            "heave_above_object": b_above.mean[keep],
            "heave_above_object_se": b_above.se[keep], "n_runs": len(runs),
            "baseline": float(np.mean(base)),
            "peak": float(np.nanmax(b_max.mean)),
            "z_at_peak": float(b_max.z[int(np.nanargmax(b_max.mean))]),
            "at": {str(q): list(value_at(q * D, b_max.z, b_max.mean, b_max.se**2))
                   for q in depths_D}}


@dataclass(frozen=True, kw_only=True)
class HeaveSection(BySize):
    """The surface heave per size: each entry's ``z, max_heave, max_rise,
    heave_above_object`` (each with its ``_se``), ``n_runs, baseline, peak, z_at_peak,
    at``.

    Attributes
    ----------
    definition : str
        What each quantity is.
    """

    definition: str = HEAVE_DEFINITION


def heave(ctx) -> HeaveSection | None:
    """The surface heave per size, from the primary runs that record ``surface_y``."""
    runs = [r for r in ctx.primary if r.has("surface_y") and len(r.dims("surface_y")) == 2]
    if not runs:
        return None
    bw = max(ctx.cfg.heave_bin_width, ctx.cfg.bin_width)
    return HeaveSection(sizes={str(D): _heave_of(g, D, bw, ctx.cfg.table_depths_D)
                               for D, g in by_size(runs).items()})


def force_design(W, H0, sizes, seeds):
    """The primary sweep: every size at one fill height, seeds ``0 .. seeds - 1``."""
    return [("force", {"W": W, "H0": H0}, {"D": list(sizes)}, f"0:{seeds}", {})]


FORCE = Study(
    "force", "mean force", force, design=force_design, result=ForceSection,
    figures=(paper_figure("fig2_snapshots", "Fig. 2 analogue: the lifted cluster, the "
                          "relaxation, the next lift", "snapshot_figure", "one run, no intervals"),
             paper_figure("fig3_force_collapse", "Fig. 3 analogue: <F>(z) per size and F/D^2 vs "
                          "z/D (dashed: slope 2)", "force_collapse_figure",
                          "bands: +-1 standard error of the mean over runs, no bootstrap")))

IMMERSION = Study(
    "immersion", "immersion depth", immersion, result=ImmersionSection,
    figures=(Figure("depth_heave", "force vs the depth below the current surface, and the "
                    "surface heave", "tetrisdrag.plot.history:depth_figure", "inputs",
                    intervals="lines: means over runs, no intervals"),))

HEAVE = Study("heave", "heave", heave, result=HeaveSection)
