"""Frames of a replayed run as images of colour codes, for the animation and the viewer.

A frame is a ``uint8`` image, row 0 at the bottom, one pixel per lattice
column and row (:func:`~tetrisdrag.plot.snapshot.raster_codes`: each site is a
1 x 2 cell, so a dimer covers 4 pixels); :data:`PALETTE` maps a code to its
colour. The codes below 16 are those of the paper's Fig. 2
(:mod:`tetrisdrag.plot.snapshot`), above them a displacement scale.

Colour modes (:data:`MODES`):

- ``"lifted"``: Fig. 2: leaning left red, right blue, lifted in this step
  green, moved in this step's relaxation orange;
- ``"orientation"``: red and blue only;
- ``"displacement"``: how far each dimer's lower site is from where it was
  after settling, ``log(1 + d) / log(1 + h_s)`` on the viridis scale;
- ``"tracers"``: red and blue, pale, under the tracer tracks (drawn by the caller).

The object is black in every mode, drawn from its sites (``State.object_sites``).
"""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import to_rgb

from .snapshot import (_LEFT, _LIFTED, _MOVED, _OBJECT, _PALETTE, _RIGHT, _site_grid,
                       raster_codes)

MODES = ("lifted", "orientation", "displacement", "tracers")

#: Pale red and blue of the ``"tracers"`` mode; displacement codes from ``DISP0`` up.
DIM_LEFT, DIM_RIGHT, DISP0 = 6, 7, 16
DISP_LEVELS = 256 - DISP0

#: ``(256, 3)`` uint8 colours of the codes.
PALETTE = np.full((256, 3), 255, dtype=np.uint8)
PALETTE[:len(_PALETTE)] = _PALETTE
PALETTE[DIM_LEFT] = [round(255 * c) for c in to_rgb("#f4b6b6")]
PALETTE[DIM_RIGHT] = [round(255 * c) for c in to_rgb("#b3cde3")]
PALETTE[DISP0:] = np.round(255 * colormaps["viridis"](np.linspace(0, 1, DISP_LEVELS))[:, :3])

#: ``crop="auto"``: at least this many columns each side of the object.
AUTO_MIN_HALF = 60


def check_mode(mode: str) -> str:
    """``mode`` if it is one of :data:`MODES`; else a ValueError naming them."""
    if mode not in MODES:
        raise ValueError(f"unknown colour mode {mode!r}; use one of {', '.join(MODES)}")
    return mode


def dimer_codes(frame, mode: str, replay) -> np.ndarray:
    """Per dimer id, its colour code in ``mode`` (``frame`` from ``replay.at``)."""
    st = frame.state
    right = np.asarray(st.s) > 0
    if mode == "tracers":
        return np.where(right, DIM_RIGHT, DIM_LEFT).astype(np.uint8)
    if mode == "displacement":
        W = st.W
        dx = (np.asarray(st.x) - replay.x0 + W // 2) % W - W // 2
        d = np.hypot(dx, np.asarray(st.y) - replay.y0)
        level = np.log1p(d) / np.log1p(max(replay.h_s, 1.0))
        return (DISP0 + np.minimum(np.round(level * (DISP_LEVELS - 1)), DISP_LEVELS - 1)) \
            .astype(np.uint8)
    code = np.where(right, _RIGHT, _LEFT).astype(np.uint8)
    if mode == "lifted":
        code[np.asarray(st.last_moved, dtype=np.intp)] = _MOVED
        code[np.asarray(st.last_cluster, dtype=np.intp)] = _LIFTED  # lifted wins, as in Fig. 2
    return code


def frame_image(frame, mode: str, replay, window) -> np.ndarray:
    """The frame's ``uint8`` code image over ``window = (x0, x1, y0, y1)``.

    It spans ``[x0 - 1/2, x1 - 1/2] x [y0 - 1, y1]`` in lattice coordinates.
    """
    return raster_codes(_site_grid(frame.state, dimer_codes(frame, mode, replay)), window) \
        .astype(np.uint8)


def downsample(image, step: int) -> np.ndarray:
    """Every ``step``-th pixel of ``image`` each way, for views zoomed out below 1 pixel a site.

    A ``step x step`` block shows its first pixel, unless it holds the object,
    a lifted or a moved dimer: those show whatever the zoom (in that order of
    precedence), as a person looking for them expects. Trailing pixels that
    fill no whole block are dropped.
    """
    if step == 1:
        return image
    rows, cols = image.shape[0] // step * step, image.shape[1] // step * step
    blocks = image[:rows, :cols].reshape(rows // step, step, cols // step, step)
    out = blocks[:, 0, :, 0].copy()
    for code in (_MOVED, _LIFTED, _OBJECT):
        out[(blocks == code).any(axis=(1, 3))] = code
    return out


def window(replay, state, crop="auto"):
    """The lattice window ``(x0, x1, y0, y1)`` a frame shows; its size is fixed for a run.

    Parameters
    ----------
    replay : tetrisdrag.replay.Replay
    state : tetrisdrag.state.State
        The frame's state: ``"auto"`` centres the window on its object.
    crop : "auto", "full" or tuple of int
        ``"auto"``: columns around the object, wide enough for every lifted
        cluster of the run (and at least ``2 * AUTO_MIN_HALF``, ``8 D`` and
        half the rows), rows from the floor to above the highest point the
        run reached; it follows the object. ``"full"``: the whole lattice.
        ``(x0, x1, y0, y1)``: fixed columns (periodic) and rows.
    """
    p = replay.params
    if crop == "full":
        return 0, p.W, 0, p.H
    if crop == "auto":
        y1 = min(p.H, replay.top + max(4, replay.top // 20))
        half = min(max(AUTO_MIN_HALF, 4 * p.D, replay.reach + 8, y1 // 4), p.W // 2)
        x0 = state.xc - half
        return x0, x0 + min(2 * half, p.W), 0, y1
    x0, x1, y0, y1 = (int(v) for v in crop)
    if not (0 < x1 - x0 <= p.W and y0 < y1):
        raise ValueError(f"crop x0,x1,y0,y1 needs 0 < x1 - x0 <= W = {p.W} and y0 < y1, "
                         f"got {x0},{x1},{y0},{y1}")
    return x0, x1, y0, y1


def parse_crop(text: str):
    """``"auto"``, ``"full"`` or ``"x0,x1,y0,y1"`` (four integers) from the command line."""
    if text in ("auto", "full"):
        return text
    try:
        x0, x1, y0, y1 = (int(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"--crop {text!r}: use 'auto', 'full' or four integers x0,x1,y0,y1") \
            from None
    return x0, x1, y0, y1
