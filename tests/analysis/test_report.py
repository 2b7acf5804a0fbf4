"""analyze() on a small real ensemble, the claims' rules, the table and the analyze command."""

import json
import time

import numpy as np
import pytest

from tetrisdrag.analysis import MeanForce, select
from tetrisdrag.analysis.force import ForceCurve
from tetrisdrag.analysis.report import (AnalysisResults, analyze, claims, format_table,
                                        history_window, immersion_depth, load_results, plain,
                                        run_from_dataset, surface_before, tracer_zones)
from tetrisdrag.cli import UserError
from tetrisdrag.cli.analyze import add_parser as add_analyze_parser
from tetrisdrag.cli.analyze import cmd_analyze
from tetrisdrag.cli.options import Parser as _Parser
from tetrisdrag.io import read_results
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file

VERDICTS = {"supported", "not supported", "inconclusive"}
CLAIM_KEYS = ["collapse", "lambda", "alpha", "fluctuations", "stickslip", "convective",
              "experiment"]


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    """W=64, H0=40, D in {2, 4}, 3 seeds, every extra; plus H0=56 at D=2 (history)."""
    d = tmp_path_factory.mktemp("ens")
    t0 = time.perf_counter()
    for H0, sizes in ((40, (2, 4)), (56, (2,))):
        for D in sizes:
            for seed in range(3):
                spec = RunSpec(Params(W=64, H0=H0, D=D, seed=seed), interface=True,
                               tracers=(16, 6), surface=True, wake=True)
                run_to_file(spec, d / f"H0{H0}_D{D}_s{seed}.nc")
    return d, time.perf_counter() - t0


@pytest.fixture(scope="module")
def result(ensemble):
    d, _ = ensemble
    t0 = time.perf_counter()
    res = analyze(load_results(d), n_boot=30, n_boot_exponents=3)
    return res, time.perf_counter() - t0


def test_small_real_ensemble_is_fast(ensemble, result):
    assert ensemble[1] + result[1] < 20


def test_analyze_gives_finite_numbers_and_json(result, tmp_path):
    res, _ = result
    assert res.ensemble["primary_H0"] == 40 and res.ensemble["sizes"] == [2, 4]
    assert res.ensemble["runs"] == {"D=2 H0=40": 3, "D=4 H0=40": 3, "D=2 H0=56": 3}
    for D in ("2", "4"):
        c = res.force["curves"][D]
        assert len(c["z"]) > 5 and np.all(np.isfinite(c["mean"]))
        assert np.all(np.diff(c["z"]) > 0)
    assert np.isfinite(res.collapse["quality"]) and np.isfinite(res.collapse["effective"]["d0"])
    assert np.isfinite(res.collapse["fit"]["a"]) and np.isfinite(res.collapse["fit"]["b"])
    assert np.isfinite(res.lambda_["two_term"]["c1"]) and np.isfinite(res.lambda_["two_term"]["c2"])
    assert any(np.isfinite(w["lambda"]) for w in res.lambda_["windowed"])
    for w in res.lambda_["windowed"]:
        lo, hi = w["window_z"]
        assert lo >= 2 * w["D"] - 1e-9 and lo < hi and w["ci"][0] <= w["lambda"] <= w["ci"][1]
    assert np.all(np.isfinite(res.fluctuations["acf"]))
    assert 0 <= res.fluctuations["p_value"] <= 1
    assert res.history["2"]["comparisons"]["56"]["window"] is not None
    assert res.ensemble["window"]["2"]["history_checked"]
    assert not res.ensemble["window"]["4"]["history_checked"]
    assert res.stickslip["n_events"] >= 0 and 0 <= res.stickslip["base_rate_void_collapse"] <= 1
    for D in ("2", "4"):
        h = res.heave[D]
        assert np.all(np.isfinite(h["max_heave"])) and h["peak"] >= h["baseline"] - 1
        assert res.tracers[D]["n_tracers"] > 0 and np.isfinite(res.tracers[D]["ratio_near_far"])
        assert np.isfinite(res.immersion["curves"][D]["mean"]).all()
    d = res.to_dict()
    text = json.dumps(d, allow_nan=False)      # plain JSON: no NaN, no NumPy types
    assert json.loads(text)["ensemble"]["primary_H0"] == 40
    path = res.to_json(tmp_path / "a.json")
    back = AnalysisResults.from_dict(json.loads(path.read_text()))
    assert back.to_dict() == d
    assert not list(tmp_path.glob(".*tmp*"))


def test_conversion_of_the_extras(ensemble):
    d, _ = ensemble
    ds = read_results(d / "H040_D4_s1.nc")
    run = run_from_dataset(ds)
    n = ds.sizes["step"]
    D, h_s = 4, float(ds.attrs["h_s"])
    # The surface before step k is the one recorded after step k-1, over |x - xc| <= D.
    sb = surface_before(ds)
    assert sb.shape == (n,)
    assert sb[1:] == pytest.approx(ds.surface_above_object.values[:-1])
    cols = (int(ds.attrs["xc0"]) + np.arange(-D, D + 1)) % 64
    assert sb[0] == pytest.approx(ds.surface_y0.values[cols].mean())
    imm = immersion_depth(ds)
    assert imm == pytest.approx(sb - (ds.yc.values + D))
    assert imm == pytest.approx(ds.z.values + sb - h_s)
    # The analysis modules take the converted run: windows, immersion depth.
    assert run.extras["surface_y"] == pytest.approx(sb)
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
    comps = res.history["2"]["comparisons"]
    assert set(comps) == {"56", "72"}
    # The primary's window is its comparison with H0 = 56 (clipped to the default window).
    w56, trusted = comps["56"]["window"], res.ensemble["window"]["2"]["z"]
    assert trusted[0] >= w56[0] - 1e-9 and trusted[1] <= w56[1] + 1e-9
    deep = res.ensemble["deep_window"]
    assert deep["2"]["H0"] == [56, 72] and res.history["2"]["deep"]["H0"] == [56, 72]
    lo, hi = deep["2"]["z"]
    assert 4 - 1e-9 <= lo < hi <= 56
    # Here the deep window reaches deepest in z/D, so lambda's is fitted there.
    asy = res.lambda_["asymptotic"]
    assert hi > trusted[1] and asy["H0"] == 72
    assert lo - 1e-9 <= asy["window_z"][0] < asy["window_z"][1] <= hi + 1e-9
    itf = res.interface["2"]   # only the H0 = 72 runs recorded the interface
    assert itf["H0"] == 72 and itf["fits"] and all(f["H0"] == 72 for f in itf["fits"])
    json.dumps(res.to_dict(), allow_nan=False)


def test_tracer_zones_scale_with_the_wedge():
    small = tracer_zones(3.0)     # a wedge narrower than 6 D: the zones of D
    assert small["near"] == (0.0, 2.0) and small["flank"] == (2.0, 6.0)
    assert small["far"] == (6.0, np.inf)
    wide = tracer_zones(18.0)     # a small object's wide wedge
    assert wide["near"] == (0.0, 6.0) and wide["flank"] == (6.0, 18.0)
    assert wide["far"] == (36.0, np.inf)


def test_history_window_finds_where_curves_part():
    z = np.arange(5.0, 200.0, 4.0)
    se = np.full(len(z), 2.0)
    a = ForceCurve(z, z**2 / 10, se, np.full(len(z), 10))
    off = np.where(z > 100, 10.0 * (z - 100) / 10, 0.0)
    b = ForceCurve(z + 0.3, (z + 0.3) ** 2 / 10 + off, se, np.full(len(z), 10))
    w = history_window(a, b)
    assert w["window"] is not None
    assert 95 <= w["window"][1] <= 110 and w["window"][0] <= 10
    # Identical curves agree everywhere; curves apart from the start never do.
    assert history_window(a, a)["window"] == (5.0, float(z[-1]))
    far = ForceCurve(z, z**2 / 10 + 50, se, np.full(len(z), 10))
    assert history_window(a, far)["window"] is None


def test_claims_rows_and_table(result):
    res, _ = result
    rows = claims(res)
    assert [c.key for c in rows] == CLAIM_KEYS
    for c in rows[:-1]:
        assert c.verdict.split(" (")[0].split(" with")[0] in VERDICTS, c.verdict
        assert c.rule and c.measured
    assert "1.6" in rows[-1].paper and "Hill" in rows[-1].paper
    text = format_table(res)
    assert "claims:" in text and "F/D^2 at z/D" in text
    for c in rows:
        assert c.claim in text


def _with(res, **sections):
    d = res.to_dict()
    for k, v in sections.items():
        d[k] = v
    return AnalysisResults.from_dict(d)


def _lambda_section(res, ci, checked=True, prev_ci=None, lam=None):
    lam_ = dict(res.to_dict()["lambda_"])
    mid = lam if lam is not None else (ci[0] + ci[1]) / 2
    prev = None if prev_ci is None else {"lambda": (prev_ci[0] + prev_ci[1]) / 2, "ci": prev_ci,
                                         "window_z": [10, 20], "n_points": 5, "n_runs": 10}
    lam_["asymptotic"] = {"D": 2, "history_checked": checked, "window_z": [100, 200],
                          "window_z_D": [50, 100], "lambda": mid, "ci": list(ci), "n_runs": 40,
                          "previous": prev}
    return lam_


@pytest.mark.parametrize("ci, checked, prev, verdict", [
    ((2.05, 2.15), True, None, "supported"),
    ((2.05, 2.15), False, None, "inconclusive"),
    ((1.95, 2.10), True, None, "inconclusive"),
    ((2.30, 2.40), True, None, "not supported"),
    ((1.50, 1.60), True, (1.53, 1.61), "not supported"),   # below 2 and flat
    ((1.50, 1.60), True, (1.20, 1.30), "inconclusive"),    # below 2 but still rising
])
def test_lambda_rule(result, ci, checked, prev, verdict):
    res, _ = result
    r = _with(res, lambda_=_lambda_section(res, ci, checked, prev))
    row = next(c for c in claims(r) if c.key == "lambda")
    assert row.verdict == verdict


@pytest.mark.parametrize("deep, verdict", [(False, "not supported"), (True, "supported")])
def test_lambda_rule_when_the_tallest_fill_heights_disagree(result, deep, verdict):
    """If the two tallest starts of a size agree at no depth, <F> is no function of z
    alone: not supported, unless the exponent comes from a deep window that agrees."""
    res, _ = result
    lam = _lambda_section(res, (2.05, 2.15))
    lam["asymptotic"]["deep"] = deep
    lam["history_dependent"] = {"2": {"H0": [800, 1600], "fraction_agree": 0.1, "windowed": [
        {"window_z_D": [100, 200], "lambda": 2.0, "ci": [1.9, 2.1]}]}}
    row = next(c for c in claims(_with(res, lambda_=lam)) if c.key == "lambda")
    assert row.verdict == verdict
    assert ("H0 = 800 and 1600 differ at every depth" in row.measured) == (not deep)
    lam["asymptotic"] = None
    row = next(c for c in claims(_with(res, lambda_=lam)) if c.key == "lambda")
    assert row.verdict == "not supported" and "z/D 100-200: 2.00 [1.90, 2.10]" in row.measured


@pytest.mark.parametrize("cis, verdict", [
    ([(0.9, 1.1), (0.85, 1.15)], "supported"),
    ([(0.9, 1.1), (1.3, 1.6)], "not supported"),
    ([(0.9, 1.1), (0.7, 1.1)], "inconclusive"),     # resolving, and straddles 0.8
    ([(0.9, 1.1), (0.5, 1.7)], "supported"),        # too wide to resolve alpha: not counted
    ([(0.5, 1.7)], "inconclusive"),                 # no depth resolves alpha
])
def test_alpha_rule(result, cis, verdict):
    res, _ = result
    fits = [{"depth": 40.0 * (i + 1), "depth_D": 10.0 * (i + 1), "alpha": sum(c) / 2,
             "alpha_ci": list(c), "usable": True} for i, c in enumerate(cis)]
    # An unusable fit (too few columns) never counts, however far off.
    fits.append({"depth": 8.0, "depth_D": 2.0, "alpha": 5.0, "alpha_ci": [4.0, 6.0],
                 "usable": False})
    r = _with(res, interface={"4": {"fits": fits}})
    assert next(c for c in claims(r) if c.key == "alpha").verdict == verdict


def test_fluctuation_and_slip_rules(result):
    res, _ = result
    fl = dict(res.to_dict()["fluctuations"])
    fl.update(acf=[0.7] + [0.0] * 19, band=[0.01] * 20, uncorrelated=False, p_value=1e-20,
              lags_outside=20)
    r = _with(res, fluctuations=fl)
    assert next(c for c in claims(r) if c.key == "fluctuations").verdict == "not supported"
    fl.update(acf=[0.005] * 20, uncorrelated=True, p_value=0.6, lags_outside=0)
    r = _with(res, fluctuations=fl)
    assert next(c for c in claims(r) if c.key == "fluctuations").verdict == "supported"
    st = dict(res.to_dict()["stickslip"])
    st.update(n_events=100, n_events_tested=100, coincide_void_collapse=70,
              fraction_coincide=0.7, base_rate_void_collapse=0.3, p_value=1e-10)
    r = _with(res, stickslip=st)
    assert next(c for c in claims(r) if c.key == "stickslip").verdict == "supported"
    st.update(coincide_void_collapse=30, fraction_coincide=0.3, p_value=0.5)
    r = _with(res, stickslip=st)
    assert next(c for c in claims(r) if c.key == "stickslip").verdict == "not supported"
    st.update(n_events=5, n_events_tested=5, coincide_void_collapse=2, fraction_coincide=0.4)
    r = _with(res, stickslip=st)
    assert next(c for c in claims(r) if c.key == "stickslip").verdict == "inconclusive"


def test_missing_sections_are_inconclusive(result):
    res, _ = result
    r = _with(res, interface=None, stickslip=None, tracers=None, fluctuations=None)
    v = {c.key: c.verdict for c in claims(r)}
    assert v["alpha"] == v["stickslip"] == v["convective"] == v["fluctuations"] == "inconclusive"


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
