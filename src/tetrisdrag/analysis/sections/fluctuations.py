"""The fluctuation section: autocorrelation of the residuals ``F - <F>(z)``.

The paper's quantity, ``dF/F``, and the decomposition of the residuals are
the ``step_changes`` study (:mod:`.studies`).
"""

from __future__ import annotations

import numpy as np

from ..fluctuations import ResidualAutocorrelation
from ..study import Figure, Study
from ..windows import in_windows


def _acf(runs, lags, cfg):
    return ResidualAutocorrelation(max_lag=lags, bin_width=cfg.bin_width, z_min_D=0.0,
                                   floor_D=None, level=cfg.level).compute(runs)


def fluctuations(ctx) -> dict | None:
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
    return out


FLUCTUATIONS = Study(
    "fluctuations", "fluctuations", fluctuations,
    figures=(Figure("fig4_fluctuations", "Fig. 4 analogue: dF/F between consecutive steps of "
                    "one run", "tetrisdrag.plot.paper:fluctuations_figure", "inputs"),
             Figure("residual_acf", "autocorrelation of the force residuals, 95 % white-noise "
                    "band", "tetrisdrag.plot.paper:residual_acf_figure", "inputs")))
