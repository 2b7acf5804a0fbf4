"""Tests of tetrisdrag.plot.interface."""


import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).parent))  # tests/plot/plot_helpers.py

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from plot_helpers import _check_axes  # noqa: E402

from tetrisdrag.plot.interface import interface_plot  # noqa: E402


def test_interface_plot_draws_the_analysis_profile_and_fits(analysis):
    ax = interface_plot(analysis)
    _check_axes(ax)
    assert ax.yaxis_inverted()
    D = max(int(k) for k in analysis.interface.sizes)
    assert f"D = {D}" in ax.get_title()
    fits = analysis.interface.sizes[str(D)]["fits"]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert sum(lab.startswith("z = ") for lab in labels) == len(fits)
    fitted = [f["alpha"] for f in fits if f["alpha"] is not None]
    assert fitted, "some depth has a poweroid fit"
    for alpha in fitted:
        assert any(f"{alpha:.2f}" in lab for lab in labels)


def test_interface_plot_names_a_missing_size(analysis):
    with pytest.raises(ValueError, match="no interface profile for D = 99"):
        interface_plot(analysis, D=99)
