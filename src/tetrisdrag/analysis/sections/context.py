"""What every study of the analysis reads: the runs, the config, the depth windows."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from ..config import AnalysisConfig
from ..force import MeanForce
from ..runs import by_size
from ..selection import Selection


@dataclass(frozen=True)
class Context:
    """What every study of one analysis reads; nothing in it changes once built.

    :meth:`of` builds it from a selection: the primary runs once, then the
    windows stage.

    Attributes
    ----------
    cfg : AnalysisConfig
    selection : Selection
    primary : list of Run
        The primary fill height's runs; ``groups`` the same by size.
    windows : DepthWindows
        Each size's depth window (the windows stage, :mod:`.history`).
    notes : list of str
        What the analysis could not do, and why (the studies add to it).
    """

    cfg: AnalysisConfig
    selection: Selection
    primary: list
    groups: dict
    windows: object
    notes: list = field(default_factory=list)

    @classmethod
    def of(cls, selection: Selection, cfg: AnalysisConfig) -> "Context":
        from .history import depth_windows
        primary = list(selection.primary)
        groups = by_size(primary)
        notes = list(selection.notes)
        return cls(cfg, selection, primary, groups,
                   depth_windows(selection, groups, cfg, notes), notes)

    @property
    def sizes(self) -> list[int]:
        return list(self.groups)

    @property
    def trusted(self):
        return self.windows.trusted

    @property
    def checked(self):
        return self.windows.checked

    @property
    def compared(self):
        return self.windows.compared

    @property
    def deep(self) -> dict:
        return self.windows.deep

    @cached_property
    def curves(self) -> dict:
        """``{D: ForceCurve}`` of the primary runs at ``cfg.bin_width``."""
        return MeanForce(self.cfg.bin_width).compute(self.primary).curves

    def ensembles(self) -> list:
        """The primary runs of the sizes with two or more runs and a trusted window."""
        return [r for g in self.groups.values() if len(g) >= 2 for r in g
                if self.trusted[r.D] is not None]
