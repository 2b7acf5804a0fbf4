"""The error of the analysis layer."""

from __future__ import annotations

from ..model import TetrisError


class AnalysisError(TetrisError, ValueError):
    """Data an analysis cannot use (too few runs, steps or sizes, a bad setting); the
    message names what is missing."""
