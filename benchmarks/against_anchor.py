"""tetrisdrag against the C anchor, side by side, interleaved, in one sitting.

    python benchmarks/against_anchor.py /tmp/anchor-c [--reps 3] [--quick]

The anchor (``../shared/anchor-c``, built with ``make``) is run as an outside
program; the package never depends on it.  Each repeat runs the anchor, then
tetrisdrag, on each workload, so that load from other work on the machine
falls on both alike.  Workloads:

- ``c``: W=4096, H=1744, H0=1600, D=32, seed 1, the full withdrawal;
- ``bed``: W=4096, H0=3200, seed 1, ``--steps 0``: deposition and settling;
- ``start``: W=64, H=80, H0=40, D=4, seed 1: a whole tiny ``trace`` process,
  which is start-up (interpreter, imports, numba's cache) and nothing else.

Per phase it prints the median wall time of each side, the spread (min-max),
the ratio tetrisdrag / anchor of the medians and its 95 % bootstrap interval,
paired by repeat (the repeats resampled with their two sides together,
:func:`tetrisdrag.analysis.stats.bootstrap`); the same for CPU time (user +
system), which other work on the machine disturbs less.  The anchor's phases
come from its ``--bench`` line; tetrisdrag's from a process that times the
API's calls (``Simulation(..., ids=False)`` deposits, ``settle()``,
``run()``).  Whole processes are ``run.sh`` (with ``TETRIS_C_SEED=1``, no
Python) and ``tetrisdrag trace``, their traces compared line for line.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: Resamples of the repeats for a ratio's interval.
BOOTSTRAP_DRAWS = 4000

WORKLOADS = {
    "c": dict(W=4096, H=1744, H0=1600, D=32, seed=1),
    "bed": dict(W=4096, H=4096, H0=3200, D=32, seed=1, steps=0),
    "start": dict(W=64, H=80, H0=40, D=4, seed=1),
}
QUICK = {
    "c": dict(W=1024, H=480, H0=400, D=16, seed=1),
    "bed": dict(W=1024, H=1024, H0=800, D=16, seed=1, steps=0),
    "start": WORKLOADS["start"],
}

#: Times one run through the API, phase by phase, in a fresh process, after a
#: tiny run has loaded every kernel from numba's cache (start-up is the
#: ``start`` workload's business, not deposition's).  Without dimer ids, as
#: ``tetrisdrag trace`` runs (the anchor keeps none either).
PHASES = r"""
import json, sys, time
from tetrisdrag import Params, Simulation
Simulation(Params(W=64, H0=40, D=4, seed=0), ids=False).run()
p = Params(**json.loads(sys.argv[1]))
t1 = time.perf_counter(); c1 = time.process_time()
sim = Simulation(p, ids=False)
t2 = time.perf_counter(); c2 = time.process_time()
sim.settle()
t3 = time.perf_counter(); c3 = time.process_time()
sim.run()
t4 = time.perf_counter(); c4 = time.process_time()
r = sim.records
print(json.dumps({"deposit": [t2 - t1, c2 - c1], "settle": [t3 - t2, c3 - c2],
                  "steps": [t4 - t3, c4 - c3], "processed": int(r.F.sum() + r.moves.sum()),
                  "settle_moves": sim.settled.settle_moves}))
"""


def flags(params: dict) -> list[str]:
    return [a for k, v in params.items() for a in (f"--{k}", str(v))]


def timed(argv: list[str], env=None, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE):
    """Run ``argv``; return (wall s, CPU s of the child, stderr text)."""
    t = time.perf_counter()
    proc = subprocess.Popen(argv, env=env, stdout=stdout, stderr=stderr)
    err = proc.stderr.read().decode() if stderr == subprocess.PIPE else ""
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"against_anchor: {argv[0]} exited {proc.returncode}: {err.strip()[-300:]}")
    return wall, usage.ru_utime + usage.ru_stime, err


def anchor_run(anchor: Path, params: dict, out: Path):
    """The anchor's whole trace process; its --bench phases."""
    env = dict(os.environ, TETRIS_C_SEED="1")
    with open(out, "w") as f:
        wall, cpu, err = timed([str(anchor / "run.sh"), *flags(params), "--bench"], env=env,
                               stdout=f)
    bench = next(json.loads(line) for line in err.splitlines() if '"bench"' in line)
    steps = bench["steps_s"]
    processed = bench["tagged"] + bench["moves"]
    return {"deposit": bench["deposit_s"], "settle": bench["settle_s"], "steps": steps,
            "ns per processed dimer": 1e9 * steps / processed if processed else None,
            "whole process": wall, "whole process (CPU)": cpu}


def ours_run(params: dict, out: Path, tetrisdrag: str):
    """tetrisdrag's whole trace process, then its phases in another process."""
    with open(out, "w") as f:
        wall, cpu, _ = timed([tetrisdrag, "trace", *flags(params)], stdout=f)
    ph = subprocess.run([sys.executable, "-c", PHASES, json.dumps(params)], check=True,
                        capture_output=True, text=True)
    t = json.loads(ph.stdout)
    processed = t["processed"]
    return {"deposit": t["deposit"][0], "settle": t["settle"][0], "steps": t["steps"][0],
            "ns per processed dimer": 1e9 * t["steps"][0] / processed if processed else None,
            "deposit (CPU)": t["deposit"][1], "settle (CPU)": t["settle"][1],
            "steps (CPU)": t["steps"][1],
            "ns per processed dimer (CPU)": 1e9 * t["steps"][1] / processed if processed else None,
            "whole process": wall, "whole process (CPU)": cpu}


def same_trace(a: Path, b: Path) -> bool:
    parse = lambda p: [json.loads(line) for line in p.read_text().splitlines() if line.strip()]
    return parse(a) == parse(b)


def summary(rows: list[dict], key: str) -> tuple[float, float, float] | None:
    vals = [r[key] for r in rows if r.get(key) is not None]
    return (statistics.median(vals), min(vals), max(vals)) if vals else None


def ratio_interval(anchor_rows: list[dict], ours_rows: list[dict], key: str) -> tuple:
    """The 95 % bootstrap interval of the ratio of medians, the repeats resampled in pairs
    (NaN for fewer than two pairs)."""
    from tetrisdrag.analysis.stats import bootstrap
    pairs = np.array([(a[key], o[key]) for a, o in zip(anchor_rows, ours_rows)
                      if a.get(key) is not None and o.get(key) is not None], float)
    if len(pairs) < 2:
        return float("nan"), float("nan")
    lo, hi = bootstrap(lambda idx: (np.median(pairs[idx, 1], axis=1)
                                    / np.median(pairs[idx, 0], axis=1)),
                       len(pairs), n_boot=BOOTSTRAP_DRAWS, seed=0)
    return float(lo), float(hi)


def report(name: str, params: dict, anchor_rows: list[dict], ours_rows: list[dict]):
    print(f"\nworkload {name}: " + " ".join(f"{k}={v}" for k, v in params.items()))
    print(f"  {'phase':32} {'anchor median [min-max]':>26} "
          f"{'tetrisdrag median [min-max]':>30} {'ratio [95 % interval, paired]':>29}")
    keys = ["deposit", "settle", "steps", "ns per processed dimer", "whole process",
            "whole process (CPU)"]
    if name == "bed":
        keys = ["deposit", "settle", "whole process", "whole process (CPU)"]
    if name == "start":
        keys = ["whole process", "whole process (CPU)"]
    for key in keys:
        a = summary(anchor_rows, key)
        o = summary(ours_rows, key)
        if a is None or o is None:
            continue
        unit = "ns" if key.startswith("ns") else "s"
        fmt = (lambda v: f"{v:.1f}") if unit == "ns" else (lambda v: f"{v:.3f}")
        cell = lambda t: f"{fmt(t[0])} [{fmt(t[1])}-{fmt(t[2])}] {unit}"
        lo, hi = ratio_interval(anchor_rows, ours_rows, key)
        print(f"  {key:32} {cell(a):>26} {cell(o):>30} {o[0] / a[0]:8.2f} [{lo:.2f}-{hi:.2f}]")
    for key in ("deposit (CPU)", "settle (CPU)", "steps (CPU)", "ns per processed dimer (CPU)"):
        o = summary(ours_rows, key)
        if o is not None and (name == "c" or name == "bed" and "steps" not in key
                              and "dimer" not in key):
            print(f"  {'tetrisdrag ' + key:32} {'':>26} {o[0]:>24.3f} [{o[1]:.3f}-{o[2]:.3f}]")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("anchor", type=Path, help="the anchor's directory (built: make -C DIR)")
    ap.add_argument("--reps", type=int, default=3, help="repeats, interleaved (default 3)")
    ap.add_argument("--quick", action="store_true", help="smaller workloads (a smoke test)")
    ap.add_argument("--only", nargs="+", choices=sorted(WORKLOADS), help="a subset of workloads")
    args = ap.parse_args(argv)
    if not (args.anchor / "tetris").is_file() or not (args.anchor / "run.sh").is_file():
        ap.error(f"{args.anchor} has no built anchor (tetris, run.sh): run make -C {args.anchor}")
    tetrisdrag = shutil.which("tetrisdrag") or \
        ap.error("tetrisdrag is not on PATH: pip install -e . in this checkout")
    loads = [os.getloadavg()[0]]
    print(f"machine: {os.cpu_count()} cpus, {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}; load average at start {loads[0]:.2f}")
    table = QUICK if args.quick else WORKLOADS
    names = args.only or list(table)
    results = {n: ([], []) for n in names}
    with tempfile.TemporaryDirectory() as tmp:
        a_out, o_out = Path(tmp, "anchor.jsonl"), Path(tmp, "ours.jsonl")
        for rep in range(args.reps):
            for name in names:
                params = table[name]
                results[name][0].append(anchor_run(args.anchor, params, a_out))
                results[name][1].append(ours_run(params, o_out, tetrisdrag))
                if not same_trace(a_out, o_out):
                    sys.exit(f"against_anchor: the traces of workload {name} differ")
                print(f"  rep {rep + 1}/{args.reps} {name}: done (traces identical)",
                      file=sys.stderr, flush=True)
            loads.append(os.getloadavg()[0])
    for name in names:
        report(name, table[name], *results[name])
    print(f"\nmedians over {args.reps} interleaved repeats; ratio = tetrisdrag / anchor, of the "
          f"medians, its interval over {BOOTSTRAP_DRAWS} resamples of the repeats in pairs; "
          f"load average during the sitting {min(loads):.2f}-{max(loads):.2f} "
          f"(on {os.cpu_count()} cpus: other work shared the machine)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
