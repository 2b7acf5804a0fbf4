"""Publication figures from results files, in the style of the paper's Figs. 2-6.

Every plotting function takes the data and an optional ``ax`` and returns
the :class:`~matplotlib.axes.Axes` it drew on (a :class:`~matplotlib.figure.Figure`
for the multi-panel :func:`snapshot_panels`). ``runs`` is a results
:class:`xarray.Dataset` (from :func:`tetrisdrag.io.read_results`), a path to a
results file, an :class:`~tetrisdrag.analysis.Run`, or a list of them.
Without ``ax`` each function draws on a new bare :class:`~matplotlib.figure.Figure`
(no pyplot: nothing to close). :func:`make_figures` writes them all from a
directory of results files.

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
>>> ax = collapse_plot([read_results(p) for p in files])  # doctest: +SKIP
"""

from __future__ import annotations

import logging
import warnings
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from ..analysis import by_size
from ..analysis.selection import select_runs
from ..model import TetrisError
from .bed import snapshot_panels
from .fluctuations import fluctuations_plot, residual_acf_plot, stick_slip_plot
from .force import collapse_plot, force_vs_depth, lambda_eff_plot
from .interface import interface_plot
from .style import STYLE, as_runs, save_figure, size_colors, styled, with_extras
from .tracers import displacement_field_plot, tracer_tracks_plot

log = logging.getLogger(__name__)

FIGURES = ("fig2_snapshots", "fig3_force_collapse", "fig3_collapse_effective",
           "fig4_fluctuations", "fig5_stick_slip", "fig6_tracer_tracks", "lambda_eff",
           "interface", "residual_acf", "displacement_field")

RESULTS_SUFFIXES = (".nc", ".h5")


class NoResultsError(TetrisError, ValueError):
    """No readable results file where :func:`make_figures` was pointed."""


def find_results(directory) -> list[Path]:
    """Candidate results files in ``directory``: ``*.nc`` and ``*.h5``, not hidden, sorted."""
    d = Path(directory)
    return sorted(p for p in d.iterdir()
                  if p.suffix in RESULTS_SUFFIXES and p.is_file() and not p.name.startswith("."))


def _primary(results) -> list:
    """The primary runs of ``results`` by the analysis's one selection rule
    (:mod:`tetrisdrag.analysis.selection`); what it leaves out is logged."""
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
    return sel.primary


def windows_of(res) -> dict:
    """``{D: (z_lo, z_hi) or None}``: the depth windows of analysis results."""
    return {int(D): None if w["z"] is None else tuple(w["z"])
            for D, w in res.ensemble["window"].items()}


def make_figures(results, out_dir, formats=("png", "pdf"), *, dpi: int | None = None,
                 snapshot: bool = True, effective: bool = True, n_boot: int = 200,
                 snapshot_step: int | None = None, windows: dict | None = None) -> list[Path]:
    """Every figure the results support, as ``{stem}.{fmt}`` files in ``out_dir``.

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
        Bootstrap resamples for bands and intervals.
    windows : dict, optional
        ``{D: (z_lo, z_hi) or None}``, the analysis's depth windows
        (:func:`windows_of` of its results): Fig. 5 then draws the slips the
        stick-slip claim counts. Default: each size's default window.

    Returns
    -------
    list of Path
        The files written, in :data:`FIGURES` order. Figures whose data are
        missing (extras not recorded, too few runs or sizes) are skipped with
        a logged warning. With Fig. 2, the caption goes to ``fig2_snapshots.txt``
        (not in the list).

    Raises
    ------
    NoResultsError
        If there is no readable results file.
    """
    from ..io import atomic_write, params_from_results
    datasets = _primary(results)
    runs = as_runs(datasets)
    sizes = sorted({r.D for r in runs})
    groups = by_size(runs)
    colors = size_colors(sizes)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ensemble = [g for g in groups.values() if len(g) >= 2]

    def single(fn):
        def make():
            ax = fn()
            return ax.figure
        return make

    def fig2():
        D = sizes[0]
        pick = min((ds for ds in datasets if int(ds.attrs["D"]) == D),
                   key=lambda ds: int(ds.attrs["seed"]))
        params = params_from_results(pick)
        n = int(pick.attrs["n_steps"])
        k = n // 3 if snapshot_step is None else snapshot_step
        fig = snapshot_panels(params, k)
        with atomic_write(out / "fig2_snapshots.txt") as tmp:
            tmp.write_text(fig.caption + "\n")
        return fig

    @styled
    def fig3():
        two = len(sizes) >= 2
        fig = Figure(figsize=(9.6 if two else 4.8, 3.8), layout="constrained")
        axes = fig.subplots(1, 2 if two else 1, squeeze=False)[0]
        force_vs_depth(runs, axes[0], colors=colors)
        axes[0].set_title("(a) raw data")
        if two:
            collapse_plot(runs, axes[1], colors=colors)
            axes[1].set_title("(b) " + axes[1].get_title())
        else:
            log.warning("fig3_force_collapse: one size only (D = %d), no collapse panel",
                        sizes[0])
        return fig

    def fig4():
        D = sizes[-1]
        run = min(groups[D], key=lambda r: r.seed if r.seed is not None else 0)
        return fluctuations_plot(run, ensemble=groups[D]).figure

    def fig6():
        with_tr = with_extras(runs, "tracer_x", "tracer_x0")
        D = max(r.D for r in with_tr)
        run = min((r for r in with_tr if r.D == D),
                  key=lambda r: r.seed if r.seed is not None else 0)
        return tracer_tracks_plot(run).figure

    has = {name: any(name in r.extras for r in runs)
           for name in ("wake_void", "tracer_x", "interface_y")}
    plan = [
        ("fig2_snapshots", snapshot, "not asked for (snapshot=False)", fig2),
        ("fig3_force_collapse", True, "", fig3),
        ("fig3_collapse_effective", effective and len(sizes) >= 2,
         "needs two or more sizes" if effective else "not asked for (effective=False)",
         single(lambda: collapse_plot(runs, effective=True, n_boot=n_boot, colors=colors))),
        ("fig4_fluctuations", True, "", fig4),
        ("fig5_stick_slip", has["wake_void"],
         "no results file records wake_void (record it with --wake / RunSpec(wake=True))",
         single(lambda: stick_slip_plot(runs, windows=windows))),
        ("fig6_tracer_tracks", has["tracer_x"],
         "no results file records tracers (--tracers NXxNY / RunSpec(tracers=(nx, ny)))", fig6),
        ("lambda_eff", bool(ensemble), "needs two or more runs of a size",
         single(lambda: lambda_eff_plot([r for g in ensemble for r in g], n_boot=n_boot,
                                        colors=colors))),
        ("interface", has["interface_y"],
         "no results file records interface_y (--interface / RunSpec(interface=True))",
         single(lambda: interface_plot(runs))),
        ("residual_acf", bool(ensemble), "needs two or more runs of a size",
         single(lambda: residual_acf_plot([r for g in ensemble for r in g], colors=colors))),
        ("displacement_field", has["tracer_x"],
         "no results file records tracers (--tracers NXxNY / RunSpec(tracers=(nx, ny)))",
         single(lambda: displacement_field_plot(runs))),
    ]
    paths = []
    for stem, ok, why, make in plan:
        if not ok:
            log.warning("skipped %s: %s", stem, why)
            continue
        try:
            with mpl.rc_context(STYLE["rc"]):
                fig = make()
        except (ValueError, KeyError, IndexError, RuntimeError, np.linalg.LinAlgError) as e:
            log.warning("skipped %s: the data do not support it (%s: %s)", stem,
                        type(e).__name__, e)
            continue
        written = save_figure(fig, out / stem, formats, dpi)
        log.info("wrote %s", ", ".join(p.name for p in written))
        paths += written
    return paths
