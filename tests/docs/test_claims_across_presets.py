"""The stored claim rows of the quick, the full and the scale preset never state opposite
verdicts.

Opposite means ``supported`` against ``not supported`` and nothing else:
``inconclusive`` opposes nothing (a smaller ensemble may leave undecided what a
larger one decides), ``partly supported`` opposes nothing (it affirms one part
of a claim and denies another, so against a whole verdict it agrees on one part
and differs on the other), and a ``comparison`` decides no claim (see
:mod:`tetrisdrag.reproduce.robust` and docs/science.md, "The same rule on two
presets"). A row whose rule text differs between the two files fails: the
stored full run predates the rule, and the full preset must be rerun.
"""

import json
from pathlib import Path

from tetrisdrag.reproduce.robust import contradictions

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_the_quick_preset_never_contradicts_the_full_preset():
    quick, full = (json.loads((DOCS / name / "claims.json").read_text())
                   for name in ("quick", "full"))
    assert {row["key"] for row in quick} == {row["key"] for row in full}
    problems = contradictions(quick, full)
    assert not problems, "\n".join(problems)


def test_the_scale_preset_never_contradicts_the_full_preset():
    """The scale study decides again, on its own designs, claims the full preset decides:
    each of its rows (one per family or design) by the same rule, never the opposite."""
    scale, full = (json.loads((DOCS / name / "claims.json").read_text())
                   for name in ("scale", "full"))
    assert scale and {row["key"] for row in scale} <= {row["key"] for row in full}
    problems = contradictions(scale, full, names=("scale", "full"))
    assert not problems, "\n".join(problems)


def test_the_stored_quick_rows_were_decided_by_the_current_rules():
    """docs/quick/claims.json is regenerated when a rule changes, so that the comparison above
    compares the rules the code decides by."""
    from tetrisdrag.analysis.config import AnalysisConfig
    from tetrisdrag.analysis.registry import STUDIES
    cfg = AnalysisConfig.from_dict(json.loads((DOCS / "quick" / "config.json").read_text()))
    stored = {row["key"]: row["rule"] for row in json.loads(
        (DOCS / "quick" / "claims.json").read_text())}
    current = {c.key: c.rule(cfg) for s in STUDIES for c in s.claims}
    assert stored == current
