"""Mirrored drives a:b and -a:b lift alike: the model's left-right symmetry at p_right = 0.5.

A test of the code (engine, drive path, analysis), not a result of the angle study.
"""

import numpy as np

from tetrisdrag.analysis.geometry import DriveComparison
from tetrisdrag.analysis.grouping import runs_by_attr
from tetrisdrag.model import Params
from tetrisdrag.simulation import Simulation


def _runs(drive, seeds):
    out = []
    for seed in seeds:
        sim = Simulation(Params(W=64, H=120, H0=40, D=2, seed=seed, drive=drive))
        sim.run()
        out.append(sim.to_xarray())
    return out


def test_mirrored_drives_agree():
    dss = _runs("1:2", range(12)) + _runs("-1:2", range(100, 112))
    dc = DriveComparison(at_D=(5, 10), n_boot=200).compute(runs_by_attr(dss, "drive"))
    lo, hi = np.array(dc.per_row_ci)
    i, j = dc.drives.index("1:2"), dc.drives.index("-1:2")
    # each drive's mean force per row risen lies inside the other's interval
    assert lo[j] <= dc.per_row[i] <= hi[j] and lo[i] <= dc.per_row[j] <= hi[i]
    assert abs(dc.exponent[i] - dc.exponent[j]) < 0.3
    assert np.sign(dc.path_slope[i]) == -np.sign(dc.path_slope[j]) == 1
