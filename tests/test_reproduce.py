"""reproduce: sweeps -> analysis -> figures -> report.md, end to end on the tiny preset."""

import dataclasses
import json
import re
import shutil
import time
from pathlib import Path

import pandas as pd
import pytest

from tetrisdrag import reproduce as rp
from tetrisdrag.cli.errors import UserError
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


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "report"
    t0 = time.perf_counter()
    path = rp.reproduce(out, "tiny", workers=2, progress=False)
    return out, path, time.perf_counter() - t0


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
            "comparison: mirrored drives differ") or re.fullmatch(
                r"comparison: (diamond|disk|plate) nearest 1\.6", short), verdict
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
    assert by_key["shape"]["numbers"]["shapes"] == ["diamond", "disk"]
    for stem in ("study_step_changes", "study_similar_collapse", "study_speed"):
        assert f"{stem}.png" in links
    meta = json.loads((out / "reproduce.json").read_text())
    assert meta["sweeps"]["force"]["ran"] == 6 and meta["estimate"]["total_s"] > 0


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
    # the report's own figures are still drawn
    assert (copy / "history.png").is_file()


def test_make_figures_stub_gets_the_primary_runs(tiny, tmp_path, monkeypatch):
    out, _, _ = tiny
    copy = tmp_path / "stub"
    shutil.copytree(out / "runs", copy / "runs")
    seen = {}

    def stub(results, out_dir, formats=("png", "pdf"), **kw):
        seen["H0"] = {int(ds.attrs["H0"]) for ds in results}
        p = Path(out_dir) / "fig3_force_collapse.png"
        shutil.copy(out / "history.png", p)
        return [p]

    import tetrisdrag.plot.figures as figures
    monkeypatch.setattr(figures, "make_figures", stub)
    text = rp.reproduce(copy, "tiny", workers=1, progress=False).read_text()
    assert seen["H0"] == {40}                # the history runs are not plotted as the ensemble
    assert "](fig3_force_collapse.png)" in text


def test_estimate_runtime_arithmetic():
    idx = pd.DataFrame({"D": [2, 2, 4, 4], "wall_time_s": [1.0, 3.0, 4.0, 4.0],
                        "status": ["done"] * 4})
    hist = pd.DataFrame({"D": [2], "wall_time_s": [10.0], "status": ["done"]})
    sweeps = {"force": {"index": idx, "wall_s": 6.0, "ran": 4},
              "history": {"index": hist, "wall_s": 5.0, "ran": 1}}
    small = rp.Preset("s", W=64, H0=40, sizes=(2, 4), seeds=2, history_H0=56,
                      history_sizes=(2,), history_seeds=1, extras_sizes=(), extras_seeds=0)
    big = rp.Preset("b", W=64, H0=40, sizes=(2, 4), seeds=10, history_H0=56,
                    history_sizes=(2, 4), history_seeds=5, extras_sizes=(), extras_seeds=0)
    est = rp.estimate_runtime(sweeps, small, big, workers=2, analysis_s=3.0, n_files=5)
    # ideal = (12 + 10) / 2 = 11 s, measured 11 s: no overhead
    assert est["overhead"] == pytest.approx(1.0)
    rows = {(r["sweep"], r["D"]): r for r in est["rows"]}
    assert rows[("force", 2)]["s_per_run"] == pytest.approx(2.0)
    # history at D=4 is scaled from D=2 by the force sweep's ratio 4/2
    assert rows[("history", 4)]["s_per_run"] == pytest.approx(20.0)
    total = 10 * 2.0 + 10 * 4.0 + 5 * 10.0 + 5 * 20.0
    assert est["sweeps_s"] == pytest.approx(total / 2)
    assert est["analysis_s"] == pytest.approx(3.0 * 30 / 5)
    # A sweep at a fill height not measured: the time at the nearest size and fill
    # height measured, times the H0 ratio cubed.
    deep = dataclasses.replace(big, deep_H0=80, deep_sizes=(4,), deep_seeds=3)
    est = rp.estimate_runtime(sweeps, small, deep, workers=2, analysis_s=3.0, n_files=5)
    row = next(r for r in est["rows"] if r["sweep"] == "deep")
    assert row["s_per_run"] == pytest.approx(4.0 * 8) and "rough" in row["how"]  # 40 -> 80
    taller = dataclasses.replace(big, history_H0=112)
    est = rp.estimate_runtime(sweeps, small, taller, workers=2, analysis_s=3.0, n_files=5)
    rows = {(r["sweep"], r["D"]): r for r in est["rows"]}
    assert rows[("history", 2)]["s_per_run"] == pytest.approx(10.0 * 8)  # 56 -> 112


def test_presets_reach_the_depths_they_promise():
    full, quick = rp.PRESETS["full"], rp.PRESETS["quick"]
    for p in (full, quick):
        D = min(p.sizes)
        # z/D >= 100 at the smallest size, 2D above the floor (h_s ~ H0)
        assert p.H0 - 4 * D >= 100 * D
        assert 4 in p.history_sizes and p.history_H0 > p.H0
        assert p.W >= p.history_H0 + 4 * max(p.history_sizes)    # no wrap-around warning
        assert {4, 16} <= set(p.extras_sizes)
    assert full.W >= full.deep_H0 + 4 * max(full.deep_sizes)
    assert full.deep_H0 > full.history_H0 and min(full.sizes) in full.deep_sizes
    assert full.seeds >= 5 * quick.seeds // 2 and set(full.history_sizes) == set(full.sizes)


def test_the_presets_hold_every_study():
    for p in (rp.PRESETS["full"], rp.PRESETS["quick"]):
        names = [s[0] for s in p.sweeps()]
        similar = [s for s in p.sweeps() if s[0].startswith("similar-D")]
        # H0 = c D for one c, three sizes or more, no wrap-around warning
        assert len({s[1]["H0"] // s[2]["D"][0] for s in similar}) == 1 and len(similar) >= 3
        assert all(s[1]["W"] >= s[1]["H0"] + 4 * s[2]["D"][0] for s in similar)
        assert sum(n.startswith("starts-H0-") for n in names) >= 2
        speed = next(s for s in p.sweeps() if s[0] == "speed")
        assert speed[2]["max_sweeps"] == list(rp.CAPS) and speed[4] == {"surface": True,
                                                                         "wake": True}
        # every cap's runs are counted
        assert p.n_runs()[("speed", 4)] == len(rp.CAPS) * int(speed[3].split(":")[1])
        angle = next(s for s in p.sweeps() if s[0] == "angle")
        assert angle[2]["drive"] == list(rp.DRIVES) and angle[1]["H"] > 2 * angle[1]["H0"]
        assert angle[4] == {"interface": True}
        width = next(s for s in p.sweeps() if s[0] == "angle-width")
        assert width[1] == {**angle[1], "W": angle[1]["W"] // 2}
        assert set(width[2]["drive"]) <= set(angle[2]["drive"])
        assert next(s for s in p.sweeps() if s[0] == "shape")[2]["shape"] == list(rp.SHAPES)


# -- the command -------------------------------------------------------------------------

def _parse(*argv):
    top = _Parser(prog="tetrisdrag")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    add_reproduce_parser(sub)
    return top.parse_args(list(argv))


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
