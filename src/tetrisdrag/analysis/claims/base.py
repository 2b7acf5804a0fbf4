"""What a claim is: its words, its thresholds, its rule, and the decision.

A claim module defines a frozen dataclass of the thresholds its verdict
tests, the ``template`` of its rule (rendered from the thresholds and the
analysis config, so that the text and the decision cannot disagree), its
``decide`` function and one :class:`Claim` built from them. A claim belongs
to a study (:class:`~tetrisdrag.analysis.study.Study`), whose section it
decides on; the registry of studies (:mod:`tetrisdrag.analysis.registry`)
orders the claims table.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field, replace
from typing import Callable

from ..config import AnalysisConfig
from ..section import plain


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
    """One row of the claims table (a row of ``claims.json``); ``study``: the key of the
    study whose section it was decided on."""

    key: str
    claim: str
    paper: str
    measured: str
    interval: str
    verdict: str
    rule: str
    numbers: dict
    study: str = ""


def render(template: str, **values) -> str:
    """A rule's text: ``template`` formatted with ``values``, on one line."""
    return " ".join(template.format(**values).split())


@dataclass(frozen=True)
class NoThresholds:
    """For a claim whose rule uses only the analysis config."""


@dataclass(frozen=True)
class Claim:
    """A claim of the paper, tested on :class:`~tetrisdrag.analysis.AnalysisResults`.

    A claim is data: its words, its rule's template, its thresholds and the
    function that decides. Replacing a rule or a threshold is
    :func:`dataclasses.replace` (or :meth:`with_thresholds`) on the study's claim.

    Attributes
    ----------
    key, statement : str
    paper : str or callable
        What the paper says, or a function of the thresholds that says it.
    template : str
        The rule's text, formatted with ``t`` (the thresholds), ``cfg`` and
        what ``values(cfg)`` returns.
    decide : callable
        ``decide(t, section, results, cfg)``: the :class:`Decision` on the
        study's section (its typed result as
        :meth:`~tetrisdrag.analysis.AnalysisResults.read` gives it) with the
        thresholds ``t``; ``results`` reads the other sections the same way.
    thresholds : frozen dataclass
    values : callable, optional
        ``values(cfg)``: numbers the rule's text needs besides ``t`` and ``cfg``.
    missing : Decision
        The decision when the results have no section for the claim.
    """

    key: str
    statement: str
    paper: object
    template: str
    decide: Callable
    thresholds: object = NoThresholds()
    values: Callable | None = None
    missing: Decision = Decision(Verdict.INCONCLUSIVE)

    def with_thresholds(self, thresholds) -> "Claim":
        """The same claim deciding with other thresholds."""
        return replace(self, thresholds=thresholds)

    @property
    def paper_text(self) -> str:
        return self.paper(self.thresholds) if callable(self.paper) else self.paper

    def rule(self, cfg: AnalysisConfig) -> str:
        """How the verdict is decided, in words, with the numbers it uses."""
        more = self.values(cfg) if self.values else {}
        return render(self.template, t=self.thresholds, cfg=cfg, **more)

    def decision(self, res, section: str) -> Decision | None:
        """The :class:`Decision` on the section ``section`` of ``res``; None where ``res``
        has no such section, or ``decide`` finds nothing in it to decide on."""
        sec = res.read(section)
        if not sec:
            return None
        return self.decide(self.thresholds, sec, res, AnalysisConfig.from_dict(res.config))

    def row(self, res, section: str) -> ClaimRow:
        """The table row of this claim on the section ``section`` of ``res``
        (:class:`~tetrisdrag.analysis.AnalysisResults`): the key of the study that owns the
        claim (:func:`~tetrisdrag.analysis.registry.row` finds it)."""
        return self.row_of(self.decision(res, section), res, section)

    def row_of(self, decision: Decision | None, res, section: str) -> ClaimRow:
        """The table row of the :meth:`decision` ``decision`` (None: :attr:`missing`)."""
        d = decision or self.missing
        return ClaimRow(self.key, self.statement, self.paper_text, d.measured, d.interval,
                        d.text, self.rule(AnalysisConfig.from_dict(res.config)),
                        plain(d.numbers), section)
