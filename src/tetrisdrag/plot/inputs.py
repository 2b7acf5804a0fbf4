"""What a registered figure is drawn from, and how it says it cannot be drawn."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ..model import TetrisError


class SkipFigure(TetrisError):
    """The results do not support a figure; the message says what it needs."""


@dataclass(frozen=True)
class FigureInputs:
    """The data of one call of :func:`~tetrisdrag.plot.figures.make_figures`.

    Attributes
    ----------
    res : AnalysisResults
        The analysis the claims' figures draw.
    datasets : list of Run or Dataset
        The primary runs (the selection of the analysis).
    out : Path
        The output directory (Fig. 2 writes its caption beside it).
    snapshot_step : int or None
        The step of Fig. 2 (default a third of the run).
    """

    res: object
    datasets: list
    out: object
    snapshot_step: int | None = None

    @cached_property
    def runs(self) -> list:
        from .style import as_runs
        return as_runs(self.datasets)

    @cached_property
    def groups(self) -> dict:
        from ..analysis import by_size
        return by_size(self.runs)

    @property
    def sizes(self) -> list[int]:
        return list(self.groups)

    @cached_property
    def colors(self) -> dict:
        from .style import size_colors
        return size_colors(self.sizes)

    @cached_property
    def cfg(self):
        from ..analysis.config import AnalysisConfig
        return AnalysisConfig.from_dict(self.res.config)

    @property
    def ensemble(self) -> list:
        """The sizes' runs where a size has two or more."""
        return [g for g in self.groups.values() if len(g) >= 2]

    def recorded(self, *names) -> list:
        """The runs that record every extra in ``names``; SkipFigure if none does."""
        runs = [r for r in self.runs if all(n in r.extras for n in names)]
        if not runs:
            option = {"wake_void": "--wake / RunSpec(wake=True)",
                      "tracer_x": "--tracers NXxNY / RunSpec(tracers=(nx, ny))",
                      "interface_y": "--interface / RunSpec(interface=True)"}
            raise SkipFigure(f"no results file records {names[0]} (record it with "
                             f"{option.get(names[0], names[0])})")
        return runs
