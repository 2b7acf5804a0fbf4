"""reproduce.robust: two presets' claim rows never state opposite verdicts."""

import pytest

from tetrisdrag.analysis.claims.base import Verdict
from tetrisdrag.reproduce.robust import contradictions, opposite, side


def _row(verdict, key="alpha", rule="alpha in [0.8, 1.2]"):
    return {"key": key, "rule": rule, "verdict": verdict}


def test_supported_against_not_supported_is_detected_either_way():
    for a, b in (("supported", "not supported"), ("not supported", "supported")):
        (line,) = contradictions([_row(a)], [_row(b)])
        assert line == f"alpha: the quick preset says {a}, the full preset {b}"


@pytest.mark.parametrize("quick, full", [
    ("inconclusive", "supported"), ("inconclusive", "not supported"),
    ("supported", "inconclusive"), ("supported", "supported"),
    ("partly supported ((a) holds, (b) fails)", "supported"),
    ("partly supported ((a) holds, (b) fails)", "not supported"),
    ("not supported", "partly supported"),
    ("comparison: plate nearest 1.6", "comparison: no shape nearest 1.6")])
def test_verdicts_that_are_not_opposite_pass(quick, full):
    assert contradictions([_row(quick)], [_row(full)]) == []


def test_a_rule_that_differs_says_the_stored_full_run_predates_it():
    (line,) = contradictions([_row("supported")], [_row("supported", rule="old rule")])
    assert "alpha" in line and "predates the rule" in line and "rerun the full preset" in line
    (line,) = contradictions([_row("supported")], [_row("supported", key="lambda")])
    assert line.startswith("alpha:") and "no row" in line


def test_only_the_quick_rows_are_checked_and_each_once():
    quick = [_row("supported"), _row("not supported", key="lambda")]
    full = [_row("not supported"), _row("not supported", key="lambda"), _row("x", key="shape")]
    assert contradictions(quick, full) == [
        "alpha: the quick preset says supported, the full preset not supported"]


def test_side_is_the_verdict_a_text_starts_with():
    assert side("partly supported ((a) holds)") is Verdict.PARTLY
    assert side("Not supported") is Verdict.NOT_SUPPORTED
    assert side("comparison: mixed") is Verdict.COMPARISON
    assert opposite("supported", "not supported") and not opposite("supported", "supported")
    with pytest.raises(ValueError, match="not a verdict"):
        side("maybe")
