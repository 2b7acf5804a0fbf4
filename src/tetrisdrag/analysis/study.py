"""What a study is: one registered object from the ensemble it needs to its figures.

A :class:`Study` carries one ``key``, used at every layer: the field of
:class:`~.results.AnalysisResults` (and of ``analysis.json``) its
``compute`` fills, the label of its progress line, the owner of its claims
(each claim decides on the study's section) and of its figures (each with
its caption). ``design`` builds the sweeps the study needs from a preset's
sizing, so that ``reproduce``'s presets are assembled from the registry
(:data:`tetrisdrag.analysis.registry.STUDIES`).

Figures are named by the drawing function's import path
(``"tetrisdrag.plot.studies:speed_plot"``), resolved by the plot layer: the
analysis never imports the plotting code.

Examples
--------
>>> from tetrisdrag.analysis.study import Figure, Study
>>> count = Study("n_primary", "primary runs", lambda ctx: {"n": len(ctx.primary)},
...               figures=(Figure("n_primary", "the number of primary runs",
...                               "mypackage.plots:n_primary_plot"),))
>>> count.key, count.figures[0].caption
('n_primary', 'the number of primary runs')
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Figure:
    """One figure of a study.

    The plot layer resolves ``draw`` when it draws
    (:func:`~tetrisdrag.plot.figures.make_figures`).

    Attributes
    ----------
    stem : str
        The file name without suffix.
    caption : str
        The report's caption.
    draw : str
        ``"module:function"`` of the drawing function.
    on : {"section", "inputs"}
        What the function takes: the study's section (a dict of plain values,
        as computed or read back from ``analysis.json``), or the
        :class:`~tetrisdrag.plot.figures.FigureInputs` (results, runs, config)
        for the figures that also draw single runs.
    """

    stem: str
    caption: str
    draw: str
    on: str = "section"


@dataclass(frozen=True)
class Study:
    """A study: its key, its computation, its claims, its figures, its ensemble.

    Attributes
    ----------
    key : str
        The one name of the study (results field, section of ``analysis.json``).
    label : str
        Its progress line, and how the notes name it.
    compute : callable or None
        ``compute(ctx)`` of a :class:`~.sections.context.Context`: the section
        as a dict of plain values, or ``None`` where the runs hold no
        ensemble for it. None for a study that only designs runs other
        studies read (it has no section).
    claims : tuple of Claim
        Decided on this study's section, in the order of the claims table.
    figures : tuple of Figure
    design : callable, optional
        ``design(W=..., **sizing)``: the sweeps ``(name, base, grid, seeds,
        options)`` the study needs, sized by a preset (whose width ``W`` a
        sizing may replace).
    empty_note : bool
        Whether a missing section is noted (the studies whose ensemble is an
        addition to the primary sweep).
    summary : callable, optional
        ``summary(section)``: the Markdown of the study's results for the
        report (for a study whose results are more than claim rows).
    """

    key: str
    label: str
    compute: Callable | None
    claims: tuple = ()
    figures: tuple = ()
    design: Callable | None = None
    empty_note: bool = False
    summary: Callable | None = None

    def sweeps(self, W: int, sizing: dict | None) -> tuple:
        """The sweeps of this study at width ``W`` (unless ``sizing`` sets its own) for a
        preset's ``sizing``; none without one."""
        if self.design is None or sizing is None:
            return ()
        return tuple(self.design(**{"W": W, **sizing}))
