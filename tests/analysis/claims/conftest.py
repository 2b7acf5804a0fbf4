"""Results with chosen sections, for the claims' rules."""

import pytest

from tetrisdrag.analysis.report import AnalysisResults


@pytest.fixture
def with_sections(result):
    """A function: the small ensemble's results with the given sections replaced."""
    res, _ = result

    def make(**sections):
        d = res.to_dict()
        d.update(sections)
        return AnalysisResults.from_dict(d)
    return make


@pytest.fixture
def row(with_sections):
    """A function: the row of claim ``key`` on the results with the given sections."""
    from tetrisdrag.analysis.registry import claims

    def get(key, **sections):
        return next(c for c in claims(with_sections(**sections)) if c.key == key)
    return get
