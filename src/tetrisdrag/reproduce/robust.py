"""Whether two presets' claim rows contradict each other: the quick preset may be less
decided than the full one, never the opposite.

A verdict's *side* is the :class:`~tetrisdrag.analysis.claims.base.Verdict`
its text starts with ("partly supported ((a) holds, (b) fails)" is
``partly supported``). Two verdicts are *opposite* when one is
``supported`` and the other ``not supported``, and only then:

- ``inconclusive`` is opposite to nothing: a smaller ensemble may fail to
  decide what a larger one decides;
- ``partly supported`` is opposite to nothing: it says one part of the
  claim holds and another fails, so against a whole verdict it agrees on one
  part and differs on the other, which is a preset resolving one part and
  not the other, not a reversal of the claim;
- a ``comparison`` decides no claim, so it is opposite to nothing.

Rows are compared where both presets decided the same rule: a key whose
rule text differs between the two (the rule texts are generated from the
thresholds the code uses) means the stored run of one preset predates the
rule, which is reported, not compared.

Examples
--------
>>> quick = [{"key": "alpha", "rule": "r", "verdict": "supported"}]
>>> contradictions(quick, [{"key": "alpha", "rule": "r", "verdict": "not supported"}])
['alpha: the quick preset says supported, the full preset not supported']
>>> contradictions(quick, [{"key": "alpha", "rule": "r", "verdict": "inconclusive"}])
[]
"""

from __future__ import annotations

from ..analysis.claims.base import Verdict

#: The pairs of verdict sides that contradict each other.
OPPOSITE = frozenset({frozenset({Verdict.SUPPORTED, Verdict.NOT_SUPPORTED})})


def side(verdict: str) -> Verdict:
    """The :class:`Verdict` a verdict's text starts with (no verdict's name starts
    another's)."""
    text = str(verdict).strip().lower()
    for v in Verdict:
        if text.startswith(v.value):
            return v
    raise ValueError(f"not a verdict: {verdict!r}")


def opposite(a: str, b: str) -> bool:
    """Whether verdicts ``a`` and ``b`` state opposite outcomes (see the module)."""
    return frozenset({side(a), side(b)}) in OPPOSITE


def contradictions(quick, full, names=("quick", "full")) -> list[str]:
    """One line for each row of ``quick`` (a claims.json list) that contradicts ``full``'s
    row of the same key, or whose rule the other run did not decide by.

    A key that ``full`` lacks, or whose rule text differs, is reported as the stored
    ``full`` run predating the rule; a key ``full`` has and ``quick`` lacks is not
    compared.
    """
    other = {row["key"]: row for row in full}
    lines = []
    for row in quick:
        key, them = row["key"], other.get(row["key"])
        if them is None or them["rule"] != row["rule"]:
            lines.append(f"{key}: the stored {names[1]} run predates the rule the {names[0]} "
                         f"run decided by ({'no row' if them is None else 'its rule text differs'}"
                         f"; rerun the {names[1]} preset)")
        elif opposite(row["verdict"], them["verdict"]):
            lines.append(f"{key}: the {names[0]} preset says {row['verdict']}, the {names[1]} "
                         f"preset {them['verdict']}")
    return lines
