"""The small results the plot tests draw."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import pytest  # noqa: E402
from plot_helpers import _ensemble  # noqa: E402

from tetrisdrag.io import read_results  # noqa: E402


@pytest.fixture(scope="module")
def full_dir(tmp_path_factory):
    """Six small runs with every extra: interface, 3x3 tracers, surface, wake."""
    return _ensemble(tmp_path_factory.mktemp("figs") / "full", interface=True, tracers=(3, 3),
                     surface=True, wake=True)


@pytest.fixture(scope="module")
def datasets(full_dir):
    return [read_results(p) for p in sorted(full_dir.glob("*.nc"))]
