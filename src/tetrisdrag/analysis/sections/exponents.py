"""The exponent section: ``lambda_eff(z/D)``, windowed power laws, the asymptotic estimate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import claims
from ..designs import start_series
from ..exponents import LocalExponent, fit_two_term, windowed_power_law
from ..force import BinnedRuns
from ..history import _curve_at, by_start
from ..runs import select
from ..section import Section
from ..stats import percentile_interval, resample_runs
from ..study import Intervals, Study, paper_figure
from ..windows import in_windows
from .curves import fit_window


def windowed_fits(runs, trusted, D, cfg) -> list:
    """Windowed power laws in the z/D windows of ``cfg.window_edges_D`` clipped to ``trusted``."""
    out = []
    zs, Fs = [r.z for r in runs], [r.F for r in runs]
    edges = cfg.window_edges_D
    for lo_D, hi_D in zip(edges[:-1], edges[1:]):
        lo, hi = max(lo_D * D, trusted[0]), min(hi_D * D, trusted[1])
        # Keep a window only if most of it (in log z) survives the clipping.
        if hi <= lo or np.log(hi / lo) < cfg.window_min_fraction * np.log(hi_D / lo_D):
            continue
        try:
            fit = windowed_power_law(zs, Fs, (lo, hi), n_boot=cfg.n_boot, ci=cfg.level,
                                     seed=cfg.seed)
        except ValueError:
            continue
        if fit.n_points < 4:
            continue
        out.append({"D": D, "window_z": [lo, hi], "window_z_D": [lo / D, hi / D],
                    "nominal_z_D": [lo_D, hi_D], "lambda": fit.lambda_, "ci": list(fit.ci),
                    "prefactor": fit.prefactor, "n_points": fit.n_points, "n_runs": fit.n_runs})
    return out


def _local_at(x, le, D, q, inside):
    if len(x) == 0:
        return None
    i = int(np.argmin(np.abs(x - q)))
    if abs(x[i] - q) > max(0.1 * q, 1.0):
        return None
    return {"z_D": float(x[i]), "lambda_eff": float(le.lambda_eff[D][i]),
            "lower": float(le.lower[D][i]), "upper": float(le.upper[D][i]),
            "trusted": bool(inside[i])}


def _local(ctx) -> dict:
    cfg, trusted = ctx.cfg, ctx.trusted
    le = LocalExponent(bin_width=cfg.lambda_bin_width, z_min_D=cfg.z_min_D, floor_D=cfg.floor_D,
                       n_boot=cfg.n_boot, ci=cfg.band_level, seed=cfg.seed)
    le.compute([r for g in ctx.groups.values() if len(g) >= 2 for r in g])
    out = {}
    for D, x in le.x.items():
        inside = np.ones(len(x), bool) if trusted[D] is None else \
            (x * D >= trusted[D][0]) & (x * D <= trusted[D][1])
        out[str(D)] = {"z_D": x, "lambda_eff": le.lambda_eff[D], "lower": le.lower[D],
                       "upper": le.upper[D], "trusted": inside,
                       "at": {str(q): _local_at(x, le, D, q, inside) for q in cfg.table_depths_D}}
    return out


def _asymptotic(ctx):
    """The exponent in the deepest trusted factor of 2 in z, preferring checked windows.

    The size and fill height with the largest trusted ``z_max / D`` is used
    (history-checked windows first, the deep windows among them); the window
    is ``[z_max / 2, z_max]``, and the factor of 2 below it is fitted too, to
    see whether the exponent still changes.
    """
    trusted = ctx.trusted
    cands = [(ctx.checked[D], trusted[D][1] / D, D, g, trusted[D], None)
             for D, g in ctx.groups.items()
             if trusted[D] is not None and len(g) >= 2 and trusted[D][1] > 2 * trusted[D][0]]
    cands += [(True, e["window"][1] / D, D, e["runs"], e["window"], e["H0"][1])
              for D, e in ctx.deep.items() if e["window"][1] > 2 * e["window"][0]]
    if not cands:
        return None
    chk, _, D, runs, (lo, hi), h0 = max(cands, key=lambda c: c[:3])
    top = fit_window(runs, (max(lo, hi / 2), hi), ctx.cfg)
    below = fit_window(runs, (max(lo, hi / 4), hi / 2), ctx.cfg) \
        if hi / 2 > 1.5 * lo else None
    if top is None:
        return None
    return {"D": D, "H0": h0 if h0 is not None else int(runs[0].H0), "deep": h0 is not None,
            "history_checked": chk, "window_z": top["window_z"],
            "window_z_D": [w / D for w in top["window_z"]], "lambda": top["lambda"],
            "ci": top["ci"], "n_runs": top["n_runs"], "previous": below}


def _two_term(ctx):
    cfg = ctx.cfg
    runs = in_windows([r for r in ctx.primary if len(ctx.groups[r.D]) >= 2], ctx.trusted)
    try:
        tt = fit_two_term(runs, bin_width=cfg.bin_width, z_min_D=0.0, floor_D=None)
    except (ValueError, np.linalg.LinAlgError) as e:
        ctx.notes.append(f"two-term fit failed: {e}")
        return None
    se = np.sqrt(np.diag(tt.cov))
    return {"c1": tt.c1, "c2": tt.c2, "c1_se": se[0], "c2_se": se[1],
            "chi2_red": tt.chi2_red, "n_points": tt.n_points,
            "window": "the trusted window of each size",
            "lambda_eff_at": {str(q): 1 + tt.c2 * q / (tt.c1 + tt.c2 * q)
                              for q in cfg.table_depths_D}}


def _pair_exponents(val, log_z0):
    """``d log <F> / d log z0`` between consecutive starts, per fraction: ``(n_q, n - 1)``."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.diff(np.log(val), axis=-1) / np.diff(log_z0)


def fixed_start(runs, cfg) -> dict | None:
    """lambda_eff at fixed ``z / z0`` from runs of one size started at several depths.

    Where ``F(z; z0) = z^lambda Phi(z / z0)``, ``<F>`` at ``z = q z0`` grows as
    ``z0^lambda`` whatever ``Phi``: the exponent between consecutive starts at
    each fraction ``q`` of ``cfg.start_fractions`` (only depths inside every
    run's window, ``z >= z_min_D D`` and above the floor cut), with intervals
    from the runs of each start resampled on their own. None with fewer than
    two starts.
    """
    starts = by_start(runs)
    if len(starts) < 2:
        return None
    D = runs[0].D
    H0s = sorted(starts)
    z0 = np.array([np.mean([r.z[0] for r in starts[h]]) for h in H0s])
    binned = [BinnedRuns([r.z for r in g], [r.F for r in g], cfg.bin_width)
              for g in (select(starts[h], cfg.z_min_D, cfg.floor_D) for h in H0s)]
    q = np.asarray(cfg.start_fractions, float)
    at = q[:, None] * z0[None, :]                       # (n_q, n_starts) depths

    def values(rows):
        return np.stack([_curve_at(b, r, at[:, i]) for i, (b, r) in
                         enumerate(zip(binned, rows))], axis=-1)

    log_z0 = np.log(z0)
    val = values([None] * len(binned))
    rng = np.random.default_rng(cfg.seed)
    boot = np.array([_pair_exponents(values([resample_runs(b.F.shape[0], 1, rng)[0]
                                             for b in binned]), log_z0)
                     for _ in range(cfg.n_boot)])
    return {"D": D, "H0": H0s, "z0": z0, "z0_D": z0 / D, "fractions": q, "value": val,
            "depth_z": at, "lambda": _pair_exponents(val, log_z0),
            "ci": percentile_interval(boot, cfg.level),
            "n_runs": [len(starts[h]) for h in H0s]}


def fixed_starts(ctx) -> dict:
    """``{str(D): fixed_start}`` of every size of the history family (every finished run)."""
    out = {}
    for D, runs in start_series(ctx.selection.finished).items():
        fs = fixed_start(runs, ctx.cfg)
        if fs is not None:
            out[str(D)] = fs
    return out


def whole_window(ctx) -> dict:
    """``{str(D): fit}``: the power law over each size's whole trusted window."""
    cfg, out = ctx.cfg, {}
    for D, g in ctx.groups.items():
        w = ctx.trusted[D]
        if len(g) < 2 or w is None:
            continue
        whole = fit_window(g, w, cfg)
        if whole is not None:
            out[str(D)] = dict(whole, window_z_D=[w[0] / D, w[1] / D],
                               history_checked=ctx.checked[D])
    return out


@dataclass(frozen=True, kw_only=True)
class LambdaSection(Section):
    """Every estimate of the withdrawal exponent lambda.

    Attributes
    ----------
    local : dict
        ``lambda_eff(z/D)`` per size, and its value at the table's depths.
    windowed : list of dict
        The power law fitted in consecutive windows of each trusted depth window.
    whole_window : dict
        ``{str(D): fit}`` over each size's whole trusted window.
    asymptotic : dict or None
        lambda of the deepest ensemble, toward large ``z / D``.
    history_dependent : dict
        ``{str(D): {H0, fraction_agree, windowed}}`` of the sizes whose two
        tallest fill heights agree at no depth.
    two_term : dict or None
        The two-term fit ``c1 z + c2 z^2``.
    fixed_start : dict
        ``{str(D): ...}``: lambda between starts at fixed fractions of ``z0``.
    exclusions : str
        The depths left out, in words.
    """

    local: dict
    windowed: list
    whole_window: dict
    asymptotic: dict | None
    history_dependent: dict
    two_term: dict | None
    fixed_start: dict
    exclusions: str


@dataclass(frozen=True, kw_only=True)
class ExperimentSection(Section):
    """The model's exponent over each size's whole window, beside the experiment's.

    Attributes
    ----------
    whole_window : dict
        ``{str(D): fit}`` (as :attr:`LambdaSection.whole_window`).
    """

    whole_window: dict


def lambda_(ctx) -> LambdaSection:
    """Every estimate of the withdrawal exponent lambda."""
    cfg, trusted, checked = ctx.cfg, ctx.trusted, ctx.checked
    local, whole, windowed = _local(ctx), whole_window(ctx), []
    for D, g in ctx.groups.items():
        if len(g) >= 2 and trusted[D] is not None:
            windowed += [dict(w, history_checked=checked[D])
                         for w in windowed_fits(g, trusted[D], D, cfg)]
    asymptotic = _asymptotic(ctx)
    # Sizes whose two tallest fill heights agree at no depth: <F>(z) depends on the
    # start everywhere; the tallest runs' exponents show how much (reported: a force
    # z^lambda Phi(z / z0) depends on its start and still has an exponent).
    dependent = {
        str(D): {"H0": e["H0"], "fraction_agree": e["comparison"]["fraction_agree"],
                 "windowed": windowed_fits(e["runs"], e["default_window"], D, cfg)}
        for D, e in ctx.compared.items() if e["window"] is None}
    return LambdaSection(
        local=local, windowed=windowed, whole_window=whole,
        asymptotic=asymptotic, history_dependent=dependent, two_term=_two_term(ctx),
        fixed_start=fixed_starts(ctx),
        exclusions=(f"surface layer z < {cfg.z_min_D:g} D left out; where a second H0 "
                    f"exists, only the history window (where the two <F>(z) agree) is "
                    f"kept, which cuts the start at the floor; elsewhere z > h_s - "
                    f"{2 + cfg.floor_D:g} D is cut"))


LAMBDA = Study(
    "lambda_", "exponents", lambda_, claims=(claims.LAMBDA,), result=LambdaSection,
    figures=(paper_figure(
        "lambda_eff", "local exponent dln<F>/dln z vs z/D (dotted: lambda = 2)",
        "lambda_eff_figure", (Intervals("bands", level="band_level", method="percentile"),
                              Intervals("lambda's intervals (legend)", method="percentile"))),))

#: The experiment's exponent beside the model's over each size's whole window.
EXPERIMENT = Study("experiment", "the experiment's exponent",
                   lambda ctx: ExperimentSection(whole_window=whole_window(ctx)),
                   claims=(claims.EXPERIMENT,), result=ExperimentSection)
