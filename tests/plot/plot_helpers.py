"""Checks shared by the plot tests."""

from matplotlib.axes import Axes

from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file

W, H0, SIZES, SEEDS = 64, 40, (2, 4), (0, 1, 2)


def _ensemble(directory, **extras):
    directory.mkdir()
    for D in SIZES:
        for seed in SEEDS:
            spec = RunSpec(Params(W=W, H0=H0, D=D, seed=seed), **extras)
            run_to_file(spec, directory / f"run_D{D}_seed{seed}.nc")
    return directory


def _drawn(ax):
    return len(ax.lines) + len(ax.collections)


def _check_axes(ax):
    assert isinstance(ax, Axes)
    assert ax.get_xlabel() and ax.get_ylabel()
    assert _drawn(ax) >= 1
