"""What a study is: one registered object from the ensemble it needs to its figures.

A :class:`Study` carries one ``key``, used at every layer: the field of
:class:`~.results.AnalysisResults` (and of ``analysis.json``) its
``compute`` fills, the label of its progress line, the owner of its claims
(each claim decides on the study's section) and of its figures (each with
its caption). ``design`` builds the sweeps the study needs from a preset's
sizing, so that ``reproduce``'s presets are assembled from the registry
(:data:`tetrisdrag.analysis.registry.STUDIES`).

A figure's caption states what its error bars and bands are: its
:class:`Intervals` (a bootstrap over runs at a level of the
:class:`~.config.AnalysisConfig`, by the config's interval kind or the one
its analysis always uses), or a sentence for a figure that draws no
interval; :meth:`Figure.caption_for` writes it from the config the analysis
used.

Figures are named by the drawing function's import path
(``"tetrisdrag.plot.studies:speed_plot"``), resolved by the plot layer: the
analysis never imports the plotting code.

Examples
--------
>>> from dataclasses import dataclass
>>> from tetrisdrag.analysis.section import Section
>>> from tetrisdrag.analysis.study import Figure, Study
>>> @dataclass(frozen=True, kw_only=True)
... class Count(Section):
...     n: int
>>> count = Study("n_primary", "primary runs", lambda ctx: Count(n=len(ctx.primary)),
...               figures=(Figure("n_primary", "the number of primary runs",
...                               "mypackage.plots:n_primary_plot",
...                               intervals="counts, no intervals"),), result=Count)
>>> count.key, count.figures[0].caption_for()
('n_primary', 'the number of primary runs; counts, no intervals.')
>>> from tetrisdrag.analysis.config import AnalysisConfig
>>> Figure("f", "<F>(z)", "m:f", intervals=(Intervals("bands"),)).caption_for(
...     AnalysisConfig(level=0.9, interval="BCa"))
'<F>(z); bands: 90 % BCa bootstrap over runs.'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .config import AnalysisConfig
from .stats import METHODS, interval_phrase

#: ``Intervals.method`` of intervals formed by the config's interval kind.
CONFIG_METHOD = "config"


@dataclass(frozen=True)
class Intervals:
    """One kind of interval a figure draws, as its caption states it.

    Attributes
    ----------
    what : str
        What shows them: ``"bands"``, ``"error bars"``, ``"intervals"``
        (in a legend or title).
    over : str
        What the bootstrap resamples: ``"runs"``, or ``"seeds"`` where the
        groups share their seeds and are resampled together.
    level : {"level", "band_level"}
        The :class:`~.config.AnalysisConfig` field that sets their level.
    method : {"config", "percentile", "BCa"}
        ``"config"``: the config's ``interval`` kind; otherwise the one the
        analysis forms these intervals by whatever the config says.
    """

    what: str = "intervals"
    over: str = "runs"
    level: str = "level"
    method: str = CONFIG_METHOD

    def __post_init__(self):
        if self.level not in ("level", "band_level"):
            raise ValueError(f"Intervals.level names a config level, got {self.level!r}")
        if self.method != CONFIG_METHOD and self.method not in METHODS:
            raise ValueError(f"Intervals.method is {CONFIG_METHOD!r} or one of "
                             f"{', '.join(METHODS)}, got {self.method!r}")

    def phrase(self, cfg: AnalysisConfig) -> str:
        """The caption's phrase for these intervals under ``cfg``."""
        method = cfg.interval if self.method == CONFIG_METHOD else self.method
        return interval_phrase(getattr(cfg, self.level), method, self.over, self.what)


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
    intervals : tuple of (Intervals or str), or str
        What its bars and bands are: each bootstrap interval it draws (an
        :class:`Intervals`), and in words what is not one ("one run, no
        intervals", "bands: +-1 standard error over runs"). Every registered
        figure declares them. A ``{level}`` in the caption is the config's
        level (a white-noise band's, say).
    """

    stem: str
    caption: str
    draw: str
    on: str = "section"
    intervals: tuple | str = ()

    def caption_for(self, cfg: AnalysisConfig | None = None) -> str:
        """The caption with what its intervals are under ``cfg`` (default: the default
        config): the caption the report and the docs print."""
        cfg = AnalysisConfig() if cfg is None else cfg
        caption = self.caption.replace("{level}", f"{100 * cfg.level:g} %")
        said = "; ".join(self.interval_phrases(cfg))
        return f"{caption}; {said}." if said else caption

    def interval_phrases(self, cfg: AnalysisConfig) -> list[str]:
        """What each of its bars and bands is under ``cfg``, as the caption says it."""
        items = (self.intervals,) if isinstance(self.intervals, str) else self.intervals
        return [i if isinstance(i, str) else i.phrase(cfg) for i in items]


def paper_figure(stem: str, caption: str, draw: str, intervals) -> Figure:
    """A figure drawn from the analysis and the runs (``on="inputs"``) by the function
    ``draw`` of :mod:`tetrisdrag.plot.paper`, the home of the paper's figures."""
    return Figure(stem, caption, f"tetrisdrag.plot.paper:{draw}", "inputs", intervals=intervals)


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
        (a ``result``), or ``None`` where the runs hold no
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
    result : type, optional
        The :class:`~.section.Section` subclass ``compute`` returns, by which
        a section read back from ``analysis.json`` is rebuilt.
    """

    key: str
    label: str
    compute: Callable | None
    claims: tuple = ()
    figures: tuple = ()
    design: Callable | None = None
    empty_note: bool = False
    summary: Callable | None = None
    result: type | None = None

    def sweeps(self, W: int, sizing: dict | None) -> tuple:
        """The sweeps of this study at width ``W`` (unless ``sizing`` sets its own) for a
        preset's ``sizing``; none without one."""
        if self.design is None or sizing is None:
            return ()
        return tuple(self.design(**{"W": W, **sizing}))
