"""The registry of studies: every layer iterates it.

:data:`STUDIES` lists each :class:`~.study.Study` once, in the order the
analysis computes them, the claims table lists their claims, the figures
are drawn and the sweeps of a preset run. Adding a study (with its claim
and figure) is its module and one line here; see
``docs/guide/adding-a-study.md``.
"""

from __future__ import annotations

from .claims.base import ClaimRow
from .sections.collapse import COLLAPSE
from .sections.exponents import EXPERIMENT, LAMBDA
from .sections.fluctuations import FLUCTUATIONS
from .sections.force import FORCE, HEAVE, IMMERSION
from .sections.history import HISTORY
from .sections.interface import INTERFACE
from .sections.stickslip import STICKSLIP
from .sections.scale import SCALE
from .sections.studies import ANGLE, HISTORY_STUDY, SHAPE, SIMILAR, SPEED, STEP_CHANGES
from .sections.tracers import TRACERS

STUDIES = (
    FORCE,
    HISTORY,
    COLLAPSE,
    SIMILAR,
    LAMBDA,
    IMMERSION,
    INTERFACE,
    FLUCTUATIONS,
    STEP_CHANGES,
    HISTORY_STUDY,
    STICKSLIP,
    HEAVE,
    TRACERS,
    SPEED,
    ANGLE,
    SHAPE,
    EXPERIMENT,
    SCALE,
)


def study(key: str, studies=STUDIES):
    """The study named ``key``; a KeyError naming the known ones if there is none."""
    for s in studies:
        if s.key == key:
            return s
    raise KeyError(f"no study {key!r}; known: {', '.join(s.key for s in studies)}")


def owner(claim_key: str, studies=STUDIES):
    """The study whose claims include one keyed ``claim_key``."""
    for s in studies:
        if any(c.key == claim_key for c in s.claims):
            return s
    raise KeyError(f"no study owns a claim {claim_key!r}")


def row(claim, res, studies=STUDIES) -> ClaimRow:
    """The row of ``claim`` on the section of the study that owns a claim of its key."""
    return claim.row(res, owner(claim.key, studies).key)


def claims(res, studies=STUDIES) -> list[ClaimRow]:
    """The paper's claims beside the measured values, with a verdict and its rule.

    A claim two studies decide (the scale study decides some again on its own
    designs) has a row for each decision made; one that neither can decide has
    one row, its first owner's, saying so.
    """
    made = [(c, s.key, c.decision(res, s.key)) for s in studies for c in s.claims]
    decided = {c.key for c, _, d in made if d is not None}
    rows, listed = [], set()
    for c, key, d in made:
        if d is not None or (c.key not in decided and c.key not in listed):
            rows.append(c.row_of(d, res, key))
            listed.add(c.key)
    return rows


def figures(studies=STUDIES) -> list:
    """``[(study, Figure)]`` of every study's figures, in registry order."""
    return [(s, f) for s in studies for f in s.figures]
