"""What several studies write the same way: a force curve, a power law in a window."""

from __future__ import annotations

from ..exponents import windowed_power_law


def curve_dict(c) -> dict:
    """A force curve as a dict of arrays."""
    return {"z": c.z, "mean": c.mean, "se": c.se, "n": c.n}


def fit_window(runs, window, cfg):
    """The power law fitted to ``runs`` in ``window`` with the bootstrap of ``cfg``, as a
    dict (None if it cannot be)."""
    try:
        fit = windowed_power_law([r.z for r in runs], [r.F for r in runs], tuple(window),
                                 n_boot=cfg.n_boot, ci=cfg.level, seed=cfg.seed)
    except ValueError:
        return None
    return {"window_z": list(window), "lambda": fit.lambda_, "ci": list(fit.ci),
            "n_points": fit.n_points, "n_runs": fit.n_runs}
