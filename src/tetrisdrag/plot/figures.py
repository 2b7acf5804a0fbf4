"""Every registered figure from results files, in the style of the paper's Figs. 2-6.

Each study of the registry (:data:`tetrisdrag.analysis.registry.STUDIES`)
names its figures and their captions; :func:`make_figures` draws each one
the results support, so ``tetrisdrag figures`` and ``reproduce`` draw the
same set. The claims' figures draw what
:func:`~tetrisdrag.analysis.report.analyze` computed, an
:class:`~tetrisdrag.analysis.AnalysisResults`, so that a figure and the claim
it illustrates show the same numbers; the pictures of single runs (Figs. 2,
4, 6) take the primary runs (:mod:`.paper`). The drawing functions take
their data and an optional ``ax`` and return what they drew on; without
``ax`` each draws on a new bare :class:`~matplotlib.figure.Figure` (no pyplot:
nothing to close).

========================  =====================================================
:func:`snapshot_panels`   Fig. 2: lifted cluster, relaxation, next lift
:func:`force_vs_depth`    Fig. 3 left: ``<F>(z)`` per size, standard-error bands
:func:`collapse_plot`     Fig. 3 right: ``F/D^a`` vs ``z/D^b``, log-log
:func:`fluctuations_plot` Fig. 4: ``dF/F`` between consecutive steps of one run
:func:`stick_slip_plot`   Fig. 5: force and wake void around the largest slip
:func:`tracer_tracks_plot` Fig. 6: tracer tracks around the object's path
:func:`lambda_eff_plot`   local exponent ``dln<F>/dln z`` vs ``z/D``
:func:`interface_plot`    interface ``z_I(r)`` with poweroid fits
:func:`residual_acf_plot` autocorrelation of force residuals
:func:`displacement_field_plot` mean tracer displacement on a coarse grid
========================  =====================================================

Examples
--------
>>> from tetrisdrag.plot.figures import make_figures, collapse_plot
>>> paths = make_figures("results/", "figures/")          # doctest: +SKIP
>>> ax = collapse_plot(analyze(load_results("results/")))  # doctest: +SKIP
"""

from __future__ import annotations

import importlib
import logging
import warnings
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from ..analysis.registry import STUDIES
from ..analysis.registry import figures as registered_figures
from ..analysis.report import analyze
from ..analysis.results import AnalysisResults
from ..analysis.selection import select_runs
from ..model import TetrisError
from .bed import snapshot_panels
from .fluctuations import fluctuations_plot, residual_acf_plot, stick_slip_plot
from .force import collapse_plot, force_vs_depth, lambda_eff_plot
from .inputs import FigureInputs, SkipFigure
from .interface import interface_plot
from .paper import windows_of
from .style import STYLE, save_figure
from .tracers import displacement_field_plot, tracer_tracks_plot

__all__ = ["FIGURES", "NoResultsError", "collapse_plot", "displacement_field_plot", "draw_study",
           "find_results", "fluctuations_plot", "force_vs_depth", "interface_plot",
           "lambda_eff_plot", "make_figures", "residual_acf_plot", "snapshot_panels",
           "stick_slip_plot", "tracer_tracks_plot", "windows_of"]

log = logging.getLogger(__name__)

#: The stems of every registered figure, in registry order.
FIGURES = tuple(f.stem for _, f in registered_figures(STUDIES))

RESULTS_SUFFIXES = (".nc", ".h5")


class NoResultsError(TetrisError, ValueError):
    """No readable results file where :func:`make_figures` was pointed."""


def find_results(directory) -> list[Path]:
    """Candidate results files in ``directory``: ``*.nc`` and ``*.h5``, not hidden, sorted."""
    d = Path(directory)
    return sorted(p for p in d.iterdir()
                  if p.suffix in RESULTS_SUFFIXES and p.is_file() and not p.name.startswith("."))


def _select(results):
    """The :class:`~tetrisdrag.analysis.selection.Selection` of ``results`` by the
    analysis's one rule; what the figures leave out is logged."""
    if isinstance(results, (str, Path)) and not Path(results).is_dir():
        raise NoResultsError(f"{results}: not a directory of results files")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            sel = select_runs(results)
        except ValueError as e:
            raise NoResultsError(f"{results}: no tetrisdrag results files (*.nc, *.h5) to plot"
                                 if isinstance(results, (str, Path)) else
                                 f"no tetrisdrag results to plot ({e})") from None
    for w in caught:
        log.warning("%s", w.message)
    for note in sel.notes:
        log.warning("%s", note)
    others = sel.n_runs - len(sel.primary)
    if others:
        log.warning("plotting the primary fill height H0 = %d; %d run(s) at other fill "
                    "heights are not plotted", sel.primary_H0, others)
    return sel


def _analysis(sel, analysis, n_boot, studies) -> AnalysisResults:
    """The analysis the figures draw: the one given, or that of every finished run (the
    studies find their ensembles among them; every fill height checks the windows)."""
    if analysis is None:
        return analyze(sel.finished, n_boot=n_boot, studies=studies)
    return AnalysisResults.from_dict(analysis) if isinstance(analysis, dict) else analysis


def make_figures(results, out_dir, formats=("png", "pdf"), *, dpi: int | None = None,
                 snapshot: bool = True, effective: bool = True, n_boot: int = 200,
                 snapshot_step: int | None = None, analysis=None,
                 studies=None) -> list[Path]:
    """Every registered figure the results support, as ``{stem}.{fmt}`` files in ``out_dir``.

    Parameters
    ----------
    results : path or sequence
        A directory (its ``*.nc`` and ``*.h5`` files; files that are not
        tetrisdrag results, runs that stopped early and second copies of a
        run are ignored with a logged note), or a sequence of Datasets /
        results-file paths. The runs are selected as the analysis selects
        them (:func:`~tetrisdrag.analysis.selection.select_runs`): the
        primary fill height of the largest family, each run once.
    out_dir : path
        Created if needed.
    formats : sequence of str
        Matplotlib formats; 200 dpi (``dpi``) for the raster ones.
    snapshot : bool
        Draw Fig. 2: it reruns the smallest size present (the run of that
        size with the lowest seed, same parameters) to step ``snapshot_step``
        (default a third of its steps).
    effective : bool
        Also the effective-size collapse ``D + d0`` (needs 2 sizes).
    n_boot : int
        Bootstrap resamples of the analysis when it is run here.
    analysis : AnalysisResults or dict, optional
        The analysis of the same results (``analysis.json`` as a dict, or
        :func:`~tetrisdrag.analysis.report.analyze`'s return), which the
        claims' figures draw; default: :func:`analyze` them here with
        ``n_boot`` resamples.
    studies : sequence of Study, optional
        Whose figures to draw (default: the registry's).

    Returns
    -------
    list of Path
        The files written, in :data:`FIGURES` order (the registry's). Figures
        whose data are missing (extras not recorded, too few runs or sizes, a
        study's ensemble absent) are skipped with a logged warning. With
        Fig. 2, the caption goes to ``fig2_snapshots.txt`` (not in the list).

    Raises
    ------
    NoResultsError
        If there is no readable results file.
    """
    sel = _select(results)
    studies = STUDIES if studies is None else tuple(studies)
    res = _analysis(sel, analysis, n_boot, studies)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    inputs = FigureInputs(res, sel.primary, out, snapshot_step)
    skip = {"fig2_snapshots": None if snapshot else "not asked for (snapshot=False)",
            "fig3_collapse_effective": None if effective else "not asked for (effective=False)"}
    paths = []
    for study, spec in registered_figures(studies):
        fig = _draw(study, spec, inputs, skip.get(spec.stem))
        if fig is not None:
            written = save_figure(fig, out / spec.stem, formats, dpi)
            log.info("wrote %s", ", ".join(p.name for p in written))
            paths += written
    return paths


def _draw(study, spec, inputs, skip):
    """The figure ``spec`` of ``study``, or None with a logged reason."""
    section = inputs.res.read(study.key)
    if skip is None and spec.on == "section" and not section:
        skip = f"no {study.key} section in the analysis (no such ensemble among the runs)"
    if skip:
        log.warning("skipped %s: %s", spec.stem, skip)
        return None
    module, name = spec.draw.split(":")
    draw = getattr(importlib.import_module(module), name)
    try:
        with mpl.rc_context(STYLE["rc"]):
            # the section in the one form the claims read too (AnalysisResults.read)
            return _as_figure(draw(section if spec.on == "section" else inputs))
    except SkipFigure as e:
        log.warning("skipped %s: %s", spec.stem, e)
    except (ValueError, KeyError, IndexError, RuntimeError, np.linalg.LinAlgError) as e:
        log.warning("skipped %s: the data do not support it (%s: %s)", spec.stem,
                    type(e).__name__, e)
    return None


def _as_figure(drawn):
    """The Figure of what a drawing function returned (a Figure, an Axes or axes)."""
    if isinstance(drawn, (list, tuple)):
        drawn = drawn[0]
    return drawn if isinstance(drawn, Figure) else drawn.figure


def draw_study(study, analysis, out_dir, formats=("png",), dpi: int | None = None) -> list:
    """The figures of ``study`` drawn from its section of ``analysis`` alone (no runs):
    ``[(path, caption)]`` of the PNGs (or first format) written, in its order, each caption
    stating its intervals under the analysis's config; a figure the section does not
    support is skipped with a logged reason."""
    res = AnalysisResults.from_dict(analysis) if isinstance(analysis, dict) else analysis
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    inputs = FigureInputs(res, [], out, None)
    written = []
    for spec in (f for f in study.figures if f.on == "section"):
        fig = _draw(study, spec, inputs, None)
        if fig is not None:
            written.append((save_figure(fig, out / spec.stem, formats, dpi)[0],
                            spec.caption_for(inputs.cfg)))
    return written
