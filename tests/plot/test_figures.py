"""Tests of tetrisdrag.plot.figures."""

import argparse
import logging
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from plot_helpers import _ensemble  # noqa: E402

from tetrisdrag.cli.errors import UserError  # noqa: E402
from tetrisdrag.cli.figures import add_parser as add_figures_parser  # noqa: E402
from tetrisdrag.cli.figures import cmd_figures  # noqa: E402
from tetrisdrag.model import Params  # noqa: E402
from tetrisdrag.plot import figures as fg  # noqa: E402
from tetrisdrag.plot.force import force_vs_depth  # noqa: E402
from tetrisdrag.runner import RunSpec, run_to_file  # noqa: E402

ALL_STEMS = set(fg.FIGURES)
#: The figures of the paper's analysis, which every ensemble with extras supports (the
#: studies' figures need their own ensembles).
PAPER_STEMS = {"fig2_snapshots", "fig3_force_collapse", "fig3_collapse_effective",
               "fig4_fluctuations", "fig5_stick_slip", "fig6_tracer_tracks", "lambda_eff",
               "interface", "residual_acf", "displacement_field"}


def test_plots_draw_on_a_given_axes(analysis):
    fig = Figure()
    ax = fig.add_subplot()
    assert force_vs_depth(analysis, ax) is ax


# -- make_figures ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def made(full_dir, tmp_path_factory):
    # A copy of the runs beside files that are not runs (the other fixtures read the runs).
    runs = shutil.copytree(full_dir, tmp_path_factory.mktemp("with-junk") / "full")
    out = tmp_path_factory.mktemp("out")
    (runs / "index.csv").write_text("not results\n")
    (runs / "notes.nc").write_text("not a results file\n")
    paths = fg.make_figures(runs, out, n_boot=10)
    return out, paths


@pytest.mark.xdist_group("made_figures")      # one worker makes them once
def test_make_figures_writes_every_figure_as_png_and_pdf(made):
    out, paths = made
    stems = {p.stem for p in paths}
    assert PAPER_STEMS <= stems <= ALL_STEMS
    assert set(paths) == {out / f"{stem}.{fmt}" for stem in stems for fmt in ("png", "pdf")}
    for p in paths:
        head = p.read_bytes()[:8]
        assert head.startswith(b"\x89PNG" if p.suffix == ".png" else b"%PDF")
        assert p.stat().st_size > 2000
    assert (out / "fig2_snapshots.txt").read_text().startswith("Lifting an object")
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporaries left


@pytest.mark.xdist_group("made_figures")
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
                     "lambda_eff", "residual_acf", "study_step_changes"}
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
    assert PAPER_STEMS - {"fig2_snapshots"} <= set(pngs) <= ALL_STEMS - {"fig2_snapshots"}
    assert not list(out.glob("*.pdf"))
    captured = capsys.readouterr()
    assert f"wrote {len(pngs)} files to {out}" in captured.out
    assert "skipped fig2_snapshots" in captured.err


def test_cli_draws_a_given_analysis(full_dir, analysis, tmp_path):
    path = tmp_path / "analysis.json"
    analysis.to_json(path)
    out = tmp_path / "figs"
    assert cmd_figures(_args(str(full_dir), "-o", str(out), "--format", "png", "--no-snapshot",
                             "--analysis", str(path), "-q")) == 0
    assert (out / "interface.png").exists() and (out / "residual_acf.png").exists()
    (tmp_path / "bad.json").write_text("[1, 2]")
    with pytest.raises(UserError, match="not the output of tetrisdrag analyze"):
        cmd_figures(_args(str(full_dir), "--analysis", str(tmp_path / "bad.json")))
    with pytest.raises(UserError, match="cannot read it"):
        cmd_figures(_args(str(full_dir), "--analysis", str(tmp_path / "missing.json")))


def test_make_figures_selects_runs_as_the_analysis_does(full_dir, tmp_path, caplog):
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
    # The analysis's selection rule: one family, each (H0, D, seed) once.
    assert "1 duplicate run(s) (same H0, D, seed) counted once" in caplog.text
    assert ("1 run(s) of other (W, p_right, max_sweeps, steps, shape, drive) were left out"
            in caplog.text)
    assert {p.stem for p in paths} >= {"fig3_force_collapse", "lambda_eff"}
