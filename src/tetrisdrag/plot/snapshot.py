"""Snapshot pictures of the bed, in the style of the paper's Fig. 2.

Each dimer is a bar along its link, from its lower site ``(x, y)`` to its
upper site ``(x + s, y + 1)``: red leans left (``s = -1``), blue leans right
(``s = +1``), green was lifted in the last step, orange moved in the last
relaxation (green wins when both), and the object is black, drawn as its
shape's outline in every periodic image that shows. Free
sites are white, so voids show as gaps between the bars.

Examples
--------
>>> from tetrisdrag.model import Params
>>> from tetrisdrag.simulation import Simulation
>>> sim = Simulation(Params(W=64, H0=40, D=4, seed=1), engine="reference")
>>> _ = sim.settle(); _ = sim.step()
>>> save_snapshot(sim.state, "/tmp/bed.png")      # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon
from matplotlib.ticker import MaxNLocator

from ..shapes import shape_named

#: Colours of the picture; ``void`` is the dot drawn on a free site below the surface.
COLORS = {
    "free": "white",
    "left": "#d62728",
    "right": "#1f77b4",
    "moved": "#ff7f0e",
    "lifted": "#2ca02c",
    "object": "black",
    "void": "0.55",
}

#: ``mode="auto"`` paints a raster image when more dimers than this touch the crop;
#: beyond it single bars are too small to read and a LineCollection gets slow.
RASTER_THRESHOLD = 20_000

#: Bar width in lattice units. Parallel neighbouring bars are sqrt(2) apart, so
#: this leaves a clear white gap wherever a site is uncovered.
BAR_WIDTH = 0.45

#: Vector mode marks voids with grey dots, this wide in lattice units, while the
#: crop has at most this many sites.
VOID_DOT, VOID_DOTS_MAX_SITES = 0.3, 40_000

#: ``crop="auto"`` is at least this many columns wide (or 8 D, or the whole lifted cluster).
AUTO_MIN_WIDTH = 120

_FREE, _LEFT, _RIGHT, _MOVED, _LIFTED, _OBJECT = range(6)
_PALETTE = np.array([[round(255 * c) for c in to_rgb(COLORS[k])]
                     for k in ("free", "left", "right", "moved", "lifted", "object")],
                    dtype=np.uint8)


def draw_bed(state, ax=None, *, crop="auto", mode="auto", show_lifted=True, show_moved=True,
             title=None, legend=True):
    """Draw the bed and the object like the paper's Fig. 2.

    Parameters
    ----------
    state : tetrisdrag.state.State
        The configuration (``Simulation.state``); only ``x, y, s, xc, yc, D,
        W, H, last_cluster, last_moved`` are read.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new pyplot figure sized to the crop if None.
    crop : "auto", None or tuple of int
        ``"auto"``: all rows from 0 to a little above the highest dimer, and
        ``max(8 D, 120)`` columns centred on the object, widened to hold the
        whole lifted cluster and to at least half the number of rows (at most
        ``W``). ``None``: the whole lattice, columns ``0 .. W-1``. A tuple
        ``(x0, x1, y0, y1)``: columns ``x0 <= x < x1`` and rows ``y0 <= y < y1``
        in lattice coordinates, where ``x`` may run past ``0`` or ``W`` (the
        lattice is periodic, e.g. ``(-20, 20, 0, 50)`` straddles the seam);
        ``0 < x1 - x0 <= W``.
    mode : {"auto", "vector", "raster"}
        ``"vector"`` draws one bar per dimer (a LineCollection) and marks voids
        with grey dots on small crops; ``"raster"`` paints one RGB image, where
        each site is a 1 x 2 cell centred on it (these cells tile the tilted
        lattice) in its dimer's colour. ``"auto"`` rasters when more than
        :data:`RASTER_THRESHOLD` dimers touch the crop.
    show_lifted, show_moved : bool
        Colour the dimers lifted in the last step / moved in the last relaxation.
    title : str, optional
    legend : bool
        Put a legend to the right of the axes (outside them, so it never
        covers the object); turn it off for panels side by side.

    Returns
    -------
    matplotlib.axes.Axes

    Notes
    -----
    In the crop, columns are unwrapped around the crop's centre (the object's
    column ``xc`` for ``"auto"``), so the object sits in the middle and each bar
    is drawn whole, once per periodic image that shows, never across the plot.

    Examples
    --------
    >>> ax = draw_bed(sim.state, mode="vector", title="after 2 steps")  # doctest: +SKIP
    >>> ax = draw_bed(sim.state, crop=None)                # the whole lattice  # doctest: +SKIP
    """
    if mode not in ("auto", "vector", "raster"):
        raise ValueError(f"mode must be 'auto', 'vector' or 'raster', got {mode!r}")
    window = _window(state, crop)
    x0, x1, y0, y1 = window
    code = _dimer_codes(state, show_lifted, show_moved)
    segments, seg_code = _segments(state, code, window)
    if mode == "auto":
        mode = "raster" if len(segments) > RASTER_THRESHOLD else "vector"
    if ax is None:
        import matplotlib.pyplot as plt
        ax = _new_axes(plt.figure, window)

    if mode == "raster":
        ax.imshow(_raster(_site_grid(state, code), window), origin="lower",
                  interpolation="nearest", extent=(x0 - 0.5, x1 - 0.5, y0 - 1, y1), zorder=1)
    else:
        ax.add_collection(_BarCollection(segments, BAR_WIDTH, colors=_PALETTE[seg_code] / 255,
                                         capstyle="round", zorder=2))
        if (x1 - x0) * (y1 - y0) // 2 <= VOID_DOTS_MAX_SITES:
            ax.add_collection(EllipseCollection(
                VOID_DOT, VOID_DOT, 0, units="xy", offsets=_voids(_site_grid(state, code), window),
                offset_transform=ax.transData, facecolors=COLORS["void"], zorder=1))
    xc = (x0 + x1) // 2 + _periodic_dx(state.xc, (x0 + x1) // 2, state.W)
    for shift in (-state.W, 0, state.W):  # every periodic image that may show
        ax.add_patch(_object_patch(state.shape, xc + shift, state.yc, state.D))

    ax.set_xlim(x0 - 0.5, x1 - 0.5)
    ax.set_ylim(y0 - 1, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (column)")
    ax.set_ylabel("y (row)")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    if title is not None:
        ax.set_title(title)
    if legend:
        _legend(ax, state, show_lifted, show_moved)
    return ax


def _object_patch(shape, xc, yc, D):
    """The object drawn as its shape's outline (:attr:`~tetrisdrag.shapes.Shape.outline`),
    half a bar beyond its outermost sites so that it looks as solid as a bar."""
    return Polygon(shape_named(shape).outline_at(xc, yc, D, BAR_WIDTH / 2),
                   color=COLORS["object"], zorder=3)


def save_snapshot(state, path, *, dpi=150, **kw):
    """Write :func:`draw_bed`'s picture to ``path``, atomically.

    Parameters
    ----------
    state : tetrisdrag.state.State
    path : str or os.PathLike
        The format follows the suffix (``.png``, ``.pdf``, ...; PNG if none).
        The picture goes to a temporary file in the same directory first, then
        replaces ``path``: a reader never sees half a file.
    dpi : float
    **kw
        Passed to :func:`draw_bed` (``crop``, ``mode``, ``title``, ...).

    Examples
    --------
    >>> save_snapshot(sim.state, "step2.png", mode="vector", title="k = 2")  # doctest: +SKIP
    """
    path = Path(path)
    window = _window(state, kw.pop("crop", "auto"))
    # A bare Figure, not pyplot: nothing to close, nothing left in pyplot's registry.
    ax = _new_axes(Figure, window)
    draw_bed(state, ax, crop=window, **kw)
    from ..io import atomic_write
    with atomic_write(path) as tmp:
        ax.figure.savefig(tmp, format=path.suffix.lstrip(".").lower() or "png", dpi=dpi,
                          bbox_inches="tight")


class _BarCollection(LineCollection):
    """Bars whose width is fixed in lattice units, whatever the figure size or dpi."""

    def __init__(self, segments, width, **kw):
        super().__init__(segments, **kw)
        self._width = width

    def draw(self, renderer):
        (ax0, _), (ax1, _) = self.axes.transData.transform([(0, 0), (1, 0)])
        self.set_linewidth(self._width * abs(ax1 - ax0) / renderer.points_to_pixels(1.0))
        super().draw(renderer)


def _periodic_dx(x, c, W):
    """``x - c`` wrapped into ``[-W/2, W/2)``."""
    return (np.asarray(x) - c + W // 2) % W - W // 2


def _window(state, crop):
    if crop is None:
        return 0, state.W, 0, state.H
    if isinstance(crop, str):
        if crop != "auto":
            raise ValueError(f"crop must be 'auto', None or (x0, x1, y0, y1), got {crop!r}")
        return _auto_window(state)
    x0, x1, y0, y1 = (int(v) for v in crop)
    if not (0 < x1 - x0 <= state.W and y0 < y1):
        raise ValueError(f"crop (x0, x1, y0, y1) needs 0 < x1 - x0 <= W = {state.W} "
                         f"and y0 < y1, got {crop!r}")
    return x0, x1, y0, y1


def _auto_window(state):
    W, D, xc = state.W, state.D, state.xc
    dx = _periodic_dx(state.x, xc, W)
    half = max(4 * D, AUTO_MIN_WIDTH // 2)
    if len(state.last_cluster):
        half = max(half, int(np.abs(dx[state.last_cluster]).max()) + 8)

    def top(half):
        inside = np.abs(dx) <= half
        highest = int(state.y[inside].max()) + 1 if inside.any() else 0
        return max(highest, int(state.object_sites()[:, 1].max()))

    # Wider than half the height, else a deep bed becomes an unreadable sliver.
    half = min(max(half, top(half) // 4), W // 2)
    y1 = min(state.H, top(half) + 1 + max(4, top(half) // 20))
    return xc - half, xc - half + min(2 * half, W), 0, y1


def _dimer_codes(state, show_lifted, show_moved):
    code = np.where(np.asarray(state.s) > 0, _RIGHT, _LEFT).astype(np.uint8)
    if show_moved:
        code[np.asarray(state.last_moved, dtype=np.intp)] = _MOVED
    if show_lifted:  # after moved: a dimer in both is green
        code[np.asarray(state.last_cluster, dtype=np.intp)] = _LIFTED
    return code


def _site_grid(state, code):
    """``(H, W)`` colour codes of the sites (non-sites stay ``_FREE``, never read)."""
    grid = np.zeros((state.H, state.W), dtype=np.uint8)
    grid[state.y, state.x] = code
    grid[state.y + 1, (state.x + state.s) % state.W] = code
    ox, oy = state.object_sites().T
    grid[oy, ox] = _OBJECT
    return grid


def _segments(state, code, window):
    """Bars touching the window, in unwrapped columns, one per periodic image."""
    x0, x1, y0, y1 = window
    W = state.W
    c = (x0 + x1) // 2
    xu = c + _periodic_dx(state.x, c, W)
    x = np.concatenate([xu - W, xu, xu + W])
    y, s, code = (np.tile(a, 3) for a in (state.y, state.s, code))
    left = np.minimum(x, x + s)
    keep = (left >= x0 - 1) & (left <= x1 - 1) & (y >= y0 - 1) & (y <= y1 - 1)
    x, y, s = x[keep], y[keep], s[keep]
    segments = np.stack([np.stack([x, y], -1), np.stack([x + s, y + 1], -1)], 1)
    return segments.astype(float), code[keep]


def _raster(grid, window):
    """RGB image of :func:`raster_codes`."""
    return _PALETTE[raster_codes(grid, window)]


def raster_codes(grid, window):
    """The site grid's codes as an image, row ``0`` at the bottom.

    Pixel ``[j, j+1]`` of column ``x`` belongs to the one site of that column at
    ``y = j`` or ``j + 1``, whose 1 x 2 cell ``[y-1, y+1]`` holds it; the image
    spans ``[x0 - 1/2, x1 - 1/2] x [y0 - 1, y1]`` in lattice coordinates.
    """
    x0, x1, y0, y1 = window
    H, W = grid.shape
    j = np.arange(y0 - 1, y1, dtype=np.int32)[:, None]
    x = np.arange(x0, x1, dtype=np.int32)[None, :]
    y = j + ((x + j) & 1)
    return np.where((y >= 0) & (y < H), grid[np.clip(y, 0, H - 1), x % W], _FREE)


def _voids(grid, window):
    """Free sites of the window below the highest covered site of their column."""
    x0, x1, y0, y1 = window
    H, W = grid.shape
    covered = grid != _FREE
    top = np.where(covered.any(0), H - 1 - np.argmax(covered[::-1], 0), -1)
    y, x = np.mgrid[max(y0, 0):min(y1, H), x0:x1]
    void = ((x + y) % 2 == 0) & (grid[y, x % W] == _FREE) & (y < top[x % W])
    return np.column_stack([x[void], y[void]]).astype(float)


def _new_axes(factory, window):
    """Axes sized to the crop at equal aspect, with room on the right for the legend.

    Placed by hand, not by a layout engine: those size the box before the equal
    aspect shrinks it, and the outside legend then falls off the figure.
    """
    x0, x1, y0, y1 = window
    dx, dy = x1 - x0, y1 - y0 + 1
    scale = min(7.0 / dx, 8.0 / dy)  # inches per lattice unit
    w, h = dx * scale, dy * scale
    left, right, bottom, top = 0.8, 3.0, 0.6, 0.5
    fw, fh = left + w + right, bottom + max(h, 2.0) + top
    fig = factory(figsize=(fw, fh))
    return fig.add_axes((left / fw, bottom / fh, w / fw, h / fh))


def _legend(ax, state, show_lifted, show_moved):
    handles = [Patch(color=COLORS["object"], label="object")]
    if show_lifted:
        label = f"lifted in the last step (F = {len(state.last_cluster)})"
        handles.append(Line2D([], [], color=COLORS["lifted"], lw=4, label=label))
    if show_moved:
        handles.append(Line2D([], [], color=COLORS["moved"], lw=4,
                              label="moved in the last relaxation"))
    handles += [Line2D([], [], color=COLORS["left"], lw=4, label="left-leaning (s = -1)"),
                Line2D([], [], color=COLORS["right"], lw=4, label="right-leaning (s = +1)")]
    # Outside the axes: inside, it could cover the object or the heave.
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0,
              frameon=False)
