"""The one selection rule of the report, the figures and reproduce."""

import pytest

from tetrisdrag.analysis.selection import select_runs


def _quadratic(z, D):
    return 0.5 * z**2


def test_family_fill_heights_and_duplicates(make_runs):
    primary = make_runs((2, 4), 2, _quadratic, H0=40, W=64)            # two sizes
    taller = make_runs((2,), 3, _quadratic, H0=56, W=64)               # more runs, one size
    other = make_runs((2,), 1, _quadratic, H0=40, W=96)                # another family
    copy = primary[0].copy()
    copy["extra"] = ("step", copy["z"].values)                         # the richer copy wins
    stopped = make_runs((4,), 1, _quadratic, H0=40, W=64, seed=9)[0]
    stopped.attrs.update(seed=99, error="LatticeOverflow")
    sel = select_runs(primary + taller + other + [copy, stopped])
    assert sel.family["W"] == 64 and sel.primary_H0 == 40             # most sizes wins
    assert sel.sizes(40) == [2, 4] and sel.sizes(56) == [2]
    assert len(sel.primary) == 4 and any("extra" in r.extras for r in sel.primary)
    assert sel.n_runs == 7 and sel.ignored == 3
    assert sel.notes == ["1 run(s) that stopped early were left out",
                         "1 run(s) of other (W, p_right, max_sweeps, steps, shape, drive) were "
                         "left out",
                         "1 duplicate run(s) (same H0, D, seed) counted once"]


def test_shapes_and_drives_are_other_families(make_runs):
    """Runs of another shape or drive are never mixed in; files without them (protocol
    1) are the diamond pulled straight up."""
    v1 = make_runs((2, 4), 2, _quadratic, H0=40, W=64)
    disk = make_runs((2, 4), 1, _quadratic, H0=40, W=64, seed=5)
    slanted = make_runs((2,), 1, _quadratic, H0=40, W=64, seed=7)
    for ds in disk:
        ds.attrs.update(shape="disk", drive="0:1")
    for ds in slanted:
        ds.attrs.update(shape="diamond", drive="1:2")
    v1[0].attrs.update(shape="diamond", drive="0:1")  # written by protocol 2, same family
    sel = select_runs(v1 + disk + slanted)
    assert (sel.family["shape"], sel.family["drive"]) == ("diamond", "0:1")
    assert len(sel.primary) == 4 and sel.ignored == 3


def test_nothing_to_select(make_runs):
    with pytest.raises(ValueError, match="no results"):
        select_runs([])
    run = make_runs((2,), 1, _quadratic)[0]
    run.attrs["error"] = "stopped"
    with pytest.raises(ValueError, match="no finished runs"):
        select_runs([run])


def test_load_results_reads_a_tree_of_sweeps_and_files_in_order(tmp_path):
    import shutil
    import warnings

    from tetrisdrag.analysis.selection import load_results
    from tetrisdrag.model import Params
    from tetrisdrag.runner import RunSpec, run_to_file
    from tetrisdrag.sweep.naming import run_file_name

    def run(seed, path):
        p = Params(W=32, H0=20, D=2, seed=seed)
        path.mkdir(exist_ok=True)
        return run_to_file(RunSpec(p), path / run_file_name(p)).path

    sweep = tmp_path / "b-sweep"
    (sweep / "checkpoints").mkdir(parents=True)
    done = [run(s, sweep) for s in (3, 1, 2)]
    run(9, sweep / "checkpoints")                          # a run in flight: not read
    shutil.copy(done[2], sweep / run_file_name(Params(W=32, H0=20, D=2, seed=4)))
    run(5, sweep)                                          # on disk, not listed as done
    lines = [f"{p.name},done" for p in done] + [
        f"{run_file_name(Params(W=32, H0=20, D=2, seed=4))},done",   # holds seed 2's run
        f"{run_file_name(Params(W=32, H0=20, D=2, seed=5))},running"]
    (sweep / "index.csv").write_text("file,status\n" + "\n".join(lines) + "\n")
    run(6, tmp_path)                                       # loose files, around the sweep
    for seed in (7, 8, 10):
        run(seed, tmp_path / "c-files")
    (tmp_path / "a-broken.nc").write_bytes(done[0].read_bytes()[:2000])
    (tmp_path / ".hidden.nc").write_bytes(b"")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        runs = load_results(tmp_path, workers=2)           # 9 files: read by two processes
    assert [r.seed for r in runs] == [6, 3, 1, 2, 10, 7, 8]   # files in name order
    said = sorted(str(w.message).split(":")[0] for w in caught)
    assert said == sorted([f"ignored {tmp_path / 'a-broken.nc'}",
                           f"ignored {sweep / run_file_name(Params(W=32, H0=20, D=2, seed=4))}"])


def test_loading_runs_needs_none_of_the_studies_modules():
    """The analyze command reads the files while it imports SciPy and numba's kernels."""
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", "import sys, tetrisdrag.analysis.selection; "
                          "print(sorted(m for m in ('scipy', 'numba', 'tetrisdrag.analysis."
                          "report') if m in sys.modules))"],
                         capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
