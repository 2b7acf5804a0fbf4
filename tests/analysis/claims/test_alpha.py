"""The alpha claim's rule: the tied poweroid on synthetic interfaces of known shape."""

import numpy as np
import pytest

from tetrisdrag.analysis.claims.alpha import ALPHA, AlphaThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.runs import Run
from tetrisdrag.analysis.sections.interface import InterfaceSection, _size

CFG = AnalysisConfig(n_boot=30, interface_depths_D=(10.0, 20.0, 30.0))
D, R = 4, 130
_SECTIONS = {}


def _runs(make_runs, drop, n_runs=10):
    """Runs whose interface is ``z - drop(r)`` beside the object (noise of one row)."""
    rng = np.random.default_rng(5)
    r = np.arange(-R, R + 1)
    out = []
    for ds in make_runs((D,), n_runs, lambda z, D: 0.5 * z**2, H0=200):
        z = ds.z.values[:, None]
        z_I = np.where(np.abs(r) <= D, z, z - drop(np.abs(r).astype(float)))
        z_I = z_I + rng.normal(0, 1.0, z_I.shape)
        y = np.where((z_I > 0) & (z > 0), np.round(ds.attrs["h_s"] - z_I), -1).astype(np.int64)
        out.append(Run.from_dataset(ds.assign(interface_y=(("step", "r"), y), r=("r", r))))
    return out


def _section(make_runs, drop):
    """The interface section of ``drop``'s runs (computed once per shape)."""
    if drop not in _SECTIONS:
        runs = _runs(make_runs, drop)
        _SECTIONS[drop] = {str(D): _size(runs, runs, D, (8.0, 180.0), CFG,
                                         np.random.default_rng(0))}
    return _SECTIONS[drop]


def _decide(sec, claim=ALPHA):
    return claim.decide(claim.thresholds, InterfaceSection(sizes=sec).read(), None, CFG)


def linear(r):
    return 1.0 * r


def steep(r):
    return 0.3 * r**1.5


def from_the_edge(r):
    """A straight wedge from the object's edge: no power of r from the axis."""
    return 1.0 * (r - D)


@pytest.mark.parametrize("drop, verdict", [(linear, "supported"), (steep, "not supported"),
                                           (from_the_edge, "inconclusive")])
def test_alpha_rule_on_synthetic_interfaces(make_runs, drop, verdict):
    d = _decide(_section(make_runs, drop))
    assert d.verdict.value == verdict, d.measured
    fits = d.numbers["fits"]
    assert fits and all(len(f["alpha_ci"]) == 2 for f in fits)
    if drop is from_the_edge:
        assert all(f["moves_with_r_min"] and not f["resolves"] for f in fits)
    else:
        true = 1.0 if drop is linear else 1.5
        # within the rounding of the interface to rows
        assert all(abs(f["alpha"] - true) < 0.03 for f in fits)


def test_self_similarity_is_measured(make_runs):
    lin = _section(make_runs, linear)[str(D)]["self_similarity"]
    assert lin and all(p["offset_ci"][0] <= 0 <= p["offset_ci"][1] for p in lin)
    steep_ = _section(make_runs, steep)[str(D)]["self_similarity"]
    assert any(not p["offset_ci"][0] <= 0 <= p["offset_ci"][1] for p in steep_)
    assert "self-similarity" in _decide({str(D): {"fits": [], "self_similarity": lin}}).measured


def test_a_pair_of_depths_without_an_interval_is_named_without_a_verdict():
    pair = {"z_D": [10.0, 20.0], "offset": None, "offset_ci": [None, None]}
    measured = _decide({str(D): {"fits": [], "self_similarity": [pair]}}).measured
    assert "z/D 10 vs 20: n/a" in measured and "collapse" not in measured


def test_the_rule_names_its_band_and_cuts():
    wide = ALPHA.with_thresholds(AlphaThresholds(band=(0.5, 2.0)))
    text = wide.rule(AnalysisConfig(interface_r_mins=(1.0, 6.0)))
    assert "[0.5, 2]" in text and "r_min = D + 1, 6" in text and "z - A r^alpha" in text
