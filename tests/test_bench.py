"""The benchmark command's arithmetic on tiny workloads (speed itself is not tested)."""

import io
import statistics

import pytest

from tetrisdrag.bench import QUICK, Workload, run_benchmarks, time_once
from tetrisdrag.bench_sweep import run_sweep_benchmark


def test_time_once_counts_the_work():
    t = time_once(Workload("t", 32, 20, 2))
    assert t.n_steps > 0 and t.processed > 0 and t.steps_s > 0 and t.H == 20 + 4 * 2 + 16


def test_table_and_ratios():
    out = io.StringIO()
    results = run_benchmarks(repeats=1, quick=True, out=out, startup=False)
    text = out.getvalue()
    assert set(results) == {w.name for w in QUICK}
    assert "area: ns per processed dimer (b)/(a)" in text and "speed-up" in text
    # both engines did the same work on (d)
    assert results["d"][0].processed == results["d-fast"][0].processed
    # (e) and (f) are (c) at 45 degrees: one row a step, twice the steps (or one more)
    assert "ns per processed dimer (e)/(c)" in text and "ns per processed dimer (f)/(c)" in text
    assert "(disk, drive 1:1)" in text
    assert abs(results["e"][0].n_steps - 2 * results["c"][0].n_steps) <= 2


@pytest.mark.slow
def test_the_sweep_benchmark_reports_the_median_of_its_rounds(capsys):
    out = run_sweep_benchmark(W=64, H0=40, D=4, runs=4, repeats=2)
    assert set(out["runs_per_s"]) == {1, 2} and all(r > 0 for r in out["runs_per_s"].values())
    assert len(out["ratios"]) == 2 and out["ratio"] == statistics.median(out["ratios"])
    text = capsys.readouterr().out
    assert "median of 2 rounds, sweeps of 4 runs, W=64 H0=40 D=4" in text
    assert f"2 vs 1 workers: {out['ratio']:.2f}x" in text
    assert ", ".join(f"{x:.2f}" for x in out["ratios"]) in text
