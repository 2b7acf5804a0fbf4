"""The numbers of an analysis, as plain JSON values."""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


def plain(obj):
    """``obj`` with NumPy types, tuples and NaN turned into JSON values (NaN -> None)."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot make {type(obj).__name__} plain")


@dataclass
class AnalysisResults:
    """The numbers of :func:`~tetrisdrag.analysis.report.analyze`, section by section.

    Every section is a dict of plain JSON values; ``None`` when the data do
    not support it (``notes`` says why). Per-size entries are keyed by
    ``str(D)``. The sections hold every curve the claims' figures draw
    (:mod:`tetrisdrag.plot`), so that a figure shows what its claim decides on.

    Attributes
    ----------
    ensemble : dict
        Runs used: family, primary H0, sizes, runs and seeds per (D, H0),
        extras recorded, the depth window of each size.
    force : dict
        Per D: ``z, mean, se, n`` of ``<F>(z)``; ``F/D^2`` at a few ``z/D``.
    collapse : dict
        Quality of ``F/D^2`` vs ``z/D`` and its rescaled curves ``x, y, se``,
        fitted ``(a, b)`` with intervals, the effective-size collapse
        ``D + d0`` (with its curves), and from which D it holds.
    history : dict or None
        Per D with two fill heights: both curves, their z-scores, the
        agreement window and exponents fitted inside it.
    immersion : dict or None
        ``<F>`` against the depth below the current surface.
    lambda_ : dict
        ``lambda_eff(z/D)`` with bands, the two-term fit, windowed power laws,
        the asymptotic estimate.
    interface : dict or None
        Per size: the mean profile ``r, z, z_I, se, fraction`` and its poweroid fits.
    fluctuations : dict or None
        The residual autocorrelation with its white-noise band, pooled and per size.
    tracers : dict or None
        Per size: displacement profile, zones, the near/far ratio and the
        binned ``field`` (cells on the tracer grid, sides folded).
    stickslip, heave : dict or None
    step_changes, similar, history_study, speed, angle, shape : dict or None
        The studies (:mod:`~tetrisdrag.analysis.sections.studies`): ``dF/F``
        and the force decomposition, the collapse of the design ``H0 = c D``,
        the force against the start depth, the relaxation cap, the drive's
        angle and the object's shape (``None`` without their ensembles).
    checks : dict
        Point values to compare with other implementations.
    notes : list of str
    config : dict
        The :class:`~tetrisdrag.analysis.config.AnalysisConfig` used.
    """

    ensemble: dict
    force: dict
    collapse: dict | None
    history: dict | None
    immersion: dict | None
    lambda_: dict | None
    interface: dict | None
    fluctuations: dict | None
    stickslip: dict | None
    heave: dict | None
    tracers: dict | None
    checks: dict
    notes: list = field(default_factory=list)
    config: dict = field(default_factory=dict)
    step_changes: dict | None = None
    similar: dict | None = None
    history_study: dict | None = None
    speed: dict | None = None
    angle: dict | None = None
    shape: dict | None = None

    def to_dict(self) -> dict:
        """The results as JSON values (``json.dumps`` takes it as is)."""
        return plain({f.name: getattr(self, f.name) for f in dataclasses.fields(self)})

    @classmethod
    def from_dict(cls, d: dict) -> "AnalysisResults":
        """Inverse of :meth:`to_dict` (arrays stay lists)."""
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def to_json(self, path) -> Path:
        """Write :meth:`to_dict` and the code's ``provenance`` to ``path`` atomically."""
        from .._provenance import provenance
        from ..io import atomic_write
        path = Path(path)
        with atomic_write(path) as tmp:
            tmp.write_text(json.dumps({**self.to_dict(), "provenance": provenance()}, indent=1,
                                      allow_nan=False) + "\n")
        return path
