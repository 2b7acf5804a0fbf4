"""The presets: built from the registry's designs, the sweeps on disk unchanged."""

import json
from pathlib import Path

import pandas as pd
import pytest

from tetrisdrag import reproduce as rp
from tetrisdrag.analysis.designs import CAPS, DRIVES, SHAPES
from tetrisdrag.analysis.registry import STUDIES

#: The sweeps of every preset as the code wrote them before the presets were built from the
#: studies' designs: runs on disk carry these names and parameters.
RECORDED = json.loads((Path(__file__).parent / "sweeps.json").read_text())


def _plain(sweeps):
    return [json.loads(json.dumps([n, b, g, s, {k: list(v) if isinstance(v, tuple) else v
                                                for k, v in o.items()}]))
            for n, b, g, s, o in sweeps]


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_every_preset_keeps_its_sweeps(name):
    new = sorted(_plain(rp.PRESETS[name].sweeps()), key=json.dumps)
    assert new == sorted(RECORDED[name], key=json.dumps)


def test_each_sweep_comes_from_one_study():
    for p in rp.PRESETS.values():
        names = [n for s in STUDIES for n, *_ in s.sweeps(p.W, p.sizing.get(s.key))]
        assert sorted(names) == sorted(n for n, *_ in p.sweeps()) and len(set(names)) == len(names)
    assert set(rp.PRESETS["tiny"].sizing) < {s.key for s in STUDIES}


def test_an_unknown_preset_is_one_error():
    with pytest.raises(rp.ReproduceError, match="unknown preset 'huge'; choose one of quick"):
        rp.preset("huge")


def _preset(name, sizes, seeds, history):
    return rp.Preset(name, W=64, sizing={"force": {"H0": 40, "sizes": sizes, "seeds": seeds},
                                         "history": history})


def test_estimate_runtime_arithmetic():
    idx = pd.DataFrame({"D": [2, 2, 4, 4], "wall_time_s": [1.0, 3.0, 4.0, 4.0],
                        "status": ["done"] * 4})
    hist = pd.DataFrame({"D": [2], "wall_time_s": [10.0], "status": ["done"]})
    sweeps = {"force": {"index": idx, "wall_s": 6.0, "ran": 4},
              "history": {"index": hist, "wall_s": 5.0, "ran": 1}}
    small = _preset("s", (2, 4), 2, {"H0": 56, "sizes": (2,), "seeds": 1})
    big = _preset("b", (2, 4), 10, {"H0": 56, "sizes": (2, 4), "seeds": 5})
    est = rp.estimate_runtime(sweeps, small, big, workers=2, analysis_s=3.0, n_files=5)
    # ideal = (12 + 10) / 2 = 11 s, measured 11 s: no overhead
    assert est["overhead"] == pytest.approx(1.0)
    rows = {(r["sweep"], r["D"]): r for r in est["rows"]}
    assert rows[("force", 2)]["s_per_run"] == pytest.approx(2.0)
    # history at D=4 is scaled from D=2 by the force sweep's ratio 4/2
    assert rows[("history", 4)]["s_per_run"] == pytest.approx(20.0)
    total = 10 * 2.0 + 10 * 4.0 + 5 * 10.0 + 5 * 20.0
    assert est["sweeps_s"] == pytest.approx(total / 2)
    assert est["analysis_s"] == pytest.approx(3.0 * 30 / 5)
    # A sweep at a fill height not measured: the time at the nearest size and fill
    # height measured, times the H0 ratio cubed.
    deep = _preset("d", (2, 4), 10, {"H0": 56, "sizes": (2, 4), "seeds": 5, "deep_H0": 80,
                                     "deep_sizes": (4,), "deep_seeds": 3})
    est = rp.estimate_runtime(sweeps, small, deep, workers=2, analysis_s=3.0, n_files=5)
    row = next(r for r in est["rows"] if r["sweep"] == "deep")
    assert row["s_per_run"] == pytest.approx(4.0 * 8) and "rough" in row["how"]  # 40 -> 80
    taller = _preset("t", (2, 4), 10, {"H0": 112, "sizes": (2, 4), "seeds": 5})
    est = rp.estimate_runtime(sweeps, small, taller, workers=2, analysis_s=3.0, n_files=5)
    rows = {(r["sweep"], r["D"]): r for r in est["rows"]}
    assert rows[("history", 2)]["s_per_run"] == pytest.approx(10.0 * 8)  # 56 -> 112


def test_presets_reach_the_depths_they_promise():
    full, quick = rp.PRESETS["full"], rp.PRESETS["quick"]
    for p in (full, quick):
        force, history = p.sizing["force"], p.sizing["history"]
        D = min(force["sizes"])
        # z/D >= 100 at the smallest size, 2D above the floor (h_s ~ H0)
        assert p.H0 - 4 * D >= 100 * D
        assert 4 in history["sizes"] and history["H0"] > p.H0
        assert p.W >= history["H0"] + 4 * max(history["sizes"])    # no wrap-around warning
        assert {4, 16} <= set(p.sizing["interface"]["sizes"])
    deep = full.sizing["history"]
    assert full.W >= deep["deep_H0"] + 4 * max(deep["deep_sizes"])
    assert deep["deep_H0"] > deep["H0"] and min(full.sizing["force"]["sizes"]) in deep["deep_sizes"]
    assert full.sizing["force"]["seeds"] >= 5 * quick.sizing["force"]["seeds"] // 2
    assert set(deep["sizes"]) == set(full.sizing["force"]["sizes"])


def test_the_presets_hold_every_study():
    for p in (rp.PRESETS["full"], rp.PRESETS["quick"]):
        names = [s[0] for s in p.sweeps()]
        similar = [s for s in p.sweeps() if s[0].startswith("similar-D")]
        # H0 = c D for one c, three sizes or more, no wrap-around warning
        assert len({s[1]["H0"] // s[2]["D"][0] for s in similar}) == 1 and len(similar) >= 3
        assert all(s[1]["W"] >= s[1]["H0"] + 4 * s[2]["D"][0] for s in similar)
        assert sum(n.startswith("starts-H0-") for n in names) >= 2
        speed = next(s for s in p.sweeps() if s[0] == "speed")
        assert speed[2]["max_sweeps"] == list(CAPS) and speed[4] == {"surface": True,
                                                                         "wake": True}
        # every cap's runs are counted
        assert p.n_runs()[("speed", 4)] == len(CAPS) * int(speed[3].split(":")[1])
        angle = next(s for s in p.sweeps() if s[0] == "angle")
        assert angle[2]["drive"] == list(DRIVES) and angle[1]["H"] > 2 * angle[1]["H0"]
        assert angle[4] == {"interface": True}
        width = next(s for s in p.sweeps() if s[0] == "angle-width")
        assert width[1] == {**angle[1], "W": angle[1]["W"] // 2}
        assert set(width[2]["drive"]) <= set(angle[2]["drive"])
        # the speed study at two sizes, the shapes at two sizes and two fill heights
        assert len(speed[2]["D"]) == 2
        shapes = [s for s in p.sweeps() if s[0].startswith("shape")]
        assert len(shapes) == 2 and all(s[2]["shape"] == list(SHAPES) for s in shapes)
        assert len({s[1]["H0"] for s in shapes}) == 2 and all(len(s[2]["D"]) == 2
                                                             for s in shapes)
