"""Everything the analysis layer says about an ensemble, as one JSON-able result.

:func:`analyze` takes the results of an ensemble (Datasets from
:func:`tetrisdrag.sweep.load_sweep`, results files, or a directory of them)
and runs every analysis the data support; :class:`AnalysisResults` holds the
numbers (plain floats, ints, lists and dicts: ``to_dict()`` is JSON as is).
:func:`claims` turns them into verdicts on the paper's claims, each with the
rule that decided it; :func:`format_table` prints them for a terminal.

Which runs go where
-------------------
Runs are grouped into *families* of equal ``(W, p_right, max_sweeps, steps)``;
the largest family is analysed (others are listed in ``ensemble.ignored``).
Within it the *primary* fill height ``H0`` is the one with the most sizes
(then the most runs): every per-size analysis uses the primary runs. Sizes
with runs at a second ``H0`` get the history comparison. Runs that stopped
early are left out, duplicates (same parameters and seed) are counted once.

Depth windows
-------------
``z`` is the depth of the object's top below the initial surface before the
step's move. Every fit leaves out the surface layer ``z < 2 D``
(``z_min_D``) and the start at the floor. Where a size has runs from two
fill heights, the start is cut where the two ``<F>(z)`` stop agreeing (the
*history window*, see :func:`history_window`); elsewhere the module default
``z <= h_s - (2 + floor_D) D`` is used and the window is flagged as not
checked for history.

Examples
--------
>>> from tetrisdrag.sweep import load_sweep                 # doctest: +SKIP
>>> res = analyze(load_sweep("results"))                   # doctest: +SKIP
>>> print(format_table(res))                               # doctest: +SKIP
>>> json.dumps(res.to_dict())                              # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from .collapse import Collapse, EffectiveSizeCollapse, _interp, collapse_quality
from .exponents import LocalExponent, fit_two_term, windowed_power_law
from .fluctuations import ResidualAutocorrelation, relative_changes
from .force import BinnedRuns, MeanForce
from .interface import InterfaceProfile, lambda_alpha_consistency
from .runs import FLOOR_D, Z_MIN_D, Run, by_size
from .stickslip import SlipEvents
from .tracers import DisplacementField, tracks

#: Depth windows of the windowed power-law fits, in units of D (edges).
WINDOW_EDGES_D = (2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 400.0, 800.0)
#: Depths (z/D) of the interface profiles.
INTERFACE_DEPTHS_D = (10.0, 20.0, 50.0, 100.0, 200.0, 400.0)
#: Fewest columns a poweroid fit needs to count in the verdict.
MIN_INTERFACE_COLUMNS = 8
#: Depths (z/D) at which lambda_eff, F/D^2 and the heave are tabulated.
TABLE_DEPTHS_D = (5.0, 10.0, 20.0, 50.0, 100.0)
#: The experiment's withdrawal exponent as the paper quotes it (Hill, Yeung & Koehler,
#: EPL 72, 137 (2005)).
LAMBDA_EXPERIMENT = 1.6
EXPERIMENT_REF = "Hill, Yeung & Koehler, EPL 72, 137 (2005)"
#: Bands of the verdicts (see claims()).
LAMBDA_SLIGHTLY_ABOVE_2 = (2.0, 2.25)
#: A change of lambda over a factor of 2 in depth below this (95 % upper bound) is "flat".
FLAT_RISE = 0.05
ALPHA_NEAR_1 = (0.8, 1.2)
COLLAPSE_CHI2 = 2.0
CONVECTIVE_RATIO = 2.0
MIN_SLIPS = 20


# -- plain values ----------------------------------------------------------------------

def plain(obj):
    """``obj`` with NumPy types, tuples and NaN turned into JSON values (NaN -> None)."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot make {type(obj).__name__} plain")


def _f(v):
    """A float, NaN for None."""
    return np.nan if v is None else float(v)


def _attr(ds, name, default=None):
    v = ds.attrs.get(name, default)
    return v if v is None else np.asarray(v).item()


# -- input -----------------------------------------------------------------------------

def load_results(path) -> list:
    """The finished runs under ``path``, as in-memory Datasets.

    ``path`` is a results file, a sweep directory (with ``index.csv``: its
    finished runs, :func:`~tetrisdrag.sweep.load_sweep`), or a directory
    holding sweep directories and/or results files at any depth (hidden
    temporaries are skipped).
    """
    from ..io import ResultsFileError, read_results
    path = Path(path)
    if path.is_file():
        return [read_results(path)]
    if not path.is_dir():
        raise ResultsFileError(f"{path}: no such file or directory; give a results file or a "
                               f"directory of them (a sweep's output)")
    out = []
    if (path / "index.csv").is_file():
        from ..sweep import load_sweep
        out += load_sweep(path)
        listed = True
    else:
        listed = False
    for child in sorted(path.iterdir()):
        if child.name.startswith("."):
            continue
        if child.is_dir():
            out += load_results(child)
        elif not listed and child.suffix in (".nc", ".h5"):
            try:
                out.append(read_results(child))
            except ResultsFileError as e:
                warnings.warn(f"ignored {child}: {e}")
    return out


def surface_before(ds) -> np.ndarray:
    """Mean column height over the object's columns before each step's move.

    Step 0: the settled surface ``surface_y0`` over ``|x - xc0| <= D``;
    step k > 0: ``surface_above_object[k - 1]`` (recorded after step k - 1).
    """
    D, W, xc = int(_attr(ds, "D")), int(_attr(ds, "W")), int(_attr(ds, "xc0"))
    cols = (xc + np.arange(-D, D + 1)) % W
    s0 = float(np.asarray(ds["surface_y0"].values, float)[cols].mean())
    above = np.asarray(ds["surface_above_object"].values, float)
    return np.concatenate([[s0], above[:-1]])


def immersion_depth(ds) -> np.ndarray:
    """Depth of the object's top below the current surface above it, before each move.

    ``surface_before_k - (yc_k + D) = z_k + surface_before_k - h_s``.
    """
    return np.asarray(ds["z"].values, float) + surface_before(ds) - float(_attr(ds, "h_s"))


def run_from_dataset(ds) -> Run:
    """A :class:`Run` with the extras as the analysis modules expect them.

    :meth:`Run.from_dataset` now keeps only per-step extras (and ``r``,
    ``tracer_x0``, ``tracer_y0``) and turns ``surface_above_object`` into
    ``surface_y``, the surface above the object *before* each move, as
    :class:`MeanForce` (``depth="immersion"``) wants; this checks that it
    did (an older version kept the 2-D after-step profile under that name
    and indexed static variables by step) and rebuilds the extras if not.
    """
    run = Run.from_dataset(ds)
    sy = run.extras.get("surface_y")
    static = [k for k in ("tracer_id", "surface_y0", "dimer_s") if k in run.extras]
    if (sy is None or np.ndim(sy) == 1) and not static:
        return run
    extras = {k: v for k, v in run.extras.items() if k not in static and k != "surface_y"}
    if "surface_above_object" in ds.variables and "surface_y0" in ds.variables:
        extras["surface_y"] = surface_before(ds)
    return Run(run.z, run.F, run.D, run.h_s, run.H0, run.W, run.seed, extras)


def _family_key(ds):
    return tuple(_attr(ds, k, -1) for k in ("W", "p_right", "max_sweeps", "steps"))


def _as_datasets(data) -> list:
    if isinstance(data, (str, Path)):
        return load_results(data)
    if hasattr(data, "data_vars"):
        return [data]
    out = []
    for d in data:
        out += _as_datasets(d) if isinstance(d, (str, Path)) else [d]
    return out


# -- the result ------------------------------------------------------------------------

@dataclass
class AnalysisResults:
    """The numbers of :func:`analyze`, section by section (plain JSON values).

    Every section is a dict; ``None`` when the data do not support it
    (``notes`` says why). Per-size entries are keyed by ``str(D)``.

    Attributes
    ----------
    ensemble : dict
        Runs used: family, primary H0, sizes, runs and seeds per (D, H0),
        extras recorded, the depth window of each size.
    force : dict
        Per D: ``z, mean, se, n`` of ``<F>(z)``; ``F/D^2`` at a few ``z/D``.
    collapse : dict
        Quality of ``F/D^2`` vs ``z/D``, fitted ``(a, b)`` with intervals,
        the effective-size collapse ``D + d0``, and from which D it holds.
    history : dict or None
        Per D with two fill heights: both curves, their z-scores, the
        agreement window and exponents fitted inside it.
    immersion : dict or None
        ``<F>`` against the depth below the current surface.
    lambda_ : dict
        ``lambda_eff(z/D)`` with bands, the two-term fit, windowed power laws,
        the asymptotic estimate.
    interface, fluctuations, stickslip, heave, tracers : dict or None
    checks : dict
        Point values to compare with other implementations.
    notes : list of str
    """

    ensemble: dict
    force: dict
    collapse: dict | None
    history: dict | None
    immersion: dict | None
    lambda_: dict | None
    interface: dict | None
    fluctuations: dict | None
    stickslip: dict | None
    heave: dict | None
    tracers: dict | None
    checks: dict
    notes: list = field(default_factory=list)

    def to_dict(self) -> dict:
        """The results as JSON values (``json.dumps`` takes it as is)."""
        return plain({f.name: getattr(self, f.name) for f in dataclasses.fields(self)})

    @classmethod
    def from_dict(cls, d: dict) -> "AnalysisResults":
        """Inverse of :meth:`to_dict` (arrays stay lists)."""
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def to_json(self, path) -> Path:
        """Write :meth:`to_dict` to ``path`` atomically."""
        from ..io import atomic_write
        path = Path(path)
        with atomic_write(path) as tmp:
            tmp.write_text(json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n")
        return path


# -- pieces ----------------------------------------------------------------------------

def _window_mask(run: Run, window) -> np.ndarray:
    return (run.z >= window[0]) & (run.z <= window[1])


def _in_window(runs, window):
    return [r.masked(_window_mask(r, window)) for r in runs]


def _curve_dict(c):
    return {"z": c.z, "mean": c.mean, "se": c.se, "n": c.n}


def _at(x, xp, yp, vp=None):
    """Linear interpolation (and its standard error) of a curve at x; NaN outside."""
    xp, yp = np.asarray(xp, float), np.asarray(yp, float)
    ok = np.isfinite(xp) & np.isfinite(yp)
    xp, yp = xp[ok], yp[ok]
    if len(xp) < 2 or not (xp[0] <= x <= xp[-1]):
        return np.nan, np.nan
    vp = np.zeros(len(xp)) if vp is None else np.nan_to_num(np.asarray(vp, float)[ok], nan=0.0)
    m, v = _interp(np.array([x]), xp, yp, vp)
    return float(m[0]), float(np.sqrt(v[0]))


def _binomial_greater(k, n, p):
    return float(stats.binomtest(int(k), int(n), float(p), alternative="greater").pvalue) \
        if n > 0 else np.nan


def history_window(curve_a, curve_b, z_lo=0.0, threshold=2.0, run_length=2):
    """Where two ``<F>(z)`` curves agree within their errors.

    The second curve is interpolated onto the bins of the first (inside the
    common range, from ``z_lo`` on); ``t = (m_a - m_b) / sqrt(se_a^2 + se_b^2)``.
    The curves *part* wherever ``|t| > threshold`` in ``run_length`` or more
    consecutive bins (a single bin beyond 2 sigma happens by chance in 1 of
    20 and does not count); the agreement window is the longest stretch in
    ``z`` between partings (at least 3 bins).

    Returns
    -------
    dict
        ``z, t`` (the comparison), ``window`` ``(z_first, z_last)`` or None if
        no stretch agrees, ``stretches`` (every agreeing stretch),
        ``fraction_agree`` (bins with ``|t| <= threshold``).
    """
    za, ma, sa = (np.asarray(v, float) for v in (curve_a.z, curve_a.mean, curve_a.se))
    zb, mb, sb = (np.asarray(v, float) for v in (curve_b.z, curve_b.mean, curve_b.se))
    okb = np.isfinite(sb)
    zb, mb, sb = zb[okb], mb[okb], sb[okb]
    if len(zb) < 2:
        return {"z": [], "t": [], "window": None, "stretches": [], "fraction_agree": np.nan}
    keep = np.isfinite(sa) & (za >= max(zb.min(), z_lo)) & (za <= zb.max())
    z = za[keep]
    if len(z) == 0:
        return {"z": [], "t": [], "window": None, "stretches": [], "fraction_agree": np.nan}
    m2, v2 = _interp(z, zb, mb, sb**2)
    t = (ma[keep] - m2) / np.sqrt(sa[keep] ** 2 + v2)
    bad = np.abs(t) > threshold
    parted = np.zeros(len(z), bool)
    for i in range(len(z) - run_length + 1):
        if bad[i:i + run_length].all():
            parted[i:i + run_length] = True
    stretches, start = [], None
    for i, p in enumerate(np.append(parted, True)):
        if not p and start is None:
            start = i
        elif p and start is not None:
            if i - start >= 3:
                stretches.append((float(z[start]), float(z[i - 1])))
            start = None
    window = max(stretches, key=lambda w: w[1] - w[0]) if stretches else None
    return {"z": z, "t": t, "window": window, "stretches": stretches,
            "fraction_agree": float(np.mean(~bad))}


def _windowed_fits(runs, trusted, D, n_boot, seed):
    """Windowed power laws in the z/D windows of WINDOW_EDGES_D clipped to ``trusted``."""
    out = []
    zs, Fs = [r.z for r in runs], [r.F for r in runs]
    edges = WINDOW_EDGES_D
    for lo_D, hi_D in zip(edges[:-1], edges[1:]):
        lo, hi = max(lo_D * D, trusted[0]), min(hi_D * D, trusted[1])
        # Keep a window only if most of it (in log z) survives the clipping.
        if hi <= lo or np.log(hi / lo) < 0.6 * np.log(hi_D / lo_D):
            continue
        try:
            fit = windowed_power_law(zs, Fs, (lo, hi), n_boot=n_boot, seed=seed)
        except ValueError:
            continue
        if fit.n_points < 4:
            continue
        out.append({"D": D, "window_z": [lo, hi], "window_z_D": [lo / D, hi / D],
                    "nominal_z_D": [lo_D, hi_D], "lambda": fit.lambda_, "ci": list(fit.ci),
                    "prefactor": fit.prefactor, "n_points": fit.n_points, "n_runs": fit.n_runs})
    return out


def _fit_window(runs, window, n_boot, seed):
    try:
        fit = windowed_power_law([r.z for r in runs], [r.F for r in runs], tuple(window),
                                 n_boot=n_boot, seed=seed)
    except ValueError:
        return None
    return {"window_z": list(window), "lambda": fit.lambda_, "ci": list(fit.ci),
            "n_points": fit.n_points, "n_runs": fit.n_runs}


# -- analyze ---------------------------------------------------------------------------

def analyze(datasets, *, n_boot=200, n_boot_exponents=50, seed=0, bin_width=2.0,
            lambda_bin_width=8.0, z_min_D=Z_MIN_D, floor_D=FLOOR_D, max_lag=20,
            slip_quantile=0.9, progress=None) -> AnalysisResults:
    """Every analysis the ensemble supports.

    Parameters
    ----------
    datasets : sequence of Dataset or paths, or a directory
        Results of the runs (see :func:`load_results` for directories).
    n_boot : int, default 200
        Bootstrap resamples of runs for the intervals (power laws, bands,
        interface exponents, d0, the tracer measure).
    n_boot_exponents : int, default 50
        Resamples for the collapse exponents ``(a, b)`` (a Nelder-Mead fit
        each: the slow part).
    seed : int
        Seed of every bootstrap.
    bin_width : float
        Depth bin width of ``<F>(z)`` (2 = one step).
    lambda_bin_width : float
        Bin width for ``lambda_eff`` (finite differences want less noise).
    z_min_D, floor_D : float
        Surface layer and floor cut, in units of D (see the module docstring).
    max_lag : int
        Lags of the residual autocorrelation.
    slip_quantile : float
        Quantile of relative force changes a slip must exceed.
    progress : callable, optional
        Called with a short string as each section starts.

    Returns
    -------
    AnalysisResults
    """
    say = progress or (lambda s: None)
    notes = []
    all_ds = _as_datasets(datasets)
    if not all_ds:
        raise ValueError("no results to analyze")

    # -- select the runs
    good, stopped = [], 0
    for ds in all_ds:
        if "error" in ds.attrs or not bool(_attr(ds, "finished", 1)):
            stopped += 1
        else:
            good.append(ds)
    if stopped:
        notes.append(f"{stopped} run(s) that stopped early were left out")
    if not good:
        raise ValueError("no finished runs to analyze")
    fams = Counter(_family_key(ds) for ds in good)
    family = fams.most_common(1)[0][0]
    ignored = sum(n for k, n in fams.items() if k != family)
    if ignored:
        notes.append(f"{ignored} run(s) of other (W, p_right, max_sweeps, steps) were left out")
    chosen, seen, dups = [], {}, 0
    for ds in good:
        if _family_key(ds) != family:
            continue
        key = tuple(_attr(ds, k) for k in ("H0", "D", "seed"))
        if key in seen:
            dups += 1
            # Keep the copy with more recorded extras.
            if len(ds.data_vars) > len(chosen[seen[key]].data_vars):
                chosen[seen[key]] = ds
            continue
        seen[key] = len(chosen)
        chosen.append(ds)
    if dups:
        notes.append(f"{dups} duplicate run(s) (same H0, D, seed) counted once")
    by_h0 = {}
    for ds in chosen:
        by_h0.setdefault(int(_attr(ds, "H0")), []).append(ds)
    primary_H0 = max(by_h0, key=lambda h: (len({int(_attr(d, "D")) for d in by_h0[h]}),
                                           len(by_h0[h]), -h))
    primary = [run_from_dataset(ds) for ds in by_h0[primary_H0]]
    prim_ds = by_h0[primary_H0]
    groups = by_size(primary)
    sizes = list(groups)

    extras_of = {}
    for ds in prim_ds:
        D = int(_attr(ds, "D"))
        for name, var in (("interface", "interface_y"), ("tracers", "tracer_x"),
                          ("surface", "surface_y"), ("wake", "wake_void")):
            if var in ds.variables:
                extras_of.setdefault(name, Counter())[D] += 1
    ensemble = {
        "family": dict(zip(("W", "p_right", "max_sweeps", "steps"), family)),
        "primary_H0": primary_H0,
        "sizes": sizes,
        "runs": {f"D={D} H0={h}": len([d for d in by_h0[h] if int(_attr(d, "D")) == D])
                 for h in sorted(by_h0) for D in sorted({int(_attr(d, "D")) for d in by_h0[h]})},
        "seeds": {f"D={D} H0={h}": sorted(int(_attr(d, "seed")) for d in by_h0[h]
                                          if int(_attr(d, "D")) == D)
                  for h in sorted(by_h0) for D in sorted({int(_attr(d, "D")) for d in by_h0[h]})},
        "h_s_mean": {str(D): float(np.mean([r.h_s for r in g])) for D, g in groups.items()},
        "extras": {name: {str(D): n for D, n in sorted(c.items())}
                   for name, c in extras_of.items()},
        "n_runs": len(chosen),
        "ignored": ignored + stopped + dups,
    }

    # -- force curves
    say("mean force")
    mf = MeanForce(bin_width).compute(primary)
    force = {"bin_width": bin_width, "curves": {}, "F_over_D2": {}}
    for D, c in mf.curves.items():
        force["curves"][str(D)] = _curve_dict(c)
        force["F_over_D2"][str(D)] = {
            str(x): list(_at(x * D, c.z, c.mean / D**2, (c.se / D**2) ** 2))
            for x in TABLE_DEPTHS_D}

    # -- history and the trusted windows
    say("history")
    default_window = {D: _default_window(g, D, z_min_D, floor_D) for D, g in groups.items()}
    trusted = dict(default_window)
    checked = {D: False for D in sizes}
    history = {}
    other_h0, runs_of = {}, {}
    for h, dss in by_h0.items():
        if h == primary_H0:
            continue
        for ds in dss:
            other_h0.setdefault(int(_attr(ds, "D")), {}).setdefault(h, []).append(ds)
    hist_bw = max(4.0, bin_width)
    for D, per_h in sorted(other_h0.items()):
        if D not in groups:
            continue
        base = MeanForce(hist_bw).compute(groups[D]).curves[D]
        entry = {"H0": [primary_H0] + sorted(per_h), "bin_width": hist_bw,
                 "curves": {str(primary_H0): _curve_dict(base)}, "comparisons": {}}
        windows = []
        # Each fill height is checked against the next taller one: the primary's
        # window comes from that comparison alone (a much taller start parts from
        # it near the surface, where its heave piles up, and would say little).
        neighbour = min((h for h in per_h if h > primary_H0), default=max(per_h))
        for h in sorted(per_h):
            runs_h = [run_from_dataset(ds) for ds in per_h[h]]
            ch = MeanForce(hist_bw).compute(runs_h).curves[D]
            runs_of.setdefault(D, {})[h] = (runs_h, ch)
            entry["curves"][str(h)] = _curve_dict(ch)
            if len(runs_h) < 2 or len(groups[D]) < 2:
                continue
            cmp = history_window(base, ch, z_lo=z_min_D * D)
            lo = hi = None
            if cmp["window"] is not None:
                lo = max(z_min_D * D, cmp["window"][0])
                hi = min(cmp["window"][1], default_window[D][1])
            if lo is not None and hi > lo:
                cmp["fits"] = {str(primary_H0): _fit_window(groups[D], (lo, hi), n_boot, seed),
                               str(h): _fit_window(runs_h, (lo, hi), n_boot, seed)}
            if h == neighbour:
                windows.append((lo, hi) if lo is not None and hi > lo else None)
            cmp["points"] = {}
            for zq in (20.0, 100.0, 200.0, 300.0):
                cmp["points"][str(zq)] = {str(primary_H0): list(_at(zq, base.z, base.mean,
                                                                    base.se**2)),
                                          str(h): list(_at(zq, ch.z, ch.mean, ch.se**2))}
            entry["comparisons"][str(h)] = cmp
        if entry["comparisons"]:
            checked[D] = True
            ok = windows and all(w is not None for w in windows)
            lo = max(w[0] for w in windows) if ok else None
            hi = min(w[1] for w in windows) if ok else None
            trusted[D] = (lo, hi) if ok and hi > lo else None
        history[str(D)] = entry
    compared = _deep_windows(runs_of, primary_H0, z_min_D, floor_D, notes)
    deep = {D: e for D, e in compared.items() if e["window"] is not None}
    for D, e in compared.items():
        history[str(D)]["deep"] = {k: v for k, v in e.items() if k != "runs"}
    ensemble["deep_window"] = {str(D): {"H0": e["H0"], "z": list(e["window"])}
                               for D, e in deep.items()}
    ensemble["window"] = {str(D): {"z": None if trusted[D] is None else list(trusted[D]),
                                   "history_checked": checked[D],
                                   "default_z": list(default_window[D])} for D in sizes}
    if not history:
        history = None
        notes.append("no size has runs from two fill heights: the start at the floor is cut "
                     f"only {floor_D:g} D above the floor (not checked for history)")
    else:
        for D in sizes:
            if checked[D] and trusted[D] is None:
                notes.append(f"D={D}: the curves from different fill heights agree nowhere "
                             f"(no 3 consecutive bins); no history-free window")

    # -- collapse
    say("collapse")
    collapse = None
    if len(sizes) >= 2 and all(len(g) >= 2 for g in groups.values()):
        col = Collapse(bin_width=bin_width, z_min_D=z_min_D, floor_D=floor_D,
                       n_boot=n_boot_exponents, seed=seed).compute(primary)
        onset, qualities = col.onset(COLLAPSE_CHI2)
        fit = col.fit_exponents()
        eff = EffectiveSizeCollapse(bin_width=bin_width, z_min_D=z_min_D, floor_D=floor_D,
                                    n_boot=n_boot_exponents, seed=seed).compute(primary)
        eff_onset, eff_q = eff.onset(COLLAPSE_CHI2)
        collapse = {
            "window": f"z >= {z_min_D:g} D and z <= h_s - {2 + floor_D:g} D",
            "a": 2.0, "b": 1.0, "quality": col.quality,
            "pair_quality": {f"{p[0]}-{p[1]}": q for p, q in col.pair_quality.items()},
            "spread": _collapse_spread(col),
            "onset_D": onset, "onset_quality": {str(k): v for k, v in qualities.items()},
            "fit": {"a": fit.a, "b": fit.b, "a_ci": list(fit.a_ci), "b_ci": list(fit.b_ci),
                    "quality": fit.quality, "lambda_ratio": fit.a / fit.b,
                    "n_boot": n_boot_exponents},
            "effective": {"d0": eff.d0, "d0_ci": list(eff.d0_ci), "quality": eff.quality,
                          "onset_D": eff_onset,
                          "onset_quality": {str(k): v for k, v in eff_q.items()}},
        }
        # The same collapse inside the history-free windows, where there are two or more.
        free = [D for D in sizes if checked[D] and trusted[D] is not None]
        if len(free) >= 2:
            sub = {D: _trim_curve(mf.curves[D], trusted[D]) for D in free}
            q, pairs = collapse_quality(sub, 2.0, 1.0, 0.0)
            collapse["history_free"] = {"sizes": free, "quality": q, "pair_quality": {
                f"{p[0]}-{p[1]}": v for p, v in pairs.items()}}
    else:
        notes.append("collapse: needs two sizes with two or more runs each")

    # -- lambda
    say("exponents")
    lam = {"local": {}, "windowed": [], "whole_window": {}}
    le = LocalExponent(bin_width=lambda_bin_width, z_min_D=z_min_D, floor_D=floor_D,
                       n_boot=n_boot, seed=seed)
    le.compute([r for g in groups.values() if len(g) >= 2 for r in g])
    for D in le.x:
        x = le.x[D]
        inside = np.ones(len(x), bool) if trusted[D] is None else \
            (x * D >= trusted[D][0]) & (x * D <= trusted[D][1])
        lam["local"][str(D)] = {"z_D": x, "lambda_eff": le.lambda_eff[D], "lower": le.lower[D],
                                "upper": le.upper[D], "trusted": inside,
                                "at": {str(q): _local_at(x, le, D, q, inside)
                                       for q in TABLE_DEPTHS_D}}
    for D, g in groups.items():
        if len(g) < 2 or trusted[D] is None:
            continue
        lam["windowed"] += [dict(w, history_checked=checked[D])
                            for w in _windowed_fits(g, trusted[D], D, n_boot, seed)]
        whole = _fit_window(g, trusted[D], n_boot, seed)
        if whole is not None:
            lam["whole_window"][str(D)] = dict(whole, window_z_D=[trusted[D][0] / D,
                                                                  trusted[D][1] / D],
                                               history_checked=checked[D])
    lam["asymptotic"] = _asymptotic(groups, trusted, checked, deep, n_boot, seed)
    # Sizes whose two tallest fill heights agree at no depth: <F>(z) depends on the
    # start everywhere; the tallest runs' exponents show how much.
    lam["history_dependent"] = {
        str(D): {"H0": e["H0"], "fraction_agree": e["comparison"]["fraction_agree"],
                 "windowed": _windowed_fits(e["runs"], e["default_window"], D, n_boot, seed)}
        for D, e in compared.items() if e["window"] is None}
    try:
        tt_runs = [r.masked(_window_mask(r, trusted[r.D])) for r in primary
                   if trusted[r.D] is not None and len(groups[r.D]) >= 2]
        tt = fit_two_term(tt_runs, bin_width=bin_width, z_min_D=0.0, floor_D=None)
        se = np.sqrt(np.diag(tt.cov))
        lam["two_term"] = {"c1": tt.c1, "c2": tt.c2, "c1_se": se[0], "c2_se": se[1],
                           "chi2_red": tt.chi2_red, "n_points": tt.n_points,
                           "window": "the trusted window of each size",
                           "lambda_eff_at": {str(q): 1 + tt.c2 * q / (tt.c1 + tt.c2 * q)
                                             for q in TABLE_DEPTHS_D}}
    except (ValueError, np.linalg.LinAlgError) as e:
        lam["two_term"] = None
        notes.append(f"two-term fit failed: {e}")
    lam["exclusions"] = (f"surface layer z < {z_min_D:g} D left out; where a second H0 exists, "
                         f"only the history window (where the two <F>(z) agree) is kept, which "
                         f"cuts the start at the floor; elsewhere z > h_s - {2 + floor_D:g} D "
                         f"is cut")

    # -- immersion depth
    say("immersion depth")
    immersion = None
    with_surf = [r for r in primary if "surface_y" in r.extras]
    if with_surf:
        immersion = {"curves": {}, "fits": {}, "offset": {}}
        mfi = MeanForce(bin_width, depth="immersion").compute(with_surf)
        mfz = MeanForce(bin_width).compute(with_surf)
        for D, c in mfi.curves.items():
            immersion["curves"][str(D)] = _curve_dict(c)
            runs_D = [r for r in with_surf if r.D == D]
            # Immersion minus z: how much deeper the object is below the heaved surface.
            dz = np.concatenate([r.extras["surface_y"] - r.h_s for r in runs_D])
            zz = np.concatenate([r.z for r in runs_D])
            immersion["offset"][str(D)] = {
                str(q): float(np.mean(dz[np.abs(zz - q * D) <= 2])) if np.any(
                    np.abs(zz - q * D) <= 2) else None for q in TABLE_DEPTHS_D}
            if len(runs_D) >= 2 and trusted[D] is not None:
                di = [r.z + r.extras["surface_y"] - r.h_s for r in runs_D]
                try:
                    fi = windowed_power_law(di, [r.F for r in runs_D], trusted[D], n_boot=n_boot,
                                            seed=seed)
                    fz = windowed_power_law([r.z for r in runs_D], [r.F for r in runs_D],
                                            trusted[D], n_boot=n_boot, seed=seed)
                    immersion["fits"][str(D)] = {
                        "window": list(trusted[D]),
                        "lambda_immersion": fi.lambda_, "ci_immersion": list(fi.ci),
                        "lambda_z": fz.lambda_, "ci_z": list(fz.ci), "n_runs": len(runs_D)}
                except ValueError:
                    pass
            immersion["curves_z"] = immersion.get("curves_z", {})
            immersion["curves_z"][str(D)] = _curve_dict(mfz.curves[D])

    # -- interface
    say("interface")
    interface = _interface(groups, trusted, n_boot, seed, lam, notes)
    # The tallest runs' interface: its shape is a property of each step's cluster, so
    # where no deep window exists it is fitted in the default window, flagged.
    deep_itf = _interface({D: e["runs"] for D, e in compared.items()},
                          {D: e["window"] or e["default_window"] for D, e in compared.items()},
                          n_boot, seed, lam, [])
    for D, e in (deep_itf or {}).items():
        e["H0"] = compared[int(D)]["H0"][1]
        for f in e["fits"]:
            f["H0"], f["history_free"] = e["H0"], compared[int(D)]["window"] is not None
    if deep_itf:  # after the primary profiles, which win for a size with both
        interface = interface or {}
        interface.update({D: e for D, e in deep_itf.items() if D not in interface})

    # -- fluctuations
    say("fluctuations")
    fluct = None
    ens = [r for g in groups.values() if len(g) >= 2 for r in g if trusted[r.D] is not None]
    if ens:
        win = [r.masked(_window_mask(r, trusted[r.D])) for r in ens]
        # Lags up to half the longest windowed run: beyond, few or no pairs.
        lags = int(min(max_lag, max(1, max(len(r.z) for r in win) // 2)))
        if lags < max_lag:
            notes.append(f"fluctuations: runs too short in the window for {max_lag} lags; "
                         f"using {lags}")
        ra = ResidualAutocorrelation(max_lag=lags, bin_width=bin_width, z_min_D=0.0,
                                     floor_D=None).compute(win)
        unc, p = ra.verdict()
        rel_acf = _relative_change_acf(win, lags)
        fluct = {"lags": ra.lags, "acf": ra.acf, "band": ra.band, "n_pairs": ra.n_pairs,
                 "uncorrelated": unc, "p_value": p,
                 "lags_outside": int(np.sum(np.abs(ra.acf) > ra.band)),
                 "relative_change_acf": rel_acf,
                 "per_size_lag1": {}}
        for D in sizes:
            sub = [r for r in win if r.D == D]
            if len(sub) >= 2:
                rd = ResidualAutocorrelation(max_lag=3, bin_width=bin_width, z_min_D=0.0,
                                             floor_D=None).compute(sub)
                fluct["per_size_lag1"][str(D)] = [rd.acf[0], rd.band[0]]

    # -- stick-slip
    say("stick-slip")
    stick = _stickslip(primary, trusted, slip_quantile, notes)

    # -- heave
    say("heave")
    heave = _heave(prim_ds, bin_width=max(4.0, bin_width))

    # -- tracers
    say("tracers")
    trac = _tracers(primary, n_boot, seed)

    # -- checks
    checks = {"F_over_D2_at_z_D_10": {str(D): force["F_over_D2"][str(D)]["10.0"]
                                      for D in sizes}}
    if history:
        checks["history_points"] = {D: {h: c["points"] for h, c in e["comparisons"].items()}
                                    for D, e in history.items()}

    return AnalysisResults(ensemble=ensemble, force=force, collapse=collapse, history=history,
                           immersion=immersion, lambda_=lam, interface=interface,
                           fluctuations=fluct, stickslip=stick, heave=heave, tracers=trac,
                           checks=checks, notes=notes)


def _trim_curve(c, window):
    keep = (c.z >= window[0]) & (c.z <= window[1])
    return type(c)(c.z[keep], c.mean[keep], c.se[keep], c.n[keep])


def _collapse_spread(col):
    """RMS over pairs and common points of the relative difference of the rescaled curves."""
    rel = []
    sizes = col.sizes
    for i, D1 in enumerate(sizes):
        for D2 in sizes[i + 1:]:
            x1, y1, x2, y2 = col.x[D1], col.y[D1], col.x[D2], col.y[D2]
            if len(x1) < 2 or len(x2) < 2:
                continue
            lo, hi = max(x1[0], x2[0]), min(x1[-1], x2[-1])
            x = x2[(x2 >= lo) & (x2 <= hi)]
            if len(x) == 0:
                continue
            f1 = np.interp(x, x1, y1)
            f2 = np.interp(x, x2, y2)
            rel.append((f1 - f2) / (0.5 * (f1 + f2)))
    return float(np.sqrt(np.mean(np.concatenate(rel) ** 2))) if rel else np.nan


def _local_at(x, le, D, q, inside):
    if len(x) == 0:
        return None
    i = int(np.argmin(np.abs(x - q)))
    if abs(x[i] - q) > max(0.1 * q, 1.0):
        return None
    return {"z_D": float(x[i]), "lambda_eff": float(le.lambda_eff[D][i]),
            "lower": float(le.lower[D][i]), "upper": float(le.upper[D][i]),
            "trusted": bool(inside[i])}


def _asymptotic(groups, trusted, checked, deep, n_boot, seed):
    """The exponent in the deepest trusted factor of 2 in z, preferring checked windows.

    The size and fill height with the largest trusted ``z_max / D`` is used
    (history-checked windows first, the deep windows of :func:`_deep_windows`
    among them); the window is ``[z_max / 2, z_max]``, and the factor of 2
    below it is fitted too, to see whether the exponent still changes.
    """
    cands = [(checked[D], trusted[D][1] / D, D, g, trusted[D], None)
             for D, g in groups.items()
             if trusted[D] is not None and len(g) >= 2 and trusted[D][1] > 2 * trusted[D][0]]
    cands += [(True, e["window"][1] / D, D, e["runs"], e["window"], e["H0"][1])
              for D, e in deep.items() if e["window"][1] > 2 * e["window"][0]]
    if not cands:
        return None
    chk, _, D, runs, (lo, hi), h0 = max(cands, key=lambda c: c[:3])
    top = _fit_window(runs, (max(lo, hi / 2), hi), n_boot, seed)
    below = _fit_window(runs, (max(lo, hi / 4), hi / 2), n_boot, seed) \
        if hi / 2 > 1.5 * lo else None
    if top is None:
        return None
    return {"D": D, "H0": h0 if h0 is not None else int(runs[0].H0), "deep": h0 is not None,
            "history_checked": chk,
            "window_z": top["window_z"],
            "window_z_D": [w / D for w in top["window_z"]], "lambda": top["lambda"],
            "ci": top["ci"], "n_runs": top["n_runs"], "previous": below}


def _default_window(runs, D, z_min_D, floor_D):
    """Depths fitted without a history check: below the surface layer, ``floor_D`` D
    above the floor (see :func:`~tetrisdrag.analysis.runs.select`)."""
    return z_min_D * D, max(r.h_s for r in runs) - (2 + floor_D) * D


def _deep_windows(runs_of, primary_H0, z_min_D, floor_D, notes):
    """Per size with two fill heights above the primary: where the two tallest agree.

    ``runs_of[D][H0]`` is ``(runs, <F>(z) curve)``. Returns ``{D: {"H0": (lower,
    taller), "window": (lo, hi) or None, "runs": taller's runs, "default_window":
    ..., "comparison": ...}}``; inside the window the
    force no longer depends on where the run started, so the taller runs are
    history-free there. No window: the two agree at no depth.
    """
    out = {}
    for D, per_h in sorted(runs_of.items()):
        hs = [h for h in sorted(per_h) if h > primary_H0 and len(per_h[h][0]) >= 2]
        if len(hs) < 2:
            continue
        (ha, (runs_a, ca)), (hb, (runs_b, cb)) = ((h, per_h[h]) for h in hs[-2:])
        cmp = history_window(ca, cb, z_lo=z_min_D * D)
        window = None
        if cmp["window"] is None:
            notes.append(f"D={D}: H0 = {ha} and {hb} agree nowhere; no deep window")
        else:
            lo = max(z_min_D * D, cmp["window"][0])
            hi = min(cmp["window"][1], _default_window(runs_a, D, z_min_D, floor_D)[1])
            window = (lo, hi) if hi > lo else None
        out[D] = {"H0": [ha, hb], "window": window, "runs": runs_b,
                  "default_window": _default_window(runs_b, D, z_min_D, floor_D),
                  "comparison": {"z": cmp["z"], "t": cmp["t"], "stretches": cmp["stretches"],
                                 "fraction_agree": cmp["fraction_agree"]}}
    return out


def _interface(groups, trusted, n_boot, seed, lam, notes):
    out = {}
    rng = np.random.default_rng(seed)
    for D, g in groups.items():
        runs = [r for r in g if "interface_y" in r.extras]
        if len(runs) < 3 or trusted[D] is None:
            continue
        depths = [q * D for q in INTERFACE_DEPTHS_D if trusted[D][0] <= q * D <= trusted[D][1]]
        if not depths:
            continue
        prof = InterfaceProfile(depths, tolerance=3.0).compute(runs)
        fits = prof.fit()
        # Sensitivity to the first fitted column (the object's corner bends the profile).
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                alt = [f.alpha for f in prof.fit(r_min=D + 4)]
            except (RuntimeError, ValueError):
                alt = [np.nan] * len(depths)
        boot = []
        for _ in range(n_boot):
            pick = [runs[i] for i in rng.integers(len(runs), size=len(runs))]
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    boot.append([f.alpha for f in InterfaceProfile(depths, 3.0).compute(pick).fit()])
            except (RuntimeError, ValueError):
                boot.append([np.nan] * len(depths))
        boot = np.array(boot, float)
        entries = []
        for j, f in enumerate(fits):
            col = boot[:, j]
            col = col[np.isfinite(col)]
            ci = list(np.percentile(col, [2.5, 97.5])) if len(col) >= 10 else [np.nan, np.nan]
            se = float(np.std(col, ddof=1)) if len(col) >= 10 else np.nan
            e = {"depth": f.depth, "depth_D": f.depth / D, "alpha": f.alpha,
                 "alpha_ci": ci, "alpha_se": se, "alpha_ci_fit": list(f.alpha_ci),
                 "alpha_r_min_D_plus_4": alt[j],
                 "z0": f.z0, "A": f.A, "r_range": list(f.r_range), "n_runs": len(runs)}
            ncol = int(f.r_range[1] - f.r_range[0] + 1) if np.isfinite(f.r_range[0]) else 0
            e["n_columns"] = ncol
            e["usable"] = bool(ncol >= MIN_INTERFACE_COLUMNS and np.isfinite(ci[0]))
            # lambda in a window around this depth, for lambda = 1 + 1/alpha
            w = (max(trusted[D][0], f.depth / 1.5), min(trusted[D][1], f.depth * 1.5))
            lw = _fit_window(g, w, n_boot, seed) if w[1] > w[0] else None
            if lw is not None and np.isfinite(f.alpha) and np.isfinite(se):
                c = lambda_alpha_consistency(lw["lambda"], (lw["ci"][1] - lw["ci"][0]) / 3.92,
                                             f.alpha, se)
                e["consistency"] = {"lambda": lw["lambda"], "lambda_ci": lw["ci"],
                                    "lambda_window_z": lw["window_z"],
                                    "lambda_pred": c.lambda_pred,
                                    "lambda_pred_se": c.lambda_pred_se, "zscore": c.zscore,
                                    "consistent": c.consistent}
            entries.append(e)
        # The mean profile itself, for plots and the report.
        out[str(D)] = {"fits": entries, "r": prof.r, "z": prof.z, "z_I": prof.z_I,
                       "se": prof.se, "fraction": prof.fraction}
    if not out:
        notes.append("interface: no size has interface_y in three or more primary runs")
        return None
    return out


def _relative_change_acf(runs, max_lag):
    """Pooled autocorrelation of the relative changes dF/F (the paper's Fig. 4 quantity)."""
    series = []
    for r in runs:
        _, d = relative_changes(r.z, r.F)
        series.append(d)
    allv = np.concatenate(series)
    mu = np.nanmean(allv)
    c0 = np.nanmean((allv - mu) ** 2)
    acf, band = [], []
    for lag in range(1, max_lag + 1):
        s, n = 0.0, 0
        for d in series:
            if len(d) > lag:
                p = (d[:-lag] - mu) * (d[lag:] - mu)
                s += np.nansum(p)
                n += int(np.sum(~np.isnan(p)))
        acf.append(s / n / c0 if n else np.nan)
        band.append(1.96 / np.sqrt(n) if n else np.nan)
    return {"acf": acf, "band": band}


def _stickslip(primary, trusted, quantile, notes):
    runs = [r for r in primary if "wake_void" in r.extras and trusted[r.D] is not None]
    if not runs:
        notes.append("stick-slip: no primary run records wake_void")
        return None
    win = [r.masked(_window_mask(r, trusted[r.D])) for r in runs]
    # SlipEvents' local mean (np.convolve "same") is longer than a run shorter than its
    # window, which breaks it: only runs of at least `window` steps go in.
    window = 9
    short = sum(len(r.z) < window for r in win)
    win = [r for r in win if len(r.z) >= window]
    if short:
        notes.append(f"stick-slip: {short} run(s) with fewer than {window} steps in the window "
                     f"left out")
    if not win:
        return None
    ev = SlipEvents(quantile=quantile, window=window).compute(win)
    # Alignment: F_k is tagged on the configuration left by step k-1, F_{k+1} on the one
    # left by step k; the wake void is recorded after each step. A slip k (drop
    # F_k -> F_{k+1}) coincides with a void collapse if the void shrinks in step k or in
    # step k+1 (void[k] < void[k-1] or void[k+1] < void[k]); the base rate is the
    # fraction of all steps k with the same two-step window.
    hits = base_hits = base_n = hits_k = hits_next = n_elig = 0
    for i, r in enumerate(win):
        v = np.asarray(r.extras["wake_void"], float)
        shrink = np.concatenate([[False], v[1:] < v[:-1], [False]])  # shrink[k]: in step k
        either = shrink[:-1] | shrink[1:]  # step k or k + 1, for k = 0 .. n - 1
        either = either[1:len(v) - 1]      # k = 1 .. n - 2: both neighbours exist
        base_hits += int(either.sum())
        base_n += len(either)
        ks = ev.k[ev.run == i]
        ks = ks[(ks >= 1) & (ks <= len(v) - 2)]
        n_elig += len(ks)
        hits += int(either[ks - 1].sum())
        hits_k += int(shrink[ks].sum())
        hits_next += int(shrink[ks + 1].sum())
    n = len(ev.k)
    base = base_hits / base_n if base_n else np.nan
    sizes = ev.size.astype(float)
    out = {"n_runs": len(win), "n_steps": int(sum(len(r.z) for r in win)),
           "quantile": quantile, "threshold_relative": ev.threshold, "n_events": n,
           "events_per_run": n / len(win),
           "n_events_tested": n_elig,
           "coincide_void_collapse": hits,
           "fraction_coincide": hits / n_elig if n_elig else np.nan,
           "base_rate_void_collapse": base,
           "p_value": _binomial_greater(hits, n_elig, base) if n_elig else np.nan,
           "coincide_same_step": hits_k, "coincide_next_step": hits_next,
           "module_void_collapse": int(np.sum(ev.void_collapse)) if ev.void_collapse is not None
           else None,
           "alignment": "slip k (drop F_k -> F_{k+1}) coincides with a void collapse when the "
                        "wake void shrinks in step k or k+1 (wake_void[k] < wake_void[k-1] or "
                        "wake_void[k+1] < wake_void[k]); base rate: the same two-step window "
                        "over all steps",
           "mean_void": float(np.mean(np.concatenate([r.extras["wake_void"] for r in win])))}
    if n:
        rel = ev.relative_size
        out["size"] = {"median": float(np.median(sizes)), "mean": float(sizes.mean()),
                       "p90": float(np.percentile(sizes, 90)), "max": float(sizes.max())}
        out["relative_size"] = {"median": float(np.median(rel)), "mean": float(rel.mean()),
                                "p90": float(np.percentile(rel, 90)), "max": float(rel.max())}
        if n >= 5:
            edges, dens = ev.size_distribution(n_bins=min(12, max(3, n // 5)), relative=True)
            out["relative_size_hist"] = {"edges": edges, "density": dens}
        out["events_z_D"] = (ev.z / np.array([win[i].D for i in ev.run])) if n else []
    return out


def _heave(prim_ds, bin_width):
    runs = [ds for ds in prim_ds if "surface_y" in ds.variables and ds["surface_y"].ndim == 2]
    if not runs:
        return None
    out = {}
    groups = {}
    for ds in runs:
        groups.setdefault(int(_attr(ds, "D")), []).append(ds)
    for D, dss in sorted(groups.items()):
        zs, hs, ha, hr, base = [], [], [], [], []
        for ds in dss:
            h_s = float(_attr(ds, "h_s"))
            s = np.asarray(ds["surface_y"].values, float)
            s0 = np.asarray(ds["surface_y0"].values, float)
            # After step k the object's top is at depth z_k - 2.
            zs.append(np.asarray(ds["z"].values, float) - 2.0)
            hs.append(s.max(axis=1) - h_s)
            hr.append((s - s0).max(axis=1))
            ha.append(np.asarray(ds["surface_above_object"].values, float) - h_s)
            base.append(s0.max() - h_s)
        b_max = BinnedRuns(zs, hs, bin_width).curve()
        b_rel = BinnedRuns(zs, hr, bin_width).curve()
        b_above = BinnedRuns(zs, ha, bin_width).curve()
        keep = b_max.z >= 0
        out[str(D)] = {"z": b_max.z[keep], "max_heave": b_max.mean[keep],
                       "max_heave_se": b_max.se[keep],
                       "max_rise": b_rel.mean[keep], "max_rise_se": b_rel.se[keep],
                       "heave_above_object": b_above.mean[keep],
                       "heave_above_object_se": b_above.se[keep], "n_runs": len(dss),
                       "baseline": float(np.mean(base)),
                       "peak": float(np.nanmax(b_max.mean)),
                       "z_at_peak": float(b_max.z[int(np.nanargmax(b_max.mean))]),
                       "at": {str(q): list(_at(q * D, b_max.z, b_max.mean, b_max.se**2))
                              for q in TABLE_DEPTHS_D}}
    out["definition"] = ("max_heave: max over columns of surface_y - h_s after each step, "
                         "against the depth of the object's top after the step (z - 2), mean "
                         "over runs; baseline: the same for the settled bed (its roughness); "
                         "max_rise: max over columns of surface_y - surface_y0; "
                         "heave_above_object: surface_above_object - h_s")
    return out


def tracer_zones(wedge_D):
    """Zones of initial distance |x0| from the axis, in units of D, for a lifted
    wedge of half-width ``wedge_D`` (in D) at the tracers' depth.

    The convection the wedge drives scales with the wedge, not with D (for
    D = 4 it is 18 D wide): near the track is the inner third of the wedge
    (at least 2 D), the flanks are the rest of it (to at least 6 D), far is
    beyond twice its half-width.
    """
    near = max(2.0, wedge_D / 3)
    flank = max(6.0, wedge_D)
    return {"axis": (0.0, 1.0), "near": (0.0, near), "flank": (near, flank),
            "far": (max(flank, 2 * wedge_D), np.inf)}


TRACER_BINS_D = (0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 64.0)


def _tracers(primary, n_boot, seed):
    runs = [r for r in primary if "tracer_x" in r.extras and "tracer_x0" in r.extras]
    if not runs:
        return None
    out = {}
    rng = np.random.default_rng(seed)
    for D, g in by_size(runs).items():
        per_run = []
        for r in g:
            t = tracks(r)
            # Only tracers the object passed under: below the surface, above its start.
            keep = t.y0 >= 2 * D
            per_run.append((np.abs(t.x0[keep]) / D, t.dx[-1][keep], t.dy[-1][keep]))
        x = np.concatenate([p[0] for p in per_run])
        dx = np.concatenate([p[1] for p in per_run]).astype(float)
        dy = np.concatenate([p[2] for p in per_run]).astype(float)
        d = np.hypot(dx, dy)
        edges = np.array(TRACER_BINS_D)
        prof = {"edges_D": edges, "mean_abs": [], "mean_dy": [], "count": []}
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = (x >= lo) & (x < hi)
            prof["count"].append(int(m.sum()))
            prof["mean_abs"].append(float(d[m].mean()) if m.any() else np.nan)
            prof["mean_dy"].append(float(dy[m].mean()) if m.any() else np.nan)

        depth0 = np.concatenate([r.h_s - tracks(r).y0 for r in g])
        wedge = (D + float(np.mean(depth0[depth0 >= 0])) / 3) / D
        zones_D = tracer_zones(wedge)

        def zones(parts):
            xx = np.concatenate([p[0] for p in parts])
            dd = np.concatenate([np.hypot(p[1], p[2]) for p in parts])
            yy = np.concatenate([p[2] for p in parts]).astype(float)
            res = {}
            for name, (lo, hi) in zones_D.items():
                m = (xx >= lo) & (xx < hi)
                res[name] = (dd[m].mean() if m.any() else np.nan,
                             yy[m].mean() if m.any() else np.nan, int(m.sum()))
            n_far = res["far"][2]
            # Floor the far mean at one lattice unit over all far tracers: finite ratio.
            far = max(res["far"][0], 1.0 / n_far) if n_far else np.nan
            ratio = res["near"][0] / far if n_far else np.nan
            return res, ratio

        res, ratio = zones(per_run)
        boot_ratio, boot_dy = [], []
        for _ in range(n_boot):
            pick = [per_run[i] for i in rng.integers(len(per_run), size=len(per_run))]
            rb, qb = zones(pick)
            boot_ratio.append(qb)
            boot_dy.append([rb[k][1] for k in ("axis", "near", "flank", "far")])
        boot_ratio = np.array(boot_ratio, float)
        boot_dy = np.array(boot_dy, float)

        def ci(a):
            a = a[np.isfinite(a)]
            return list(np.percentile(a, [2.5, 97.5])) if len(a) >= 10 else [np.nan, np.nan]

        # Width of the zone: where mean |d| falls to half its value near the track.
        centers = 0.5 * (edges[:-1] + edges[1:])
        prof_abs = np.array(prof["mean_abs"], float)
        half, zone = 0.5 * res["near"][0], np.nan
        for i in range(1, len(centers)):
            if np.isfinite(prof_abs[i]) and prof_abs[i] < half:
                a, b = prof_abs[i - 1], prof_abs[i]
                zone = centers[i - 1] + (centers[i] - centers[i - 1]) * (a - half) / (a - b) \
                    if np.isfinite(a) and a > b else centers[i]
                break
        field_ = DisplacementField(cell=(max(2.0, float(D)), 16.0)).compute(g)
        out[str(D)] = {
            "n_runs": len(g), "n_tracers": int(len(x)),
            "profile": prof,
            "zones_D": {k: list(v) for k, v in zones_D.items()},
            "zones": {k: {"mean_abs": v[0], "mean_dy": v[1], "count": v[2]}
                      for k, v in res.items()},
            "ratio_near_far": ratio, "ratio_ci": ci(boot_ratio),
            "zone_half_width_D": zone, "zone_half_width": zone * D,
            "wedge_half_width_D": wedge,
            "mean_dy_ci": {k: ci(boot_dy[:, j])
                           for j, k in enumerate(("axis", "near", "flank", "far"))},
            "field": {"x_edges": field_.x_edges, "y_edges": field_.y_edges,
                      "dx": field_.dx, "dy": field_.dy, "count": field_.count},
        }
    out["definition"] = ("displacement after the last step of tracers with y0 >= 2D, binned "
                         "by initial distance |x0| from the axis in units of D; zones (see "
                         "zones_D) scale with the wedge half-width w: near |x0| < max(2D, w/3), "
                         "flank up to max(6D, w), far beyond max(6D, 2w); ratio = mean "
                         "|displacement| near over far (floored at "
                         "1 / number of far tracers); zone_half_width: |x0| where the mean "
                         "|displacement| falls to half its value near the track; "
                         "wedge_half_width: D + z/3 at the tracers' mean initial depth; "
                         "intervals: "
                         "bootstrap over runs")
    return out


# -- claims ----------------------------------------------------------------------------

@dataclass(frozen=True)
class Claim:
    """One row of the claims table."""

    key: str
    claim: str
    paper: str
    measured: str
    interval: str
    verdict: str
    rule: str


def _fmt(v, p=3):
    """``v`` with ``p`` decimals (scientific when very large or small); "n/a" for NaN/None."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, (int, np.integer)):
        return str(v)
    a = abs(v)
    if a != 0 and (a >= 1e5 or a < 10.0 ** -p):
        return f"{v:.{max(p - 1, 1)}e}"
    return f"{v:.{p}f}"


def _ci(ci, p=3):
    if ci is None or any(c is None for c in ci):
        return "n/a"
    return f"[{_fmt(_f(ci[0]), p)}, {_fmt(_f(ci[1]), p)}]"


def claims(res: AnalysisResults) -> list[Claim]:
    """The paper's claims beside the measured values, with a verdict and its rule."""
    r = res if isinstance(res, dict) else res.to_dict()
    out = []

    # 1. collapse
    c = r.get("collapse")
    rule = (f"supported if F/D^2 vs z/D collapses within the errors (pooled chi^2 per point "
            f"<= {COLLAPSE_CHI2:g}) for all sizes, or from some D on with >= 2 sizes left "
            f"(the D it holds from is given); not supported if it holds for no such set, "
            f"neither in D nor in the fitted effective size D + d0; inconclusive with fewer "
            f"than 2 sizes")
    if not c:
        out.append(Claim("collapse", "F/D^2 collapses as a function of z/D",
                         "data collapse (Fig. 3)", "n/a", "n/a", "inconclusive", rule))
    else:
        q, on, eff = _f(c["quality"]), c["onset_D"], c["effective"]
        fit = c["fit"]
        meas = (f"chi^2/pt = {_fmt(q, 1)} (all D; rms spread {_fmt(100 * _f(c['spread']), 1)} %); "
                f"holds from D = {on if on is not None else 'none'}; with D + d0, "
                f"d0 = {_fmt(_f(eff['d0']), 2)}: chi^2/pt = {_fmt(_f(eff['quality']), 1)}, "
                f"holds from D = {eff['onset_D'] if eff['onset_D'] is not None else 'none'}; "
                f"best (a, b) = ({_fmt(_f(fit['a']), 2)}, {_fmt(_f(fit['b']), 2)})")
        hf = c.get("history_free")
        if hf:
            meas += (f"; history-free windows (D = {', '.join(map(str, hf['sizes']))}): "
                     f"chi^2/pt = {_fmt(_f(hf['quality']), 1)}")
        interval = (f"a {_ci(fit['a_ci'], 2)}, b {_ci(fit['b_ci'], 2)}, "
                    f"d0 {_ci(eff['d0_ci'], 2)} (95 %)")
        if q <= COLLAPSE_CHI2:
            verdict = "supported"
        elif on is not None:
            verdict = f"supported (from D = {on})"
        elif eff["onset_D"] is not None:
            verdict = f"supported with D + d0 (from D = {eff['onset_D']})"
        else:
            verdict = "not supported"
        out.append(Claim("collapse", "F/D^2 collapses as a function of z/D",
                         "data collapse, as in the experiment (Fig. 3)", meas, interval,
                         verdict, rule))

    # 2. lambda slightly above 2 asymptotically
    lam = r.get("lambda_") or {}
    asy = lam.get("asymptotic")
    lo_b, hi_b = LAMBDA_SLIGHTLY_ABOVE_2
    rule = (f"lambda fitted in the deepest history-free factor of 2 in z of the size (and "
            f"fill height) reaching the largest z/D (95 % bootstrap interval); supported if the interval lies in "
            f"({lo_b:g}, {hi_b:g}]; not supported if it lies above {hi_b:g}, or below {lo_b:g} "
            f"while the exponent has stopped rising (the 95 % upper bound of its change from "
            f"the factor of 2 below is <= {FLAT_RISE:g}); inconclusive otherwise (interval "
            f"straddles a bound, or below 2 and possibly still rising), or if no window was "
            f"checked for history; not supported, whatever the above, if the two tallest fill "
            f"heights of a size agree at no depth (then <F> is not a function of z alone at "
            f"that scale, and has no asymptotic exponent in z)")
    meas, interval, verdict = "n/a", "n/a", "inconclusive"
    if asy:
        ci = [_f(v) for v in asy["ci"]]
        prev = asy.get("previous")
        rise = None
        if prev is not None:
            # Change of lambda over the last factor of 2 in depth, normal approximation
            # from the two 95 % intervals.
            se = np.hypot((ci[1] - ci[0]) / 3.92, (_f(prev["ci"][1]) - _f(prev["ci"][0])) / 3.92)
            d = _f(asy["lambda"]) - _f(prev["lambda"])
            rise = (d - 1.96 * se, d + 1.96 * se)
        rising = rise is not None and rise[0] > 0
        flat = rise is not None and rise[1] <= FLAT_RISE
        if not asy["history_checked"]:
            verdict = "inconclusive"
        elif lo_b < ci[0] and ci[1] <= hi_b:
            verdict = "supported"
        elif ci[0] > hi_b or (ci[1] <= lo_b and flat):
            verdict = "not supported"
        else:
            verdict = "inconclusive"
        meas = (f"lambda = {_fmt(_f(asy['lambda']))} at D = {asy['D']}"
                + (f", H0 = {asy['H0']}" if asy.get("H0") else "") + ", "
                f"z/D in [{_fmt(asy['window_z_D'][0], 1)}, {_fmt(asy['window_z_D'][1], 1)}]"
                + ("" if asy["history_checked"] else " (window not checked for history)"))
        if prev is not None:
            meas += (f"; {_fmt(_f(prev['lambda']))} {_ci(prev['ci'])} one factor of 2 "
                     f"shallower, change {_ci(rise)}" + (" (still rising)" if rising else ""))
        tt = lam.get("two_term")
        if tt:
            meas += (f"; two-term c1 D z + c2 z^2: c1 = {_fmt(_f(tt['c1']))}, "
                     f"c2 = {_fmt(_f(tt['c2']), 4)} (chi^2/dof {_fmt(_f(tt['chi2_red']), 1)})")
        interval = _ci(asy["ci"]) + " (95 %)"
    dep = lam.get("history_dependent") or {}
    if dep and not (asy and asy.get("deep")):
        verdict, parts = "not supported", []
        for D, e in sorted(dep.items(), key=lambda t: int(t[0])):
            ws = "; ".join(f"z/D {_fmt(w['window_z_D'][0], 0)}-{_fmt(w['window_z_D'][1], 0)}: "
                           f"{_fmt(_f(w['lambda']), 2)} {_ci(w['ci'], 2)}" for w in e["windowed"])
            parts.append(f"D = {D}: <F>(z) from H0 = {e['H0'][0]} and {e['H0'][1]} differ at "
                         f"every depth (within errors in "
                         f"{_fmt(100 * _f(e['fraction_agree']), 0)} % of the bins, never in 3 "
                         f"consecutive ones); lambda at H0 = {e['H0'][1]} by window: {ws}")
        meas = "; ".join(parts) + ("" if not asy else f". History-free window: {meas}")
        interval = "per window above (95 %)" if not asy else interval + "; per window above"
    out.append(Claim("lambda", "lambda slightly above 2 (asymptotically)",
                     "F ~ z^lambda, lambda ~ 2, minutely faster than quadratic", meas,
                     interval, verdict, rule))

    # 3. alpha near 1
    itf = r.get("interface")
    lo_a, hi_a = ALPHA_NEAR_1
    rule = (f"poweroid z_I(r) = z0 - A r^alpha fitted to the mean interface at each depth "
            f"(in the primary runs' history windows, and in the runs of a size's tallest fill "
            f"height, flagged where no window is history-free there) "
            f"(columns r > D lifted in >= 90 % of the steps; depths with fewer than "
            f"{MIN_INTERFACE_COLUMNS} such columns are shown but not used); "
            f"95 % bootstrap interval over runs; a depth resolves alpha if its interval is no "
            f"wider than [{lo_a:g}, {hi_a:g}]; supported if every resolving depth's interval "
            f"lies in [{lo_a:g}, {hi_a:g}]; not supported if some resolving depth's interval "
            f"lies outside it; inconclusive otherwise (or if no depth resolves alpha)")
    fits = [f for D, e in (itf or {}).items() for f in e["fits"] if f.get("usable")]
    if not fits:
        out.append(Claim("alpha", "near-linear interface (alpha near 1)",
                         "interface almost linear, alpha ~ 1 (Fig. 2)", "n/a", "n/a",
                         "inconclusive", rule))
    else:
        res = [f for f in fits if f["alpha_ci"][1] - f["alpha_ci"][0] <= hi_a - lo_a + 1e-9]
        inside = [lo_a <= f["alpha_ci"][0] and f["alpha_ci"][1] <= hi_a for f in res]
        outside = [f["alpha_ci"][1] < lo_a or f["alpha_ci"][0] > hi_a for f in res]
        verdict = ("inconclusive" if not res else "not supported" if any(outside)
                   else "supported" if all(inside) else "inconclusive")
        Ds = sorted({int(D) for D in itf})
        meas = "; ".join(
            f"D={int(round(f['depth'] / f['depth_D']))}"
            + (f" H0={f['H0']}" if f.get("H0") else "")
            + (" (history-dependent)" if f.get("history_free") is False else "")
            + f" z/D={_fmt(f['depth_D'], 0)}: "
            f"alpha = {_fmt(_f(f['alpha']), 2)}"
            + (f" [{_fmt(_f(f['alpha_r_min_D_plus_4']), 2)} from r > D + 3]"
               if f.get("alpha_r_min_D_plus_4") is not None else "")
            + (f" (1+1/alpha = {_fmt(_f(f['consistency']['lambda_pred']), 2)} vs lambda "
               f"{_fmt(_f(f['consistency']['lambda']), 2)}: "
               f"{'consistent' if f['consistency']['consistent'] else 'inconsistent'})"
               if f.get("consistency") else "") for f in fits)
        interval = "; ".join(f"{_ci(f['alpha_ci'], 2)}" for f in fits) + " (95 %)"
        out.append(Claim("alpha", "near-linear interface (alpha near 1)",
                         "interface almost linear, alpha ~ 1; lambda = 1 + 1/alpha",
                         meas + f" (D = {', '.join(map(str, Ds))})", interval, verdict, rule))

    # 4. uncorrelated fluctuations
    fl = r.get("fluctuations")
    rule = ("autocorrelation of the standardised residuals F - <F>(z) over lags 1-20 (fewer "
            "for short runs) against "
            "95 % white-noise bands; one-sided binomial test of the number of lags outside "
            "(level 0.05); supported if the test passes and lag 1 is inside its band; not "
            "supported if the test fails; inconclusive if it passes with lag 1 outside")
    if not fl:
        out.append(Claim("fluctuations", "uncorrelated force fluctuations",
                         "fluctuations seem entirely uncorrelated (Fig. 4)", "n/a", "n/a",
                         "inconclusive", rule))
    else:
        a1, b1 = _f(fl["acf"][0]), _f(fl["band"][0])
        if not fl["uncorrelated"]:
            verdict = "not supported"
        elif abs(a1) <= b1:
            verdict = "supported"
        else:
            verdict = "inconclusive"
        rc = fl.get("relative_change_acf") or {}
        meas = (f"residual ACF lag 1 = {_fmt(a1)} (band +-{_fmt(b1, 4)}), "
                f"{fl['lags_outside']}/{len(fl['lags'])} lags outside, p = "
                f"{_fmt(_f(fl['p_value']), 2)}")
        if rc.get("acf"):
            meas += f"; ACF of dF/F at lag 1 = {_fmt(_f(rc['acf'][0]))}"
        out.append(Claim("fluctuations", "uncorrelated force fluctuations",
                         "fluctuations seem entirely uncorrelated (Fig. 4)", meas,
                         f"band +-{_fmt(b1, 4)} (95 %, lag 1)", verdict, rule))

    # 5. stick-slip
    st = r.get("stickslip")
    rule = (f"slips: drops F_k - F_(k+1) above the {int(100 * 0.9)} % quantile of |dF| / local "
            f"mean; a slip k coincides with a wake-void collapse if the void (measured after "
            f"each relaxation) shrinks in step k or k+1; supported if >= {MIN_SLIPS} slips and "
            f"the fraction coinciding exceeds the base rate of that two-step window over all "
            f"steps "
            f"(one-sided binomial test, p < 0.05); not supported if >= {MIN_SLIPS} slips and "
            f"p >= 0.05; inconclusive otherwise")
    if not st:
        out.append(Claim("stickslip", "stick-slip in the wake",
                         "jams in the wake, slips when they resolve (Fig. 5)", "n/a", "n/a",
                         "inconclusive", rule))
    else:
        n, p = st["n_events_tested"], _f(st["p_value"])
        if n < MIN_SLIPS:
            verdict = "inconclusive"
        else:
            verdict = "supported" if p < 0.05 else "not supported"
        frac = _f(st["fraction_coincide"])
        meas = (f"{st['n_events']} slips in {st['n_runs']} runs ({n} away from the ends); "
                f"{st['coincide_void_collapse']} "
                f"({_fmt(100 * frac, 1)} %) with a wake-void collapse vs base rate "
                f"{_fmt(100 * _f(st['base_rate_void_collapse']), 1)} %, p = {_fmt(p, 2)}")
        if st.get("relative_size"):
            meas += (f"; drop / local mean: median {_fmt(_f(st['relative_size']['median']))}, "
                     f"max {_fmt(_f(st['relative_size']['max']))}")
        lo, hi = _wilson(st["coincide_void_collapse"], n)
        out.append(Claim("stickslip", "stick-slip in the wake",
                         "jams in the wake, slips when they resolve (Fig. 5)", meas,
                         f"fraction {_ci([lo, hi])} (95 % Wilson)", verdict, rule))

    # 6. convective zone
    tr = r.get("tracers")
    rule = (f"final displacement of tracers vs initial distance |x0| from the axis, in zones "
            f"that scale with the lifted wedge's half-width w = D + z/3 at the tracers' mean "
            f"depth: near |x0| < max(2D, w/3), flanks up to max(6D, w), far beyond "
            f"max(6D, 2w); supported "
            f"if mean |d| near exceeds that far by more than "
            f"{CONVECTIVE_RATIO:g}x (lower bound of the 95 % bootstrap interval over runs) and "
            f"the mean dy near the axis is > 0 while that at the flanks "
            f"is < 0, both intervals excluding 0, and the zone stays inside "
            f"the lifted wedge (the |x0| where mean |d| halves is below the wedge half-width "
            f"D + z/3 at the tracers' mean depth); not supported if the ratio's upper bound is "
            f"below {CONVECTIVE_RATIO:g}; inconclusive otherwise")
    per = {D: e for D, e in (tr or {}).items() if D != "definition"}
    if not per:
        out.append(Claim("convective", "convective zone near the track",
                         "tracers near the track move up and out, then down and in (Fig. 6)",
                         "n/a", "n/a", "inconclusive", rule))
    else:
        verdicts, meas, ints = [], [], []
        for D, e in sorted(per.items(), key=lambda t: int(t[0])):
            rci = [_f(v) for v in e["ratio_ci"]]
            near_ci = [_f(v) for v in e["mean_dy_ci"]["near"]]
            flank_ci = [_f(v) for v in e["mean_dy_ci"]["flank"]]
            pattern = near_ci[0] > 0 and flank_ci[1] < 0
            confined = _f(e.get("zone_half_width_D")) < _f(e.get("wedge_half_width_D"))
            if rci[0] > CONVECTIVE_RATIO and pattern and confined:
                verdicts.append("supported")
            elif rci[1] < CONVECTIVE_RATIO:
                verdicts.append("not supported")
            else:
                verdicts.append("inconclusive")
            z = e["zones"]
            meas.append(f"D={D} ({verdicts[-1]}): |d| near/far = "
                        f"{_fmt(_f(e['ratio_near_far']), 2)} "
                        f"({_fmt(_f(z['near']['mean_abs']), 2)} vs "
                        f"{_fmt(_f(z['far']['mean_abs']), 2)}); mean dy near "
                        f"{_fmt(_f(z['near']['mean_dy']), 2)}, flank "
                        f"{_fmt(_f(z['flank']['mean_dy']), 2)}; zone half-width "
                        f"{_fmt(_f(e.get('zone_half_width_D')), 1)} D vs wedge "
                        f"{_fmt(_f(e.get('wedge_half_width_D')), 1)} D")
            ints.append(f"D={D}: ratio {_ci(e['ratio_ci'], 2)}, dy near {_ci(near_ci, 2)}, "
                        f"flank {_ci(flank_ci, 2)}")
        verdict = verdicts[0] if len(set(verdicts)) == 1 else "inconclusive"
        out.append(Claim("convective", "convective zone near the track",
                         "convective zone, not penetrating far from the track (Fig. 6)",
                         "; ".join(meas), "; ".join(ints) + " (95 %)", verdict,
                         rule + "; with several sizes, the verdict is theirs if they agree, "
                                "else inconclusive"))

    # 7. the experiment's exponent, for comparison
    whole = lam.get("whole_window") or {}
    parts = [f"D={D}: {_fmt(_f(w['lambda']))} {_ci(w['ci'])} (z/D "
             f"{_fmt(w['window_z_D'][0], 1)}-{_fmt(w['window_z_D'][1], 1)}"
             f"{'' if w['history_checked'] else ', history not checked'})"
             for D, w in sorted(whole.items(), key=lambda t: int(t[0]))]
    above = [(_f(w["ci"][0]) > LAMBDA_EXPERIMENT) for w in whole.values()]
    below = [(_f(w["ci"][1]) < LAMBDA_EXPERIMENT) for w in whole.values()]
    comp = ("n/a" if not whole else "model steeper than the experiment" if all(above)
            else "model shallower than the experiment" if all(below)
            else "mixed: some sizes consistent with 1.6 or on either side")
    out.append(Claim("experiment", "experiment's withdrawal exponent (for comparison)",
                     f"lambda ~ {LAMBDA_EXPERIMENT} ({EXPERIMENT_REF})",
                     "; ".join(parts) or "n/a", "95 % bootstrap", f"comparison: {comp}",
                     "lambda fitted over each size's whole trusted window, compared with 1.6: "
                     "steeper/shallower if the interval excludes 1.6"))
    return out


def _wilson(k, n, z=1.96):
    if not n:
        return np.nan, np.nan
    p = min(max(k / n, 0.0), 1.0)
    den = 1 + z**2 / n
    c = (p + z**2 / (2 * n)) / den
    h = z * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / den
    return c - h, c + h


# -- text ------------------------------------------------------------------------------

def format_table(res: AnalysisResults, width: int = 100) -> str:
    """A readable summary of the results for a terminal."""
    import textwrap
    r = res.to_dict() if isinstance(res, AnalysisResults) else res
    e = r["ensemble"]
    lines = [f"ensemble: {e['n_runs']} runs, W={e['family']['W']}, primary H0={e['primary_H0']}, "
             f"sizes D={', '.join(map(str, e['sizes']))}"]
    for k, n in e["runs"].items():
        lines.append(f"  {k}: {n} runs")
    if e["extras"]:
        lines.append("  extras: " + "; ".join(
            f"{name} ({', '.join(f'D={D}: {n}' for D, n in c.items())})"
            for name, c in e["extras"].items()))
    lines.append("depth windows (z):")
    for D, w in e["window"].items():
        lines.append(f"  D={D}: " + ("none" if w["z"] is None else
                                     f"{_fmt(w['z'][0], 1)} .. {_fmt(w['z'][1], 1)}")
                     + (" (history-checked)" if w["history_checked"] else
                        " (default; history not checked)"))
    lines.append("")
    lines.append("F/D^2 at z/D =   " + "".join(f"{q:>16g}" for q in TABLE_DEPTHS_D))
    for D, row in r["force"]["F_over_D2"].items():
        lines.append(f"  D={D:<4}         " + "".join(
            f"{_fmt(_f(v[0]), 2):>9} +-{_fmt(_f(v[1]), 2):<5}" if v[0] is not None
            else f"{'':>16}" for v in row.values()))
    lam = r.get("lambda_") or {}
    if lam.get("local"):
        lines.append("lambda_eff at z/D =" + "".join(f"{q:>16g}" for q in TABLE_DEPTHS_D))
        for D, e2 in lam["local"].items():
            cells = []
            for q in TABLE_DEPTHS_D:
                a = e2["at"].get(str(q))
                cells.append(f"{'':>16}" if not a or a["lambda_eff"] is None else
                             f"{a['lambda_eff']:>9.3f} {'+-' + format(((a['upper'] or 0) - (a['lower'] or 0)) / 2, '.3f'):<6}"
                             + ("" if a["trusted"] else "*"))
            lines.append(f"  D={D:<4}           " + "".join(cells))
        lines.append("  (band: 68 % bootstrap; * outside the trusted window)")
    if lam.get("windowed"):
        lines.append("windowed power laws (95 % bootstrap):")
        for w in lam["windowed"]:
            lines.append(f"  D={w['D']:<3} z/D {w['window_z_D'][0]:6.1f}-{w['window_z_D'][1]:<6.1f} "
                         f"lambda = {w['lambda']:.3f} {_ci(w['ci'])}"
                         + ("" if w["history_checked"] else "  (history not checked)"))
    if lam.get("two_term"):
        t = lam["two_term"]
        lines.append(f"two-term fit c1 D z + c2 z^2: c1 = {t['c1']:.4f} +- {t['c1_se']:.4f}, "
                     f"c2 = {t['c2']:.5f} +- {t['c2_se']:.5f}, chi^2/dof = {t['chi2_red']:.2f}")
    h = r.get("history")
    if h:
        lines.append("history (curves from different H0):")
        for D, ent in h.items():
            for hh, cmp in ent["comparisons"].items():
                w = cmp["window"]
                lines.append(f"  D={D}, H0 {ent['H0'][0]} vs {hh}: agree for z in "
                             + ("none" if w is None else f"[{w[0]:.1f}, {w[1]:.1f}]")
                             + f" ({_fmt(100 * _f(cmp['fraction_agree']), 0)} % of bins within 2 se)")
                for zq, pts in cmp["points"].items():
                    a, b = pts[str(ent["H0"][0])], pts[hh]
                    if a[0] is not None and b[0] is not None:
                        lines.append(f"    <F>(z={float(zq):g}) = {a[0]:.1f} +- {a[1]:.1f} vs "
                                     f"{b[0]:.1f} +- {b[1]:.1f}")
                for hk, f in (cmp.get("fits") or {}).items():
                    if f:
                        lines.append(f"    H0={hk}: lambda = {f['lambda']:.3f} {_ci(f['ci'])} "
                                     f"in z {f['window_z'][0]:.1f}-{f['window_z'][1]:.1f}")
    lines.append("")
    lines.append("claims:")
    for c in claims(res):
        lines.append(f"* {c.claim}: {c.verdict.upper()}")
        lines += textwrap.wrap(f"measured: {c.measured}", width, initial_indent="    ",
                               subsequent_indent="      ")
        lines += textwrap.wrap(f"interval: {c.interval}", width, initial_indent="    ",
                               subsequent_indent="      ")
    if r.get("notes"):
        lines.append("")
        lines += ["note: " + n for n in r["notes"]]
    return "\n".join(lines)
