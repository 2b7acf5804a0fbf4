"""The lifted cluster's shape per drive: synthetic profiles with known reach, and real runs."""

import doctest

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis import Run, cluster
from tetrisdrag.analysis.cluster import ClusterShape
from tetrisdrag.analysis.grouping import runs_by_attr
from tetrisdrag.analysis.stats import resample_runs
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file

R = np.arange(-40, 41)


def leaning_run(left, right, slope=1.0, D=2, steps=80):
    """A cluster reaching ``left`` columns left and ``right`` right, climbing ``slope`` rows
    per column away from the object's top row."""
    z = 240.0 - 2 * np.arange(steps)
    top = (z[0] + 2 * D) - z
    prof = np.where((R >= -left) & (R <= right), top[:, None] + np.round(slope * np.abs(R)), -1)
    return Run(z=z, F=np.ones(steps), D=D, H0=240, W=128,
               extras={"interface_y": prof.astype(np.int16), "r": R})


def test_examples():
    assert doctest.testmod(cluster).failed == 0


def test_reach_and_slope_are_read_off_each_side():
    cs = ClusterShape(at_D=(40, 60), n_boot=10).compute(
        {"0:1": [leaning_run(12, 12)] * 4, "1:1": [leaning_run(8, 20, slope=2.0)] * 4})
    np.testing.assert_allclose(cs.lead_extent, [[6, 6], [10, 10]])
    np.testing.assert_allclose(cs.trail_extent, [[6, 6], [4, 4]])
    np.testing.assert_allclose(cs.lead_slope, [[1, 1], [2, 2]])
    # identical runs: every resample is the same ensemble
    np.testing.assert_allclose(cs.lead_extent_ci[0], cs.lead_extent)
    assert cs.profile.shape == (2, 2, len(R)) and list(cs.n_runs) == [4, 4]


def test_a_leftward_drive_leads_on_the_left():
    """-a:b moves left, so its leading side is the left one: the mirror reads the same."""
    cs = ClusterShape(at_D=(50,), n_boot=5).compute(
        {"1:1": [leaning_run(8, 20)] * 3, "-1:1": [leaning_run(20, 8)] * 3})
    np.testing.assert_allclose(cs.lead_extent[0], cs.lead_extent[1])
    np.testing.assert_allclose(cs.trail_extent[0], cs.trail_extent[1])
    np.testing.assert_allclose(cs.profile[0], cs.profile[1])


def test_a_column_lifted_in_fewer_than_half_the_steps_is_outside():
    run = leaning_run(12, 12)
    prof = run.extras["interface_y"].copy()
    prof[::3, R == 12] = -1            # lifted in 2 of 3 steps: inside
    prof[::2, R <= -10] = -1
    prof[1::4, R <= -10] = -1          # lifted in 1 of 4 steps: outside
    run = Run(z=run.z, F=run.F, D=run.D, H0=run.H0, W=run.W,
              extras={"interface_y": prof, "r": R})
    cs = ClusterShape(at_D=(50,), n_boot=5, bin_width=20).compute({"0:1": [run] * 2})
    assert cs.lead_extent[0, 0] == 6 and cs.trail_extent[0, 0] == 9 / 2


def test_runs_without_the_interface_are_refused():
    run = Run(z=np.array([50.0, 48.0]), F=np.array([1, 1]), D=2, H0=60, W=64)
    with pytest.raises(ValueError, match="--interface"):
        ClusterShape(at_D=(10,)).compute({"0:1": [run]})


def test_real_runs_straight_up_and_at_45_degrees(tmp_path):
    for drive in ("0:1", "1:1"):
        for seed in range(3):
            spec = RunSpec(Params(W=96, H0=48, H=120, D=3, seed=seed, drive=drive),
                           interface=True)
            run_to_file(spec, tmp_path / f"{drive.replace(':', '_')}_{seed}.nc")
    dss = [xr.open_dataset(p).load() for p in sorted(tmp_path.glob("*.nc"))]
    cs = ClusterShape(at_D=(6,), n_boot=20).compute(runs_by_attr(dss, "drive"))
    up, slant = cs.drives.index("0:1"), cs.drives.index("1:1")
    # straight up the cluster reaches past the object (2D + 1 columns wide) on both sides,
    # and its lower boundary climbs away from the object on both
    assert cs.lead_extent[up, 0] > 1 and cs.trail_extent[up, 0] > 1
    assert cs.lead_slope[up, 0] > 0 and cs.trail_slope[up, 0] > 0
    # at 45 degrees it leans: it reaches further ahead than straight up, less behind
    assert cs.lead_extent[slant, 0] > cs.lead_extent[up, 0]
    assert cs.trail_extent[slant, 0] < cs.trail_extent[up, 0]


def _naive_measures(cs, u, f):
    """The four measures of one ensemble's mean ``u`` and fraction ``f``, column by column."""
    out = np.full((4, u.shape[0]), np.nan)
    for side, sign in enumerate((1, -1)):
        cols = sorted(np.flatnonzero(sign * cs.r > 0), key=lambda c: sign * cs.r[c])
        for j in range(u.shape[0]):
            reach = 0
            while reach < len(cols) and f[j, cols[reach]] >= cluster.MIN_FRACTION:
                reach += 1
            out[side, j] = abs(cs.r[cols[reach - 1]]) / cs.D if reach else 0.0
            ok = [c for c in cols[:reach] if abs(cs.r[c]) > cs.D and np.isfinite(u[j, c])]
            if len(ok) >= 2:
                out[2 + side, j] = np.polyfit(np.abs(cs.r[ok]), u[j, ok], 1)[0]
    return out


@pytest.mark.parametrize("cut", [None, 6])
def test_resampled_measures_match_a_naive_loop_over_resamples(cut):
    """``cut``: a column no run lifts, beyond which the reach cannot go."""
    rng = np.random.default_rng(3)
    cs = ClusterShape(at_D=(10, 20), n_boot=30, seed=5)
    cs.D, cs.r = 2, np.arange(-9, 10)
    u = rng.normal(5, 2, (7, 2, len(cs.r)))
    u[rng.random(u.shape) < 0.2] = np.nan
    frac = rng.choice([0.0, 0.25, 0.5, 0.75, 1.0], size=u.shape, p=[0.1, 0.1, 0.2, 0.2, 0.4])
    if cut is not None:
        frac[..., np.abs(cs.r) == cut] = 0.25
        reach = np.abs(cs.r[cs._reachable(frac)])
        assert reach.min() == 1 and reach.max() == cut
    boot = cs._boot(u, frac, 1)
    rows = resample_runs(len(u), 30, 6)
    naive = np.stack([_naive_measures(cs, cluster._nanmean(u[r]), frac[r].mean(axis=0))
                      for r in rows])
    assert boot.shape == (30, 4, 2) and np.isfinite(naive[:, 2:]).any()
    np.testing.assert_allclose(boot, naive, rtol=1e-12, atol=1e-14)
