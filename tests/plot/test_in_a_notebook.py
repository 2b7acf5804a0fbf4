"""A figure of the package shows in its notebook cell, without the user asking for it."""

import nbformat
import pytest
from nbclient import NotebookClient

from tetrisdrag.plot.style import _in_kernel, new_axes

CELL = """\
import numpy as np
from tetrisdrag.analysis import Run
from tetrisdrag.plot.fluctuations import fluctuations_plot
z = 40.0 - np.arange(40)
run = Run(z=z, F=(z ** 2).astype(int) + 5, D=2)
fluctuations_plot(run);
"""


def test_outside_a_kernel_a_bare_figure():
    assert not _in_kernel()
    ax = new_axes(None)
    assert type(ax.figure).__name__ == "Figure" and ax.figure.canvas.manager is None


@pytest.mark.slow
def test_a_plot_shows_in_its_cell_from_a_real_kernel():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(CELL)])
    NotebookClient(nb, timeout=300, kernel_name="python3").execute()
    outputs = nb.cells[0].outputs
    assert any("image/png" in o.get("data", {}) for o in outputs), outputs
