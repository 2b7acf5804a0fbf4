"""Publication figures: each plot draws what the analysis computes; make_figures and the CLI."""

import argparse
import logging

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from tetrisdrag.analysis import (Collapse, DisplacementField, MeanForce,  # noqa: E402
                                 ResidualAutocorrelation, tracks)
from tetrisdrag.cli import UserError  # noqa: E402
from tetrisdrag.cli.figures import add_parser as add_figures_parser  # noqa: E402
from tetrisdrag.cli.figures import cmd_figures  # noqa: E402
from tetrisdrag.io import read_results  # noqa: E402
from tetrisdrag.model import Params  # noqa: E402
from tetrisdrag.plot import COLORS  # noqa: E402
from tetrisdrag.plot import figures as fg  # noqa: E402
from tetrisdrag.runner import RunSpec, run_to_file  # noqa: E402
from tetrisdrag.simulation import Simulation  # noqa: E402

W, H0, SIZES, SEEDS = 64, 40, (2, 4), (0, 1, 2)
ALL_STEMS = set(fg.FIGURES)


def _ensemble(directory, **extras):
    directory.mkdir()
    for D in SIZES:
        for seed in SEEDS:
            spec = RunSpec(Params(W=W, H0=H0, D=D, seed=seed), **extras)
            run_to_file(spec, directory / f"run_D{D}_seed{seed}.nc")
    return directory


@pytest.fixture(scope="module")
def full_dir(tmp_path_factory):
    """Six small runs with every extra: interface, 3x3 tracers, surface, wake."""
    return _ensemble(tmp_path_factory.mktemp("figs") / "full", interface=True, tracers=(3, 3),
                     surface=True, wake=True)


@pytest.fixture(scope="module")
def datasets(full_dir):
    return [read_results(p) for p in sorted(full_dir.glob("*.nc"))]


def _drawn(ax):
    return len(ax.lines) + len(ax.collections)


def _check_axes(ax):
    assert isinstance(ax, Axes)
    assert ax.get_xlabel() and ax.get_ylabel()
    assert _drawn(ax) >= 1


# -- the run conversion -------------------------------------------------------------

def test_as_runs_keeps_per_step_extras_and_survives_select(datasets):
    from tetrisdrag.analysis import select
    runs = fg.as_runs(datasets)
    assert {"interface_y", "r", "tracer_x", "tracer_x0", "wake_void",
            "surface_y"} <= set(runs[0].extras)
    assert runs[0].extras["surface_y"].ndim == 1  # the surface above the object, per step
    assert "surface_y0" not in runs[0].extras and "tracer_id" not in runs[0].extras
    out = select(runs, 2.0, 2.0)  # indexes every extra but the static ones by step
    assert all(len(r.z) == len(r.extras["wake_void"]) for r in out)


def test_as_runs_reads_paths(full_dir):
    runs = fg.as_runs(sorted(full_dir.glob("*.nc"))[:2])
    assert [r.D for r in runs] == [2, 2] and len(runs[0].z) > 5


def test_size_colors_distinct_and_sequential():
    c = fg.size_colors([16, 4, 8])
    assert list(c) == [4, 8, 16]
    assert len({tuple(v) for v in c.values()}) == 3


# -- each plot ----------------------------------------------------------------------

def test_force_vs_depth_draws_the_mean_force(datasets):
    ax = fg.force_vs_depth(datasets)
    _check_axes(ax)
    lines = {line.get_label(): line for line in ax.lines}
    runs = [r.masked(r.z >= 0) for r in fg.as_runs(datasets)]
    mf = MeanForce().compute(runs)
    for D in SIZES:
        line = lines[f"D = {D} ({len(SEEDS)} runs)"]
        np.testing.assert_allclose(line.get_ydata(), mf.curves[D].mean)
        np.testing.assert_allclose(line.get_xdata(), mf.curves[D].z)
    assert len(ax.collections) == len(SIZES)  # one SE band each
    assert "rows" in ax.get_xlabel() and "dimers" in ax.get_ylabel()


def test_collapse_plot_log_log_with_quality(datasets):
    ax = fg.collapse_plot(datasets)
    _check_axes(ax)
    assert ax.get_xscale() == ax.get_yscale() == "log"
    q = Collapse(a=2, b=1).compute(fg.as_runs(datasets)).quality
    assert f"{q:.2f}" in ax.get_title()
    assert ax.collapse.quality == pytest.approx(q)
    assert ax.get_legend() is not None


def test_collapse_plot_effective_size(datasets):
    ax = fg.collapse_plot(datasets, effective=True, n_boot=5)
    assert "d_0" in ax.get_title() and np.isfinite(ax.collapse.d0)
    _check_axes(ax)


def test_fluctuations_plot_is_dF_over_F_of_one_run(datasets):
    ds = datasets[-1]
    ax = fg.fluctuations_plot(ds, ensemble=datasets)
    _check_axes(ax)
    run = fg.as_runs(ds)[0]
    line = next(li for li in ax.lines if li.get_label().startswith("one run"))
    z, F = line.get_xdata(), line.get_ydata()
    k = np.searchsorted(-run.z, -z[0])  # z decreases with k
    assert F[0] == pytest.approx((run.F[k + 1] - run.F[k]) / run.F[k])
    assert len(ax.collections) == 1  # the ensemble band


def test_stick_slip_plot_marks_the_largest_slip(datasets):
    ax = fg.stick_slip_plot(datasets)
    _check_axes(ax)
    assert ax.void_ax.get_ylabel()
    ev, i = ax.events, ax.event
    assert ev.size[i] == ev.size.max()
    span = [p for p in ax.patches]
    assert span, "the event is shaded"
    x0, x1 = span[0].get_x(), span[0].get_x() + span[0].get_width()
    assert x1 - x0 == 1
    force = ax.lines[0]
    k = int(x0)
    steps, F = force.get_xdata(), force.get_ydata()
    drop = F[steps == k][0] - F[steps == k + 1][0]
    assert drop == ev.size[i] > 0
    f_slip, f_all = ax.void_stats
    assert 0 <= f_slip <= 1 and 0 <= f_all <= 1


def test_stick_slip_plot_needs_the_wake(datasets):
    bare = [ds.drop_vars(["wake_void", "wake_depth", "wake_truncated"]) for ds in datasets]
    with pytest.raises(KeyError, match="wake_void"):
        fg.stick_slip_plot(bare)


def test_tracer_tracks_start_at_initial_positions(datasets):
    ds = datasets[-1]
    ax = fg.tracer_tracks_plot(ds)
    _check_axes(ax)
    t = tracks(fg.as_runs(ds)[0])
    starts = {(float(x), float(y)) for x, y in zip(t.x0, t.y0)}
    segs = [c for c in ax.collections if hasattr(c, "get_segments")][0].get_segments()
    assert segs, "some tracer moved"
    assert all((s[0][0], s[0][1]) in starts for s in segs)
    assert ax.get_aspect() == 1.0


def test_lambda_eff_plot_has_bands_and_the_line_at_two(datasets):
    ax = fg.lambda_eff_plot(datasets, n_boot=20)
    _check_axes(ax)
    assert any(np.allclose(li.get_ydata(), 2) for li in ax.lines)
    assert set(ax.curves) == set(SIZES)
    assert ax.get_xscale() == "log"
    assert ax.two_term is not None and ax.windowed is not None


def test_local_exponent_curves_auto_widens_bins():
    from tetrisdrag.analysis import Run
    z = 400.5 - 2.0 * np.arange(198)
    runs = [Run(z=z + 0.3 * i, F=np.round(0.5 * z**2).astype(int), D=2) for i in range(3)]
    x, lam, lo, hi = fg.local_exponent_curves(runs, "auto", n_boot=5)[2]
    assert np.all(np.diff(x) > 0)
    np.testing.assert_allclose(lam[x * 2 > 20], 2, atol=0.03)  # binning bias ~ 1/z^2 below
    gaps = np.diff(x * 2)
    assert gaps[-1] > 4 * gaps[0]  # deeper bins are wider


def test_interface_plot_overlays_poweroid_fits(datasets):
    ax = fg.interface_plot(datasets, depths=[14, 22])
    _check_axes(ax)
    assert len(ax.fits) == 2
    assert ax.yaxis_inverted()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for fit in ax.fits:
        if np.isfinite(fit.alpha):
            assert any(f"{fit.alpha:.2f}" in lab for lab in labels)
    assert any(np.isfinite(f.alpha) for f in ax.fits)


def test_default_depths_inside_the_runs(datasets):
    d = fg.default_depths(datasets)
    runs = [r for r in fg.as_runs(datasets) if r.D == max(SIZES)]
    assert len(d) == 3 and np.all(d <= min(r.z.max() for r in runs))
    assert np.all(d >= 2 * max(SIZES))


def test_residual_acf_plot_band_and_values(datasets):
    ax = fg.residual_acf_plot(datasets, max_lag=5)
    _check_axes(ax)
    rac = ResidualAutocorrelation(max_lag=5).compute(fg.as_runs(datasets))
    pooled = next(li for li in ax.lines if li.get_label().startswith("pooled"))
    np.testing.assert_allclose(pooled.get_ydata(), rac.acf)
    assert "band" in ax.get_legend().get_texts()[0].get_text()


def test_displacement_field_plot_quiver_is_the_field(datasets):
    ax = fg.displacement_field_plot(datasets, cell=(8.0, 8.0))
    _check_axes(ax)
    f = DisplacementField(cell=(8.0, 8.0)).compute(
        [r for r in fg.as_runs(datasets) if r.D == max(SIZES)])
    from matplotlib.quiver import Quiver
    q = next(c for c in ax.collections if isinstance(c, Quiver))
    ok = f.count > 0
    np.testing.assert_allclose(np.sort(q.U), np.sort(f.dx[ok]))
    np.testing.assert_allclose(np.sort(q.V), np.sort(f.dy[ok]))


def test_grid_spacing_from_jittered_points():
    rng = np.random.default_rng(0)
    v = np.repeat(np.arange(5) * 8.0 + 4, 6) + rng.integers(-1, 2, 30)
    assert fg._spacing(v) == pytest.approx(8.0, abs=0.5)


def test_plots_draw_on_a_given_axes(datasets):
    fig = Figure()
    ax = fig.add_subplot()
    assert fg.force_vs_depth(datasets, ax) is ax


# -- Fig. 2 ---------------------------------------------------------------------------

def _bars(ax):
    from matplotlib.collections import LineCollection
    lc = next(c for c in ax.collections if isinstance(c, LineCollection))
    return [tuple(np.round(c, 3)) for c in lc.get_colors()]


def test_lifted_state_is_the_bed_between_lift_and_relaxation():
    sim = Simulation(Params(W=W, H0=H0, D=4, seed=3))
    sim.settle()
    for _ in range(5):
        sim.step()
    before = sim.state
    sim.step()
    after = sim.state
    lifted = fg.lifted_state(before, after)
    grid = lifted.occupancy()  # raises or miscounts if two things cover a site
    covered = np.sum(grid >= 0)
    assert covered == 2 * lifted.n_dimers
    assert np.sum(grid == -2) == (lifted.D + 1) ** 2
    C = after.last_cluster
    np.testing.assert_array_equal(lifted.y[C], before.y[C] + 2)
    assert lifted.yc == after.yc and len(lifted.last_moved) == 0


def test_snapshot_panels_three_panels_one_legend():
    fig = fg.snapshot_panels(Params(W=W, H0=H0, D=4, seed=1), 6, mode="vector")
    assert isinstance(fig, Figure)
    axes = fig.axes
    assert len(axes) == 3 and all(ax.get_xlabel() for ax in axes)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in axes)
    green, orange = tuple(np.round(to_rgba(COLORS["lifted"]), 3)), \
        tuple(np.round(to_rgba(COLORS["moved"]), 3))
    a, b, c = (_bars(ax) for ax in axes)
    assert green in a and orange not in a
    assert orange in b and green not in b
    assert green in c and orange not in c
    sa, sb, sc = fig.states
    assert len(sa.last_cluster) > 0 and len(sb.last_moved) > 0
    assert f"F = {len(sa.last_cluster)}" in axes[0].get_title()
    assert "before the relaxation" in fig.caption


def test_snapshot_panels_after_steps_and_errors():
    p = Params(W=W, H0=H0, D=4, seed=1)
    fig = fg.snapshot_panels(p, 2, exact=False, mode="vector")
    assert "after the step's relaxation" in fig.caption
    sim = Simulation(p)
    sim.run()
    with pytest.raises(ValueError):
        fg.snapshot_panels(sim, 3)
    with pytest.raises(ValueError, match="ends"):
        fg.snapshot_panels(p, sim.k - 1)


# -- make_figures ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def made(full_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    (full_dir / "index.csv").write_text("not results\n")
    (full_dir / "notes.nc").write_text("not a results file\n")
    paths = fg.make_figures(full_dir, out, n_boot=10)
    return out, paths


def test_make_figures_writes_every_figure_as_png_and_pdf(made):
    out, paths = made
    expected = {out / f"{stem}.{fmt}" for stem in ALL_STEMS for fmt in ("png", "pdf")}
    assert set(paths) == expected
    for p in paths:
        head = p.read_bytes()[:8]
        assert head.startswith(b"\x89PNG" if p.suffix == ".png" else b"%PDF")
        assert p.stat().st_size > 2000
    assert (out / "fig2_snapshots.txt").read_text().startswith("Lifting an object")
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporaries left


def test_make_figures_png_at_200_dpi(made):
    from PIL import Image
    out, _ = made
    with Image.open(out / "fig3_force_collapse.png") as im:
        dpi = im.info.get("dpi")
    assert dpi is not None and round(dpi[0]) == 200


def test_make_figures_skips_missing_extras(tmp_path, caplog):
    bare = _ensemble(tmp_path / "bare")
    with caplog.at_level(logging.WARNING, logger=fg.__name__):
        paths = fg.make_figures(bare, tmp_path / "out", formats=("png",), snapshot=False,
                                n_boot=5)
    stems = {p.stem for p in paths}
    assert stems == {"fig3_force_collapse", "fig3_collapse_effective", "fig4_fluctuations",
                     "lambda_eff", "residual_acf"}
    notes = caplog.text
    for stem in ("fig5_stick_slip", "fig6_tracer_tracks", "interface", "displacement_field",
                 "fig2_snapshots"):
        assert f"skipped {stem}" in notes
    assert "wake_void" in notes and "tracers" in notes


def test_make_figures_from_datasets_one_size(datasets, tmp_path, caplog):
    one = [ds for ds in datasets if int(ds.attrs["D"]) == 2][:1]
    with caplog.at_level(logging.WARNING, logger=fg.__name__):
        paths = fg.make_figures(one, tmp_path, formats=("png",), snapshot=False, n_boot=5)
    stems = {p.stem for p in paths}
    assert "fig3_force_collapse" in stems and "fig4_fluctuations" in stems
    assert "lambda_eff" not in stems and "fig3_collapse_effective" not in stems
    assert "skipped lambda_eff" in caplog.text


def test_make_figures_no_results(tmp_path):
    (tmp_path / "x.nc").write_text("junk")
    with pytest.raises(fg.NoResultsError):
        fg.make_figures(tmp_path, tmp_path / "out")
    with pytest.raises(fg.NoResultsError):
        fg.make_figures(tmp_path / "missing", tmp_path / "out")


# -- the CLI ---------------------------------------------------------------------------

def _args(*argv):
    top = argparse.ArgumentParser(prog="tetrisdrag")
    add_figures_parser(top.add_subparsers(dest="command"))
    return top.parse_args(["figures", *argv])


def test_cli_parses_defaults():
    a = _args("res")
    assert a.results_dir == "res" and a.formats == ["png", "pdf"] and a.out_dir is None
    assert a.func is cmd_figures and a.snapshot is True


@pytest.mark.parametrize("setup, message", [
    ("missing", "no such directory"),
    ("file", "not a directory"),
    ("empty", "no results files"),
    ("junk", "every file there was skipped"),
])
def test_cli_user_errors(tmp_path, setup, message):
    target = tmp_path / "res"
    if setup == "file":
        target.write_text("x")
    elif setup in ("empty", "junk"):
        target.mkdir()
        if setup == "junk":
            (target / "a.nc").write_text("junk")
    with pytest.raises(UserError, match=message) as e:
        cmd_figures(_args(str(target), "-q"))
    assert "\n" not in str(e.value)


def test_cli_writes_figures(full_dir, tmp_path, capsys):
    out = tmp_path / "figs"
    status = cmd_figures(_args(str(full_dir), "-o", str(out), "--format", "png",
                               "--no-snapshot", "--n-boot", "5"))
    assert status == 0
    pngs = sorted(p.stem for p in out.glob("*.png"))
    assert len(pngs) == len(ALL_STEMS) - 1 and "fig2_snapshots" not in pngs
    assert not list(out.glob("*.pdf"))
    captured = capsys.readouterr()
    assert f"wrote {len(pngs)} files to {out}" in captured.out
    assert "skipped fig2_snapshots" in captured.err


def test_make_figures_ignores_copies_and_other_parameter_sets(full_dir, tmp_path, caplog):
    import shutil
    src = tmp_path / "res"
    src.mkdir()
    for p in sorted(full_dir.glob("run_D2_*.nc")):
        shutil.copy(p, src / p.name)
    shutil.copy(src / "run_D2_seed0.nc", src / "copy.h5")
    run_to_file(RunSpec(Params(W=48, H0=20, D=2, seed=0)), src / "other.nc")
    with caplog.at_level(logging.WARNING, logger=fg.__name__):
        paths = fg.make_figures(src, tmp_path / "out", formats=("png",), snapshot=False,
                                effective=False, n_boot=5)
    assert "ignored run_D2_seed0.nc: the same run as copy.h5" in caplog.text  # sorted names
    assert "mix 2 parameter sets" in caplog.text and "3 of 4 runs" in caplog.text
    assert {p.stem for p in paths} >= {"fig3_force_collapse", "lambda_eff"}
