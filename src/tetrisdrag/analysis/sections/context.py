"""What every section of the analysis reads: the runs, the config, the windows."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..collapse import _interp
from ..config import AnalysisConfig
from ..exponents import windowed_power_law
from ..runs import Run, by_size
from ..selection import Selection
from ..windows import default_window


@dataclass
class Context:
    """The state shared by the sections of one analysis.

    Attributes
    ----------
    cfg : AnalysisConfig
    selection : Selection
    primary : list of Run
        The primary fill height's runs; ``groups`` the same by size.
    trusted : dict
        ``{D: (z_lo, z_hi) or None}``: each size's fit window (the default
        window until the history section checks it).
    checked : dict
        ``{D: bool}``: whether the window was checked for history.
    compared : dict
        The deep windows (:func:`~tetrisdrag.analysis.windows.deep_windows`).
    curves : dict
        ``{D: ForceCurve}`` of the primary runs at ``cfg.bin_width``.
    notes : list of str
    """

    cfg: AnalysisConfig
    selection: Selection
    primary: list
    groups: dict
    default: dict
    trusted: dict
    checked: dict
    compared: dict = field(default_factory=dict)
    curves: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @classmethod
    def of(cls, selection: Selection, cfg: AnalysisConfig) -> "Context":
        primary = [Run.from_dataset(ds) for ds in selection.primary]
        groups = by_size(primary)
        default = {D: default_window(g, D, cfg.z_min_D, cfg.floor_D) for D, g in groups.items()}
        return cls(cfg, selection, primary, groups, default, dict(default),
                   {D: False for D in groups}, notes=list(selection.notes))

    @property
    def sizes(self) -> list[int]:
        return list(self.groups)

    @property
    def deep(self) -> dict:
        """The deep windows that exist."""
        return {D: e for D, e in self.compared.items() if e["window"] is not None}

    def ensembles(self) -> list:
        """The primary runs of the sizes with two or more runs and a trusted window."""
        return [r for g in self.groups.values() if len(g) >= 2 for r in g
                if self.trusted[r.D] is not None]


def curve_dict(c) -> dict:
    """A force curve as a dict of arrays."""
    return {"z": c.z, "mean": c.mean, "se": c.se, "n": c.n}


def value_at(x, xp, yp, vp=None):
    """Linear interpolation (and its standard error) of a curve at x; NaN outside."""
    xp, yp = np.asarray(xp, float), np.asarray(yp, float)
    ok = np.isfinite(xp) & np.isfinite(yp)
    xp, yp = xp[ok], yp[ok]
    if len(xp) < 2 or not (xp[0] <= x <= xp[-1]):
        return np.nan, np.nan
    vp = np.zeros(len(xp)) if vp is None else np.nan_to_num(np.asarray(vp, float)[ok], nan=0.0)
    m, v = _interp(np.array([x]), xp, yp, vp)
    return float(m[0]), float(np.sqrt(v[0]))


def fit_window(runs, window, n_boot, seed):
    """The power law fitted to ``runs`` in ``window``, as a dict (None if it cannot be)."""
    try:
        fit = windowed_power_law([r.z for r in runs], [r.F for r in runs], tuple(window),
                                 n_boot=n_boot, seed=seed)
    except ValueError:
        return None
    return {"window_z": list(window), "lambda": fit.lambda_, "ci": list(fit.ci),
            "n_points": fit.n_points, "n_runs": fit.n_runs}
