"""Animations of a withdrawal: the bed as the paper's Fig. 2, beside the force so far.

Frames come from re-running the simulation (:class:`~tetrisdrag.replay.Replay`),
so nothing but the parameters has to be stored. Each frame is painted as a
NumPy image (the bed, :mod:`tetrisdrag.plot.frames`, ``scale`` pixels per
lattice unit) beside a panel of F against z whose axes matplotlib draws once;
the curve so far and the current point are drawn on it per frame with Pillow.
MP4 goes through imageio's ffmpeg writer (the ffmpeg binary of imageio-ffmpeg),
GIF through Pillow.

Examples
--------
>>> from tetrisdrag.model import Params
>>> from tetrisdrag.replay import Replay
>>> write_animation(Replay(Params(W=128, H0=60, D=6, seed=0), every=None), "run.gif")
... # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image, ImageDraw, ImageFont

from . import frames as fr

SUFFIXES = (".mp4", ".gif")

#: Pixels of the F(z) panel: its width, and its least height.
PANEL_W, PANEL_MIN_H = 360, 300

#: ``scale=None`` picks the largest integer scale that keeps the bed within this width.
AUTO_BED_WIDTH = 720

_CURVE = (31, 31, 31)
_POINT = (214, 39, 40)


def frame_steps(n_steps: int, stride: int) -> list[int]:
    """The steps done before each frame: every ``stride``-th step, and the last one."""
    if stride < 1:
        raise ValueError(f"--stride must be >= 1, got {stride}")
    done = list(range(1, n_steps + 1, stride))
    if n_steps and done[-1] != n_steps:
        done.append(n_steps)
    return done


class Painter:
    """Paints frame after frame of one run at one size.

    Parameters
    ----------
    replay : tetrisdrag.replay.Replay
    mode : str
        A colour mode of :data:`tetrisdrag.plot.frames.MODES`; ``"tracers"``
        needs ``tracks``.
    crop : "auto", "full" or tuple
        See :func:`tetrisdrag.plot.frames.window`.
    scale : int, optional
        Pixels per lattice column and row (a site is ``scale`` by ``2 scale``).
    tracks : tuple of ndarray, optional
        ``(x, y)``, each ``(step, tracer)``: tracer positions after each step.
    """

    def __init__(self, replay, *, mode="lifted", crop="auto", scale=None, tracks=None):
        self.replay, self.mode, self.crop = replay, fr.check_mode(mode), crop
        if mode == "tracers" and tracks is None:
            raise ValueError("the tracers mode needs tracer tracks")
        self.tracks = tracks
        x0, x1, y0, y1 = fr.window(replay, replay.at(0).state, crop)
        cols, rows = x1 - x0, y1 - y0 + 1
        self.scale = int(scale) if scale else max(1, AUTO_BED_WIDTH // cols)
        if self.scale < 1:
            raise ValueError(f"--scale must be >= 1, got {scale}")
        self.bed_size = (cols * self.scale, rows * self.scale)
        h = max(self.bed_size[1], PANEL_MIN_H)
        # Even sizes: H.264 in yuv420p halves both.
        self.size = ((self.bed_size[0] + PANEL_W + 1) // 2 * 2, (h + 1) // 2 * 2)
        self._panel, self._to_px = _panel_background(replay, PANEL_W, self.size[1])
        self._font = ImageFont.load_default(size=14)

    def paint(self, frame) -> np.ndarray:
        """The ``(height, width, 3)`` uint8 picture of ``frame`` (from ``replay.at``)."""
        window = fr.window(self.replay, frame.state, self.crop)
        bed = fr.PALETTE[fr.frame_image(frame, self.mode, self.replay, window)[::-1]]
        if self.scale > 1:
            bed = bed.repeat(self.scale, 0).repeat(self.scale, 1)
        out = np.full((self.size[1], self.size[0], 3), 255, dtype=np.uint8)
        out[out.shape[0] - bed.shape[0]:, :bed.shape[1]] = bed
        out[:, self.bed_size[0]:self.bed_size[0] + PANEL_W] = self._panel
        image = Image.fromarray(out)
        draw = ImageDraw.Draw(image)
        if self.mode == "tracers":
            self._draw_tracks(draw, frame, window, out.shape[0])
        self._draw_force(draw, frame.n_done)
        return np.asarray(image)

    def _draw_force(self, draw, n_done):
        rec = self.replay.records
        off = self.bed_size[0]
        if n_done:
            pts = [(off + x, y) for x, y in self._to_px[:n_done]]
            if len(pts) > 1:
                draw.line(pts, fill=_CURVE, width=2)
            x, y = pts[-1]
            draw.ellipse((x - 4, y - 4, x + 4, y + 4), fill=_POINT)
            k = n_done - 1
            text = f"step k = {k}   z = {rec['z'][k]:.1f}   F = {rec['F'][k]}"
        else:
            text = "settled bed"
        draw.text((off + 12, 8), text, fill=(0, 0, 0), font=self._font)

    def _draw_tracks(self, draw, frame, window, height):
        x0, _, y0, _ = window
        tx, ty = self.tracks
        n = frame.n_done
        if not n:
            return
        W, s = self.replay.params.W, self.scale
        # Unwrapped around the window's left edge; a jump of W across the seam breaks the line.
        px = ((tx[:n] - x0) % W + 0.5) * s
        py = height - (ty[:n] - y0 + 1.5) * s
        for j in range(tx.shape[1]):
            seg = [(px[0, j], py[0, j])]
            for i in range(1, n):
                if abs(px[i, j] - px[i - 1, j]) > W * s / 2:
                    draw.line(seg, fill=(0, 0, 0), width=max(1, s // 2))
                    seg = []
                seg.append((px[i, j], py[i, j]))
            draw.line(seg, fill=(0, 0, 0), width=max(1, s // 2))
            draw.ellipse((px[n - 1, j] - s, py[n - 1, j] - s, px[n - 1, j] + s,
                          py[n - 1, j] + s), fill=(0, 0, 0))


def _panel_background(replay, width, height):
    """The F(z) axes as an RGB array, and each step's (z, F) in its pixels."""
    dpi = 100
    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    ax = fig.add_axes((0.25, 0.17, 0.7, 0.69))  # room for 5-digit force labels
    z, F = replay.records["z"], replay.records["F"]
    ax.plot(z, F, color="0.8", lw=1)
    ax.set_xlabel("depth z (rows)")
    ax.set_ylabel("force F (dimers lifted)")
    if len(z):
        ax.set_xlim(max(z.max(), 1) * 1.02, min(z.min(), 0))  # the object rises: z falls
        ax.set_ylim(0, max(F.max(), 1) * 1.05)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    rgb = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    pts = ax.transData.transform(np.column_stack([z, F])) if len(z) else np.zeros((0, 2))
    return rgb, [(x, rgb.shape[0] - y) for x, y in pts]


def write_animation(replay, path, *, stride=1, fps=10, progress=None, **painter_kw):
    """Write one frame per ``stride`` steps of ``replay`` to ``path`` (.mp4 or .gif).

    Parameters
    ----------
    replay : tetrisdrag.replay.Replay
    path : str or os.PathLike
        ``.mp4`` (H.264 through imageio-ffmpeg) or ``.gif`` (Pillow; all frames
        are held in memory, so prefer MP4 for big beds). Written atomically.
    stride, fps : int
    progress : callable, optional
        Called after each frame with the number of frames written.
    **painter_kw
        ``mode``, ``crop``, ``scale``, ``tracks`` of :class:`Painter`.

    Returns
    -------
    int
        The number of frames.
    """
    from ..io import atomic_write
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise ValueError(f"-o {path}: an animation must end in .mp4 or .gif")
    if fps < 1:
        raise ValueError(f"--fps must be >= 1, got {fps}")
    painter = Painter(replay, **painter_kw)
    steps = frame_steps(replay.n_steps, stride)
    pictures = (painter.paint(replay.at(n)) for n in steps)
    with atomic_write(path) as tmp:
        if path.suffix.lower() == ".gif":
            _write_gif(tmp, pictures, fps, progress)
        else:
            _write_mp4(tmp, pictures, fps, progress)
    return len(steps)


def _write_mp4(path, pictures, fps, progress):
    import imageio.v2 as imageio
    with imageio.get_writer(path, format="FFMPEG", fps=fps, codec="libx264", quality=7,
                            macro_block_size=2, pixelformat="yuv420p",
                            ffmpeg_log_level="error") as writer:
        for i, pic in enumerate(pictures, 1):
            writer.append_data(pic)
            if progress is not None:
                progress(i)


def _write_gif(path, pictures, fps, progress):
    images, palette = [], None
    for i, pic in enumerate(pictures, 1):
        image = Image.fromarray(pic)
        # One palette for all frames, from the first: no flicker between frames.
        palette = palette or image.quantize(colors=255, method=Image.Quantize.MEDIANCUT)
        images.append(image.quantize(palette=palette, dither=Image.Dither.NONE))
        if progress is not None:
            progress(i)
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=round(1000 / fps), loop=0)
