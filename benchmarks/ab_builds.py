"""Builds of tetrisdrag against each other, interleaved, in one sitting.

    python benchmarks/ab_builds.py SRC_A SRC_B [SRC_C ...] [--W 4096 --H0 800 --D 16]
                                   [--reps 12] [--kernels]

Each ``SRC`` is a build's ``src`` directory (a ``git archive`` of a commit, with
its ``_version.py``), put first on ``PYTHONPATH`` of one worker process that
stays up for the whole sitting (numba's cache is loaded once, by a tiny run,
before any timing).  The workers run the same workload one at a time, in the
order A, B, ... then ... B, A, and so on, so that load from other work falls
on every build alike; each run's CPU time is that worker's own.  Per phase it
prints each build's median [min, lower quartile, max], and for each build
after the first the ratios to the first of the runs made next to each other
(paired): their median and interquartile range.

Phases: deposition, settling and the steps through ``Simulation(..., ids=False)``,
as ``tetrisdrag trace`` runs; with ``--kernels``, the steps' three kernels
(``tag``, ``lift``, ``relax``) called one by one, as the compiled step loop
calls them, and timed apart.  Every run of every build must process the same
dimers (and, with ``--kernels``, end in the same configuration hash).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

WORKER = r"""
import json, sys, time
import numpy as np
from tetrisdrag import Params, Simulation
from tetrisdrag.engines.fast import kernels as K
from tetrisdrag.engines.fast.engine import FastEngine
from tetrisdrag.model import push_vector

def phases(p):
    c1 = time.process_time()
    sim = Simulation(p, ids=False)
    c2 = time.process_time()
    sim.settle()
    c3 = time.process_time()
    sim.run()
    c4 = time.process_time()
    r = sim.records
    return {"deposit": c2 - c1, "settle": c3 - c2, "steps": c4 - c3,
            "processed": int(r.F.sum() + r.moves.sum()), "sha": ""}

def kernels(p):
    e = FastEngine(p, np.random.default_rng(p.seed), ids=False)
    e.settle()
    t = {"tag": 0.0, "lift": 0.0, "relax": 0.0}
    processed = 0
    while True:
        vx, vy = v = push_vector(*p.drive, e.X, e.Y)
        freed_off, new_off = e.edges(v)
        c0 = time.process_time()
        n, top = K.tag(e.bits, e.W, e.H, e.xc, e.yc, new_off, vx, vy, e.tagged)
        while n > len(e.tagged):
            K.untag(e.bits, e.W, e.tagged, n)
            e.tagged = np.empty(2 * n, np.int64)
            n, top = K.tag(e.bits, e.W, e.H, e.xc, e.yc, new_off, vx, vy, e.tagged)
        if max(top, e.yc + e.obj_top + vy) >= e.H:
            sys.exit("overflow: make H larger")
        c1 = time.process_time()
        K.lift(e.bits, e.cands, False, e.ids, e.cluster, e.W, e.H, e.xc, e.yc, freed_off,
               new_off, vx, vy, e.tagged, n)
        c2 = time.process_time()
        e.xc, e.yc, e.X, e.Y = (e.xc + vx) % e.W, e.yc + vy, e.X + vx, e.Y + vy
        moves, sweeps = e.relax(None)
        c3 = time.process_time()
        t["tag"] += c1 - c0
        t["lift"] += c2 - c1
        t["relax"] += c3 - c2
        processed += n + moves
        if e.yc + e.obj_bot > e.h_s:
            return dict(t, processed=processed, sha=e.config_sha256())

run = kernels if sys.argv[1] == "kernels" else phases
Simulation(Params(W=64, H0=40, D=4, seed=0), ids=False).run()
run(Params(W=64, H0=40, D=4, seed=0))
print("ready", flush=True)
for line in sys.stdin:
    print(json.dumps(run(Params(**json.loads(line)))), flush=True)
"""


def name(src: str) -> str:
    """A build's name: the directory holding its ``src``."""
    parts = os.path.normpath(src).split(os.sep)
    return parts[-2] if parts[-1] == "src" and len(parts) > 1 else parts[-1]


def sitting(builds: list[str], params: dict, reps: int, mode: str) -> dict:
    """Every build's runs, ``reps`` each, interleaved."""
    workers = {b: subprocess.Popen([sys.executable, "-c", WORKER, mode],
                                   env=dict(os.environ, PYTHONPATH=b), text=True,
                                   stdin=subprocess.PIPE, stdout=subprocess.PIPE)
               for b in builds}
    try:
        for b, w in workers.items():
            if w.stdout.readline().strip() != "ready":
                sys.exit(f"the worker of {b} did not start")
        runs = {b: [] for b in builds}
        for r in range(reps):
            for b in builds if r % 2 == 0 else builds[::-1]:
                workers[b].stdin.write(json.dumps(params) + "\n")
                workers[b].stdin.flush()
                runs[b].append(json.loads(workers[b].stdout.readline()))
        return runs
    finally:
        for w in workers.values():
            w.stdin.close()
            w.wait()


def report(runs: dict, keys: tuple[str, ...]) -> None:
    builds = list(runs)
    done = {(x["processed"], x["sha"]) for v in runs.values() for x in v}
    if len(done) != 1:
        sys.exit(f"the builds did different work: {sorted(done)}")
    print(f"processed dimers a run: {done.pop()[0]}")
    for b in builds:
        cols = []
        for k in keys:
            xs = sorted(x[k] for x in runs[b])
            cols.append(f"{k} {statistics.median(xs):.4f} [{xs[0]:.4f} {xs[len(xs) // 4]:.4f} "
                        f"{xs[-1]:.4f}] s")
        print(f"  {name(b):12} " + "  ".join(cols))
    for b in builds[1:]:
        for k in keys:
            rs = sorted(x[k] / y[k] for x, y in zip(runs[b], runs[builds[0]]))
            n = len(rs)
            print(f"  paired {name(b)}/{name(builds[0])} {k}: median {statistics.median(rs):.3f}"
                  f" IQR [{rs[n // 4]:.3f}-{rs[(3 * n) // 4]:.3f}] over {n}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("builds", nargs="+", help="each build's src directory; the first is the base")
    for k, v in dict(W=4096, H0=800, D=16, seed=1).items():
        ap.add_argument(f"--{k}", type=int, default=v)
    ap.add_argument("--H", type=int, help="rows (default: the Params default)")
    ap.add_argument("--reps", type=int, default=12)
    ap.add_argument("--kernels", action="store_true", help="time tag, lift and relax apart")
    args = ap.parse_args(argv)
    params = dict(W=args.W, H0=args.H0, D=args.D, seed=args.seed)
    if args.H:
        params["H"] = args.H
    mode = "kernels" if args.kernels else "phases"
    print(f"workload {params}, {args.reps} runs a build, {mode}; "
          f"load average {os.getloadavg()[0]:.2f}", flush=True)
    runs = sitting(args.builds, params, args.reps, mode)
    report(runs, ("tag", "lift", "relax") if args.kernels else ("deposit", "settle", "steps"))
    print(f"CPU seconds; medians [min, lower quartile, max]; load average {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
