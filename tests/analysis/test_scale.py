"""The scale study: each estimator on synthetic data of known answer, and the section on a
tiny scale-like directory made by the sweep code, whole and partial."""

import json
import shutil
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.designs import lattice_width
from tetrisdrag.analysis.dilatancy import ColumnMechanism
from tetrisdrag.analysis.finite_size import FiniteSizeScaling
from tetrisdrag.analysis.scale import scale_study, width_ratio
from tetrisdrag.analysis.scale_text import partial_note, scale_summary
from tetrisdrag.analysis.selection import load_results
from tetrisdrag.analysis.start_depth import StartConvergence
from tetrisdrag.sweep import Sweep


def _run(rng, D, H0, mean, noise=0.01, extras=None):
    """A run from ``H0`` whose force is ``mean(z)`` times a noise of relative size ``noise``."""
    h_s = H0 - rng.uniform(0, 1)
    z = h_s - 2 * D - 2.0 * np.arange(int(H0 // 2) - 2 * D)
    F = mean(z) * (1 + noise * rng.normal(size=len(z)))
    return Run(z=z, F=F, D=D, H0=H0, extras=extras(z) if extras else {})


# -- estimators on data of known answer -----------------------------------------------

def _fss_runs(amp, omega, sizes=(4, 8, 16, 32), n=6, seed=0):
    rng = np.random.default_rng(seed)
    return [_run(rng, D, 25 * D, lambda z, D=D: 0.4 * z**2 * (1 + amp * D**-omega))
            for D in sizes for _ in range(n)]


def test_fss_recovers_the_correction_exponent():
    f = FiniteSizeScaling(n_boot=60).compute(_fss_runs(1.5, 0.8))
    assert f.fit is not None and not f.fit.at_bound
    lo, hi = f.omega_ci
    assert lo <= 0.8 <= hi and hi - lo < 0.4
    assert f.converging is True                       # |d| shrinks as D^-omega
    a = f.tabulated()["a"]
    assert np.all(a < 2) and np.all(np.diff(np.abs(a - 2), axis=0) < 0)   # a -> 2


def test_fss_of_an_exact_collapse_agrees_from_the_smallest_size():
    f = FiniteSizeScaling(n_boot=60).compute(_fss_runs(0.0, 1.0))
    assert f.agree.all() and f.converged_from == 4
    assert np.nanmax(np.abs(f.a - 2)) < 0.05


def test_fss_of_diverging_sizes_does_not_converge():
    # F/D^2 grows as log D: consecutive ratios do not shrink, and never agree.
    rng = np.random.default_rng(1)
    runs = [_run(rng, D, 25 * D, lambda z, D=D: z**2 * (1 + 0.1 * np.log2(D)) ** (np.log2(D)))
            for D in (4, 8, 16) for _ in range(5)]
    f = FiniteSizeScaling(n_boot=40).compute(runs)
    assert f.converging is False and f.converged_from is None and not f.agree.any()


def test_start_convergence_of_a_scaling_form_measures_its_lambda():
    rng = np.random.default_rng(2)
    # z0 is the start depth, the first step's z
    runs = [_run(rng, 4, H0, lambda z: z**1.4 * (2 - z / z[0])) for H0 in (200, 400, 800)
            for _ in range(6)]
    s = StartConvergence(depths=(40.0, 80.0, 150.0), n_boot=60).compute(runs)
    lo, hi = s.lambda_pooled_ci
    assert lo <= 1.4 <= hi and hi - lo < 0.1
    assert not s.agree.any()                          # the force depends on z0 at fixed z
    # lambda_eff at z = u z0 of z^1.4 (2 - u): 1.4 - u / (2 - u)
    u = np.array(s.u)
    np.testing.assert_allclose(s.lambda_eff, np.broadcast_to(1.4 - u / (2 - u), s.lambda_eff.shape),
                               atol=0.05)


def test_a_force_that_forgets_its_start_converges():
    rng = np.random.default_rng(3)
    runs = [_run(rng, 4, H0, lambda z: z**1.5) for H0 in (200, 400, 800) for _ in range(6)]
    s = StartConvergence(depths=(40.0, 80.0, 150.0), n_boot=60).compute(runs)
    assert s.agree.all() and s.converged_from == 200
    assert np.nanmax(np.abs(s.lambda_eff - 1.5)) < 0.05


def _column(rng, H0, phi, coupling):
    def extras(z):
        heave = rng.normal(size=len(z))
        return {"column_sites": np.full(len(z), 200), "column_covered": np.full(len(z), int(200 * phi)),
                "column_surface": H0 + heave, "column_surface0": np.full(len(z), float(H0)),
                "_heave": heave}
    run = _run(rng, 2, H0, lambda z: 10 * z, noise=0.0, extras=extras)
    return Run(run.z, run.F * (1 + coupling * run.extras["_heave"]), 2, H0=H0, extras=run.extras)


def test_the_column_mechanism_reads_packing_heave_and_their_correlation():
    rng = np.random.default_rng(4)
    runs = ([_column(rng, 100, 0.9, -0.05) for _ in range(25)]
            + [_column(rng, 200, 0.8, 0.0) for _ in range(25)])
    m = ColumnMechanism(depths=(30.0, 60.0), n_boot=60).compute(runs)
    np.testing.assert_allclose(m.phi, [[0.9, 0.9], [0.8, 0.8]])
    assert np.all(m.r_heave_ci[1][0] < -0.5)          # coupled start: F falls with the heave
    lo, hi = m.r_heave_ci[:, 1]
    assert np.all(lo < 0) and np.all(hi > 0)          # uncoupled start: no correlation


def _crater(rng, H0, out_at, phi_first):
    """A run to ``z = -4`` whose column packs at ``phi_first`` at its first step and 0.9
    after, and whose force vanishes above depth ``out_at`` (``out_at > 0``: a crater, the
    object out below the initial surface)."""
    z = np.arange(H0 - 4.0, -6.0, -2.0)
    covered = np.full(len(z), 180)
    covered[0] = int(200 * phi_first)
    extras = {"column_sites": np.full(len(z), 200), "column_covered": covered,
              "column_surface": H0 + rng.normal(size=len(z)),
              "column_surface0": np.full(len(z), float(H0))}
    return Run(z, np.where(z > out_at, 10 * np.abs(z) + 1, 0), 2, H0=H0, extras=extras)


def test_the_column_mechanism_measures_compaction_and_the_breakout():
    rng = np.random.default_rng(5)
    shallow = [_crater(rng, 100, -3.0, 0.8) for _ in range(20)]      # lifts to the surface
    deep = [_crater(rng, 200, 40.0 if i % 2 else -3.0, 0.8) for i in range(20)]
    m = ColumnMechanism(depths=(60.0,), n_boot=60).compute(shallow + deep)
    np.testing.assert_allclose(m.phi_start, [0.8, 0.8])
    assert np.all(m.phi > m.phi_start[:, None])                        # denser after
    np.testing.assert_allclose(m.below_surface, [0.0, 0.5])
    assert m.breakout[0] < 0 < m.breakout[1]
    assert m.breakout_ci[0][1] > m.breakout_ci[1][0]                  # they separate
    lo, hi = m.below_surface_ci[:, 1]
    assert lo < 0.5 < hi


def test_width_ratio_flags_a_changed_force_only():
    rng = np.random.default_rng(5)
    cfg = AnalysisConfig(n_boot=60)
    narrow = [_run(rng, 2, 200, lambda z: z**1.5) for _ in range(8)]
    same = width_ratio(narrow, [_run(rng, 2, 200, lambda z: z**1.5) for _ in range(8)],
                       [40.0, 80.0], cfg)
    more = width_ratio(narrow, [_run(rng, 2, 200, lambda z: 1.1 * z**1.5) for _ in range(8)],
                       [40.0, 80.0], cfg)
    assert not same["any_flagged"] and more["flagged"].all()
    np.testing.assert_allclose(more["ratio"], 0.1, atol=0.02)


# -- the section on a tiny scale-like directory -----------------------------------------

@pytest.fixture(scope="module")
def tiny_scale(tmp_path_factory):
    """Sweeps shaped like the scale study's, at small sizes: H0 = 25 D at D = 1, 2, 3, two
    starts of D = 2 with the column, and one of them at twice its width."""
    d = tmp_path_factory.mktemp("scale") / "runs"
    sweeps = [(f"fss25-D{D}", 25 * D, D, lattice_width(25 * D, D), {}) for D in (1, 2, 3)]
    sweeps += [(f"z0-D2-H0-{H0}", H0, 2, lattice_width(H0, 2), {"column": True})
               for H0 in (64, 128)]
    sweeps.append(("width2x-z0-D2-H0-128", 128, 2, 2 * lattice_width(128, 2), {}))
    with ThreadPoolExecutor(1) as pool:       # one process: numba compiles once
        for name, H0, D, W, options in sweeps:
            Sweep({"W": W, "H0": H0}, {"D": [D]}, "0:4", d / name, **options).run(
                executor=pool, progress=False)
    return d


@pytest.mark.slow
def test_the_section_of_a_tiny_scale_directory(tiny_scale):
    sec = scale_study(load_results(tiny_scale), AnalysisConfig(n_boot=20))
    f = sec.fss["25"]
    assert f["sizes"] == [1, 2, 3] and f["fit"] is not None and sec.fss["50"] is None
    h = sec.history["2"]
    assert h["starts"] == [64, 128] and len(h["d"]) == 1
    assert sec.column["2"]["starts"] == [64, 128]
    w = sec.width["H0-128-D2"]
    assert w["W"] == 256 and w["n_runs"] == [4, 4]
    # none of the real design's sweeps is complete at these sizes: every one is listed
    assert len(sec.missing) == len(sec.inventory)
    text = scale_summary(sec)
    assert "**Partial**" in text and "H0 = 25 D" in text and "95 %" in text


@pytest.mark.slow
def test_a_partial_directory_reports_what_it_has(tiny_scale, tmp_path):
    part = tmp_path / "runs"
    shutil.copytree(tiny_scale / "fss25-D1", part / "fss25-D1")
    shutil.copytree(tiny_scale / "z0-D2-H0-64", part / "z0-D2-H0-64")
    # a run in flight: its checkpoint is not a result, and is passed over without a warning
    (part / "fss25-D1" / "checkpoints").mkdir(exist_ok=True)
    (part / "fss25-D1" / "checkpoints" / "W32_seed9.nc.ckpt.h5").write_bytes(b"\x89HDF")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        datasets = load_results(part)
    sec = scale_study(datasets, AnalysisConfig(n_boot=20))
    assert sec.fss == {"25": None, "50": None}
    assert sec.history["2"] is None and sec.width == {}
    assert sec.column["2"]["starts"] == [64]
    text = scale_summary(sec)
    assert "fewer than two sizes finished" in text and "No design has finished" in text


@pytest.mark.slow
def test_report_runs_of_the_scale_preset_on_a_partial_directory(tiny_scale, tmp_path):
    from tetrisdrag.reproduce import PRESETS, publish_study, report_runs
    preset = PRESETS["scale"].__class__(**{**PRESETS["scale"].__dict__, "n_boot": 20,
                                           "formats": ("png",)})
    path = report_runs(tmp_path / "report", preset, runs_dir=tiny_scale)
    text = path.read_text()
    assert "## The scale study" in text and "**Partial**" in text
    # the claims the study decides again, on its own designs' runs
    claims = text.split("## Claims")[1].split("\n## ")[0]
    assert claims.count("| F/D^2 collapses") == 1 and "| lambda slightly above 2" in claims
    assert "H0 = 25 D, D = 1, 2, 3" in claims
    drawn = {p.stem for p in (tmp_path / "report").glob("*.png")}
    assert {"scale_fss", "scale_history", "scale_column", "scale_width"} <= drawn
    page = publish_study(tmp_path / "report" / "analysis.json", tmp_path / "docs").read_text()
    assert page.startswith("# The scale study: results (partial)\n\n## Verdicts")
    assert json.loads((tmp_path / "docs" / "claims.json").read_text())[0]["study"] == "scale"
    assert page.count("](scale_") == 4 and "\\<F>" in page
    assert {p.name for p in (tmp_path / "docs").iterdir()} >= {"results.md", "scale_fss.png"}


def test_the_partial_note_agrees_in_number_with_the_sweeps_it_names():
    assert partial_note(["z0-D4-H0-6400"], 28) == (
        "**Partial**: 1 of 28 sweeps is not complete (z0-D4-H0-6400); what follows uses the "
        "finished runs only.")
    assert partial_note(["a", "b"], 28).startswith(
        "**Partial**: 2 of 28 sweeps are not complete (a, b)")
