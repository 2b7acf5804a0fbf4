import sys
from pathlib import Path

import pytest

from tetrisdrag.cli import main
from tetrisdrag.model import Params
from tetrisdrag.replay import Replay

sys.path.insert(0, str(Path(__file__).resolve().parent))
from support import ARGS, PARAMS, start_view  # noqa: E402  (tests/viewer/support.py)



@pytest.fixture(scope="session")
def run_files(tmp_path_factory):
    """A results file with tracer tracks and one without."""
    d = tmp_path_factory.mktemp("runs")
    assert main(["run", *ARGS, "--tracers", "6x4", "-o", str(d / "t.nc"), "--no-png", "-q"]) == 0
    assert main(["run", *ARGS, "--steps", "5", "-o", str(d / "plain.nc"), "--no-png",
                 "-q"]) == 0
    return d / "t.nc", d / "plain.nc"


@pytest.fixture(scope="session")
def replay():
    return Replay(Params(**PARAMS))


@pytest.fixture(scope="module")
def driver():
    from browser import make_driver
    d = make_driver()
    yield d
    d.quit()


@pytest.fixture(scope="module")
def server(run_files):
    proc, url = start_view([str(run_files[0]), "--no-browser", "-q"])
    yield proc, url
    proc.terminate()
    proc.wait(10)
