"""The shapes' registry (tetrisdrag.shapes): MODEL.md section 3's three shapes, and a
new one added by one entry that runs on both engines, traces and draws."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.path import Path as Outline  # noqa: E402

from tetrisdrag import Params, Simulation, shapes  # noqa: E402
from tetrisdrag.cli import main  # noqa: E402
from tetrisdrag.model import InvalidParameters  # noqa: E402
from tetrisdrag.plot import draw_bed  # noqa: E402
from tetrisdrag.shapes import SHAPES, Shape, ShapeError  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import naive  # noqa: E402  (tests/naive.py)


def _roof_inside(dx, dy, D):
    return abs(dx) <= D and 0 <= dy and abs(dx) + dy <= D + 1


#: A plate with a roof: two full rows from row 0, then narrowing to a point.
ROOF = Shape("roof", rule="abs(dx) <= D and 0 <= dy and abs(dx) + dy <= D + 1",
             inside=_roof_inside, start_row=lambda D: 0,
             outline=lambda D, pad: [(-D - pad, -pad), (D + pad, -pad), (D + pad, 1 + pad),
                                     (0, D + 1 + 2 * pad), (-D - pad, 1 + pad)])


@pytest.fixture
def roof(monkeypatch):
    """The throwaway shape, registered for one test (and in the oracle, as its own entry)."""
    monkeypatch.setitem(naive.SHAPES, "roof", lambda dx, dy, D: _roof_inside(dx, dy, D))
    yield shapes.register(ROOF)
    del shapes._REGISTRY["roof"]


def test_the_model_s_shapes_default_first():
    assert list(SHAPES) == ["diamond", "disk", "plate"] and shapes.DEFAULT_SHAPE == "diamond"
    for name, shape in SHAPES.items():
        assert shape.name == name
        for D in (1, 3, 6):
            assert shape.start_row(D) == naive.start_yc(name, D)


def test_the_model_s_shapes_pass_the_registration_check():
    """They are added without :func:`shapes.register`'s checks, which are made here."""
    for shape in SHAPES.values():
        for D in shapes.CHECKED_SIZES:
            assert shapes._misfit(shape, D) == "", (shape.name, D)


def test_a_new_shape_is_one_entry(roof):
    """Its parameters validate, its sites are the oracle's, and it is 2D + 1 wide."""
    p = Params(W=32, H0=12, D=4, shape="roof")
    assert p.yc0 == 0 and not p.is_v1 and p.v2_tag == "_roof"
    placed = {((p.xc + dx) % p.W, p.yc0 + dy) for dx, dy in p.offsets().tolist()}
    assert placed == naive.shape_sites("roof", p.xc, p.yc0, p.D, p.W)
    assert len(placed) == 15 and (p.xc, 0) in placed and (p.xc, 4) in placed
    assert {x for x, _ in placed} == {(p.xc + dx) % p.W for dx in range(-4, 5)}


@pytest.mark.parametrize("drive", [(0, 1), (1, 2)])
def test_a_new_shape_runs_alike_on_both_engines(roof, drive):
    """Step by step the same records, dimers and hash on the reference and the
    fast engine (with and without ids), to the end of the run."""
    p = Params(W=32, H0=12, D=3, seed=5, shape="roof", drive=drive)
    fast, ref, bare = Simulation(p), Simulation(p, engine="reference"), Simulation(p, ids=False)
    for sim in (fast, ref, bare):
        sim.settle()
    assert fast.settled == ref.settled == bare.settled
    while not ref.finished:
        r = ref.step()
        assert fast.step() == r == bare.step(), f"step {r.k}"
        for a, b in zip(fast.state.occupancy(), ref.state.occupancy()):
            assert np.array_equal(a, b), f"step {r.k}"
        assert fast.config_sha256() == ref.config_sha256() == bare.config_sha256()
    assert fast.finished and bare.finished and ref.k > 5


def test_a_new_shape_traces_on_both_engines(roof, capsys):
    """``tetrisdrag trace --shape roof``: the same lines from either engine."""
    argv = ["trace", "--W", "32", "--H0", "12", "--D", "3", "--seed", "2", "--shape", "roof"]
    out = {}
    for engine in ("fast", "reference"):
        assert main(argv + ["--engine", engine]) == 0
        out[engine] = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert out["fast"] == out["reference"]
    assert out["fast"][-1]["kind"] == "final" and "xc" in out["fast"][1]


def test_a_new_shape_is_drawn_around_its_sites(roof):
    sim = Simulation(Params(W=32, H0=12, D=4, seed=1, shape="roof"))
    sim.settle()
    st = sim.state
    ax = draw_bed(st, Figure().add_subplot(), crop=None, mode="vector")
    outline = next(p for p in ax.patches if Outline(p.get_xy()).contains_point((st.xc, st.yc)))
    assert Outline(outline.get_xy()).contains_points(st.object_sites()).all()
    assert not Outline(outline.get_xy()).contains_point((st.xc, st.yc - 1))  # below it


def test_unknown_and_misfit_shapes_are_refused():
    with pytest.raises(InvalidParameters, match="diamond, disk, plate"):
        Params(W=32, H0=12, D=2, shape="roof")
    with pytest.raises(ShapeError, match="registered already"):
        shapes.register(SHAPES["disk"])
    misfits = {"columns wide": dict(inside=lambda dx, dy, D: abs(dx) < D and dy == 0),
               "beyond": dict(inside=lambda dx, dy, D: abs(dx) <= D and 0 <= dy <= 3 * D),
               "row 0": dict(inside=lambda dx, dy, D: abs(dx) <= D and 0 <= dy <= 1,
                             start_row=lambda D: D)}
    for why, kw in misfits.items():
        entry = dict(name="misfit", rule="", start_row=lambda D: 0, outline=lambda D, pad: [])
        entry.update(kw)
        with pytest.raises(ShapeError, match=why):
            shapes.register(Shape(**entry))
    assert "misfit" not in SHAPES
