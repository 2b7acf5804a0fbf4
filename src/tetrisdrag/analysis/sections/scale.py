"""The scale study as a registered study: its design, its section, figures and page."""

from __future__ import annotations

from ..designs import scale_sweeps
from ..scale import ScaleSection, scale_study
from ..scale_text import scale_summary
from ..study import Figure, Intervals, Study


def _figure(stem, caption, draw):
    return Figure(stem, caption + " Each ensemble resampled on its own",
                  f"tetrisdrag.plot.scale:{draw}",
                  intervals=(Intervals("bands and error bars", method="percentile"),))


#: Sizes to D = 128 at H0 = 25 D and 50 D, starts to H0 = 6400, the width check, and the
#: column above the object; analysed from whatever of it has finished.
SCALE = Study(
    "scale", "the scale study", lambda ctx: scale_study(ctx.selection.finished, ctx.cfg),
    design=lambda W: scale_sweeps(), summary=scale_summary, result=ScaleSection,
    figures=(
        _figure("scale_fss", "F/D^2 against z/D per size for H0 = 25 D and 50 D (bands: "
                "intervals of the mean; dotted: a = 2), with the one-omega fit's limit y(z/D); below, the "
                "exponent a of F ~ D^a between consecutive sizes (2 where F/D^2 collapses).",
                "fss_plot"),
        _figure("scale_history", "per size, <F>(z) from each start H0; F/z^lambda against "
                "z/z0 with lambda from the slope across starts; lambda_eff at fixed z/z0 "
                "per start.", "history_plot"),
        _figure("scale_column", "the column above the object per size and start: its "
                "packing fraction and surface heave against depth, and <F> against the "
                "heave at the tabulated depths.", "column_plot"),
        _figure("scale_width", "F at twice the width over F at the width, less 1, at "
                "fixed depths, per width-check design (flagged where it excludes 0 and "
                "exceeds the agreement tolerance).", "width_plot")))
