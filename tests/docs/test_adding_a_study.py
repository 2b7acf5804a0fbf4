"""The worked example of docs/guide/adding-a-study.md, run as the page writes it."""

import re
import sys
import types
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from PIL import Image

PAGE = Path(__file__).parents[2] / "docs" / "guide" / "adding-a-study.md"
MODULE = "tetrisdrag.analysis.sections.reach"


def _blocks():
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(), flags=re.S)


@pytest.fixture(scope="module")
def reach():
    """The page's study module, importable under the name its figure gives."""
    module = types.ModuleType(MODULE)
    sys.modules[MODULE] = module
    exec(compile(_blocks()[0], str(PAGE), "exec"), module.__dict__)
    yield module
    del sys.modules[MODULE]


def _runs(sizes=(2, 4), n=3, H0=160):
    """Runs of one family (one W, one fill height): their windows end ``2 + floor_D`` D
    above the floor."""
    rng, out = np.random.default_rng(0), []
    for D in sizes:
        for seed in range(n):
            h_s = H0 - rng.uniform(0.0, 2.0)
            z = h_s - 2 * D - 2.0 * np.arange(int((H0 + 2 * D) // 2))
            F = rng.poisson(np.maximum(0.4 * z**2 / D, 0.0))
            out.append(xr.Dataset({"z": ("step", z), "F": ("step", F)},
                                  attrs={"W": 64, "H": H0 + 4 * D, "H0": H0, "D": D,
                                         "p_right": 0.5, "seed": seed, "h_s": h_s}))
    return out


@pytest.mark.slow
def test_the_worked_example_runs_as_written(reach, tmp_path):
    env = {"REACH": reach.REACH, "datasets": _runs(), "out_dir": tmp_path}
    exec(compile(_blocks()[1], str(PAGE), "exec"), env)
    res, row, paths = env["res"], env["row"], env["paths"]
    # every size's window ends 2 + floor_D = 4 D above the floor: z/D just below 160/D - 4
    reach_D = res.reach.z_D
    assert set(reach_D) == {"2", "4"} and 75 < reach_D["2"] < 76 and 35 < reach_D["4"] < 36
    assert row.verdict == "supported" and row.rule.endswith("reaches z/D = 20")
    assert "reach" in res.to_dict()
    png = tmp_path / "reach.png"
    assert png in paths
    pixels = np.asarray(Image.open(png).convert("L"))
    assert pixels.min() < 100 and pixels.max() > 200      # bars and axes drawn on white
    # the same study with a deeper threshold says the opposite
    from tetrisdrag.analysis.registry import STUDIES, claims
    deeper = reach.REACH_CLAIM.with_thresholds(reach.ReachThresholds(depth_D=40.0))
    assert deeper.row(res, "reach").verdict == "not supported"
    assert [r.key for r in claims(res, STUDIES + (reach.REACH,))][-2:] == ["experiment", "reach"]


def test_the_design_sizes_into_sweeps(reach):
    from tetrisdrag.reproduce.presets import Preset
    p = Preset("p", W=256, sizing={"reach": dict(H0=200, sizes=(4, 8), seeds=6)})
    assert p.sweeps((reach.REACH,)) == [("reach", {"W": 256, "H0": 200}, {"D": [4, 8]}, "0:6",
                                         {})]


def test_no_section_without_windows(reach):
    ctx = types.SimpleNamespace(windows=types.SimpleNamespace(trusted={2: None}))
    assert reach.reach(ctx) is None
