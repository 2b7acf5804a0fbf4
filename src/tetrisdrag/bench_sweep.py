"""Ensemble throughput of the local pool: runs per second with 1 and 2 workers.

Each pool first runs the workload once untimed: worker start-up (imports,
loading the compiled kernels) is paid once per sweep, not per run, and is
not what this measures.  Then the median of ``repeats`` timed sweeps (fresh
directories, every run written) gives runs/s; the pool sizes take turns.

Two workers finish a sweep when the busier of them does: its runs differ in
length, and the last one leaves the other worker idle.  So a sweep has many
runs a worker (16 runs by default), which makes that wait, and each sweep's
own fixed cost, a small part of what the ratio measures.

.. code-block:: console

    $ python -m tetrisdrag.bench_sweep        # on 2 idle cores
    1 worker: <rate> runs/s (median of 3 sweeps of 16 runs, W=1024 H0=400 D=16)
    2 workers: <rate> runs/s (median of 3 sweeps of 16 runs, W=1024 H0=400 D=16)
    2 vs 1 workers: <ratio>x
"""

from __future__ import annotations

import contextlib
import statistics
import tempfile
import time

from .sweep import Sweep, local_pool


def run_sweep_benchmark(W: int = 1024, H0: int = 400, D: int = 16, runs: int = 16,
                        repeats: int = 3, workers=(1, 2)) -> dict:
    """Print and return the runs/s of a sweep of ``runs`` seeds for each pool size.

    Parameters
    ----------
    W, H0, D : int
        One run's bed; big enough that the per-run overhead (writing the
        results file, about 0.04 s; sending the task) and the last run's
        wait for the slowest worker are small.  At W=512 H0=200 D=8 a run
        simulates in 0.05 s, and 2 workers give only about 1.7x.
    runs : int
        Seeds per sweep: 8 a worker or more keep the last runs' wait small.
    repeats : int
        Timed sweeps per pool size (the median is reported).
    workers : sequence of int
        Pool sizes; the ratio is last over first.

    Returns
    -------
    dict
        ``{"runs_per_s": {n_workers: rate}, "ratio": float}``

    Examples
    --------
    >>> run_sweep_benchmark(W=64, H0=40, D=4, runs=4, repeats=1)   # doctest: +SKIP
    """
    what = f"{repeats} sweeps of {runs} runs, W={W} H0={H0} D={D}"
    times = {n: [] for n in workers}
    with tempfile.TemporaryDirectory() as tmp, contextlib.ExitStack() as stack:
        pools = {n: stack.enter_context(local_pool(n)) for n in workers}
        # Round 0 warms the pools; later rounds alternate the pool sizes, so
        # that a change in the machine's load hits every size alike.
        for r in range(repeats + 1):
            for n, pool in pools.items():
                sweep = Sweep({"W": W, "H0": H0, "D": D}, {}, range(runs), f"{tmp}/{n}-{r}")
                t0 = time.perf_counter()
                sweep.run(executor=pool, progress=False)
                times[n].append(time.perf_counter() - t0)
    rates = {n: runs / statistics.median(t[1:]) for n, t in times.items()}
    for n, rate in rates.items():
        print(f"{n} worker{'s' * (n > 1)}: {rate:.3g} runs/s (median of {what})")
    ratio = rates[workers[-1]] / rates[workers[0]]
    print(f"{workers[-1]} vs {workers[0]} workers: {ratio:.2f}x")
    return {"runs_per_s": rates, "ratio": ratio}


if __name__ == "__main__":
    run_sweep_benchmark()
