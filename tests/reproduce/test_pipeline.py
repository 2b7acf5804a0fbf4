"""reproduce: sweeps -> analysis -> figures -> report.md, end to end on the tiny preset."""

import json
import re
import shutil
import time
from pathlib import Path

import pandas as pd
import pytest

from tetrisdrag import reproduce as rp
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import figures
from tetrisdrag.cli.errors import UserError
from tetrisdrag.cli.figures import add_parser as add_figures_parser
from tetrisdrag.cli.figures import cmd_figures
from tetrisdrag.cli.options import Parser as _Parser
from tetrisdrag.cli.reproduce import add_parser as add_reproduce_parser
from tetrisdrag.cli.reproduce import cmd_reproduce

CLAIMS = ["F/D^2 collapses as a function of z/D", "lambda slightly above 2 (asymptotically)",
          "near-linear interface (alpha near 1)",
          "uncorrelated changes dF/F between consecutive moves",
          "F depends on the depth z alone", "stick-slip in the wake",
          "convective zone near the track", "a cap on the relaxation is a finite drive speed",
          "motion at an angle above the horizontal",
          "object shape (diamond, disk, plate) at equal width",
          "experiment's withdrawal exponent (for comparison)"]


#: The tests of the one tiny reproduce run on one xdist worker, which makes it once.
ON_TINY = pytest.mark.xdist_group("tiny_reproduce")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    t0 = time.perf_counter()
    path = rp.reproduce(out, "tiny", workers=2, progress=False)
    return out, path, time.perf_counter() - t0


@ON_TINY
def test_tiny_end_to_end(tiny):
    out, path, wall = tiny
    assert path == out / "report.md" and path.is_file()
    text = path.read_text()
    assert "| claim | paper | measured | interval | verdict |" in text
    rows = [line for line in text.splitlines() if line.startswith("| ") and "**" in line]
    assert len(rows) == len(CLAIMS)
    for claim, row in zip(CLAIMS, rows):
        assert row.startswith(f"| {claim} |")
        verdict = re.search(r"\*\*(.+?)\*\*", row).group(1)
        short = verdict.split(" (")[0].split(" with")[0].split(";")[0]
        assert short in (
            "supported", "partly supported", "not supported", "inconclusive",
            "comparison: model shallower than the experiment",
            "comparison: model steeper than the experiment",
            "comparison: mixed: some sizes consistent with 1.6 or on either side",
            "comparison: n/a", "comparison: mirrored drives agree",
            "comparison: no law 1 + A v^beta fits at every depth of a size",
            "comparison: no shape nearest 1.6 within the intervals") or re.fullmatch(
                r"comparison: (diamond|disk|plate) nearest 1\.6 at every fill height and size|"
                r"comparison: 1 \+ A v\^beta fits at every depth at D=\d+(, D=\d+)*",
                short), verdict
    # every claim's rule is written down
    for claim in CLAIMS:
        assert f"- **{claim}**:" in text
    for needle in ("Hill, Yeung & Koehler, EPL 72, 137 (2005)", "## Parameters and seeds",
                   "## Runtime", "## Versions", "numpy", "10000:10003"):
        assert needle in text
    # figures beside the report, linked relatively, and all there
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
    assert len(links) >= 5
    for link in links:
        assert not Path(link).is_absolute() and (out / link).is_file()
    assert "history.png" in links
    # the data and the numbers
    for name in ("force", "history", "extras"):
        idx = pd.read_csv(out / "runs" / name / "index.csv")
        assert (idx.status == "done").all()
    data = json.loads((out / "analysis.json").read_text())
    assert data["ensemble"]["primary_H0"] == 40
    claims = json.loads((out / "claims.json").read_text())
    assert [c["claim"] for c in claims] == CLAIMS
    by_key = {c["key"]: c for c in claims}
    assert len(by_key["fluctuations"]["numbers"]["dFF_acf"]) >= 5
    assert by_key["speed"]["numbers"]["caps"] == [1, -1]
    assert by_key["collapse"]["numbers"]["H0_over_D"] == 12
    (group,) = by_key["shape"]["numbers"]["groups"].values()
    assert group["shapes"] == ["diamond", "disk"]
    for stem in ("study_step_changes", "study_similar_collapse", "study_speed"):
        assert f"{stem}.png" in links
    # every figure carries its study's caption, with what its intervals are under the
    # config the analysis recorded (the default's: 95 %, percentile)
    cfg = AnalysisConfig.from_dict(data["config"])
    assert (cfg.level, cfg.interval) == (0.95, "percentile")
    captions = {f.stem: f.caption_for(cfg) for _, f in figures()}
    for link in links:
        assert f"*{captions[Path(link).stem]}* (`{link}`)" in text
    shown = [captions[Path(link).stem] for link in links]
    assert sum("95 % percentile bootstrap over runs" in c for c in shown) >= 5
    meta = json.loads((out / "reproduce.json").read_text())
    assert meta["sweeps"]["force"]["ran"] == 6 and meta["estimate"]["total_s"] > 0


@ON_TINY
def test_the_figures_command_draws_every_figure_reproduce_draws(tiny, tmp_path):
    out, _, _ = tiny
    drawn = {Path(p).stem for p in json.loads((out / "reproduce.json").read_text())["figures"]}
    assert {"history", "study_speed", "study_shape", "fig5_stick_slip"} <= drawn
    top = _Parser(prog="tetrisdrag")
    add_figures_parser(top.add_subparsers(dest="command", required=True, parser_class=_Parser))
    args = top.parse_args(["figures", str(out / "runs"), "-o", str(tmp_path / "figs"),
                           "--format", "png", "--analysis", str(out / "analysis.json"), "-q"])
    assert cmd_figures(args) == 0
    assert {p.stem for p in (tmp_path / "figs").glob("*.png")} == drawn


@ON_TINY
def test_rerun_resumes_and_survives_broken_figures(tiny, tmp_path, monkeypatch):
    out, _, _ = tiny
    copy = tmp_path / "again"
    shutil.copytree(out / "runs", copy / "runs")
    calls = []

    def broken(results, out_dir, formats=("png", "pdf"), **kw):
        calls.append((len(results), Path(out_dir), tuple(formats)))
        raise RuntimeError("figures are being rewritten")

    import tetrisdrag.plot.figures as figures
    monkeypatch.setattr(figures, "make_figures", broken)
    path = rp.reproduce(copy, "tiny", workers=1, progress=False)
    meta = json.loads((copy / "reproduce.json").read_text())
    assert all(s["ran"] == 0 for s in meta["sweeps"].values())     # nothing ran again
    assert calls and calls[0][1] == copy and calls[0][2] == ("png",)
    text = path.read_text()
    assert "make_figures failed: RuntimeError: figures are being rewritten" in text
    assert "| claim | paper | measured | interval | verdict |" in text
    assert (copy / "claims.json").is_file()


@ON_TINY
def test_make_figures_stub_gets_the_primary_runs(tiny, tmp_path, monkeypatch):
    out, _, _ = tiny
    copy = tmp_path / "stub"
    shutil.copytree(out / "runs", copy / "runs")
    seen = {}

    def stub(results, out_dir, formats=("png", "pdf"), **kw):
        seen["H0"] = {r.H0 for r in results}           # the selection's typed runs
        p = Path(out_dir) / "fig3_force_collapse.png"
        shutil.copy(out / "history.png", p)
        return [p]

    import tetrisdrag.plot.figures as figures
    monkeypatch.setattr(figures, "make_figures", stub)
    text = rp.reproduce(copy, "tiny", workers=1, progress=False).read_text()
    assert seen["H0"] == {40}                # the history runs are not plotted as the ensemble
    assert "](fig3_force_collapse.png)" in text


# -- the command -------------------------------------------------------------------------

def _parse(*argv):
    top = _Parser(prog="tetrisdrag")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    add_reproduce_parser(sub)
    return top.parse_args(list(argv))


@ON_TINY
def test_reproduce_command_hidden_preset(tiny, tmp_path, capsys, monkeypatch):
    out, _, _ = tiny
    copy = tmp_path / "cli"
    shutil.copytree(out / "runs", copy / "runs")
    args = _parse("reproduce", "--preset", "tiny", "-o", str(copy), "--workers", "1", "-q")
    assert cmd_reproduce(args) == 0
    assert "wrote" in capsys.readouterr().out and (copy / "report.md").is_file()
    assert _parse("reproduce").preset is None and _parse("reproduce", "--quick").quick


def test_reproduce_command_errors(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(UserError, match="not a directory"):
        cmd_reproduce(_parse("reproduce", "-o", str(f)))
    with pytest.raises(UserError, match="contradict"):
        cmd_reproduce(_parse("reproduce", "--quick", "--preset", "tiny"))
    with pytest.raises(UserError, match="workers"):
        cmd_reproduce(_parse("reproduce", "--workers", "0", "-o", str(tmp_path / "r")))


@ON_TINY
def test_a_second_call_reports_the_time_the_sweeps_took_when_they_ran(tiny):
    out, path, _ = tiny
    first = json.loads((out / "runs" / "timings.json").read_text())
    assert set(first) == {s[0] for s in rp.PRESETS["tiny"].sweeps()}
    assert all(v["wall_s"] > 0 and v["ran"] > 0 for v in first.values())
    rp.reproduce(out, "tiny", workers=1, progress=False)
    meta = json.loads((out / "reproduce.json").read_text())
    assert all(v["ran"] == 0 for v in meta["sweeps"].values())       # everything resumed
    assert {k: v["ledger"]["wall_s"] for k, v in meta["sweeps"].items()} == {
        k: v["wall_s"] for k, v in first.items()}
    assert json.loads((out / "runs" / "timings.json").read_text()) == first
    assert "the sweeps took" in path.read_text()
