"""The benchmark command's arithmetic on tiny workloads (speed itself is not tested)."""

import io

from tetrisdrag.bench import QUICK, Workload, run_benchmarks, time_once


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
