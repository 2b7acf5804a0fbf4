"""The fluctuation section: autocorrelation of the residuals ``F - <F>(z)``.

The paper's quantity, ``dF/F``, and the decomposition of the residuals are
the ``step_changes`` study (:mod:`.studies`); its two tests are here:
:func:`step_correlation` (a portmanteau test of ``dF/F`` at lags >= 2) and
:func:`memory` (the integrated autocorrelation time of the residuals, in runs
of two lengths).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..autocorrelation import integrated_time, portmanteau
from ..errors import AnalysisError
from ..fluctuations import ResidualAutocorrelation
from ..runs import by_size
from ..section import Section
from ..stats import bootstrap, counts, normal_quantile, percentile_interval
from ..stepnoise import change_series
from ..study import Study, paper_figure
from ..windows import in_windows


def _acf(runs, lags, cfg):
    return ResidualAutocorrelation(max_lag=lags, bin_width=cfg.bin_width, z_min_D=0.0,
                                   floor_D=None, level=cfg.level).compute(runs)


@dataclass(frozen=True, kw_only=True)
class FluctuationsSection(Section):
    """The autocorrelation of the residuals ``F - <F>(z)`` in the trusted windows.

    Attributes
    ----------
    lags : list of int
    acf, band : list of float
        The pooled autocorrelation at each lag, and the white-noise band.
    n_pairs : list of int
        The pairs behind each lag.
    uncorrelated : bool
        Whether the pooled test finds the residuals white; ``p_value`` its p.
    p_value : float
    lags_outside : int
        Lags whose autocorrelation is outside the band.
    per_size : dict
        ``{str(D): {acf, band, n_pairs}}``; ``per_size_lag1`` each size's
        ``[acf, band]`` at lag 1.
    per_size_lag1 : dict
    """

    lags: list
    acf: list
    band: list
    n_pairs: list
    uncorrelated: bool
    p_value: float
    lags_outside: int
    per_size: dict
    per_size_lag1: dict


def fluctuations(ctx) -> FluctuationsSection | None:
    """The residual autocorrelation in the trusted windows, pooled and per size (the
    curves with their white-noise bands and pair counts, and each size's lag 1)."""
    cfg = ctx.cfg
    win = in_windows(ctx.ensembles(), ctx.trusted)
    if not win:
        return None
    # Lags up to half the longest windowed run: beyond, few or no pairs.
    lags = int(min(cfg.max_lag, max(1, max(len(r.z) for r in win) // 2)))
    if lags < cfg.max_lag:
        ctx.notes.append(f"fluctuations: runs too short in the window for {cfg.max_lag} lags; "
                         f"using {lags}")
    ra = _acf(win, lags, cfg)
    unc, p = ra.verdict()
    out = {"lags": ra.lags, "acf": ra.acf, "band": ra.band, "n_pairs": ra.n_pairs,
           "uncorrelated": unc, "p_value": p,
           "lags_outside": int(np.sum(np.abs(ra.acf) > ra.band)),
           "per_size": {}, "per_size_lag1": {}}
    for D in ctx.sizes:
        sub = [r for r in win if r.D == D]
        if len(sub) >= 2:
            # Each lag's sum is over its own pairs: lag 1 does not depend on the lags computed.
            rd = _acf(sub, lags, cfg)
            out["per_size"][str(D)] = {"acf": rd.acf, "band": rd.band, "n_pairs": rd.n_pairs}
            out["per_size_lag1"][str(D)] = [rd.acf[0], rd.band[0]]
    return FluctuationsSection(**out)


FLUCTUATIONS = Study(
    "fluctuations", "fluctuations", fluctuations, result=FluctuationsSection,
    figures=(paper_figure("fig4_fluctuations", "Fig. 4 analogue: dF/F between consecutive "
                          "steps of one run", "fluctuations_figure",
                          "one run; grey: +-the rms of its size's runs, no intervals"),
             paper_figure("residual_acf", "autocorrelation of the force residuals; grey: the "
                          "{level} white-noise band", "residual_acf_figure",
                          "no bootstrap intervals")))


def _residual_series(runs, cfg) -> list:
    """Each run's standardised residual ``(F - <F>(z)) / s(z)`` in its depth window."""
    ra = ResidualAutocorrelation(max_lag=1, bin_width=cfg.bin_width, z_min_D=cfg.z_min_D,
                                 floor_D=cfg.floor_D, level=cfg.level).compute(runs)
    return [r[np.isfinite(r)] for r in ra.residuals if np.isfinite(r).sum() > 1]


def _lag_sums(series, max_lag) -> np.ndarray:
    """``(n_runs, max_lag + 1)``: each series' sums of ``x_k x_(k+l)``."""
    out = np.zeros((len(series), max_lag + 1))
    for i, x in enumerate(series):
        for lag in range(min(max_lag, len(x) - 1) + 1):
            out[i, lag] = x[: len(x) - lag] @ x[lag:]
    return out


def _tau_at(sums, window, cfg):
    """``tau`` at ``window`` of the pooled runs and its interval over resampled runs."""
    def stat(idx):
        s = counts(idx, len(sums)) @ sums
        return 2.0 * np.cumsum(s / s[:, :1], axis=1)[:, window] - 1.0
    lo, hi, boot = bootstrap(stat, len(sums), n_boot=cfg.n_boot, seed=cfg.seed,
                             level=cfg.level, samples=True)
    return float(stat(np.arange(len(sums))[None])[0]), [float(lo), float(hi)], boot


def _memory_size(short, long, cfg) -> dict:
    """Integrated times of the residuals of one size's runs, and of longer runs if any."""
    res = [_residual_series(short, cfg)] + ([_residual_series(long, cfg)] if long else [])
    # Residuals against the ensemble mean: a run's own offset is memory, not removed.
    times = [integrated_time(s, center=False) for s in res]
    # The windows compared: the short runs' own, or their longest lag if it did not settle.
    window = times[0].window
    out = {"n_steps": [float(np.median([len(x) for x in s])) for s in res],
           "tau": [t.tau for t in times], "window": [t.window for t in times],
           "converged": [t.converged for t in times], "common_window": window,
           "n_runs": [len(s) for s in res]}
    at = [_tau_at(_lag_sums(s, window), window, cfg) for s in res]
    out["tau_common"], out["tau_common_ci"] = [a[0] for a in at], [a[1] for a in at]
    if long:
        out["ratio"] = at[1][0] / at[0][0]
        out["ratio_ci"] = list(percentile_interval(at[1][2] / at[0][2], cfg.level))
    return out


def memory(runs, longer, cfg) -> dict:
    """``{str(D): integrated times}`` of each size's residuals, beside longer runs' where
    ``longer`` (``{D: runs}`` from a taller fill height) has some."""
    out = {}
    for D, group in by_size(runs).items():
        if len(group) < 2:
            continue
        long = longer.get(D) or []
        try:
            out[str(D)] = dict(_memory_size(group, long if len(long) >= 2 else None, cfg),
                               H0=[int(group[0].H0)] + ([int(long[0].H0)] if long else []))
        except (ValueError, IndexError, AnalysisError):
            continue
    return out


def step_correlation(runs, cfg) -> dict:
    """The portmanteau test of ``dF/F`` (the ensemble mean's change removed) at lags
    ``2 .. cfg.dff_max_lag``, each run standardised on its own."""
    pm = portmanteau(change_series(runs, cfg.z_min_D, cfg.floor_D, detrend=True),
                     lags=range(2, cfg.dff_max_lag + 1))
    return {"lags": list(pm.lags), "rho": pm.rho, "resolution": pm.resolution,
            "statistic": pm.statistic, "dof": pm.dof, "p_value": pm.p_value,
            "effect": pm.effect,
            "detectable": normal_quantile(cfg.level) * float(np.max(pm.resolution))}


def taller_runs(ctx) -> dict:
    """``{D: runs}`` of each primary size's tallest fill height above the primary's
    (the selection's other fill heights: longer runs of the same size)."""
    h0, out = ctx.selection.primary_H0, {}
    for h, runs in sorted(ctx.selection.by_h0.items()):
        if h <= h0:
            continue
        for D, g in by_size(runs).items():
            if D in ctx.groups:
                out[D] = g
    return out
