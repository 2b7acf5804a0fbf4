"""The paper's claims, one module each.

A claim is decided on the section of the study that owns it: adding one is
a module with its ``Thresholds``, its rule's template, its ``decide`` and
one :class:`~.base.Claim`, named in its study's ``claims`` (see
:mod:`tetrisdrag.analysis.registry`, which also turns results into the
claims table).
"""

from __future__ import annotations

from .alpha import ALPHA
from .angle import ANGLE
from .base import Claim, ClaimRow, Decision, Verdict
from .collapse import COLLAPSE
from .convective import CONVECTIVE
from .experiment import EXPERIMENT
from .fluctuations import FLUCTUATIONS
from .history import HISTORY
from .lambda_ import LAMBDA
from .shape import SHAPE
from .speed import SPEED
from .stickslip import STICKSLIP

__all__ = ["ALPHA", "ANGLE", "COLLAPSE", "CONVECTIVE", "Claim", "ClaimRow", "Decision",
           "EXPERIMENT", "FLUCTUATIONS", "HISTORY", "LAMBDA", "SHAPE", "SPEED", "STICKSLIP",
           "Verdict"]
