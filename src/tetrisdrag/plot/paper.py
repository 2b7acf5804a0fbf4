"""The registered figures that draw single runs beside the analysis: the paper's Figs. 2-6
and the claims' curves, each a function of :class:`~.inputs.FigureInputs`.

The studies name them (:class:`~tetrisdrag.analysis.study.Figure`);
:func:`~.figures.make_figures` draws them.
"""

from __future__ import annotations

import logging

from matplotlib.figure import Figure

from .bed import snapshot_panels
from .fluctuations import fluctuations_plot, residual_acf_plot, stick_slip_plot
from .force import collapse_plot, force_vs_depth, lambda_eff_plot
from .inputs import SkipFigure
from .interface import interface_plot
from .style import styled
from .tracers import displacement_field_plot, tracer_tracks_plot

log = logging.getLogger(__name__)


def windows_of(res) -> dict:
    """``{D: (z_lo, z_hi) or None}``: the depth windows of analysis results."""
    return {int(D): None if w["z"] is None else tuple(w["z"])
            for D, w in res.ensemble["window"].items()}


def _lowest_seed(runs):
    return min(runs, key=lambda r: r.seed if r.seed is not None else 0)


def snapshot_figure(inputs):
    """Fig. 2: reruns the smallest size's lowest seed to a third of its steps (or
    ``snapshot_step``) and writes the caption to ``fig2_snapshots.txt``."""
    from ..io import atomic_write, params_from_results
    D = inputs.sizes[0]
    pick = min((r for r in inputs.runs if r.D == D), key=lambda r: r.seed)
    step = len(pick.z) // 3 if inputs.snapshot_step is None else inputs.snapshot_step
    fig = snapshot_panels(params_from_results(pick.source), step)
    with atomic_write(inputs.out / "fig2_snapshots.txt") as tmp:
        tmp.write_text(fig.caption + "\n")
    return fig


@styled
def force_collapse_figure(inputs):
    """Fig. 3: ``<F>(z)`` per size and, with two sizes, ``F/D^2`` against ``z/D``."""
    sizes, colors = inputs.sizes, inputs.colors
    two = len(sizes) >= 2
    fig = Figure(figsize=(9.6 if two else 4.8, 3.8), layout="constrained")
    axes = fig.subplots(1, 2 if two else 1, squeeze=False)[0]
    force_vs_depth(inputs.res, axes[0], colors=colors)
    axes[0].set_title("(a) raw data")
    if two:
        collapse_plot(inputs.res, axes[1], colors=colors)
        axes[1].set_title("(b) " + axes[1].get_title())
    else:
        log.warning("fig3_force_collapse: one size only (D = %d), no collapse panel", sizes[0])
    return fig


def effective_collapse_figure(inputs):
    if len(inputs.sizes) < 2:
        raise SkipFigure("needs two or more sizes")
    return collapse_plot(inputs.res, effective=True, colors=inputs.colors)


def fluctuations_figure(inputs):
    """Fig. 4: the largest size's lowest seed, against its size's ensemble."""
    group = inputs.groups[inputs.sizes[-1]]
    return fluctuations_plot(_lowest_seed(group), ensemble=group)


def stick_slip_figure(inputs):
    inputs.recorded("wake_void")
    cfg = inputs.cfg
    return stick_slip_plot(inputs.runs, windows=windows_of(inputs.res),
                           quantile=cfg.slip_quantile, window=cfg.slip_window)


def tracer_tracks_figure(inputs):
    """Fig. 6: the largest size with tracers, its lowest seed."""
    runs = inputs.recorded("tracer_x", "tracer_x0")
    D = max(r.D for r in runs)
    return tracer_tracks_plot(_lowest_seed([r for r in runs if r.D == D]))


def _needs_ensemble(inputs):
    if not inputs.ensemble:
        raise SkipFigure("needs two or more runs of a size")


def lambda_eff_figure(inputs):
    _needs_ensemble(inputs)
    return lambda_eff_plot(inputs.res, colors=inputs.colors)


def residual_acf_figure(inputs):
    _needs_ensemble(inputs)
    return residual_acf_plot(inputs.res, colors=inputs.colors)


def interface_figure(inputs):
    inputs.recorded("interface_y")
    return interface_plot(inputs.res)


def displacement_field_figure(inputs):
    inputs.recorded("tracer_x")
    return displacement_field_plot(inputs.res)
