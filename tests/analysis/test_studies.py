"""The study sections on synthetic results files: each finds its ensemble and returns plain values."""

import doctest
import json

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis import designs, geometry, grouping, history, similarity, speed, stepnoise
from tetrisdrag.analysis.sections import studies
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import plain

CFG = AnalysisConfig(n_boot=20)


@pytest.mark.parametrize("module", [designs, geometry, grouping, history, similarity, speed,
                                    stepnoise])
def test_examples(module):
    assert doctest.testmod(module).failed == 0


def law(z, D):
    return 0.5 * np.maximum(z, 0) ** 2


def test_step_changes(make_runs):
    out = studies.step_changes(make_runs((2, 4), 10, lambda z, D: 10 * law(z, D)), CFG)
    assert len(out.acf) == CFG.dff_max_lag and out.n_runs == 20
    assert set(out.per_size) == {"2", "4"} and set(out.decomposition) == {"2", "4"}
    # Poisson noise on a smooth trend, dF/F's mean trend removed: -1/2 at lag 1, 0 beyond.
    det = np.asarray(out.detrended["acf"])
    np.testing.assert_allclose(det, stepnoise.white_difference_acf(len(det)), atol=0.1)
    json.dumps(plain(out))


def test_similar_collapse_finds_the_design(make_runs):
    assert studies.similar_collapse(make_runs((2, 4, 8), 4, law, H0=200), CFG) is None
    runs = []
    for D in (2, 4, 8):
        runs += make_runs((D,), 6, law, H0=50 * D, seed=D, W=512)
    out = studies.similar_collapse(runs, CFG)
    assert out.H0_over_D == 50 and out.sizes == [2, 4, 8]
    assert out.z_D == (5.0, 10.0, 20.0, 40.0)
    assert np.all(np.asarray(out.spread) < 0.1)
    json.dumps(plain(out))


def test_history_study(make_runs):
    runs = []
    for H0 in (100, 200):
        runs += make_runs((2,), 5, law, H0=H0, seed=H0)
    out = studies.history_study(runs, CFG)
    assert set(out.variables) == {"z", "travelled", "immersion"}
    assert out.variables["immersion"] is None        # no surface recorded
    assert out.variables["z"]["2"]["H0"] == [100, 200]
    assert set(out.scaling) == set()                  # one size per start depth
    json.dumps(plain(out))


def test_speed_angle_shape_need_their_series(make_runs):
    runs = make_runs((4,), 3, law, H0=160)
    assert studies.speed_study(runs, CFG) is None
    assert studies.angle_study(runs, CFG) is None and studies.shape_study(runs, CFG) is None
    capped = [ds.assign_attrs(max_sweeps=2) for ds in make_runs((4,), 3, law, H0=160, seed=1)]
    out = studies.speed_study(runs + capped, CFG)
    assert out.caps == [2, -1] and out.n_runs == 6
    json.dumps(plain(out))


def test_angle_and_shape_sections(make_runs):
    runs = make_runs((4,), 3, law, H0=160)
    for ds in runs:
        ds["xc"] = ("step", np.full(ds.sizes["step"], 100))
    slanted = [xr.Dataset({"z": ("step", ds["z"].values[::2] + 0.0), "F": ("step", ds["F"].values[::2]),
                           "xc": ("step", 100 + np.arange(len(ds["z"].values[::2])))},
                          attrs={**ds.attrs, "drive": "1:1"}) for ds in runs]
    out = studies.angle_study(runs + slanted, CFG)
    assert out.drives == ["0:1", "1:1"] and out.mirror == {}
    disks = [ds.assign_attrs(shape="disk") for ds in runs]
    out = studies.shape_study(runs + disks, CFG)
    (g,) = out.groups.values()
    assert g["shapes"] == ["diamond", "disk"] and out.nearest in (None, "diamond", "disk")
    json.dumps(plain(out))


def test_angle_section_holds_the_cluster_shape_of_real_runs(tmp_path):
    from tetrisdrag.model import Params
    from tetrisdrag.runner import RunSpec, run_to_file
    for drive in ("0:1", "1:2", "-1:2"):
        for seed in range(2):
            run_to_file(RunSpec(Params(W=96, H0=48, H=120, D=3, seed=seed, drive=drive),
                                interface=True), tmp_path / f"{drive.replace(':', '_')}{seed}.nc")
    dss = [xr.open_dataset(p).load() for p in sorted(tmp_path.glob("*.nc"))]
    out = studies.angle_study(dss, AnalysisConfig(n_boot=10, study_at_D=(4, 6, 8)))
    cl = out.cluster
    assert cl["drives"] == out.drives and list(cl["n_runs"]) == [2, 2, 2]
    profile = np.asarray(cl["profile"])
    assert profile.shape == (3, 3, len(cl["r_D"])) and np.isfinite(profile).any()
    assert set(out.curves) == set(out.drives)
    json.dumps(plain(out))
    # a run of the series without the interface (another sweep's) is left out of the shape
    del dss[0]["interface_y"]
    cl = studies.angle_study(dss, AnalysisConfig(n_boot=10, study_at_D=(4, 6, 8))).cluster
    assert sorted(cl["n_runs"]) == [1, 2, 2]
    # without the interface recorded there is no cluster, and the rest stays
    for ds in dss[1:]:
        del ds["interface_y"]
    assert studies.angle_study(dss, AnalysisConfig(n_boot=10)).cluster is None


def test_step_changes_pool_the_force_sweep_not_the_extras_runs(make_runs):
    plain = make_runs((2,), 6, lambda z, D: 10 * law(z, D))
    extras = make_runs((2,), 4, lambda z, D: 10 * law(z, D), seed=9)
    for ds in extras:
        ds["surface_above_object"] = ("step", np.zeros(ds.sizes["step"]))
    out = studies.step_changes(plain + extras, CFG)
    assert out.n_runs == 6 and out.pool == "runs without extras"
    assert studies.step_changes(extras, CFG).n_runs == 4


def test_the_width_check_sees_sideways_steps_push_rows_around_the_boundary(tmp_path):
    """A (2, 0) step tags rows of dimers until a free site: in a settled bed that is the
    whole periodic width, so the 2:1 drive's force doubles with W; 0:1's does not."""
    from tetrisdrag.model import Params
    from tetrisdrag.runner import RunSpec, run_to_file
    import warnings
    for W in (64, 128):
        for drive in ("0:1", "2:1"):
            for seed in range(3):
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")          # 2:1 at W = 64 goes around
                    run_to_file(RunSpec(Params(W=W, H0=40, H=100, D=2, seed=seed, drive=drive)),
                                tmp_path / f"W{W}_{drive.replace(':', '_')}_{seed}.nc")
    dss = [xr.open_dataset(p).load() for p in sorted(tmp_path.glob("*.nc"))]
    wide = studies.angle_study(dss, AnalysisConfig(n_boot=20, study_at_D=(4, 8))).width
    assert wide["W"] in (64, 128) and {wide["W"], wide["other_W"]} == {64, 128}
    ratio = dict(zip(wide["drives"], np.asarray(wide["ratio"]) ** (1 if wide["W"] == 128 else -1)))
    assert 1.6 < ratio["2:1"] < 2.4 and 0.7 < ratio["0:1"] < 1.3
