"""The fluctuation section: autocorrelation of the residuals and of ``dF/F``."""

from __future__ import annotations

import numpy as np

from ..fluctuations import ResidualAutocorrelation, relative_changes
from ..windows import in_windows


def relative_change_acf(runs, max_lag) -> dict:
    """Pooled autocorrelation of the relative changes dF/F (the paper's Fig. 4 quantity)."""
    series = [relative_changes(r.z, r.F)[1] for r in runs]
    allv = np.concatenate(series)
    mu = np.nanmean(allv)
    c0 = np.nanmean((allv - mu) ** 2)
    acf, band = [], []
    for lag in range(1, max_lag + 1):
        s, n = 0.0, 0
        for d in series:
            if len(d) > lag:
                p = (d[:-lag] - mu) * (d[lag:] - mu)
                s += np.nansum(p)
                n += int(np.sum(~np.isnan(p)))
        acf.append(s / n / c0 if n else np.nan)
        band.append(1.96 / np.sqrt(n) if n else np.nan)
    return {"acf": acf, "band": band}


def _acf(runs, lags, bin_width):
    return ResidualAutocorrelation(max_lag=lags, bin_width=bin_width, z_min_D=0.0,
                                   floor_D=None).compute(runs)


def fluctuations(ctx) -> dict | None:
    """The residual autocorrelation in the trusted windows, pooled and per size."""
    cfg = ctx.cfg
    win = in_windows(ctx.ensembles(), ctx.trusted)
    if not win:
        return None
    # Lags up to half the longest windowed run: beyond, few or no pairs.
    lags = int(min(cfg.max_lag, max(1, max(len(r.z) for r in win) // 2)))
    if lags < cfg.max_lag:
        ctx.notes.append(f"fluctuations: runs too short in the window for {cfg.max_lag} lags; "
                         f"using {lags}")
    ra = _acf(win, lags, cfg.bin_width)
    unc, p = ra.verdict()
    out = {"lags": ra.lags, "acf": ra.acf, "band": ra.band, "n_pairs": ra.n_pairs,
           "uncorrelated": unc, "p_value": p,
           "lags_outside": int(np.sum(np.abs(ra.acf) > ra.band)),
           "relative_change_acf": relative_change_acf(win, lags), "per_size_lag1": {}}
    for D in ctx.sizes:
        sub = [r for r in win if r.D == D]
        if len(sub) >= 2:
            rd = _acf(sub, 3, cfg.bin_width)
            out["per_size_lag1"][str(D)] = [rd.acf[0], rd.band[0]]
    return out
