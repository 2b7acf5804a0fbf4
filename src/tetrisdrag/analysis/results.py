"""The numbers of an analysis, as plain JSON values."""

from __future__ import annotations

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


#: The fields of the results that are not a study's section.
RECORDS = ("ensemble", "checks", "notes", "config")


@dataclass
class AnalysisResults:
    """The numbers of :func:`~tetrisdrag.analysis.report.analyze`, study by study.

    Every section is a dict of plain JSON values, keyed by its study's
    ``key`` (:data:`~tetrisdrag.analysis.registry.STUDIES`) and read as an
    attribute (``res.force``, ``res.speed``); ``None`` when the data do not
    support it (``notes`` says why), as do the sections of studies the results
    were computed without. Per-size entries are keyed by
    ``str(D)``. The sections hold every curve the studies' figures draw
    (:mod:`tetrisdrag.plot`), so that a figure shows what its claim decides on.

    Attributes
    ----------
    ensemble : dict
        Runs used: family, primary H0, sizes, runs and seeds per (D, H0),
        extras recorded, the depth window of each size.
    checks : dict
        Point values to compare with other implementations.
    notes : list of str
    config : dict
        The :class:`~tetrisdrag.analysis.config.AnalysisConfig` used.
    sections : dict
        ``{study key: section or None}``.
    """

    ensemble: dict
    checks: dict
    notes: list = field(default_factory=list)
    config: dict = field(default_factory=dict)
    sections: dict = field(default_factory=dict)

    def __getattr__(self, name):
        """A section by its study's key; a section the results lack reads None."""
        if name.startswith("_") or name == "sections":
            raise AttributeError(name)
        return self.sections.get(name)

    def to_dict(self) -> dict:
        """The results as JSON values (``json.dumps`` takes it as is): the records and one
        entry per section."""
        return plain({"ensemble": self.ensemble, **self.sections, "checks": self.checks,
                      "notes": self.notes, "config": self.config})

    @classmethod
    def from_dict(cls, d: dict) -> "AnalysisResults":
        """Inverse of :meth:`to_dict` (arrays stay lists). Results written before the
        experiment's comparison was a section of its own read it from ``lambda_``."""
        sections = {k: v for k, v in d.items() if k not in RECORDS and k != "provenance"}
        if "experiment" not in sections and (sections.get("lambda_") or {}).get("whole_window"):
            sections["experiment"] = {"whole_window": sections["lambda_"]["whole_window"]}
        return cls(**{k: d[k] for k in RECORDS if k in d}, sections=sections)

    def to_json(self, path) -> Path:
        """Write :meth:`to_dict` and the code's ``provenance`` to ``path`` atomically."""
        from .._provenance import provenance
        from ..io import atomic_write
        path = Path(path)
        with atomic_write(path) as tmp:
            tmp.write_text(json.dumps({**self.to_dict(), "provenance": provenance()}, indent=1,
                                      allow_nan=False) + "\n")
        return path
