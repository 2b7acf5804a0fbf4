"""The stick-slip section: slips in the trusted windows and wake-void collapses."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from .. import claims
from ..events import coincidence_test, triggered_average
from ..runs import by_size
from ..section import Section, optional
from ..stats import bootstrap, counts
from ..stickslip import WakeSlips, local_mean
from ..study import Figure, Intervals, Study, paper_figure

#: Steps either side of a slip in its triggered averages.
TRIGGER_SPAN = 10

ALIGNMENT = ("slip k (drop F_k -> F_{k+1}) coincides with a void collapse when the "
             "wake void shrinks in step k or k+1 (wake_void[k] < wake_void[k-1] or "
             "wake_void[k+1] < wake_void[k]); base rate: the same two-step window "
             "over all steps")


def wake_slips(ctx) -> WakeSlips:
    """The slips of the primary runs in their trusted windows."""
    return WakeSlips(ctx.cfg.slip_quantile, ctx.cfg.slip_window).compute(ctx.primary,
                                                                          ctx.trusted)


def _binomial_greater(k, n, p):
    return float(stats.binomtest(int(k), int(n), float(p), alternative="greater").pvalue)


def _summary(a) -> dict:
    return {"median": float(np.median(a)), "mean": float(a.mean()),
            "p90": float(np.percentile(a, 90)), "max": float(a.max())}


def _interval(stat, n_runs, cfg, samples=False):
    """``bootstrap`` of ``stat`` over ``n_runs`` runs at the config's level; NaN (and no
    samples) with fewer than two runs, which cannot be resampled."""
    if n_runs < 2:
        shape = np.shape(stat(np.zeros((1, max(n_runs, 1)), dtype=np.int64))[0])
        nan = np.full(shape, np.nan)
        return (nan, nan, None) if samples else (nan, nan)
    return bootstrap(stat, n_runs, n_boot=cfg.n_boot, seed=cfg.seed, level=cfg.level,
                     method="percentile" if samples else cfg.interval, samples=samples)


def _weighted(values, weights, idx):
    """``sum w v / sum w`` over the runs drawn in each resample of ``idx``."""
    c = counts(idx, len(weights))
    with np.errstate(invalid="ignore", divide="ignore"):
        return (c @ (weights * values)) / (c @ weights)


def run_level_test(ws: WakeSlips, cfg) -> dict:
    """The coincidence of slips and void collapses tested with runs as the unit.

    ``p_value``: circular shifts of each run's collapse windows by its own
    random offset (:func:`~..events.coincidence_test`), which keep every run's
    events and their spacing; ``excess``: the coincidence fraction over the
    base rate of the window, with its bootstrap interval over runs.
    """
    windows, slips = ws.collapse_windows(), ws.tested_slips()
    ct = coincidence_test([k - 1 for k in slips], [np.flatnonzero(w) for w in windows],
                          [len(w) for w in windows], n_shifts=cfg.n_surrogates, seed=cfg.seed)
    hits = np.array([w[k - 1].sum() for w, k in zip(windows, slips)], float)
    tested = np.array([len(k) for k in slips], float)
    base = np.array([w.sum() for w in windows], float)
    steps = np.array([len(w) for w in windows], float)

    def excess(idx):
        c = counts(idx, len(tested))
        with np.errstate(invalid="ignore", divide="ignore"):
            return (c @ hits) / (c @ tested) - (c @ base) / (c @ steps)

    lo, hi = _interval(excess, len(tested), cfg)
    value = hits.sum() / tested.sum() - base.sum() / steps.sum() if tested.sum() else np.nan
    return {"p_value": ct.p_value, "chance": ct.chance, "n_surrogates": cfg.n_surrogates,
            "excess": float(value), "excess_ci": [float(lo), float(hi)],
            "n_runs_with_slips": int(np.sum(tested > 0))}


def triggered(ws: WakeSlips, cfg) -> dict:
    """``F`` over its local mean and the wake void under the object, averaged over the
    tested slips (those with both neighbours) at each step from ``-TRIGGER_SPAN`` to ``+TRIGGER_SPAN`` (the slip's drop is
    from lag 0 to 1), with bootstrap intervals over runs.

    The void at lag ``j`` is the one present when step ``k + j`` lifts (left by the
    relaxation of step ``k + j - 1``), so a collapse between the lifts ``k`` and
    ``k + 1`` shows as a drop from lag 0 to 1, aligned with the force's.
    """
    ks = ws.tested_slips()
    force = [r.F / np.where((m := local_mean(r.F, ws.window)) > 0, m, np.nan)
             for r in ws.inside]
    void = [np.concatenate([[np.nan], np.asarray(r.extras["wake_void"], float)[:-1]])
            for r in ws.inside]
    out = {"lags": np.arange(-TRIGGER_SPAN, TRIGGER_SPAN + 1)}
    for name, series in (("force", force), ("void", void)):
        ta = triggered_average(series, ks, TRIGGER_SPAN, TRIGGER_SPAN)
        w = ta.events[:, None] * np.isfinite(ta.per_run)
        v = np.nan_to_num(ta.per_run)
        lo, hi = _interval(lambda idx: _weighted(v, w, idx), len(ks), cfg)
        out[name] = {"mean": ta.mean, "ci": [lo, hi],
                     "baseline": float(np.nanmean(np.concatenate(series)))}
    return out


def sizes_by_D(ws: WakeSlips, cfg) -> dict:
    """Per size: slips per step and the mean drop (dimers, and over the local mean), with
    bootstrap intervals over runs; and the slope of ``log`` mean drop against ``log D``."""
    ev, out, boots = ws.events, {}, {}
    index = {id(r): i for i, r in enumerate(ws.inside)}
    for D, group in by_size(ws.inside).items():
        rows = [index[id(r)] for r in group]
        size = np.array([ev.size[ev.run == i].sum() for i in rows], float)
        rel = np.array([ev.relative_size[ev.run == i].sum() for i in rows], float)
        n = np.array([np.sum(ev.run == i) for i in rows], float)
        steps = np.array([len(ws.inside[i].z) for i in rows], float)

        def stat(idx):
            c = counts(idx, len(rows))
            with np.errstate(invalid="ignore", divide="ignore"):
                return np.stack([(c @ size) / (c @ n), (c @ rel) / (c @ n),
                                 (c @ n) / (c @ steps)], axis=-1)

        lo, hi, samples = _interval(stat, len(rows), cfg, samples=True)
        val = [size.sum() / n.sum() if n.sum() else np.nan,
               rel.sum() / n.sum() if n.sum() else np.nan, n.sum() / steps.sum()]
        out[str(D)] = {"n_runs": len(rows), "n_events": int(n.sum()),
                       **{k: float(val[j]) for j, k in enumerate(("mean_size", "mean_relative",
                                                                  "rate"))},
                       **{k + "_ci": [float(lo[j]), float(hi[j])]
                          for j, k in enumerate(("mean_size", "mean_relative", "rate"))}}
        if samples is not None and n.sum() > 0:
            boots[D] = samples[:, 0]
    res = {"per_size": out}
    if len(boots) >= 2:
        D = np.array(sorted(boots), float)
        m = np.array([out[str(int(d))]["mean_size"] for d in D])
        slopes = [np.polyfit(np.log(D), np.log(b), 1)[0]
                  for b in np.stack([boots[int(d)] for d in D], axis=1)
                  if np.all(np.isfinite(b) & (b > 0))]
        res["size_exponent"] = float(np.polyfit(np.log(D), np.log(m), 1)[0])
        res["size_exponent_ci"] = ([float(np.percentile(slopes, 50 * (1 - cfg.level))),
                                    float(np.percentile(slopes, 50 * (1 + cfg.level)))]
                                   if slopes else [np.nan, np.nan])
    return res


@dataclass(frozen=True, kw_only=True)
class StickSlipSection(Section):
    """Slips in the trusted windows and their coincidence with wake-void collapses.

    Attributes
    ----------
    n_runs, n_steps : int
        The runs and steps searched.
    quantile, threshold_relative : float
        A slip is a drop ``F_k -> F_{k+1}`` beyond this quantile; its
        threshold relative to the local mean.
    n_events : int
    events_per_run : float
    n_events_tested : int
        Slips with a wake void either side.
    coincide_void_collapse : int
        Those that coincide with a void collapse; ``fraction_coincide`` their
        share, ``base_rate_void_collapse`` the share of all steps, and
        ``p_value`` the one-sided binomial test of the excess.
    fraction_coincide, base_rate_void_collapse, p_value : float
    coincide_same_step, coincide_next_step : int
        The coincidences by the step the void shrinks in.
    module_void_collapse : int or None
        The void collapses the event module counts (where it records them).
    alignment : str
        The coincidence rule, in words.
    mean_void : float
    size, relative_size : dict, optional
        ``{median, mean, ...}`` of the drops (dimers; over the local mean).
    relative_size_hist : dict, optional
        ``{edges, density}`` of the relative drops (five slips or more).
    events_z_D : list, optional
        Each slip's depth in units of its size.
    run_level, triggered : dict, optional
        The test over runs against surrogates; the averages around the slips.
    per_size : dict, optional
        ``{str(D): {n_runs, n_events, mean_size, mean_relative, rate}}`` with
        intervals.
    size_exponent : float, optional
        The slope of ``log`` mean drop against ``log D`` (two sizes or more),
        with ``size_exponent_ci``.
    size_exponent_ci : list, optional
    """

    n_runs: int
    n_steps: int
    quantile: float
    threshold_relative: float
    n_events: int
    events_per_run: float
    n_events_tested: int
    coincide_void_collapse: int
    fraction_coincide: float
    base_rate_void_collapse: float
    p_value: float
    coincide_same_step: int
    coincide_next_step: int
    module_void_collapse: int | None
    alignment: str
    mean_void: float
    size: dict | None = optional()
    relative_size: dict | None = optional()
    relative_size_hist: dict | None = optional()
    events_z_D: list | None = optional()
    run_level: dict | None = optional()
    triggered: dict | None = optional()
    per_size: dict | None = optional()
    size_exponent: float | None = optional()
    size_exponent_ci: list | None = optional()


def stickslip(ctx) -> StickSlipSection | None:
    """Slip counts and sizes, and their coincidence with wake-void collapses."""
    ws = wake_slips(ctx)
    if not ws.n_candidates:
        ctx.notes.append("stick-slip: no primary run records wake_void")
        return None
    if ws.n_short:
        ctx.notes.append(f"stick-slip: {ws.n_short} run(s) with fewer than {ws.window} "
                         f"steps in the window left out")
    if ws.events is None:
        return None
    ev, c = ws.events, ws.coincidence()
    n = len(ev.k)
    out = {"n_runs": len(ws.inside), "n_steps": int(sum(len(r.z) for r in ws.inside)),
           "quantile": ws.quantile, "threshold_relative": ev.threshold, "n_events": n,
           "events_per_run": n / len(ws.inside),
           "n_events_tested": c["tested"],
           "coincide_void_collapse": c["hits"],
           "fraction_coincide": c["fraction"],
           "base_rate_void_collapse": c["base_rate"],
           "p_value": _binomial_greater(c["hits"], c["tested"], c["base_rate"])
           if c["tested"] else np.nan,
           "coincide_same_step": c["hits_k"], "coincide_next_step": c["hits_next"],
           "module_void_collapse": int(np.sum(ev.void_collapse))
           if ev.void_collapse is not None else None,
           "alignment": ALIGNMENT,
           "mean_void": float(np.mean(np.concatenate([r.extras["wake_void"]
                                                      for r in ws.inside])))}
    if n:
        out["size"] = _summary(ev.size.astype(float))
        out["relative_size"] = _summary(ev.relative_size)
        if n >= 5:
            edges, dens = ev.size_distribution(n_bins=min(12, max(3, n // 5)), relative=True)
            out["relative_size_hist"] = {"edges": edges, "density": dens}
        out["events_z_D"] = ev.z / np.array([ws.inside[i].D for i in ev.run])
        out["run_level"] = run_level_test(ws, ctx.cfg)
        out["triggered"] = triggered(ws, ctx.cfg)
        out.update(sizes_by_D(ws, ctx.cfg))
    return StickSlipSection(**out)


STICKSLIP = Study(
    "stickslip", "stick-slip", stickslip, claims=(claims.STICKSLIP,),
    result=StickSlipSection,
    figures=(paper_figure("fig5_stick_slip", "Fig. 5 analogue: force and wake void around "
                          "the largest slip", "stick_slip_figure", "one run, no intervals"),
             Figure("stick_slip_triggered", "force over its local mean and the wake void "
                    "under the object averaged over every slip (the drop is from lag 0 to "
                    "1); dotted: the mean over all steps; right: the mean drop per size",
                    "tetrisdrag.plot.studies:stick_slip_triggered_plot",
                    intervals=(Intervals("bands", method="percentile"),
                               Intervals("right, error bars")))))
