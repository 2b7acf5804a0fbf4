"""Instruction counts of the fast engine's phases, under callgrind, in one run.

    python benchmarks/phases_callgrind.py [--W 1024 --H0 400 --D 16 --seed 1] [--cache] [--branch]
                                          [--split]

Seconds on a shared machine are noise; callgrind's instruction counts (and,
with ``--cache``, its simulated cache misses, with ``--branch``, its simulated
branch mispredictions) are the same whatever else runs.  The run is made
under ``valgrind --tool=callgrind --collect-atstart=no``:
a small C helper, compiled here into a temporary directory from valgrind's
``callgrind.h``, switches collection on once the kernels are loaded, and
writes the counts of the bed's building (deposition, settling) and of the
steps apart.  Each phase is the inclusive cost of its kernel, found in
callgrind's output by the kernel's native entry address, which the run
prints (the JIT code has no symbols).  The steps are made one at a time
through the engine's kernels (``tag``, ``lift``, ``relax``: the same calls, in
the same order, as the compiled step loop), without dimer ids, as ``trace``
runs.  Prints one JSON line: instructions (and misses) per phase, processed
dimers, instructions per processed dimer.  Needs valgrind, its headers and a
C compiler.

With ``--split``, the relaxation is split too: the kernels are compiled (into
a numba cache of their own) with nothing inlined at numba's level and the
relaxation's parts marked ``noinline`` for LLVM (:data:`SPLIT`), so that each
is a function of its own with an address; each part's inclusive count is
printed, and ``relax``'s own (the sweeps' loop and the rows' order) is what
is left.  That build makes calls the production one does not, so its counts
are a little higher: it says where the relaxation's instructions go, and
the build without ``--split`` says how many there are.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

#: Phase -> (dump, kernel).
PHASES = {"deposit": ("build", "deposit"), "add_movable": ("build", "add_movable"),
          "settle": ("build", "relax"), "column_tops": ("build", "column_tops"),
          "tag": ("steps", "tag"), "lift": ("steps", "lift"), "relax": ("steps", "relax")}

#: With ``--split``: the relaxation's parts kept out of line, as phase -> function
#: (qualified by module), each counted inclusively: ``sweeps`` holds the
#: others, ``candidates`` (a row's scan) ``movable words``, and ``moves``
#: ``moved away``; ``first_move`` is the test of each listed dimer in the
#: sweeps and of the rows' end sites in the scan.
SPLIT = {"sweeps": "relax._sweeps", "candidates": "candidates.take_row", "movable words": "candidates._movable_word",
         "shuffle": "pcg.shuffled", "first move": "sites.first_move",
         "moves": "relax.apply_move", "moved away": "candidates.moved_away"}

HELPER = """#include <valgrind/callgrind.h>
void cg_toggle(void) { CALLGRIND_TOGGLE_COLLECT; }
void cg_dump(const char *name) { CALLGRIND_DUMP_STATS_AT(name); }
"""

#: Run inside valgrind: argv = helper .so, params JSON, and (JSON, false for none)
#: the functions to keep out of line and a file for their compiled names.
CHILD = r"""
import ctypes, json, re, sys
import numpy as np
split = json.loads(sys.argv[3])
if split:
    import numba
    from numba.core import codegen
    _njit, _add = numba.njit, codegen.CPUCodeLibrary.add_ir_module
    def njit(*a, **k):
        k.pop("inline", None)
        return _njit(*a, **k)
    def qualified(name):  # "_ZN10tetrisdrag7engines4fast5relax7_sweepsB3v20..." -> "relax._sweeps"
        parts, i = [], 3
        while i < len(name) and name[i].isdigit():
            n = re.match(r"\d+", name[i:]).group()
            i += len(n)
            parts.append(name[i:i + int(n)])
            i += int(n)
        return ".".join(parts[3:])
    def add_ir_module(self, mod):
        for f in mod.functions:
            if f.blocks and qualified(f.name) in split["parts"]:
                f.attributes.add("noinline")
        return _add(self, mod)
    numba.njit, codegen.CPUCodeLibrary.add_ir_module = njit, add_ir_module
from tetrisdrag import Params
from tetrisdrag.engines.fast import kernels as K
from tetrisdrag.engines.fast.engine import FastEngine
from tetrisdrag.model import push_vector
helper, params = ctypes.CDLL(sys.argv[1]), json.loads(sys.argv[2])
w = FastEngine(Params(W=64, H0=40, D=4, seed=0), np.random.default_rng(0), ids=False)
w.settle()
w.step(0)
entry = {}
for name in ("deposit", "add_movable", "relax", "column_tops", "tag", "lift"):
    (cres,) = getattr(K, name).overloads.values()
    entry[name] = cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name)
parts = {}
if split:  # the names are in the module only when it was compiled here, not loaded
    (cres,) = K.relax.overloads.values()
    names = [f.name for f in cres.library._final_module.functions
             if not f.is_declaration and qualified(f.name) in split["parts"]]
    if names:
        with open(split["names"], "w") as f:
            json.dump(names, f)
    else:
        with open(split["names"]) as f:
            names = json.load(f)
    for name in names:
        parts.setdefault(qualified(name), []).append(cres.library.get_pointer_to_function(name))
p = Params(**params)
rng = np.random.default_rng(p.seed)
helper.cg_toggle()
e = FastEngine(p, rng, ids=False)
e.settle()
helper.cg_dump(b"build")
processed = 0
while True:
    vx, vy = v = push_vector(*p.drive, e.X, e.Y)
    freed_off, new_off = e.edges(v)
    n, top = K.tag(e.bits, e.W, e.H, e.xc, e.yc, new_off, vx, vy, e.tagged)
    while n > len(e.tagged):
        K.untag(e.bits, e.W, e.tagged, n)
        e.tagged = np.empty(2 * n, np.int64)
        n, top = K.tag(e.bits, e.W, e.H, e.xc, e.yc, new_off, vx, vy, e.tagged)
    if max(top, e.yc + e.obj_top + vy) >= e.H:
        sys.exit("overflow: make H larger")
    K.lift(e.bits, e.cands, False, e.ids, e.cluster, e.W, e.H, e.xc, e.yc, freed_off, new_off,
           vx, vy, e.tagged, n)
    e.xc, e.yc, e.X, e.Y = (e.xc + vx) % e.W, e.yc + vy, e.X + vx, e.Y + vy
    moves, sweeps = e.relax(None)
    processed += n + moves
    if e.yc + e.obj_bot > e.h_s:
        break
helper.cg_dump(b"steps")
helper.cg_toggle()
print(json.dumps({"processed": processed, "sha": e.config_sha256(),
                  "entry": entry, "parts": parts}))
"""


def host_cpu() -> dict:
    """``NUMBA_CPU_NAME`` and ``NUMBA_CPU_FEATURES`` of this machine's CPU."""
    from llvmlite import binding
    return {"NUMBA_CPU_NAME": binding.get_host_cpu_name(),
            "NUMBA_CPU_FEATURES": binding.get_host_cpu_features().flatten()}


def inclusive(dump: Path, addresses: dict, own: bool = False) -> dict:
    """Inclusive counts (with ``own``, exclusive ones) of the functions at ``addresses``
    (name -> int) in ``dump``."""
    out = subprocess.run(["callgrind_annotate", f"--inclusive={'no' if own else 'yes'}",
                          "--threshold=100", str(dump)],
                         capture_output=True, text=True, check=True).stdout
    events = re.search(r"^Events shown:\s+(.*)$", out, re.M).group(1).split()
    found = {}
    for line in out.splitlines():
        # A count is digits, or "." for none (the simulators' events often are).
        m = re.match(r"^\s*((?:[\d,]+|\.)(?:\s+\([^)]*\))?(?:\s+(?:[\d,]+|\.)(?:\s+\([^)]*\))?)*)"
                     r"\s+\?\?\?:(0x[0-9a-f]+)", line)
        if not m:
            continue
        nums = [0 if n == "." else int(n.replace(",", ""))
                for n in re.findall(r"([\d,]+|\.)(?:\s+\([^)]*\))?", m.group(1))]
        found[int(m.group(2), 16)] = dict(zip(events, nums))
    return {name: found.get(a) for name, a in addresses.items()}


def parts(dump: Path, addresses: dict) -> dict:
    """Inclusive counts of :data:`SPLIT`'s parts (each the sum over its compiled copies),
    and the sweeps' own (the loop over the rows and their entries)."""
    flat = {f"{name}#{k}": a for name, adds in addresses.items() for k, a in enumerate(adds)}
    counts = {False: inclusive(dump, flat), True: inclusive(dump, flat, own=True)}
    out = {}
    for phase, own in [*((phase, False) for phase in SPLIT), ("sweeps' own", True)]:
        name = SPLIT["sweeps" if own else phase]
        found = [c for k, c in counts[own].items() if k.split("#")[0] == name and c]
        out[phase] = {e: sum(c[e] for c in found) for e in found[0]} if found else None
    return out


def totals(dump: Path) -> dict:
    text = dump.read_text()
    events = re.search(r"^events: (.*)$", text, re.M).group(1).split()
    tot = re.search(r"^(?:totals|summary): (.*)$", text, re.M).group(1).split()
    return dict(zip(events, map(int, tot)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for k, v in dict(W=1024, H0=400, D=16, seed=1).items():
        ap.add_argument(f"--{k}", type=int, default=v)
    ap.add_argument("--H", type=int, help="rows (default H0 + 4D + 16)")
    ap.add_argument("--cache", action="store_true", help="simulate the caches too (slower)")
    ap.add_argument("--branch", action="store_true",
                    help="simulate the branch predictors too (Bc/Bcm, Bi/Bim: mispredictions)")
    ap.add_argument("--split", action="store_true",
                    help="split the relaxation into its parts (a build with them out of line)")
    ap.add_argument("--keep", type=Path, help="keep callgrind's files in this directory")
    args = ap.parse_args(argv)
    params = dict(W=args.W, H0=args.H0, D=args.D, seed=args.seed,
                  H=args.H or args.H0 + 4 * args.D + 16)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = args.keep or Path(tmp)
        tmp.mkdir(parents=True, exist_ok=True)
        so = tmp / "cgtoggle.so"
        (tmp / "cgtoggle.c").write_text(HELPER)
        subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", so, tmp / "cgtoggle.c"],
                       check=True)
        # Natively first: the kernels this run calls are compiled into numba's
        # cache, which a compilation under valgrind would take many minutes to fill.
        # The cache is keyed by the CPU's name and features, which valgrind's
        # emulated CPU reports otherwise: both runs are told the host's.
        env = dict(os.environ, **host_cpu())
        split = json.dumps(args.split and {"parts": sorted(SPLIT.values()),
                                           "names": str(tmp / "split-names.json")})
        if args.split:  # not the production build: a cache of its own
            env["NUMBA_CACHE_DIR"] = str(tmp / "numba-split")
        subprocess.run([sys.executable, "-c", CHILD, str(so), json.dumps(
            dict(W=64, H0=40, D=4, seed=0, H=72)), split], check=True, capture_output=True,
            env=env)
        out = tmp / "cg.out"
        cmd = ["valgrind", "--tool=callgrind", "--collect-atstart=no",
               f"--callgrind-out-file={out}", *(["--cache-sim=yes"] if args.cache else []),
               *(["--branch-sim=yes"] if args.branch else [])]
        proc = subprocess.run([*cmd, sys.executable, "-c", CHILD, str(so), json.dumps(params),
                               split],
                              capture_output=True, text=True, env=env)
        if proc.returncode != 0:
            sys.exit(f"phases_callgrind: {proc.stderr.strip()[-800:]}")
        child = json.loads(proc.stdout.strip().splitlines()[-1])
        files = sorted(tmp.glob("cg.out.*"), key=lambda f: int(f.name.rsplit(".", 1)[1]))
        by_dump = dict(zip(("build", "steps"), files[-2:]))
        result = {"params": params, "processed": child["processed"], "sha": child["sha"]}
        for phase, (dump, kernel) in PHASES.items():
            result[phase] = inclusive(by_dump[dump], {kernel: child["entry"][kernel]})[kernel]
        if args.split:
            result["relax split"] = parts(by_dump["steps"], child["parts"])
        result["build total"] = totals(by_dump["build"])
        result["steps total"] = totals(by_dump["steps"])
    steps = sum(result[p]["Ir"] for p in ("tag", "lift", "relax"))
    result["Ir per processed dimer (steps)"] = steps / result["processed"]
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
