"""``tetrisdrag bench``: how fast the engines are, measured, not assumed.

Every figure is a median over repeats of wall time measured in this process,
after the kernels are compiled (compile and cache-load times are measured
apart, in fresh processes).  Processed dimers = lifted + moved, summed over
the steps: the work a step must do.  The cost per processed dimer must not
grow with the lattice's area, which workloads (a) and (b) compare.
"""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

from .model import LatticeOverflow, Params, default_H
from .simulation import Simulation


@dataclass(frozen=True)
class Workload:
    name: str
    W: int
    H0: int
    D: int
    engine: str = "fast"
    seed: int = 1
    target_s: float | None = None  # for the steps alone, one core
    shape: str = "diamond"
    drive: tuple[int, int] = (0, 1)

    def params(self, H=None) -> Params:
        return Params(W=self.W, H0=self.H0, D=self.D, seed=self.seed,
                      H=H or self.H0 + 4 * self.D + 16, shape=self.shape, drive=self.drive)


WORKLOADS = (
    Workload("a", 1024, 400, 16, target_s=0.3),
    Workload("b", 4096, 400, 16),
    Workload("c", 4096, 1600, 32, target_s=14.0),
    Workload("d", 64, 40, 4, engine="reference"),
    Workload("d-fast", 64, 40, 4),
    Workload("e", 4096, 1600, 32, drive=(1, 1)),
    Workload("f", 4096, 1600, 32, drive=(1, 1), shape="disk"),
)
#: Protocol v2's workloads, each compared per processed dimer with (c): at most this.
V2_RATIO = 1.1
QUICK = (Workload("a", 256, 100, 8), Workload("b", 1024, 100, 8), Workload("c", 256, 100, 8),
         Workload("d", 32, 20, 2, engine="reference"), Workload("d-fast", 32, 20, 2),
         Workload("e", 256, 100, 8, drive=(1, 1)),
         Workload("f", 256, 100, 8, drive=(1, 1), shape="disk"))


@dataclass(frozen=True)
class Timing:
    build_s: float
    steps_s: float
    n_steps: int
    processed: int
    H: int


def time_once(w: Workload) -> Timing:
    """Deposit + settle, then the whole withdrawal, timed apart."""
    for H in (None, default_H(w.H0, w.D), 2 * default_H(w.H0, w.D)):
        p = w.params(H)
        t0 = time.perf_counter()
        sim = Simulation(p, engine=w.engine)
        sim.settle()
        t1 = time.perf_counter()
        try:
            sim.run()
        except LatticeOverflow:
            continue  # H0 + 4D + 16 rows first, then taller lattices where a run overflows
        t2 = time.perf_counter()
        r = sim.records
        return Timing(t1 - t0, t2 - t1, sim.k, int(r.F.sum() + r.moves.sum()), p.H)
    raise RuntimeError(f"workload {w.name} overflowed even at H={p.H}")


def startup_times() -> tuple[float, float]:
    """Seconds to first result in a new process: with an empty numba cache, then cached."""
    code = ("import time; t=time.perf_counter(); from tetrisdrag import Params, Simulation; "
            "s=Simulation(Params(W=16, H0=8, D=1)); s.run(); print(time.perf_counter()-t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = [float(subprocess.run([sys.executable, "-c", code], env=env, check=True,
                                    capture_output=True, text=True).stdout) for _ in range(2)]
    return out[0], out[1]


def machine() -> str:
    cpu = platform.processor() or "unknown cpu"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    import numba
    import numpy
    return (f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}; "
            f"Python {platform.python_version()}, numpy {numpy.__version__}, "
            f"numba {numba.__version__}")


def run_benchmarks(repeats: int = 3, only=None, quick: bool = False, out=sys.stdout,
                   startup: bool = True):
    """Print the table; return ``{name: (median Timing, all Timings)}``.

    ``startup`` also times a first run in fresh processes (compiling, then cached).
    """
    chosen = [w for w in (QUICK if quick else WORKLOADS) if only is None or w.name in only]
    say = lambda s="": print(s, file=out, flush=True)  # noqa: E731
    say(f"machine: {machine()}")
    if startup:
        cold, warm = startup_times()
        say(f"first run in a new process (W=16): {cold:.2f} s compiling, {warm:.2f} s from "
            f"numba's cache")
    say(f"medians over {repeats} repeats, interleaved (one repeat of every workload, then the "
        f"next); steps timed apart from deposit + settle")
    say(f"{'':6} {'W':>5} {'H0':>5} {'D':>3} {'H':>5} {'engine':>9} {'build s':>8} "
        f"{'steps s':>8} {'steps':>6} {'steps/s':>8} {'processed':>10} {'Mdimer/s':>8} "
        f"{'ns/dimer':>8}")
    Simulation(Params(W=16, H0=8, D=1)).run()  # load the kernels before timing
    # Interleaved, so that a slow spell of a shared machine hits every workload alike.
    timings = {w.name: [] for w in chosen}
    for rep in range(repeats):
        for w in chosen:
            if w.engine == "fast" or rep == 0:
                timings[w.name].append(time_once(w))
    results = {}
    for w in chosen:
        runs = timings[w.name]
        med = Timing(statistics.median(r.build_s for r in runs),
                     statistics.median(r.steps_s for r in runs),
                     runs[0].n_steps, runs[0].processed, runs[0].H)
        results[w.name] = (med, runs)
        ns = med.steps_s / max(med.processed, 1) * 1e9
        target = "" if w.target_s is None else \
            f"  target {w.target_s:g} s: {'met' if med.steps_s <= w.target_s else 'MISSED'}"
        v2 = "" if (w.shape, w.drive) == ("diamond", (0, 1)) else \
            f"  ({w.shape}, drive {w.drive[0]}:{w.drive[1]})"
        say(f"{w.name:6} {w.W:5d} {w.H0:5d} {w.D:3d} {med.H:5d} {w.engine:>9} "
            f"{med.build_s:8.3f} {med.steps_s:8.3f} {med.n_steps:6d} "
            f"{med.n_steps / med.steps_s:8.1f} {med.processed:10d} "
            f"{med.processed / med.steps_s / 1e6:8.2f} {ns:8.1f}{target}{v2}")
    _ratios(results, say)
    return results


def _ratios(results, say):
    def ns(name):
        med = results[name][0]
        return med.steps_s / max(med.processed, 1) * 1e9
    if "a" in results and "b" in results:
        r = ns("b") / ns("a")
        say(f"area: ns per processed dimer (b)/(a) = {r:.3f} (4x the area; must be <= 1.15: "
            f"{'met' if r <= 1.15 else 'MISSED'})")
    if "c" in results:
        say("against the C anchor: python benchmarks/against_anchor.py PATH (interleaved, "
            "one sitting; a quoted time is no comparison)")
    for name in ("e", "f"):
        if name in results and "c" in results:
            r = ns(name) / ns("c")
            say(f"protocol v2: ns per processed dimer ({name})/(c) = {r:.3f} (must be <= "
                f"{V2_RATIO:g}: {'met' if r <= V2_RATIO else 'MISSED'})")
    if "d" in results and "d-fast" in results:
        ref, fast = results["d"][0], results["d-fast"][0]
        say(f"speed-up of the fast engine over the reference on (d): "
            f"{ref.steps_s / fast.steps_s:.0f}x (steps), "
            f"{(ref.build_s + ref.steps_s) / (fast.build_s + fast.steps_s):.0f}x (whole run)")
