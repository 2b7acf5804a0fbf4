"""The viewer's Bokeh pieces, shared by the live server and the exported page.

The bed is one ``image`` glyph of colour codes (:mod:`tetrisdrag.plot.frames`)
mapped through a 256-colour palette, so a million dimers cost one image, not
a million shapes; the browser zooms and pans it. Beside it, the force and the
wake void against z, with a marker at the current step.
"""

from __future__ import annotations

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import (ColumnDataSource, CustomJS, Div, LinearColorMapper, Range1d, Slider, Span,
                          Toggle)
from bokeh.plotting import figure

from ..plot.frames import PALETTE

#: The bed's frame at most this many pixels wide and high at first (then zoom and pan).
BED_MAX_W, BED_MAX_H = 960, 640

#: Names the tests and callbacks find the models by.
BED, STEP, PLAY, TITLE = "bed", "step", "play", "title"

COLOR_MAPPER_ARGS = dict(palette=["#%02x%02x%02x" % tuple(c) for c in PALETTE],
                         low=-0.5, high=255.5)


def bed_scale(window) -> int:
    """Whole screen pixels per lattice unit at first: the image maps onto the canvas exactly."""
    x0, x1, y0, y1 = window
    return max(1, min(BED_MAX_W // (x1 - x0), BED_MAX_H // (y1 - y0 + 1)))


def bed_figure(window, centre):
    """The bed's figure and its (empty) image source; the view starts centred on ``centre``.

    Parameters
    ----------
    window : tuple of int
        ``(x0, x1, y0, y1)``: the lattice window the bed may show
        (:func:`tetrisdrag.plot.frames.window`).
    centre : tuple of float
        Lattice coordinates to centre the first view on when the window is
        larger than the frame.

    Returns
    -------
    fig : bokeh Figure
    source : ColumnDataSource
        Fill it with :func:`image_columns`.
    """
    x0, x1, y0, y1 = window
    s = bed_scale(window)
    cols, rows = x1 - x0, y1 - y0 + 1
    w, h = min(cols * s, BED_MAX_W), min(rows * s, BED_MAX_H)
    left = float(np.clip(centre[0] - w / s / 2, x0 - 0.5, x1 - 0.5 - w / s))
    bottom = float(np.clip(centre[1] - h / s / 2, y0 - 1, y1 - h / s))
    fig = figure(name=BED, frame_width=w, frame_height=h, match_aspect=True,
                 x_range=Range1d(left, left + w / s), y_range=Range1d(bottom, bottom + h / s),
                 tools="pan,wheel_zoom,box_zoom,reset,save", active_scroll="wheel_zoom",
                 x_axis_label="x (column)", y_axis_label="y (row)", toolbar_location="above",
                 output_backend="canvas")
    fig.grid.visible = False
    fig.axis.major_tick_in = fig.axis.minor_tick_in = 0  # nothing of the axes over the bed
    source = ColumnDataSource({k: [] for k in ("image", "x", "y", "dw", "dh")})
    fig.image(image="image", x="x", y="y", dw="dw", dh="dh", source=source,
              color_mapper=LinearColorMapper(**COLOR_MAPPER_ARGS))
    return fig, source


def image_columns(image, window, step=1) -> dict:
    """The image source's data: ``image`` (codes over ``window``, every ``step``-th pixel
    pooled, :func:`tetrisdrag.plot.frames.downsample`) placed where ``window`` is."""
    x0, _, y0, _ = window
    rows, cols = image.shape
    return {"image": [image], "x": [x0 - 0.5], "y": [y0 - 1.0], "dw": [cols * step],
            "dh": [rows * step]}


def curve_figures(z, F, wake, k):
    """The force and the wake void against z, with a Span and a dot at step ``k``.

    Returns
    -------
    figures : list of bokeh Figure
    marker : dict
        ``"span"`` (one Span per figure) and ``"dot"`` (a ColumnDataSource
        with ``z, F, wake`` of the current step) to move with the slider.
    """
    dot = ColumnDataSource({"z": [z[k]], "F": [F[k]], "wake": [wake[k]]})
    spans, figs = [], []
    xr = Range1d(float(z.max()) + 1, float(z.min()) - 1)  # the object rises: z falls to the right
    for name, y, label in (("force", F, "force F (dimers lifted)"),
                           ("wake", wake, "wake void (free sites)")):
        f = figure(name=name, width=420, height=250, x_range=xr, x_axis_label="depth z (rows)",
                   y_axis_label=label, tools="pan,wheel_zoom,reset,tap", toolbar_location="above")
        f.line(z, y, color="#333333")
        f.scatter("z", "F" if name == "force" else "wake", source=dot, size=9, color="#d62728")
        span = Span(location=float(z[k]), dimension="height", line_color="#d62728",
                    line_dash="dashed")
        f.add_layout(span)
        spans.append(span)
        figs.append(f)
    return figs, {"span": spans, "dot": dot}


def controls(n_steps, k):
    """The step slider (the number of the step just made, from 0) and play/pause."""
    slider = Slider(name=STEP, start=0, end=max(n_steps - 1, 1), value=k, step=1,
                    title="step k", width=600, disabled=n_steps < 2)
    play = Toggle(name=PLAY, label="► play", button_type="success", width=90)
    play.js_on_change("active", CustomJS(code="cb_obj.label = cb_obj.active ? '❚❚ pause' : "
                                              "'► play'"))
    return slider, play


def title_div(label, k, z, F):
    return Div(name=TITLE, text=title_text(label, k, z, F), width=900)


def title_text(label, k, z, F) -> str:
    return f"<b>{label}</b> &nbsp; after step k = {k}: depth z = {z:.1f}, force F = {F}"


def legend_div(mode) -> Div:
    """What the colours mean in ``mode``, in words (no colour swatches: only the bed is coloured)."""
    text = {"lifted": "red: leans left; blue: leans right; green: lifted in this step; "
                      "orange: moved in this step's relaxation; black: the object",
            "orientation": "red: leans left; blue: leans right; black: the object",
            "displacement": "distance from the position after settling, log(1 + d) / "
                            "log(1 + h_s), dark blue (0) to yellow; black: the object",
            "tracers": "pale red / blue: leaning left / right; black lines: tracer tracks "
                       "so far; black: the object"}[mode]
    return Div(text=f"<small>{text}; white: free sites</small>", width=420)


def assemble(title, legend, slider, play, bed, curves, controls=(), notes=()):
    """The page: the title, the controls, the bed, and beside it the curves and the notes."""
    return column(title, row(play, slider, *controls), row(bed, column(*curves, legend, *notes)))
