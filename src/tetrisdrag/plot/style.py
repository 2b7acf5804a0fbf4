"""The one style of every figure, and the helpers the figure modules share."""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib import ticker
from matplotlib.figure import Figure

from ..analysis import Run

#: The one style of every figure: colour per D from ``cmap`` (sampled in
#: ``cmap_range`` so that no curve is too pale), band opacity, sizes, rcParams.
STYLE = {
    "cmap": "viridis",
    "cmap_range": (0.0, 0.82),
    "band_alpha": 0.25,
    "lw": 1.4,
    "ms": 3.0,
    "figsize": (4.8, 3.6),
    "dpi": 200,
    "ref_color": "0.35",
    "rc": {
        "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 7.5,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "legend.frameon": False,
        "axes.grid": False, "lines.linewidth": 1.4, "savefig.dpi": 200,
        "pdf.fonttype": 42,
    },
}


def styled(fn):
    """Run ``fn`` under the figure rcParams (artists read them when created)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with mpl.rc_context(STYLE["rc"]):
            return fn(*args, **kwargs)
    return wrapper


def size_colors(sizes) -> dict:
    """Colour of each object size ``D``: evenly spaced along the sequential colormap."""
    sizes = sorted(set(int(D) for D in sizes))
    cmap = mpl.colormaps[STYLE["cmap"]]
    lo, hi = STYLE["cmap_range"]
    t = np.linspace(lo, hi, len(sizes)) if len(sizes) > 1 else [0.5 * (lo + hi)]
    return {D: cmap(v) for D, v in zip(sizes, t)}


def new_axes(ax, figsize=None):
    """``ax``, or the axes of a new figure.

    Inside a Jupyter kernel the figure is made through pyplot, so that it
    shows in its cell as every matplotlib figure there does; elsewhere it is
    a bare :class:`~matplotlib.figure.Figure` (no GUI backend, no global
    figure list for scripts and the report to close).
    """
    if ax is not None:
        return ax
    size = figsize or STYLE["figsize"]
    if _in_kernel():
        import matplotlib.pyplot as plt
        return plt.figure(figsize=size, layout="constrained").add_subplot()
    return Figure(figsize=size, layout="constrained").add_subplot()


def _in_kernel() -> bool:
    """Whether this runs in a Jupyter kernel (IPython's ZMQ shell)."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return type(shell).__name__ == "ZMQInteractiveShell"


def gfmt(v) -> str:
    return f"{float(v):g}"


def power_label(base: str, e) -> str:
    """``base^e`` in mathtext, plain ``base`` for ``e = 1``."""
    return base if float(e) == 1 else f"{base}^{{{gfmt(e)}}}"


def plain_log_ticks(axis):
    """Label a log axis 1, 2, 5, 10, ... instead of ``2 x 10^0``."""
    def minor(v, _):
        if v <= 0:
            return ""
        m = v / 10 ** np.floor(np.log10(v) + 1e-9)
        return f"{v:g}" if min(abs(m - 2), abs(m - 5)) < 1e-6 else ""
    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.FuncFormatter(minor))


def to_run(data) -> Run:
    """A :class:`Run` from a Dataset, a path or a Run."""
    if isinstance(data, Run):
        return data
    if isinstance(data, (str, Path)):
        from ..io import read_results
        data = read_results(data)
    return Run.from_dataset(data)


def as_runs(data) -> list[Run]:
    """A run, Dataset, path, or a sequence of them, as a list of :class:`Run`."""
    if isinstance(data, (Run, str, Path)) or hasattr(data, "data_vars"):
        data = [data]
    return [to_run(d) for d in data]


def with_extras(runs, *names) -> list[Run]:
    return [r for r in runs if all(n in r.extras for n in names)]


def arrays(entry, *keys) -> list[np.ndarray]:
    """``entry[key]`` for each key as float arrays (a results file's None is NaN)."""
    return [np.asarray(entry[k], dtype=float) for k in keys]


def per_size(section) -> dict:
    """``{D: entry}`` of an analysis section's per-size entries (keys ``str(D)``), by D."""
    return dict(sorted((int(k), v) for k, v in (section or {}).items() if k.isdigit()))


def needs(section, what: str):
    """``section``, or a ValueError that names the missing part of the analysis."""
    if not section:
        raise ValueError(f"the analysis has no {what}")
    return section


def band(ax, x, y, lo, hi, color, label=None, marker=None, zorder=2):
    """A line with a shaded band ``lo..hi`` (NaN-safe)."""
    line, = ax.plot(x, y, color=color, lw=STYLE["lw"], label=label, marker=marker,
                    ms=STYLE["ms"], zorder=zorder)
    ok = np.isfinite(lo) & np.isfinite(hi)
    if ok.any():
        ax.fill_between(x, np.where(ok, lo, np.nan), np.where(ok, hi, np.nan), color=color,
                        alpha=STYLE["band_alpha"], lw=0, zorder=zorder - 1)
    return line


def run_label(run) -> str:
    return f"D = {run.D}" + ("" if run.seed is None else f", seed {int(run.seed)}")


def save_figure(fig, stem, formats=("png", "pdf"), dpi=None) -> list[Path]:
    """Write ``fig`` as ``{stem}.{fmt}`` for each format, each atomically."""
    from ..io import atomic_write
    stem = Path(stem)
    paths = []
    with mpl.rc_context(STYLE["rc"]):
        for fmt in formats:
            path = stem.with_name(f"{stem.name}.{fmt}")
            with atomic_write(path) as tmp:
                fig.savefig(tmp, format=fmt, dpi=dpi or STYLE["dpi"], bbox_inches="tight",
                            metadata={"Creator": "tetrisdrag"} if fmt in ("png", "pdf") else None)
            paths.append(path)
    return paths


def nan_array(x):
    """``x`` as a float array, ``None`` entries as NaN (``None`` stays ``None``)."""
    return np.array([np.nan if v is None else v for v in np.ravel(x)], float).reshape(
        np.shape(x)) if x is not None else None


def axes_row(axes, n, width=None):
    """``axes`` as a list, or ``n`` side-by-side axes of a new figure."""
    if axes is not None:
        return list(axes)
    w, h = STYLE["figsize"]
    fig = Figure(figsize=(width or w * n * 0.85, h), layout="constrained")
    return list(np.atleast_1d(fig.subplots(1, n)))


def errorbar_ci(ax, x, y, ci, **kw):
    """Error bars from an interval ``ci`` of shape ``(2, n)`` around ``y``."""
    y, ci = nan_array(y), nan_array(ci)
    err = np.abs(np.stack([y - ci[0], ci[1] - y]))
    return ax.errorbar(x, y, yerr=err, capsize=2, ms=STYLE["ms"] + 1, **kw)
