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
from tetrisdrag.cli import console
rc = console()
print(json.dumps({"rc": rc, "modules": sorted(sys.modules), "gc_enabled": gc.isenabled(),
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


def test_trace_collects_garbage_again_with_start_up_frozen(trace_process):
    assert trace_process["gc_enabled"]
    assert trace_process["frozen"] > 100_000  # numba's and NumPy's objects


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
