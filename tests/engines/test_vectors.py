"""Both engines reproduce the reference traces (``vectors``, protocol v1, and
``vectors-v2``: shapes and drives, whose step lines carry ``xc``).

The traces and their checker are read from the repository's copy,
``tests/conformance``, so that a clone alone runs every case; where the
shared reference (``../shared``) sits beside the clone, the copy is checked
to be identical to it.

The vectors were made by an independent, literal implementation of MODEL.md.
Each case is rebuilt here through the Python API and compared the way
``shared/tools/conform.py`` compares a CLI's output: parsed JSON values, the
required keys of MODEL.md section 10, line by line.  A sample of cases also
goes through the ``tetrisdrag trace`` command in a subprocess.

The fast engine runs every case; the reference engine the cases that took
the independent implementation at most ``REF_MAX_SECONDS``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import shlex
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from tetrisdrag.model import InvalidParameters, LatticeOverflow, Params, WrapWarning
from tetrisdrag.simulation import Simulation
from tetrisdrag.trace import config_sha256 as package_sha256

REPO = Path(__file__).resolve().parents[2]
COPY = REPO / "tests" / "conformance"
SHARED = (REPO / ".." / "shared").resolve()
#: The copied folders and file, each relative to COPY and to SHARED.
COPIED = ("vectors", "vectors-v2", "tools/conform.py")
VECTORS, VECTORS_V2, CONFORM = (COPY / name for name in COPIED)
REF_MAX_SECONDS = 1.5

#: Required keys per line kind (MODEL.md section 10; as in conform.py).
REQUIRED = {
    "settled": ("h_s", "n_dimers", "settle_moves", "settle_sweeps", "config_sha256"),
    "step": ("k", "yc", "z", "F", "moves", "sweeps"),
    "final": ("config_sha256", "n_steps"),
    "error": ("error", "k"),
}


def _load_index(folder):
    path = folder / "index.json"
    if not path.is_file():
        return None
    with open(path) as f:
        index = json.load(f)
    for case in index["cases"]:
        case["folder"] = folder
    return index


INDEX, INDEX_V2 = _load_index(VECTORS), _load_index(VECTORS_V2)
CASES_V1 = INDEX["cases"] if INDEX else []
CASES_V2 = INDEX_V2["cases"] if INDEX_V2 else []
CASES = CASES_V1 + CASES_V2
needs_shared = pytest.mark.skipif(
    not (SHARED / "vectors" / "index.json").is_file(),
    reason=f"the shared reference is not beside the clone ({SHARED})")


def _ids(cases):
    return [c["name"] for c in cases]


def _params(case) -> Params:
    v2 = {"shape": case["shape"], "drive": tuple(case["drive"])} if "shape" in case else {}
    return Params(W=case["W"], H=case["H"], H0=case["H0"], D=case["D"], seed=case["seed"],
                  p_right=case["p_right"], max_sweeps=case["max_sweeps"], steps=case["steps"],
                  **v2)


def _expected(case) -> list[dict]:
    with open(case["folder"] / case["file"]) as f:
        return [json.loads(line) for line in f if line.strip()]


def sha256_of(x, y, s) -> str:
    """MODEL.md section 10's hash, written out independently of tetrisdrag.trace."""
    rows = sorted(zip(np.asarray(y).tolist(), np.asarray(x).tolist(), np.asarray(s).tolist()))
    text = "".join(f"{xx} {yy} {ss}\n" for yy, xx, ss in rows)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _json(obj: dict) -> dict:
    """Through JSON and back: values as a parser sees them (as conform.py does)."""
    return json.loads(json.dumps(obj))


def api_trace(case, engine: str) -> list[dict]:
    """The trace of ``case``, built from the Python API."""
    params = _params(case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WrapWarning)
        sim = Simulation(params, engine=engine)
    s = sim.settle()
    st = sim.state
    sha = sha256_of(st.x, st.y, st.s)
    assert package_sha256(st.x, st.y, st.s) == sha, "tetrisdrag.trace.config_sha256 disagrees"
    lines = [{"kind": "settled", "h_s": s.h_s, "n_dimers": s.n_dimers,
              "settle_moves": s.settle_moves, "settle_sweeps": s.settle_sweeps,
              "config_sha256": sha}]
    try:
        while not sim.finished:
            r = sim.step()
            lines.append({"kind": "step", "k": r.k, "yc": r.yc, "z": r.z, "F": r.F,
                          "moves": r.moves, "sweeps": r.sweeps}
                         | ({} if params.is_v1 else {"xc": r.xc}))
    except LatticeOverflow as e:
        lines.append({"kind": "error", "error": "LatticeOverflow", "k": e.k, "message": str(e)})
        return [_json(line) for line in lines]
    st = sim.state
    lines.append({"kind": "final", "config_sha256": sha256_of(st.x, st.y, st.s),
                  "n_steps": sim.k})
    return [_json(line) for line in lines]


def compare(expected, got):
    """None if the traces agree, else a description (the rule of conform.py)."""
    for i, want in enumerate(expected):
        if i >= len(got):
            return f"trace ends after {len(got)} lines; expected line {i + 1}: {want}"
        have, kind = got[i], want.get("kind")
        if have.get("kind") != kind:
            return f"line {i + 1}: kind {have.get('kind')!r}, expected {kind!r}"
        keys = REQUIRED.get(kind, ())
        if kind == "step" and "xc" in want:  # protocol v2: shape or drive not the default
            keys = ("xc",) + keys
        for key in keys:
            if key not in have:
                return f"line {i + 1} ({kind}): missing key {key!r}"
            if have[key] != want[key]:
                return f"line {i + 1} ({kind}): {key} = {have[key]!r}, expected {want[key]!r}"
    if len(got) > len(expected):
        return f"{len(got) - len(expected)} extra lines: {got[len(expected)]}"
    return None


VALID = [c for c in CASES if c["exit_code"] != 2]
INVALID = [c for c in CASES if c["exit_code"] == 2]
REF_CASES = [c for c in VALID if c["runtime_s"] <= REF_MAX_SECONDS]


# -- the index itself ----------------------------------------------------------------

def _files(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` (or ``root`` itself), by path relative to ``root``."""
    if root.is_file():
        return {".": root.read_bytes()}
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file()}


@needs_shared
@pytest.mark.parametrize("name", COPIED)
def test_copy_is_identical_to_the_shared_reference(name):
    copy, shared = _files(COPY / name), _files(SHARED / name)
    assert copy.keys() == shared.keys()
    changed = [path for path in copy if copy[path] != shared[path]]
    assert not changed, f"tests/conformance/{name} differs from shared/{name}: {changed[:5]}"


def test_index_is_usable():
    """Guard against an empty or truncated index (which would make every test pass)."""
    assert INDEX is not None and INDEX_V2 is not None, f"no index.json under {COPY}"
    assert len(CASES_V1) >= 50 and len(CASES_V2) >= 30
    for cases in (CASES_V1, CASES_V2):
        assert {c["exit_code"] for c in cases} == {0, 2, 3}
    assert len(REF_CASES) >= 60
    for c in CASES:
        assert (c["folder"] / c["file"]).is_file() or c["exit_code"] == 2, c["name"]
    assert all(not _params(c).is_v1 for c in CASES_V2 if c["exit_code"] != 2)


def test_rng_matches_index():
    """The generator of MODEL.md section 4 gives the index's first doubles."""
    chk = INDEX["rng_check"]
    rng = np.random.default_rng(chk["seed"])
    assert [rng.random() for _ in chk["first_doubles"]] == chk["first_doubles"]


@pytest.mark.parametrize("case", VALID, ids=_ids(VALID))
def test_geometry_and_wrap_warning_match_index(case):
    """xc, the object's site count and the W < H0 + 4D warning, as the index records
    (the index's flag is that warning's only: the drive's own warning is not in it)."""
    p = _params(case)
    assert p.xc == case["xc"]
    assert len(p.offsets()) == case["n_object_sites"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        p.warn_if_wrapping()
    wedge = [w for w in caught if issubclass(w.category, WrapWarning) and "H0 + 4D" in
             str(w.message)]
    assert bool(wedge) == case["wrap_warning"]


# -- the Python API ----------------------------------------------------------------

@pytest.mark.parametrize("case", INVALID, ids=_ids(INVALID))
def test_invalid_cases_raise(case):
    with pytest.raises(InvalidParameters):
        _params(case)


@pytest.mark.parametrize("case", VALID, ids=_ids(VALID))
def test_fast_engine_reproduces_vector(case):
    expected = _expected(case)
    got = api_trace(case, "fast")
    assert compare(expected, got) is None, compare(expected, got)
    if case["exit_code"] == 3:
        assert got[-1]["kind"] == "error" and got[-1]["k"] == expected[-1]["k"]


@pytest.mark.parametrize("case", REF_CASES, ids=_ids(REF_CASES))
def test_reference_engine_reproduces_vector(case):
    expected = _expected(case)
    got = api_trace(case, "reference")
    assert compare(expected, got) is None, compare(expected, got)


@pytest.mark.parametrize("engine", ["fast", "reference"])
def test_overflow_cases_raise_at_expected_step(engine):
    """exit_code 3: LatticeOverflow at the expected k; the steps before it stand."""
    cases = [c for c in VALID if c["exit_code"] == 3]
    assert cases
    for case in cases:
        want = _expected(case)
        k_err = want[-1]["k"]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", WrapWarning)
            sim = Simulation(_params(case), engine=engine)
        sim.settle()
        for _ in range(k_err):
            sim.step()
        with pytest.raises(LatticeOverflow) as info:
            sim.step()
        assert info.value.k == k_err
        assert info.value.H == case["H"]
        assert info.value.needed_H > case["H"]
        assert sim.k == k_err  # the refused step left no record


# -- the command line ----------------------------------------------------------------

def _cli_cmd() -> str | None:
    """How to call ``tetrisdrag``: the console script beside this Python, else ``-c``."""
    if importlib.util.find_spec("tetrisdrag.cli") is None:
        return None
    script = Path(sys.executable).parent / "tetrisdrag"
    if script.is_file():
        return shlex.quote(str(script))
    return shlex.join([sys.executable, "-c",
                       "import sys; from tetrisdrag.cli import main; sys.exit(main())"])


def _cli_sample():
    """About six cases: plain, capped sweeps, steps, p_right endpoints, overflow, invalid."""
    wanted = ["W16_H28_H0-8_D1_seed1_p0.5", "W32_H44_H0-20_D2_seed1_p0.3_ms2",
              "W64_H72_H0-40_D4_seed1_p0.5_steps5", "W32_H44_H0-20_D2_seed1_p1.0",
              "W32_H26_H0-20_D2_seed1_p0.5_minH", "W16_H40_H0-8_D4_seed1_p0.5",
              "W128_H108_H0-60_D8_seed2_p0.3_ms3"]
    # Protocol v2: a slanted disk, a plate that overflows, a negative drive (--drive=-1:3),
    # the vertical drive written 0:2 (xc printed), refused drive and shape.
    wanted += ["W96_H70_H0-30_D6_seed2_p0.5_disk_drive1x2",
               "W32_H26_H0-20_D2_seed1_p0.5_plate_minH", "W64_H58_H0-30_D3_seed1_p0.5_drivem1x3",
               "W64_H58_H0-30_D3_seed1_p0.5_drive0x2", "W32_H44_H0-20_D2_seed1_p0.5_drive1x0",
               "W32_H44_H0-20_D2_seed1_p0.5_square"]
    by_name = {c["name"]: c for c in CASES}
    return [by_name[n] for n in wanted if n in by_name]


CLI_SAMPLE = _cli_sample()


def _conform():
    spec = importlib.util.spec_from_file_location("conform", CONFORM)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("engine", ["fast", "reference"])
@pytest.mark.parametrize("case", CLI_SAMPLE, ids=_ids(CLI_SAMPLE))
def test_cli_trace_reproduces_vector(case, engine):
    cmd = _cli_cmd()
    if cmd is None:
        pytest.skip("tetrisdrag.cli does not exist yet")
    if engine == "reference" and case["runtime_s"] > REF_MAX_SECONDS:
        pytest.skip("too slow for the reference engine")
    problem = _conform().check_case(f"{cmd} trace --engine {engine}", str(case["folder"]),
                                    case, timeout=120)
    assert problem is None, problem
