"""The claim base, the registry and the rows."""

import dataclasses
import json
from dataclasses import dataclass

from tetrisdrag.analysis.claims import Claim, Decision, Verdict
from tetrisdrag.analysis.claims.lambda_ import LAMBDA, LambdaThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import STUDIES, claims
from tetrisdrag.analysis.registry import row as claim_row
from tetrisdrag.analysis.registry import study
from tetrisdrag.analysis.report import format_table

VERDICTS = {"supported", "partly supported", "not supported", "inconclusive"}
CLAIM_KEYS = ["collapse", "lambda", "alpha", "fluctuations", "history", "stickslip",
              "convective", "speed", "angle", "shape", "experiment"]
COMPARISONS = {"speed", "angle", "shape", "experiment"}


def test_claims_rows_and_table(result):
    res, _ = result
    rows = claims(res)
    # the scale study decides four of them again; with no scale section, one row each
    assert [c.key for c in rows] == CLAIM_KEYS
    assert [c.key for s in STUDIES for c in s.claims] == CLAIM_KEYS + [
        "collapse", "collapse", "history", "lambda"]
    for c in rows:
        if c.key in COMPARISONS:
            assert c.verdict.startswith("comparison"), c.verdict
        else:
            assert c.verdict.split(" (")[0].split(" with")[0] in VERDICTS, c.verdict
        assert c.rule and c.measured
    assert "1.6" in rows[-1].paper and "Hill" in rows[-1].paper
    assert rows[-1].verdict.startswith("comparison: ")
    text = format_table(res)
    assert "claims:" in text and "F/D^2 at z/D" in text
    for c in rows:
        assert c.claim in text


def test_every_row_has_named_numbers_as_json(result):
    res, _ = result
    for c in claims(res):
        assert c.numbers or c.measured == "n/a", c.key
        json.dumps(c.numbers, allow_nan=False)


def test_missing_sections_are_inconclusive(with_sections):
    r = with_sections(interface=None, stickslip=None, tracers=None, fluctuations=None,
                      collapse=None, lambda_=None, step_changes=None, similar=None,
                      history_study=None, speed=None, angle=None, shape=None,
                      experiment=None)
    v = {c.key: c.verdict for c in claims(r)}
    assert set(v[k] for k in CLAIM_KEYS if k not in COMPARISONS) == {"inconclusive"}
    assert v["experiment"] == "comparison: n/a"
    assert v["angle"].startswith("comparison: n/a") and v["shape"].startswith("comparison: n/a")


def test_verdict_values():
    assert [v.value for v in Verdict] == ["supported", "partly supported", "not supported",
                                         "inconclusive", "comparison"]


def test_the_rule_and_the_decision_use_the_same_thresholds(with_sections, result):
    """A wider band both reads in the rule and turns the verdict."""
    res, _ = result
    lam = res.to_dict()["lambda_"]
    lam["asymptotic"] = {"D": 2, "history_checked": True, "window_z": [100, 200],
                         "window_z_D": [50, 100], "lambda": 2.35, "ci": [2.3, 2.4],
                         "n_runs": 40, "previous": None}
    lam["history_dependent"], lam["fixed_start"], lam["two_term"] = {}, {}, None
    r = with_sections(lambda_=lam)
    wide = LAMBDA.with_thresholds(LambdaThresholds(band=(2.0, 2.5)))
    default_row, wide_row = (claim_row(c, r) for c in (LAMBDA, wide))
    assert default_row.verdict == "not supported" and "(2, 2.25]" in default_row.rule
    assert wide_row.verdict == "supported" and "(2, 2.5]" in wide_row.rule


@dataclass(frozen=True)
class _Within:
    limit: float = 1e6


def _small_force(t, force, res, cfg):
    """A rule made up for the test: F/D^2 at z/D = 10 below a limit, where measured."""
    vals = {D: v["10.0"][0] for D, v in force.F_over_D2.items()}
    ok = all(v < t.limit for v in vals.values() if v is not None)
    return Decision(Verdict.SUPPORTED if ok else Verdict.NOT_SUPPORTED, "see numbers",
                    numbers=vals)


SMALL = Claim("force", "F/D^2 small", "(none)", "F/D^2 at z/D = 10 below {t.limit:g}",
              _small_force, _Within())


def test_a_new_claim_is_one_claim_and_one_entry_in_its_study(result):
    res, _ = result
    force = dataclasses.replace(study("force"),
                                claims=(SMALL, SMALL.with_thresholds(_Within(0.0))))
    rows = claims(res, STUDIES + (force,))
    assert [r.key for r in rows[-2:]] == ["force", "force"]
    assert rows[-2].verdict == "supported" and rows[-1].verdict == "not supported"
    assert rows[-2].rule == "F/D^2 at z/D = 10 below 1e+06" and set(rows[-2].numbers) == {"2", "4"}
    assert AnalysisConfig.from_dict(res.config) == AnalysisConfig(n_boot=30, n_boot_exponents=3)
