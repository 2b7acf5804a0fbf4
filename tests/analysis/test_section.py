"""Typed sections: the stored form, the way back, and the one form claims and figures read."""

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tetrisdrag.analysis.registry import STUDIES
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.scale import ScaleSection
from tetrisdrag.analysis.section import BySize, Section, optional, plain

DOCS = Path(__file__).resolve().parents[2] / "docs"


@dataclass(frozen=True, kw_only=True)
class _Counts(BySize):
    n: int
    note: str | None = optional()


def test_the_stored_form_puts_sizes_in_place_and_leaves_out_an_unset_optional():
    c = _Counts(sizes={"2": np.array([1.0, np.nan])}, n=np.int64(3))
    assert plain(c) == {"2": [1.0, None], "n": 3}
    assert list(plain(_Counts(sizes={"4": 1}, n=1, note="x"))) == ["4", "n", "note"]
    back = _Counts.from_plain(plain(c))
    assert back == c.read() == _Counts(sizes={"2": [1.0, None]}, n=3)


def test_a_field_the_stored_form_lacks_reads_none():
    assert _Counts.from_plain({"8": [1]}) == _Counts(sizes={"8": [1]}, n=None)


def test_every_study_declares_the_type_it_computes():
    for s in STUDIES:
        if s.compute is not None:
            assert issubclass(s.result, Section), s.key


def test_a_loaded_analysis_reads_as_the_computed_one(result):
    res, _ = result
    text = json.dumps({**res.to_dict(), "provenance": {}}, allow_nan=False)
    back = AnalysisResults.from_dict(json.loads(text))
    computed = [s for s in STUDIES if res.sections.get(s.key) is not None]
    assert len(computed) >= 10
    for s in computed:
        assert type(res.sections[s.key]) is type(back.sections[s.key]) is s.result
        assert back.read(s.key) == res.read(s.key) == getattr(res, s.key)
    assert back.to_dict() == res.to_dict()


@pytest.mark.skipif(not (DOCS / "scale" / "analysis.json").exists(),
                    reason="no published scale analysis")
def test_the_published_scale_analysis_loads_typed_and_writes_back_the_same():
    stored = json.loads((DOCS / "scale" / "analysis.json").read_text())
    res = AnalysisResults.from_dict(stored)
    assert isinstance(res.sections["scale"], ScaleSection)
    assert res.to_dict() == {k: v for k, v in stored.items() if k != "provenance"}
