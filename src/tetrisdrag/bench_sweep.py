"""Ensemble throughput of the local pool: runs per second with 1 and 2 workers.

Each round starts a fresh pool of each size and warms every worker with a
tiny run written to a results file, as a sweep's run is (imports, loading
the compiled kernels, the file writers' first use: paid once per worker,
not per run, and not what this measures), before one timed sweep (a fresh
directory, every run written).
A process's speed on a virtual machine depends on more than its code (where
its memory and code land, which core it gets), and a pool's workers keep
theirs for the whole sweep: fresh pools each round sample it anew, where
reusing one pool would fix every round to one draw.  The pool sizes take
turns within a round, so a change in the machine's load hits both alike; the
ratio reported is the median of the rounds' ratios.

Two workers finish a sweep when the busier of them does: its runs differ in
length, and the last one leaves the other worker idle.  So a sweep has many
runs a worker (16 runs by default), which makes that wait, and each sweep's
own fixed cost, a small part of what the ratio measures.

.. code-block:: console

    $ python -m tetrisdrag.bench_sweep        # on 2 idle cores
    1 worker: <rate> runs/s (median of 5 rounds, sweeps of 16 runs, W=1024 H0=400 D=16)
    2 workers: <rate> runs/s (median of 5 rounds, sweeps of 16 runs, W=1024 H0=400 D=16)
    2 vs 1 workers: <ratio>x (median of the rounds' ratios <r1>-<r5>)
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time

from .model import Params
from .runner import RunSpec
from .sweep import Sweep, local_pool
from .sweep.worker import run_one


def run_sweep_benchmark(W: int = 1024, H0: int = 400, D: int = 16, runs: int = 16,
                        repeats: int = 5, workers=(1, 2)) -> dict:
    """Print and return the runs/s of a sweep of ``runs`` seeds for each pool size.

    Parameters
    ----------
    W, H0, D : int
        One run's bed; big enough that the per-run overhead (writing the
        results file, sending the task) and the last run's wait for the
        slowest worker are small beside the run.
    runs : int
        Seeds per sweep: 8 a worker or more keep the last runs' wait small.
    repeats : int
        Rounds: in each, a fresh pool of each size times one sweep.
    workers : sequence of int
        Pool sizes; the ratio is last over first.

    Returns
    -------
    dict
        ``{"runs_per_s": {n_workers: median rate}, "ratios": [each round's],
        "ratio": their median}``

    Examples
    --------
    >>> run_sweep_benchmark(W=64, H0=40, D=4, runs=4, repeats=1)   # doctest: +SKIP
    """
    what = f"median of {repeats} rounds, sweeps of {runs} runs, W={W} H0={H0} D={D}"
    times = {n: [] for n in workers}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeats):
            for n in workers[::-1] if r % 2 else workers:
                sweep = Sweep({"W": W, "H0": H0, "D": D}, {}, range(runs), f"{tmp}/{n}-{r}")
                times[n].append(_timed_sweep(sweep, n))
    rates = {n: runs / statistics.median(t) for n, t in times.items()}
    ratios = [a / b for a, b in zip(times[workers[0]], times[workers[-1]])]
    ratio = statistics.median(ratios)
    for n, rate in rates.items():
        print(f"{n} worker{'s' * (n > 1)}: {rate:.3g} runs/s ({what})")
    print(f"{workers[-1]} vs {workers[0]} workers: {ratio:.2f}x (median of the rounds' ratios "
          f"{', '.join(f'{x:.2f}' for x in ratios)})")
    return {"runs_per_s": rates, "ratios": ratios, "ratio": ratio}


def _timed_sweep(sweep: Sweep, workers: int) -> float:
    """Seconds ``sweep`` takes on a fresh pool of ``workers``, every worker warmed first."""
    with local_pool(workers) as pool:
        warmed = set()
        while len(warmed) < workers:
            warmed |= {f.result() for f in [pool.submit(_warm) for _ in range(workers)]}
        t0 = time.perf_counter()
        sweep.run(executor=pool, progress=False)
        return time.perf_counter() - t0


def _warm(hold: float = 0.2) -> int:
    """This worker's process id, once it has made a tiny run to a results file as a
    sweep's run is made (the kernels loaded, the file writers imported) and held on
    for ``hold`` seconds (so that the pool's other workers take the other warm-up
    tasks)."""
    with tempfile.TemporaryDirectory() as tmp:
        run_one(RunSpec(Params(W=64, H0=40, D=4, seed=0)), f"{tmp}/warm.nc")
    time.sleep(hold)
    return os.getpid()


if __name__ == "__main__":
    run_sweep_benchmark()
