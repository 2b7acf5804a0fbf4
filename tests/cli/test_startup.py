"""What ``tetrisdrag trace`` loads and sets on its way to computing (cli.console)."""

import json
import os
import subprocess
import sys

import pytest

from tetrisdrag.cli import COMMANDS, main

#: Runs the console entry point on a tiny trace, then reports on the process.
PROBE = """
import gc, json, os, sys
sys.argv = ["tetrisdrag", "trace", "--W", "32", "--H0", "12", "--D", "2", "--seed", "1"]
import importlib.metadata as metadata
looked_up, entry_points = [], metadata.entry_points
metadata.entry_points = lambda *a, **k: looked_up.append(a or k) or entry_points(*a, **k)
from tetrisdrag.cli import console
rc = console(leave=False)
from numba.core.registry import CPUDispatcher
compiled = sorted({f"{f.py_func.__module__}.{f.py_func.__name__}"
                   for name, module in list(sys.modules.items()) if name.startswith("tetrisdrag")
                   for f in vars(module).values()
                   if isinstance(f, CPUDispatcher) and f.stats.cache_misses})
print(json.dumps({"rc": rc, "modules": sorted(sys.modules), "gc_enabled": gc.isenabled(),
                  "compiled": compiled, "entry_points_read": len(looked_up),
                  "frozen": gc.get_freeze_count(),
                  "openblas": os.environ.get("OPENBLAS_NUM_THREADS"),
                  "numba_colors": __import__("numba").core.config.COLOR_SCHEME}))
"""


def probe(env_extra=None, cwd=None):
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    env.update(env_extra or {})
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, cwd=cwd, capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def trace_process():
    return probe()


def test_trace_imports_no_other_subcommand_and_no_heavy_library(trace_process):
    assert trace_process["rc"] == 0
    modules = set(trace_process["modules"])
    others = {f"tetrisdrag.cli.{name}" for name in COMMANDS if name != "trace"}
    assert "tetrisdrag.cli.trace" in modules
    assert not modules & others
    for heavy in ("scipy", "xarray", "h5py", "matplotlib", "dask", "bokeh", "yaml"):
        assert heavy not in modules, heavy
    # The version was fixed at build time: no git, no metadata scan (tetrisdrag.provenance).
    assert "tetrisdrag._version" in modules and "tetrisdrag._provenance" not in modules


def test_trace_does_not_look_for_numba_extensions(trace_process):
    assert trace_process["entry_points_read"] == 0


def test_a_second_trace_compiles_nothing(trace_process):
    """Every kernel that Python calls is loaded from numba's cache, and the helpers
    that only compiled code calls (``_numba.inner``) are never compiled on their own."""
    assert probe()["compiled"] == []


def test_trace_collects_garbage_again_with_start_up_frozen(trace_process):
    assert trace_process["gc_enabled"]
    assert trace_process["frozen"] > 50_000  # numba's and NumPy's objects (0 unfrozen)


def test_openblas_gets_one_thread_unless_the_user_says(trace_process):
    assert trace_process["openblas"] == "1"
    assert probe({"OPENBLAS_NUM_THREADS": "3"})["openblas"] == "3"


def test_a_numba_config_file_is_still_read(tmp_path):
    (tmp_path / ".numba_config.yaml").write_text("color_scheme: dark_bg\n")
    assert probe(cwd=tmp_path)["numba_colors"] == "dark_bg"


def test_main_in_process_leaves_the_collector_alone(capsys):
    import gc

    frozen = gc.get_freeze_count()
    assert main(["trace", "--W", "32", "--H0", "12", "--D", "2", "--seed", "1"]) == 0
    assert gc.isenabled() and gc.get_freeze_count() == frozen
    capsys.readouterr()


def test_help_lists_every_subcommand(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert all(name in out for name in COMMANDS)


#: The console entry point as the installed script calls it, after an atexit function.
SCRIPT = """
import atexit, sys
from pathlib import Path
marker, sys.argv = Path(sys.argv[1]), ["tetrisdrag"] + sys.argv[2:]
atexit.register(marker.write_text, "atexit ran")
from tetrisdrag.cli import console
sys.exit(console())
"""


def console_script(tmp_path, *args, **kwargs):
    marker = tmp_path / "marker"
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(marker), *args], cwd=tmp_path,
                          capture_output=True, text=True, **kwargs)
    return done, marker


def test_the_console_script_ends_with_the_status_the_output_and_atexit(tmp_path):
    done, marker = console_script(tmp_path, "trace", "--W", "32", "--H0", "12", "--D", "2",
                                  "--seed", "1")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.splitlines()[-1])["kind"] == "final"
    assert marker.read_text() == "atexit ran"


def test_the_console_script_under_a_profiler_exits_as_usual(tmp_path):
    """cProfile writes its statistics after the script returns: the script must return."""
    script = tmp_path / "script.py"
    script.write_text(SCRIPT)
    done = subprocess.run([sys.executable, "-m", "cProfile", "-o", "prof.out", str(script),
                           str(tmp_path / "marker"), "trace", "--W", "32", "--H0", "12", "--D",
                           "2", "--seed", "1"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "prof.out").stat().st_size > 0


def test_the_console_script_keeps_a_user_error_status(tmp_path):
    done, marker = console_script(tmp_path, "trace", "--W", "3", "--H0", "12", "--D", "2")
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
    assert marker.read_text() == "atexit ran"


def test_a_results_file_from_the_console_script_is_whole(tmp_path):
    import xarray as xr

    from tetrisdrag.io import read_results

    done, _ = console_script(tmp_path, "run", "--W", "32", "--H0", "12", "--D", "2",
                             "--seed", "1", "-o", "run.nc", "--no-png", "-q")
    assert done.returncode == 0, done.stderr
    ds = read_results(tmp_path / "run.nc")          # checksum over every dataset verified
    assert ds.sizes["step"] > 0
    with xr.open_dataset(tmp_path / "run.nc", engine="h5netcdf") as outside:
        assert outside["F"].shape == ds["F"].shape


def test_the_console_script_into_a_closed_pipe_ends_with_one_line(tmp_path):
    read, write = os.pipe()
    os.close(read)                       # the reader has gone: every write fails
    try:
        done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "marker"), "trace",
                               "--W", "64", "--H0", "40", "--D", "4", "--seed", "1"],
                              stdout=write, stderr=subprocess.PIPE, text=True)
    finally:
        os.close(write)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
    assert "reader closed the pipe" in done.stderr and "permissions" not in done.stderr
