"""The paper's claims, one module each, and the registry the report iterates.

Adding a claim: a module with its ``Thresholds`` and a
:class:`~.base.Claim` subclass, and one line in :data:`REGISTRY`.
"""

from __future__ import annotations

from .alpha import AlphaClaim
from .angle import AngleClaim
from .base import Claim, ClaimRow, Decision, Verdict
from .collapse import CollapseClaim
from .convective import ConvectiveClaim
from .experiment import ExperimentClaim
from .fluctuations import FluctuationsClaim
from .history import HistoryClaim
from .lambda_ import LambdaClaim
from .shape import ShapeClaim
from .speed import SpeedClaim
from .stickslip import StickSlipClaim

#: The claims in the order of the report's table.
REGISTRY = (
    CollapseClaim(),
    LambdaClaim(),
    AlphaClaim(),
    FluctuationsClaim(),
    HistoryClaim(),
    StickSlipClaim(),
    ConvectiveClaim(),
    SpeedClaim(),
    AngleClaim(),
    ShapeClaim(),
    ExperimentClaim(),
)


def claims(res, registry=REGISTRY) -> list[ClaimRow]:
    """The paper's claims beside the measured values, with a verdict and its rule."""
    return [c.row(res) for c in registry]


__all__ = ["REGISTRY", "Claim", "ClaimRow", "Decision", "Verdict", "claims"]
