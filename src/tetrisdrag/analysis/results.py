"""The numbers of an analysis: the typed sections of its studies, and their JSON form."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from .registry import STUDIES
from .section import Section, plain

__all__ = ["AnalysisResults", "plain"]


#: The fields of the results that are not a study's section.
RECORDS = ("ensemble", "checks", "notes", "config")


@dataclass
class AnalysisResults:
    """The numbers of :func:`~tetrisdrag.analysis.report.analyze`, study by study.

    Every section is its study's typed result (a
    :class:`~.section.Section`), keyed by the study's ``key``
    (:data:`~tetrisdrag.analysis.registry.STUDIES`) and read as an attribute
    (``res.force``, ``res.speed``, in the form :meth:`read` gives); ``None``
    when the data do not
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

    ensemble: dict = field(default_factory=dict)
    checks: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    config: dict = field(default_factory=dict)
    sections: dict = field(default_factory=dict)

    def __getattr__(self, name):
        """A section by its study's key, as :meth:`read` gives it."""
        if name.startswith("_") or name == "sections":
            raise AttributeError(name)
        return self.read(name)

    def read(self, key: str):
        """The section of the study ``key`` in the one form the claims and figures read
        (:meth:`~.section.Section.read`: its type, its values as ``analysis.json`` holds
        them); None where the results lack it."""
        s = self.sections.get(key)
        return s.read() if isinstance(s, Section) else plain(s)

    def to_dict(self) -> dict:
        """The results as JSON values (``json.dumps`` takes it as is): the records and one
        entry per section."""
        return plain({"ensemble": self.ensemble, **self.sections, "checks": self.checks,
                      "notes": self.notes, "config": self.config})

    @classmethod
    def from_dict(cls, d: dict, studies=STUDIES) -> "AnalysisResults":
        """Inverse of :meth:`to_dict`: each section of a study in ``studies`` rebuilt as its
        typed result (arrays stay lists). Results written before the experiment's
        comparison was a section of its own read it from ``lambda_``."""
        sections = {k: v for k, v in d.items() if k not in RECORDS and k != "provenance"}
        if "experiment" not in sections and (sections.get("lambda_") or {}).get("whole_window"):
            sections["experiment"] = {"whole_window": sections["lambda_"]["whole_window"]}
        types = {s.key: s.result for s in studies if s.result is not None}
        sections = {k: types[k].from_plain(v) if v is not None and k in types else v
                    for k, v in sections.items()}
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
