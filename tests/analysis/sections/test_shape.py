"""The shape section and its comparison on runs of known exponent and prefactor."""

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis.claims.shape import SHAPE
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import plain
from tetrisdrag.analysis.sections.studies import shape_study
from tetrisdrag.plot.studies import shape_plot

CFG = AnalysisConfig(n_boot=40)


def _ds(rng, shape, H0, D, seed, lam, c):
    z = H0 - 2.0 * D - 2.0 * np.arange(int(H0 // 2) - D)
    F = rng.poisson(c * np.maximum(z, 1) ** lam)
    return xr.Dataset({"z": ("step", z), "F": ("step", F)},
                      attrs={"W": 512, "H0": H0, "D": D, "seed": seed, "p_right": 0.5,
                             "max_sweeps": -1, "shape": shape, "drive": "0:1"})


def _row(laws, seeds=6):
    rng = np.random.default_rng(0)
    dss = [_ds(rng, s, H0, D, k, lam, c) for s, (lam, c) in laws.items()
           for H0 in (200, 400) for D in (2, 4) for k in range(seeds)]
    sec = shape_study(dss, CFG)
    res = AnalysisResults(config=plain(CFG.__dict__), sections={"shape": sec})
    return sec, SHAPE.row(res, "shape")


@pytest.mark.parametrize("laws, nearest", [
    ({"diamond": (2.0, 0.1), "disk": (1.85, 0.1), "plate": (1.6, 0.2)}, "plate"),
    # the disk and plate are equally near 1.6: no shape is named
    ({"diamond": (2.0, 0.1), "disk": (1.62, 0.2), "plate": (1.6, 0.2)}, None),
])
def test_a_shape_is_named_only_when_the_intervals_separate_it(laws, nearest):
    sec, row = _row(laws)
    assert sec.nearest == nearest and len(sec.groups) == 4
    if nearest:
        assert row.verdict == "comparison: plate nearest 1.6 at every fill height and size"
    else:
        assert row.verdict == "comparison: no shape nearest 1.6 within the intervals"
    g = sec.groups["H0=400, D=4"]
    assert g["reference"] == "diamond"
    i = g["shapes"].index("plate")
    # F_plate / F_diamond = 2 z^-0.4 at z = 40 D
    lo, hi = np.array(g["ratio_ci"])[:, i, 2]
    want = 2 * 160.0 ** -0.4
    assert lo < want < hi and hi - lo < 0.3 * want


def test_the_figure_draws_every_group():
    sec, _ = _row({"diamond": (2.0, 0.1), "plate": (1.6, 0.2)}, seeds=3)
    ax1, ax2 = shape_plot(sec.read())
    assert [t.get_text() for t in ax1.get_xticklabels()] == [
        "H0=200\nD=2", "H0=200\nD=4", "H0=400\nD=2", "H0=400\nD=4"]
