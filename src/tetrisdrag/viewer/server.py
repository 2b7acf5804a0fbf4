"""The live viewer: a Bokeh server that draws any step of a replayed run on demand.

Each browser tab is a Bokeh session on one shared :class:`~tetrisdrag.replay.Replay`:
moving the slider asks the replay for that step (an in-memory checkpoint
and a few steps at most), paints the frame's codes and sends one image.
Slider moves that arrive while a frame is being made are merged, so the
page follows the latest one rather than a queue. The server serves the
page, BokehJS's own assets and the session's websocket, nothing else.
"""

from __future__ import annotations

import logging
import math
import socket

import numpy as np
from bokeh.events import MouseMove, RangesUpdate, Tap
from bokeh.models import ColumnDataSource, Div, Select

from ..model import FREE, NOT_A_SITE, OBJECT
from ..plot import frames as fr
from . import layout

#: The largest websocket message a page may send.  A page sends only its
#: controls' changes and pointer events, a few kB; the images go the other way.
MAX_MESSAGE_BYTES = 1 << 24

#: Milliseconds between frames while playing.
PLAY_INTERVAL_MS = 120

#: The image sent reaches this fraction of the view beyond each edge, so a short pan
#: needs no new image (and a longer one, a new image when it ends).
PAN_MARGIN = 0.25


class Session:
    """The document of one browser tab, kept in step with its slider.

    Parameters
    ----------
    doc : bokeh.document.Document
    run : tetrisdrag.replay.Run
    mode : str
        The first colour mode.
    crop : "full", "auto" or tuple
        The part of the lattice the image covers (``"full"``: all of it).
    """

    def __init__(self, doc, run, mode, crop="full"):
        self.doc, self.run, self.replay = doc, run, run.replay
        self.mode, self.crop = mode, crop
        rec = self.replay.records
        self.k = 0
        self._target, self._scheduled, self._grid = 0, False, None
        self.frame = self.replay.at(1)
        self.window = fr.window(self.replay, self.frame.state, crop)
        st = self.frame.state
        self.bed, self.image = layout.bed_figure(self.window, (st.xc, st.yc))
        xr, yr = self.bed.x_range, self.bed.y_range
        self._view = (xr.start, xr.end, yr.start, yr.end)
        self._shown = None
        self._paint()
        self.tracks = ColumnDataSource({"xs": [], "ys": []})
        self.bed.multi_line("xs", "ys", source=self.tracks, color="black", line_width=1.5)
        self.curves, self.marker = layout.curve_figures(rec["z"], rec["F"],
                                                        self.replay.wake_void, 0)
        self.slider, self.play = layout.controls(self.replay.n_steps, 0)
        modes = [m for m in fr.MODES if m != "tracers" or run.tracks is not None]
        self.select = Select(name="color", title="colour", value=mode, options=modes, width=160)
        self.title = layout.title_div(run.label, 0, rec["z"][0], rec["F"][0])
        self.info = Div(name="info", text="<small>hover over the bed: a dimer's id, position "
                                          "and moves</small>", width=420)
        self.legend = layout.legend_div(mode)
        self.slider.on_change("value", self._on_slider)
        self.select.on_change("value", self._on_mode)
        self.bed.on_event(MouseMove, self._on_hover)
        self.bed.on_event(RangesUpdate, self._on_ranges)
        for f in self.curves:
            f.on_event(Tap, self._on_tap)
        self._update_tracks()
        doc.add_root(layout.assemble(self.title, self.legend, self.slider, self.play, self.bed,
                                     self.curves, controls=(self.select,), notes=(self.info,)))
        doc.title = f"tetrisdrag view: {run.label}"
        doc.add_periodic_callback(self._tick, PLAY_INTERVAL_MS)

    # -- painting ----------------------------------------------------------------

    def _paint(self):
        """Send the visible part of the bed, with a margin for panning, at about one image
        pixel per screen pixel: a zoomed-out view of a huge bed stays a small image."""
        window, step = self._view_window()
        codes = fr.downsample(fr.frame_image(self.frame, self.mode, self.replay, window), step)
        self.image.data = layout.image_columns(codes, window, step)
        self._shown = (window, step)

    def _view_window(self):
        vx0, vx1, vy0, vy1 = self._view
        X0, X1, Y0, Y1 = self.window
        # Whole lattice units per screen pixel (1 while zoomed in): blocks of step x step.
        step = max(1, int((vx1 - vx0) / self.bed.frame_width),
                   int((vy1 - vy0) / self.bed.frame_height))
        mx, my = (vx1 - vx0) * PAN_MARGIN, (vy1 - vy0) * PAN_MARGIN
        # On the step grid from the window's corner, so a pan keeps every block in place.
        x0 = X0 + max(0, math.floor(vx0 - mx + 0.5) - X0) // step * step
        y0 = Y0 + max(0, math.floor(vy0 - my) + 1 - Y0) // step * step
        x1 = min(X1, math.ceil(vx1 + mx + 0.5))
        y1 = min(Y1, math.ceil(vy1 + my))
        return (x0, max(x1, x0 + step), y0, max(y1, y0 + step)), step

    def _on_ranges(self, event):
        self._view = (event.x0, event.x1, event.y0, event.y1)
        window, step = self._view_window()
        if self._shown is not None:
            (sx0, sx1, sy0, sy1), shown_step = self._shown
            inside = (sx0 <= max(event.x0 + 0.5, self.window[0]) and
                      min(event.x1 + 0.5, self.window[1]) <= sx1 and
                      sy0 - 1 <= max(event.y0, self.window[2] - 1) and
                      min(event.y1, self.window[3]) <= sy1)
            if inside and step == shown_step:
                return
        self._paint()

    def _on_slider(self, attr, old, new):
        self._target = int(new)
        if not self._scheduled:
            self._scheduled = True
            self.doc.add_next_tick_callback(self._render)

    def _render(self):
        self._scheduled = False
        self.k = self._target
        self.frame = self.replay.at(self.k + 1)
        self._grid = None
        self.window = fr.window(self.replay, self.frame.state, self.crop)
        self._paint()
        rec = self.replay.records
        z, F = float(rec["z"][self.k]), int(rec["F"][self.k])
        for span in self.marker["span"]:
            span.location = z
        self.marker["dot"].data = {"z": [z], "F": [F], "wake": [int(self.replay.wake_void[self.k])]}
        self.title.text = layout.title_text(self.run.label, self.k, z, F)
        self._update_tracks()

    def _on_mode(self, attr, old, new):
        self.mode = new
        self.legend.text = layout.legend_div(new).text
        self._paint()
        self._update_tracks()

    def _update_tracks(self):
        if self.mode != "tracers":
            self.tracks.data = {"xs": [], "ys": []}
            return
        xs, ys = track_lines(self.run.tracks, self.k + 1, self.window[0], self.replay.params.W)
        self.tracks.data = {"xs": xs, "ys": ys}

    # -- interaction ---------------------------------------------------------------

    def _tick(self):
        if not self.play.active:
            return
        if self.slider.value >= self.slider.end:
            self.play.active = False
        else:
            self.slider.value = self.slider.value + 1

    def _on_tap(self, event):
        z = self.replay.records["z"]
        self.slider.value = int(np.argmin(np.abs(z - event.x)))

    def _on_hover(self, event):
        if event.x is None or event.y is None:
            return
        self.info.text = f"<small>{self.describe(event.x, event.y)}</small>"

    def describe(self, x: float, y: float) -> str:
        """What covers the pixel at lattice coordinates ``(x, y)``: a dimer's id, position and moves."""
        st = self.frame.state
        W = st.W
        col, j = int(np.floor(x + 0.5)), int(np.floor(y))
        site_y = j + ((col + j) & 1)  # the site of this column whose 1 x 2 cell holds the pixel
        if not 0 <= site_y < st.H:
            return f"({col}, {site_y}): outside the lattice"
        if self._grid is None:
            self._grid = st.occupancy()
        owner = int(self._grid[site_y, col % W])
        where = f"site ({col % W}, {site_y})"
        if owner == FREE:
            return f"{where}: free"
        if owner == OBJECT:
            return f"{where}: the object (centre ({st.xc}, {st.yc}))"
        if owner == NOT_A_SITE:
            return f"{where}: not a lattice site"
        f = self.frame
        dx = (int(st.x[owner]) - int(self.replay.x0[owner]) + W // 2) % W - W // 2
        dy = int(st.y[owner]) - int(self.replay.y0[owner])
        lean = "right" if st.s[owner] > 0 else "left"
        return (f"dimer {owner}: lower site ({st.x[owner]}, {st.y[owner]}), leans {lean}; "
                f"lifted in {f.n_lifted[owner]} steps and moved in {f.n_moved[owner]} "
                f"relaxations so far; moved by ({dx:+d}, {dy:+d}) since settling")


def track_lines(tracks, n_done, x0, W):
    """Tracer tracks over the first ``n_done`` steps as Bokeh multi_line data.

    Columns are shifted by multiples of ``W`` into the window starting at
    ``x0``; a jump across the periodic seam breaks the line (NaN).
    """
    tx, ty = tracks
    if n_done < 1:
        return [], []
    x = (x0 + (tx[:n_done] - x0) % W).astype(float)
    y = ty[:n_done].astype(float) + 0.5
    xs, ys = [], []
    for j in range(x.shape[1]):
        cx, cy = x[:, j], y[:, j]
        jump = np.nonzero(np.abs(np.diff(cx)) > W / 2)[0] + 1
        xs.append(np.insert(cx, jump, np.nan))
        ys.append(np.insert(cy, jump, np.nan))
    return xs, ys


def free_port(host: str) -> int:
    """A port free on ``host`` now (the OS picks it)."""
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


#: Bokeh's loggers of the messages a page sends that it cannot parse or apply.
#: Bokeh answers them by closing that page's connection and serves the others
#: on: they are the page's errors, not the server's, so they are kept at debug
#: level instead of filling the server's log with tracebacks.
PAGE_ERROR_LOGGERS = ("bokeh.server.views.ws", "bokeh.server.protocol_handler", "bokeh.protocol")


class _PageErrors(logging.Filter):
    """Demote a record of :data:`PAGE_ERROR_LOGGERS` to debug level."""

    def filter(self, record):
        record.levelno, record.levelname = logging.DEBUG, "DEBUG"
        return logging.getLogger(record.name).isEnabledFor(logging.DEBUG)


def _quiet_page_errors():
    for name in PAGE_ERROR_LOGGERS:
        logger = logging.getLogger(name)
        if not any(isinstance(f, _PageErrors) for f in logger.filters):
            logger.addFilter(_PageErrors())


def make_server(run, *, mode="lifted", host="127.0.0.1", port=0, crop="full"):
    """A started-not-yet Bokeh server for ``run`` on ``host:port`` (0: a free port).

    Returns
    -------
    bokeh.server.server.Server
        ``.port`` is the port bound; ``start()`` it, then run ``io_loop``.

    Raises
    ------
    OSError
        If the port is in use or the host cannot be bound.
    """
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.server.server import Server
    fr.check_mode(mode)
    port = port or free_port(host)
    app = Application(FunctionHandler(lambda doc: Session(doc, run, mode, crop)))
    origins = [f"{host}:{port}"] + ([f"localhost:{port}"] if host == "127.0.0.1" else [])
    _quiet_page_errors()
    # No extra_patterns, no static directory of ours: only the app, BokehJS and the websocket.
    return Server({"/": app}, address=host, port=port, allow_websocket_origin=origins,
                  websocket_max_message_size=MAX_MESSAGE_BYTES)
