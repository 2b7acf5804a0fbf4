"""``view --export``: one self-contained HTML page of a run, to send to a colleague.

The frames (every ``stride``-th step over a fixed crop) are embedded as
``uint8`` code images, BokehJS inline; the slider and play button are
JavaScript callbacks that swap the embedded frames in, so the page needs no
server and no network.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from bokeh.embed import file_html
from bokeh.models import ColumnDataSource, CustomJS
from bokeh.resources import INLINE

from ..model import TetrisError
from ..plot import frames as fr
from . import layout
from .server import track_lines

#: The largest page ``export_html`` writes, in bytes (about 50 MB: a page a browser still opens).
MAX_BYTES = 50 * 2**20

#: Base64 text per embedded byte, and what BokehJS and the rest of the page weigh.
_B64, _PAGE_BYTES = 4 / 3, 4 * 2**20

_SLIDER_JS = """
const i = Math.max(0, Math.min(frames.data.k.length - 1,
                   frames.data.k.findIndex(k => k >= cb_obj.value)));
const k = frames.data.k[i], z = frames.data.z[i], F = frames.data.F[i];
bed.data = {...bed.data, image: [frames.data.image[i]], x: [frames.data.x[i]]};
for (const s of spans) s.location = z;
dot.data = {z: [z], F: [F], wake: [frames.data.wake[i]]};
title.text = prefix + ` &nbsp; after step k = ${k}: depth z = ${z.toFixed(1)}, force F = ${F}`;
if (tracks_all.length)
    tracks.data = tracks_all[i];
"""

_PLAY_JS = """
const play = cb_obj;
const step = () => {
    if (!play.active) return;
    const next = frames.data.k.find(k => k > slider.value);
    if (next === undefined) { play.active = false; return; }
    slider.value = next;
    setTimeout(step, interval);
};
if (play.active) setTimeout(step, interval);
"""


class ExportTooLarge(TetrisError, ValueError):
    """The page would exceed :data:`MAX_BYTES`."""


def export_steps(n_steps: int, stride: int) -> list[int]:
    """The steps ``k`` whose frames the page holds: every ``stride``-th, and the last."""
    if stride < 1:
        raise ValueError(f"--stride must be >= 1, got {stride}")
    ks = list(range(0, n_steps, stride))
    if ks and ks[-1] != n_steps - 1:
        ks.append(n_steps - 1)
    return ks


def export_html(run, path, *, stride=1, crop="auto", mode="lifted", progress=None) -> dict:
    """Write the page for ``run`` to ``path`` atomically; return its ``frames`` and ``bytes``.

    Raises
    ------
    ExportTooLarge
        Before anything is drawn, if the frames would not fit in :data:`MAX_BYTES`;
        the message names a stride that fits.
    """
    from ..io import atomic_write
    replay = run.replay
    fr.check_mode(mode)
    ks = export_steps(replay.n_steps, stride)
    first = fr.window(replay, replay.at(ks[0] + 1).state, crop)
    per_frame = (first[1] - first[0]) * (first[3] - first[2] + 1)
    estimate = _PAGE_BYTES + _B64 * per_frame * len(ks)
    if estimate > MAX_BYTES:
        fit = int(np.ceil(stride * estimate / (MAX_BYTES - _PAGE_BYTES)))
        raise ExportTooLarge(f"--export would hold {len(ks)} frames of {per_frame} pixels "
                             f"(about {estimate / 2**20:.0f} MB, more than "
                             f"{MAX_BYTES // 2**20} MB); pass --stride {fit} or a smaller --crop")
    images, lefts, tracks = [], [], []
    for i, k in enumerate(ks, 1):
        frame = replay.at(k + 1)
        window = fr.window(replay, frame.state, crop)
        images.append(fr.frame_image(frame, mode, replay, window))
        lefts.append(window[0] - 0.5)
        if mode == "tracers":
            xs, ys = track_lines(run.tracks, k + 1, window[0], replay.params.W)
            tracks.append({"xs": xs, "ys": ys})
        if progress is not None:
            progress(i)
    page = _page(run, ks, images, lefts, tracks, first, mode)
    with atomic_write(path) as tmp:
        Path(tmp).write_text(page, encoding="utf-8")
    return {"frames": len(ks), "bytes": Path(path).stat().st_size}


def _page(run, ks, images, lefts, tracks, window, mode) -> str:
    replay = run.replay
    rec = replay.records
    z, F, wake = rec["z"], rec["F"], replay.wake_void
    first = replay.at(ks[0] + 1).state
    bed, bed_src = layout.bed_figure(window, (first.xc, first.yc))
    bed_src.data = layout.image_columns(images[0], window)
    track_src = ColumnDataSource(tracks[0] if tracks else {"xs": [], "ys": []})
    bed.multi_line("xs", "ys", source=track_src, color="black", line_width=1.5)
    curves, marker = layout.curve_figures(z, F, wake, ks[0])
    slider, play = layout.controls(replay.n_steps, ks[0])
    slider.step = ks[1] - ks[0] if len(ks) > 1 else 1
    title = layout.title_div(run.label, ks[0], z[ks[0]], F[ks[0]])
    frames = ColumnDataSource({"k": ks, "z": z[ks].tolist(), "F": F[ks].tolist(),
                               "wake": wake[ks].tolist(), "image": images, "x": lefts})
    slider.js_on_change("value", CustomJS(
        args=dict(frames=frames, bed=bed_src, spans=marker["span"], dot=marker["dot"],
                  title=title, prefix=f"<b>{run.label}</b>", tracks=track_src,
                  tracks_all=tracks), code=_SLIDER_JS))
    play.js_on_change("active", CustomJS(args=dict(frames=frames, slider=slider, interval=150),
                                         code=_PLAY_JS))
    root = layout.assemble(title, layout.legend_div(mode), slider, play, bed, curves)
    return file_html(root, INLINE, title=f"tetrisdrag: {run.label}")
