"""analyze() on a small real ensemble, the claims' rules, the table and the analyze command."""

import json

import numpy as np
import pytest

from tetrisdrag.analysis import MeanForce, select
from tetrisdrag.analysis.report import AnalysisResults, analyze, plain
from tetrisdrag.analysis.runs import Run
from tetrisdrag.analysis.selection import load_results
from tetrisdrag.cli.errors import UserError
from tetrisdrag.cli.analyze import add_parser as add_analyze_parser
from tetrisdrag.cli.analyze import cmd_analyze
from tetrisdrag.cli.options import Parser as _Parser
from tetrisdrag.io import read_results
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file


def test_analyze_gives_finite_numbers_and_json(result, tmp_path):
    res, _ = result
    assert res.ensemble["primary_H0"] == 40 and res.ensemble["sizes"] == [2, 4]
    assert res.ensemble["runs"] == {"D=2 H0=40": 3, "D=4 H0=40": 3, "D=2 H0=56": 3}
    for D in ("2", "4"):
        c = res.force.curves[D]
        assert len(c["z"]) > 5 and np.all(np.isfinite(c["mean"]))
        assert np.all(np.diff(c["z"]) > 0)
    assert np.isfinite(res.collapse.quality) and np.isfinite(res.collapse.effective["d0"])
    assert np.isfinite(res.collapse.fit["a"]) and np.isfinite(res.collapse.fit["b"])
    assert np.isfinite(res.lambda_.two_term["c1"]) and np.isfinite(res.lambda_.two_term["c2"])
    assert any(np.isfinite(w["lambda"]) for w in res.lambda_.windowed)
    for w in res.lambda_.windowed:
        lo, hi = w["window_z"]
        assert lo >= 2 * w["D"] - 1e-9 and lo < hi and w["ci"][0] <= w["lambda"] <= w["ci"][1]
    assert np.all(np.isfinite(res.fluctuations.acf))
    assert 0 <= res.fluctuations.p_value <= 1
    assert res.history.sizes["2"]["comparisons"]["56"]["window"] is not None
    assert res.ensemble["window"]["2"]["history_checked"]
    assert not res.ensemble["window"]["4"]["history_checked"]
    assert res.stickslip.n_events >= 0 and 0 <= res.stickslip.base_rate_void_collapse <= 1
    for D in ("2", "4"):
        h = res.heave.sizes[D]
        assert np.all(np.isfinite(h["max_heave"])) and h["peak"] >= h["baseline"] - 1
        assert res.tracers.sizes[D]["n_tracers"] > 0
        assert np.isfinite(res.tracers.sizes[D]["ratio_near_far"])
        assert np.isfinite(res.immersion.curves[D]["mean"]).all()
    d = res.to_dict()
    text = json.dumps(d, allow_nan=False)      # plain JSON: no NaN, no NumPy types
    assert json.loads(text)["ensemble"]["primary_H0"] == 40
    path = res.to_json(tmp_path / "a.json")
    back = AnalysisResults.from_dict(json.loads(path.read_text()))
    assert back.to_dict() == d
    assert not list(tmp_path.glob(".*tmp*"))


def test_studies_in_worker_processes_give_the_same_numbers(ensemble, result):
    """Each study seeds its own resampling: computed two at a time in other processes, the
    sections and the notes are those of one process, to the last bit."""
    from tetrisdrag.analysis.parallel import can_share
    from tetrisdrag.analysis.registry import STUDIES
    d, _ = ensemble
    assert can_share(STUDIES, 2) and not can_share(STUDIES, 1)
    shared = analyze(load_results(d), n_boot=30, n_boot_exponents=3, workers=2)
    assert shared.to_dict() == result[0].to_dict()


def test_conversion_of_the_extras(ensemble):
    d, _ = ensemble
    ds = read_results(d / "H040_D4_s1.nc")
    run = Run.from_dataset(ds)
    n = ds.sizes["step"]
    D, h_s = 4, float(ds.attrs["h_s"])
    # The surface before step k is the one recorded after step k-1, over |x - xc| <= D.
    sb = run.extras["surface_y"]
    assert sb.shape == (n,)
    assert sb[1:] == pytest.approx(ds.surface_above_object.values[:-1])
    cols = (int(ds.attrs["xc0"]) + np.arange(-D, D + 1)) % 64
    assert sb[0] == pytest.approx(ds.surface_y0.values[cols].mean())
    imm = run.z + sb - h_s
    assert imm == pytest.approx(sb - (ds.yc.values + D))
    # The analysis modules take the converted run: windows, immersion depth.
    assert "tracer_id" not in run.extras and "surface_y0" not in run.extras
    sel = select([run], 2.0, 2.0)[0]
    assert len(sel.z) < n and sel.extras["tracer_x"].shape[0] == len(sel.z)
    c = MeanForce(bin_width=2.0, depth="immersion").compute([run, run]).curves[4]
    assert c.z.min() == pytest.approx(imm.min(), abs=2)


def test_deep_window_from_the_two_tallest_fill_heights(tmp_path):
    """Three fill heights of one size: the primary is checked against the next taller
    one only, and the two tallest give the deep window, fitted in the tallest runs."""
    for H0, seeds, extras in ((40, 4, False), (56, 3, False), (72, 3, True)):
        for seed in range(seeds):
            spec = RunSpec(Params(W=64, H0=H0, D=2, seed=seed), interface=extras)
            run_to_file(spec, tmp_path / f"H0{H0}_s{seed}.nc")
    res = analyze(load_results(tmp_path), n_boot=20, n_boot_exponents=3)
    assert res.ensemble["primary_H0"] == 40
    comps = res.history.sizes["2"]["comparisons"]
    assert set(comps) == {"56", "72"}
    # The primary's window is its comparison with H0 = 56 (clipped to the default window).
    w56, trusted = comps["56"]["window"], res.ensemble["window"]["2"]["z"]
    assert trusted[0] >= w56[0] - 1e-9 and trusted[1] <= w56[1] + 1e-9
    deep = res.ensemble["deep_window"]
    assert deep["2"]["H0"] == [56, 72] and res.history.sizes["2"]["deep"]["H0"] == [56, 72]
    lo, hi = deep["2"]["z"]
    assert 4 - 1e-9 <= lo < hi <= 56
    # Here the deep window reaches deepest in z/D, so lambda's is fitted there.
    asy = res.lambda_.asymptotic
    assert hi > trusted[1] and asy["H0"] == 72
    assert lo - 1e-9 <= asy["window_z"][0] < asy["window_z"][1] <= hi + 1e-9
    itf = res.interface.sizes["2"]   # only the H0 = 72 runs recorded the interface
    assert itf["H0"] == 72 and itf["fits"] and all(f["H0"] == 72 for f in itf["fits"])
    json.dumps(res.to_dict(), allow_nan=False)


def test_a_shorter_fill_height_is_compared_but_does_not_set_the_window(tmp_path):
    """Only a taller start checks the primary's window: a shorter one parts from it where
    its own start at the floor is (the design H0 = c D puts such runs beside the primary)."""
    for H0, seeds in ((40, 4), (30, 3)):
        for seed in range(seeds):
            run_to_file(RunSpec(Params(W=64, H0=H0, D=2, seed=seed)),
                        tmp_path / f"H0{H0}_s{seed}.nc")
    res = analyze(load_results(tmp_path), n_boot=10, n_boot_exponents=2)
    assert res.ensemble["primary_H0"] == 40
    assert set(res.history.sizes["2"]["comparisons"]) == {"30"}
    w = res.ensemble["window"]["2"]
    assert not w["history_checked"] and w["z"] == w["default_z"]


def test_plain():
    assert plain({1: np.float64("nan"), "a": (np.int32(2), np.array([1.5, np.inf]))}) == \
        {"1": None, "a": [2, [1.5, None]]}
    with pytest.raises(TypeError):
        plain(object())


# -- the command -------------------------------------------------------------------------

def _parse(*argv):
    top = _Parser(prog="tetrisdrag")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    add_analyze_parser(sub)
    return top.parse_args(list(argv))


def test_analyze_command(ensemble, tmp_path, capsys):
    d, _ = ensemble
    out = tmp_path / "an.json"
    args = _parse("analyze", str(d), "-o", str(out), "--n-boot", "10", "--n-boot-exponents", "2")
    assert cmd_analyze(args) == 0
    text = capsys.readouterr().out
    assert "claims:" in text and "wrote" in text
    data = json.loads(out.read_text())
    assert data["ensemble"]["n_runs"] == 9 and "lambda_" in data


def test_analyze_command_errors(tmp_path):
    with pytest.raises(UserError, match="no such directory"):
        cmd_analyze(_parse("analyze", str(tmp_path / "nope")))
    with pytest.raises(UserError, match="no tetrisdrag results"):
        cmd_analyze(_parse("analyze", str(tmp_path), "-o", str(tmp_path / "x.json")))
    with pytest.raises(UserError, match="must end in .json"):
        cmd_analyze(_parse("analyze", str(tmp_path), "-o", str(tmp_path / "x.txt")))
