"""What a claim is: its words, its thresholds, its rule, and the decision.

A claim module defines a frozen dataclass of the thresholds its verdict
tests and a :class:`Claim` subclass with ``key``, ``statement``, ``paper``,
the results ``section`` it reads, the ``template`` of its rule (rendered
from the thresholds and the analysis config, so that the text and the
decision cannot disagree) and ``decide()``; the registry in
:mod:`tetrisdrag.analysis.claims` lists the claims the report shows.
"""

from __future__ import annotations

import enum
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar

from ..config import AnalysisConfig
from ..results import AnalysisResults, plain


class Verdict(str, enum.Enum):
    """The outcome of a claim."""

    SUPPORTED = "supported"
    PARTLY = "partly supported"
    NOT_SUPPORTED = "not supported"
    INCONCLUSIVE = "inconclusive"
    COMPARISON = "comparison"


@dataclass(frozen=True)
class Decision:
    """What :meth:`Claim.decide` found.

    Attributes
    ----------
    verdict : Verdict
    measured, interval : str
        The measured values and their intervals, as the table shows them.
    numbers : dict
        The same values by name, for ``claims.json``.
    detail : str
        Text after the verdict in the table, e.g. ``" (from D = 8)"``.
    """

    verdict: Verdict
    measured: str = "n/a"
    interval: str = "n/a"
    numbers: dict = field(default_factory=dict)
    detail: str = ""

    @property
    def text(self) -> str:
        return self.verdict.value + self.detail


@dataclass(frozen=True)
class ClaimRow:
    """One row of the claims table (a row of ``claims.json``)."""

    key: str
    claim: str
    paper: str
    measured: str
    interval: str
    verdict: str
    rule: str
    numbers: dict


def render(template: str, **values) -> str:
    """A rule's text: ``template`` formatted with ``values``, on one line."""
    return " ".join(template.format(**values).split())


@dataclass(frozen=True)
class NoThresholds:
    """For a claim whose rule uses only the analysis config."""


class Claim(ABC):
    """A claim of the paper, tested on :class:`~tetrisdrag.analysis.AnalysisResults`.

    Parameters
    ----------
    thresholds : frozen dataclass, optional
        The claim's ``Thresholds`` (its defaults if not given).
    """

    key: ClassVar[str]
    statement: ClassVar[str]
    paper: ClassVar[str]
    #: The results section ``decide`` reads (``AnalysisResults`` field name).
    section: ClassVar[str]
    #: The rule's text, formatted with ``t`` (the thresholds), ``cfg`` and :meth:`values`.
    template: ClassVar[str]
    Thresholds: ClassVar[type] = NoThresholds

    def __init__(self, thresholds=None):
        self.thresholds = self.Thresholds() if thresholds is None else thresholds

    def values(self, cfg: AnalysisConfig) -> dict:
        """Numbers the rule's text needs besides the thresholds and the config."""
        return {}

    def rule(self, cfg: AnalysisConfig) -> str:
        """How the verdict is decided, in words, with the numbers it uses."""
        return render(self.template, t=self.thresholds, cfg=cfg, **self.values(cfg))

    def missing(self) -> Decision:
        """The decision when the results have no ``section``."""
        return Decision(Verdict.INCONCLUSIVE)

    @abstractmethod
    def decide(self, sec: dict, res: dict, cfg: AnalysisConfig) -> Decision:
        """The verdict on the section ``sec`` of the results ``res`` (plain dicts)."""

    def row(self, res) -> ClaimRow:
        """The table row of this claim on ``res`` (AnalysisResults or its dict)."""
        r = res.to_dict() if isinstance(res, AnalysisResults) else res
        cfg = AnalysisConfig.from_dict(r.get("config"))
        sec = r.get(self.section)
        d = self.decide(sec, r, cfg) if sec else self.missing()
        return ClaimRow(self.key, self.statement, self.paper, d.measured, d.interval, d.text,
                        self.rule(cfg), plain(d.numbers))
