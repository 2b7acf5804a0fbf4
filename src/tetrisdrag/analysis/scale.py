"""The scale study's section: finite-size scaling, start depth, width check, column.

:func:`scale_study` finds the runs of each design of
:func:`~.designs.scale_sweeps` among the finished runs by their parameters
(a run of two designs of equal parameters counts for both), says which
designs are complete and which are missing or partial, and analyses what
there is:

- ``fss``: per family ``H0 = c D``, :class:`~.finite_size.FiniteSizeScaling`;
- ``history``: per size of the start-depth design,
  :class:`~.start_depth.StartConvergence`;
- ``width``: per ``(H0, D)`` run at the design's width and at twice it (the
  width check), the force at fixed depths at ``2W`` over that at ``W``,
  flagged where it changed;
- ``column``: per size, :class:`~.dilatancy.ColumnMechanism`.

A design with no runs leaves its part empty; nothing fails on a partial
directory.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .depths import at_depths
from .designs import _plain, finished, lattice_width, scale_sweeps
from .dilatancy import ColumnMechanism, has_column
from .errors import AnalysisError
from .finite_size import FiniteSizeScaling, fit_p_value
from .runs import as_runs, select
from .section import Section, optional
from .start_depth import StartConvergence
from .stats import group_means, percentile_interval

#: The families of the finite-size scaling: ``H0 = c D``.
FAMILIES = (25, 50)
#: The sizes of the start-depth design.
HISTORY_SIZES = (2, 4, 8)


def _key(run):
    return tuple(int(getattr(run, k)) for k in ("W", "H0", "D", "seed"))


def design_runs(runs) -> dict:
    """``{(W, H0, D, seed): Run}`` of the finished plain runs, the copy with the most
    variables kept."""
    out = {}
    for run in finished(runs):
        if _plain(run) and (_key(run) not in out
                            or run.n_variables > out[_key(run)].n_variables):
            out[_key(run)] = run
    return out


def inventory(runs: dict) -> list:
    """Per design sweep: its parameters, runs expected and found, ``complete``."""
    out = []
    for name, base, grid, seeds, options in scale_sweeps():
        a, b = (int(s) for s in seeds.split(":"))
        W, H0, D = base["W"], base["H0"], grid["D"][0]
        found = sum(1 for s in range(a, b) if (W, H0, D, s) in runs
                    and (not options.get("column") or runs[(W, H0, D, s)].has("column_sites")))
        out.append({"sweep": name, "W": W, "H0": H0, "D": D, "expected": b - a,
                    "found": found, "complete": found == b - a})
    return out


def _select(runs: dict, keep) -> list:
    return [run for (W, H0, D, _), run in sorted(runs.items()) if keep(W, H0, D)]


def family_runs(runs: dict, c: int) -> list:
    """The runs of the finite-size family ``H0 = c D`` at the design's widths."""
    return _select(runs, lambda W, H0, D: H0 == c * D and W == lattice_width(H0, D))


def _fss(runs, cfg) -> dict:
    out = {}
    for c in FAMILIES:
        group = family_runs(runs, c)
        try:
            f = FiniteSizeScaling(cfg.scale_bin_D, cfg.scale_z_D, cfg.z_min_D, cfg.floor_D,
                                  cfg.n_boot, cfg.level, cfg.seed,
                                  cfg.scale_agree_rel).compute(group)
        except AnalysisError:
            out[str(c)] = None
            continue
        fit = f.fit
        out[str(c)] = {
            "sizes": f.sizes, "n_runs": {str(D): n for D, n in f.n_runs.items()},
            "z_D": f.x, "F_D2": f.F_D2, "F_D2_ci": f.F_D2_ci,
            "fit": None if fit is None else {
                "omega": fit.omega, "omega_ci": f.omega_ci, "y": fit.y, "y_ci": f.y_ci,
                "b": fit.b, "chi2_per_dof": fit.chi2_per_dof, "dof": fit.dof,
                "p_value": fit_p_value(fit), "at_bound": fit.at_bound,
                "correction": fit.correction(f.sizes)},
            "a": f.a, "a_ci": f.a_ci, "a_table": f.tabulated(),
            "d": f.d, "d_ci": f.d_ci, "agree": f.agree, "converging": f.converging,
            "converged_from": f.converged_from}
    return out


def history_runs(runs: dict, D: int) -> list:
    """The start-depth design's runs of size ``D``: those that recorded the column, at the
    design's widths."""
    return [r for r in _select(runs, lambda W, H0, D_: D_ == D and W == lattice_width(H0, D))
            if has_column(r)]


def _history(runs, cfg) -> dict:
    out = {}
    for D in HISTORY_SIZES:
        try:
            s = StartConvergence(cfg.scale_depths, cfg.scale_u, cfg.scale_tolerance,
                                 cfg.z_min_D, cfg.floor_D, cfg.n_boot, cfg.level, cfg.seed,
                                 cfg.scale_agree_rel).compute(history_runs(runs, D))
        except AnalysisError:
            out[str(D)] = None
            continue
        out[str(D)] = {
            "starts": s.starts, "z0": s.z0, "n_runs": {str(h): n for h, n in s.n_runs.items()},
            "depths": s.depths_used, "common_depths": s.common_depths,
            "F": s.F, "F_ci": s.F_ci, "ratio": s.ratio, "ratio_ci": s.ratio_ci,
            "d": s.d, "d_ci": s.d_ci, "agree": s.agree, "converging": s.converging,
            "converged_from": s.converged_from, "u": list(s.u),
            "lambda_u": s.lambda_u, "lambda_u_ci": s.lambda_u_ci,
            "lambda_pooled": s.lambda_pooled, "lambda_pooled_ci": s.lambda_pooled_ci,
            "lambda_eff": s.lambda_eff, "lambda_eff_ci": s.lambda_eff_ci,
            "curves": {str(h): c for h, c in s.curves.items()}}
    return out


def width_ratio(narrow, wide, depths, cfg) -> dict | None:
    """``<F>`` at ``depths`` of the ``wide`` runs over the ``narrow`` ones, less 1, with the
    interval of independent resamples of each; ``flagged`` where it holds no 0 and exceeds
    ``cfg.scale_agree_rel``."""
    mats = [at_depths([r.z for r in g], [r.F for r in g], depths, cfg.scale_tolerance)
            for g in (select(narrow, cfg.z_min_D, cfg.floor_D),
                      select(wide, cfg.z_min_D, cfg.floor_D))]
    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)      # depths a width does not reach
        F = [np.nanmean(M, 0) for M in mats]
        boot = group_means(mats, cfg.n_boot, cfg.seed)
        ratio, samples = F[1] / F[0] - 1, boot[1] / boot[0] - 1
    ok = np.isfinite(ratio)
    if not ok.any():
        return None
    lo, hi = percentile_interval(samples[:, ok], cfg.level)
    flagged = ((lo > 0) | (hi < 0)) & (np.abs(ratio[ok]) > cfg.scale_agree_rel)
    return {"depths": [d for d, k in zip(depths, ok) if k], "ratio": ratio[ok],
            "ratio_ci": [lo, hi], "flagged": flagged, "any_flagged": bool(flagged.any())}


def _width(runs, cfg) -> dict:
    """Per ``(H0, D)`` with runs at the design's width and at twice it, the width check."""
    out = {}
    pairs = sorted({(H0, D) for (W, H0, D, _) in runs if W == 2 * lattice_width(H0, D)})
    for H0, D in pairs:
        W = lattice_width(H0, D)
        narrow = _select(runs, lambda w, h, d: (w, h, d) == (W, H0, D))
        wide = _select(runs, lambda w, h, d: (w, h, d) == (2 * W, H0, D))
        res = None
        if len(narrow) >= 2 and len(wide) >= 2:
            res = width_ratio(narrow, wide, [x * D for x in cfg.study_at_D]
                              + [d for d in cfg.scale_depths if d > max(cfg.study_at_D) * D],
                              cfg)
        out[f"H0-{H0}-D{D}"] = None if res is None else {
            "W": W, "H0": H0, "D": D, "n_runs": [len(narrow), len(wide)], **res}
    return out


def _column(runs, cfg) -> dict:
    out = {}
    for D in HISTORY_SIZES:
        group = history_runs(runs, D)
        try:
            m = ColumnMechanism(cfg.scale_depths, cfg.scale_tolerance, cfg.z_min_D,
                                cfg.floor_D, cfg.n_boot, cfg.level, cfg.seed).compute(group)
        except AnalysisError:
            out[str(D)] = None
            continue
        out[str(D)] = {"starts": m.starts, "n_runs": {str(h): n for h, n in m.n_runs.items()},
                       "depths": m.depths_used,
                       **{k: getattr(m, k) for k in (
                           "F", "F_ci", "phi", "phi_ci", "heave", "heave_ci", "r_heave",
                           "r_heave_ci", "r_phi", "r_phi_ci", "slope_heave", "slope_heave_ci",
                           "slope_phi", "slope_phi_ci", "phi_start", "phi_start_ci",
                           "breakout", "breakout_ci", "below_surface", "below_surface_ci")}}
    return out


@dataclass(frozen=True, kw_only=True)
class ScaleSection(Section):
    """The scale study's section (see the module docstring).

    Attributes
    ----------
    level, n_boot : float, int
        The intervals' level and resamples; ``interval`` their kind.
    interval : str
    agree_rel : float
        The relative difference within which two ensembles agree.
    inventory : list of dict
        Per design: its sweep, the runs found and whether it is complete.
    missing : list of str
        The sweeps not complete.
    fss, history, width, column : dict
        The four parts.
    verdicts : dict or None
        The sections the registry's claims that the study decides at its scale read
        (:mod:`.sections.scale`), each computed from one of its designs.
    """

    level: float
    n_boot: int
    interval: str
    agree_rel: float
    inventory: list
    missing: list
    fss: dict
    history: dict
    width: dict
    column: dict
    verdicts: dict | None = optional()


def scale_study(runs, cfg, verdicts=None) -> ScaleSection | None:
    """The scale study's section (see the module docstring); None where ``runs`` hold
    no ensemble of any of its designs. ``verdicts(runs, cfg)``, given the
    :func:`design_runs`, fills the section's ``verdicts``."""
    runs = design_runs(as_runs(runs))
    inv = inventory(runs)
    parts = {"fss": _fss(runs, cfg), "history": _history(runs, cfg),
             "width": _width(runs, cfg), "column": _column(runs, cfg)}
    if not any(v for part in parts.values() for v in part.values()):
        return None
    return ScaleSection(level=cfg.level, n_boot=cfg.n_boot, interval="percentile",
                        agree_rel=cfg.scale_agree_rel, inventory=inv,
                        missing=[row["sweep"] for row in inv if not row["complete"]],
                        verdicts=None if verdicts is None else verdicts(runs, cfg), **parts)
