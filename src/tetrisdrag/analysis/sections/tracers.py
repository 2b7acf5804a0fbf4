"""The tracer section: displacement against the initial distance from the track."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import claims
from ..circulation import enclosed_area, turned_back
from ..cluster import ClusterShape
from ..errors import AnalysisError
from ..runs import by_size
from ..section import BySize
from ..stats import bootstrap, counts, percentile_interval, resample_runs, resampled_means
from ..study import Figure, Intervals, Study, paper_figure
from ..tracers import DisplacementField, Tracks, tracks

#: Depth bands (equal numbers of tracers) in which the zone's width is compared with the
#: lifted cluster's reach.
N_BANDS = 3

ZONES = ("axis", "near", "flank", "far")
DEFINITION = ("displacement after the last step of tracers with y0 >= {y0_min_D:g}D, binned "
              "by initial distance |x0| from the axis in units of D; zones (see "
              "zones_D) scale with the wedge half-width w: near |x0| < max(2D, w/3), "
              "flank up to max(6D, w), far beyond max(6D, 2w); ratio = mean "
              "|displacement| near over far (floored at "
              "1 / number of far tracers); zone_half_width: |x0| where the mean "
              "|displacement| falls to half its value near the track; "
              "wedge_half_width: the lifted cluster's measured half-width (mean of its "
              "reach ahead and behind, columns lifted in half the steps) at the tracers' "
              "mean initial depth (D + z/3 where the runs hold no interface); circulation: "
              "the signed area each tracer's path encloses with its chord, folded so that "
              "a roll up near the axis and down on the flank is positive, in D^2, and the "
              "fraction of paths that rise and fall back by 2 rows or more; "
              "intervals: bootstrap over runs")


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


def _passed(t, D, y0_min_D):
    """A run's tracks ``t``: ``|x0| / D, dx, dy`` of the tracers the object passed under."""
    keep = t.y0 >= y0_min_D * D          # below the surface, above the object's start
    return np.abs(t.x0[keep]) / D, t.dx[-1][keep], t.dy[-1][keep]


def _profile(x, d, dy, edges):
    prof = {"edges_D": edges, "mean_abs": [], "mean_dy": [], "count": []}
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (x >= lo) & (x < hi)
        prof["count"].append(int(m.sum()))
        prof["mean_abs"].append(float(d[m].mean()) if m.any() else np.nan)
        prof["mean_dy"].append(float(dy[m].mean()) if m.any() else np.nan)
    return prof


def _zone_sums(per_run, zones_D) -> np.ndarray:
    """Per run and zone: the sum of ``|d|``, the sum of ``dy`` and the count of tracers."""
    sums = np.zeros((len(per_run), len(zones_D), 3))
    for i, (x, dx, dy) in enumerate(per_run):
        d, dy = np.hypot(dx, dy), dy.astype(float)
        for k, (lo, hi) in enumerate(zones_D.values()):
            m = (x >= lo) & (x < hi)
            sums[i, k] = d[m].sum(), dy[m].sum(), m.sum()
    return sums


def _zone_means(total, zones_D):
    """From sums over runs (``(..., zone, 3)``): mean ``|d|`` and ``dy`` per zone, and the
    near/far ratio, the far mean floored at one lattice unit over all far tracers."""
    names = list(zones_D)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = total[..., :2] / total[..., 2:]
        n_far = total[..., names.index("far"), 2]
        far = np.where(n_far > 0, np.maximum(mean[..., names.index("far"), 0], 1.0 / n_far),
                       np.nan)
        return mean, mean[..., names.index("near"), 0] / far


def _zones(per_run, zones_D):
    """Mean |d|, mean dy and count per zone, and the near/far ratio."""
    total = _zone_sums(per_run, zones_D).sum(axis=0)
    mean, ratio = _zone_means(total, zones_D)
    res = {name: (float(mean[k, 0]), float(mean[k, 1]), int(total[k, 2]))
           for k, name in enumerate(zones_D)}
    return res, float(ratio)


def _boot_zones(per_run, zones_D, idx):
    """:func:`_zones`' near/far ratio and mean dy per zone (in :data:`ZONES`' order) of
    each resample of runs ``idx``, from each run's sums per zone."""
    total = np.einsum("bi,izc->bzc", counts(idx, len(per_run)), _zone_sums(per_run, zones_D))
    mean, ratio = _zone_means(total, zones_D)
    return ratio, mean[:, [list(zones_D).index(k) for k in ZONES], 1]


def _ci(a, level):
    a = a[np.isfinite(a)]
    return list(percentile_interval(a, level)) if len(a) >= 10 else [np.nan, np.nan]


def _half_width(edges, prof_abs, near):
    """Where mean |d| falls to half its value near the track (in D)."""
    centers = 0.5 * (edges[:-1] + edges[1:])
    half = 0.5 * near
    for i in range(1, len(centers)):
        if np.isfinite(prof_abs[i]) and prof_abs[i] < half:
            a, b = prof_abs[i - 1], prof_abs[i]
            return centers[i - 1] + (centers[i] - centers[i - 1]) * (a - half) / (a - b) \
                if np.isfinite(a) and a > b else centers[i]
    return np.nan


def grid_spacing(v, jitter: float = 2.0) -> float:
    """Spacing of the grid the values ``v`` cluster on (tracers sit near grid points).

    Values closer than ``jitter`` are one cluster; the spacing is the median
    gap between cluster means (4 if there are fewer than two clusters).
    """
    u = np.sort(np.asarray(v, float))
    if len(u) < 2:
        return 4.0
    cut = np.flatnonzero(np.diff(u) > jitter) + 1
    means = np.array([c.mean() for c in np.split(u, cut)])
    return float(np.median(np.diff(means))) if len(means) > 1 else 4.0


def field(finals) -> dict:
    """The mean displacement by the end of the runs on the tracer grid, sides folded, from
    their tracks' ends (:func:`_ends`).

    One cell per grid point of the tracers' initial positions (every run picks
    them on the same grid); ``x_mean, y_mean`` are the mean initial position
    of each cell's tracers, where its arrow starts.
    """
    x0 = np.abs(np.concatenate([t.x0 for t in finals]).astype(float))
    y0 = np.concatenate([t.y0 for t in finals]).astype(float)
    cell = (grid_spacing(x0), grid_spacing(y0))
    f = DisplacementField(cell=cell).compute(finals)
    bins = (f.x_edges, f.y_edges)
    with np.errstate(invalid="ignore", divide="ignore"):
        x_mean = np.histogram2d(x0, y0, bins, weights=x0)[0] / f.count
        y_mean = np.histogram2d(x0, y0, bins, weights=y0)[0] / f.count
    return {"cell": list(cell), "folded": True, "x_edges": f.x_edges, "y_edges": f.y_edges,
            "x_mean": x_mean, "y_mean": y_mean, "dx": f.dx, "dy": f.dy, "count": f.count}


def _reach(g, D, depths, cfg):
    """The lifted cluster's half-width (mean of its reach on the two sides, in D) at the
    depths ``depths`` (rows), with intervals; None where the runs hold no interface."""
    if not all("interface_y" in r.extras for r in g):
        return None
    try:
        cs = ClusterShape(at_D=np.asarray(depths) / D, n_boot=cfg.n_boot, ci=cfg.level,
                          seed=cfg.seed, z_min_D=cfg.z_min_D, floor_D=cfg.floor_D,
                          bin_width=cfg.bin_width).compute({"0:1": g})
    except AnalysisError:
        return None
    half = 0.5 * (cs.lead_extent[0] + cs.trail_extent[0])
    lo = 0.5 * (cs.lead_extent_ci[0, 0] + cs.trail_extent_ci[0, 0])
    hi = 0.5 * (cs.lead_extent_ci[1, 0] + cs.trail_extent_ci[1, 0])
    return half, np.stack([lo, hi])


def _path(r, t, D, y0_min_D):
    """Of run ``r`` and its tracks ``t``: ``|x0| / D``, initial depth ``z0``, the folded
    enclosed area (D^2), whether the path turned back, and the final ``|d|`` of the
    tracers the object passed under."""
    keep = t.y0 >= y0_min_D * D
    x = np.vstack([np.zeros(len(t.x0)), t.dx]).astype(float)
    y = np.vstack([np.zeros(len(t.y0)), t.dy]).astype(float)
    area = -np.sign(t.x0) * enclosed_area(x, y) / D**2
    return {"x": np.abs(t.x0[keep]) / D, "z0": (r.h_s - t.y0[keep]).astype(float),
            "area": area[keep], "back": turned_back(y, 2.0)[keep],
            "d": np.hypot(t.dx[-1], t.dy[-1])[keep].astype(float)}


def _ends(t) -> Tracks:
    """Tracks ``t`` cut to their last step (all a run's final displacement needs)."""
    return Tracks(t.x0, t.y0, t.dx[-1:].copy(), t.dy[-1:].copy())   # not views: they hold it all


def _boot(stat, n, cfg):
    if n < 2:
        v = stat(np.zeros((1, 1), dtype=np.int64))[0]
        return np.full((2,) + np.shape(v), np.nan)
    return np.stack(bootstrap(stat, n, n_boot=cfg.n_boot, seed=cfg.seed, level=cfg.level))


def circulation(paths, reach_D, cfg) -> dict:
    """Folded enclosed area inside the lifted cluster's reach, and the fraction of paths
    turning back inside it against that beyond twice the reach, over runs."""
    cols = {k: [] for k in ("area", "n_in", "back_in", "n_far", "back_far")}
    for p in paths:
        inside, far = p["x"] < reach_D, p["x"] >= 2 * reach_D
        cols["area"].append(p["area"][inside].sum())
        cols["n_in"].append(inside.sum())
        cols["back_in"].append(p["back"][inside].sum())
        cols["n_far"].append(far.sum())
        cols["back_far"].append(p["back"][far].sum())
    a = {k: np.asarray(v, float) for k, v in cols.items()}

    def stat(idx):
        c = counts(idx, len(paths))
        with np.errstate(invalid="ignore", divide="ignore"):
            inside = (c @ a["back_in"]) / (c @ a["n_in"])
            far = (c @ a["back_far"]) / (c @ a["n_far"])
            return np.stack([(c @ a["area"]) / (c @ a["n_in"]), inside, far, inside - far], -1)

    value = stat(np.arange(len(paths))[None, :])[0]
    ci = _boot(stat, len(paths), cfg)
    names = ("area_inside", "turned_inside", "turned_far", "turned_excess")
    return {**{k: float(value[j]) for j, k in enumerate(names)},
            **{k + "_ci": ci[:, j].tolist() for j, k in enumerate(names)},
            "n_inside": int(a["n_in"].sum()), "n_far": int(a["n_far"].sum())}


def _half_widths(paths, edges, mask_of):
    """A statistic of run indices: the zone half-width of the tracers ``mask_of(p)``."""
    centers = 0.5 * (edges[:-1] + edges[1:])
    sums, ns = [], []
    for p in paths:
        m = mask_of(p)
        b = np.digitize(p["x"][m], edges) - 1
        ok = (b >= 0) & (b < len(centers))
        sums.append(np.bincount(b[ok], p["d"][m][ok], len(centers)))
        ns.append(np.bincount(b[ok], minlength=len(centers)))
    sums, ns = np.array(sums, float), np.array(ns, float)

    def stat(idx):
        c = counts(idx, len(paths))
        with np.errstate(invalid="ignore", divide="ignore"):
            prof = (c @ sums) / (c @ ns)
        return np.array([_half_width(edges, row, row[0]) for row in prof])
    return stat


def reach_at_heights(g, D, z0, cfg):
    """The lifted cluster's half-width at the depths ``z0`` (rows below the initial
    surface) over the object's passage: per object depth ``z`` of the window (on a grid of
    ``cfg.tracer_bins_D``-independent depths), the outermost columns lifted in half the
    steps or more whose cluster's lower boundary lies above ``z0`` (``u(r) <= z - z0``),
    the largest over ``z > z0``, the two sides averaged; in D, with intervals over runs.
    None where the runs hold no interface."""
    if not all("interface_y" in r.extras for r in g):
        return None
    top = min(r.z.max() for r in g) / D
    at = np.geomspace(max(cfg.z_min_D, 1.0), max(top - cfg.floor_D, cfg.z_min_D + 1), 10)
    cs = ClusterShape(at_D=at, n_boot=2, ci=cfg.level, seed=cfg.seed, z_min_D=cfg.z_min_D,
                      floor_D=cfg.floor_D, bin_width=cfg.bin_width)
    try:
        cs.D, cs.drives = D, ["0:1"]
        u, frac = cs._per_run(g, "0:1")                      # (runs, at, r), u in rows
    except AnalysisError:
        return None
    # Only the columns some resample can count: a mean over runs is at most their
    # largest (the margin keeps one that rounding could lift to the threshold); the
    # first column too, so that a reach of none reads 0.
    keep = (frac >= 0.5 - 1e-9).any(axis=(0, 1))
    keep[:1] = True
    cols = np.flatnonzero(keep)
    u, frac = u[..., cols], frac[..., cols]
    r = np.abs(cs.r[cols]) / D
    n = u.shape[0]
    flat_u = u.reshape(n, -1)
    flat_f = frac.reshape(n, -1)

    def stat(idx):
        mu = resampled_means(flat_u, idx).reshape((len(idx),) + u.shape[1:])
        mf = resampled_means(flat_f, idx).reshape((len(idx),) + u.shape[1:])
        out = np.zeros((len(idx), len(z0)))
        for k, h in enumerate(z0):
            depth = at * D - h                                # rows from the object up to z0
            ok = (mf >= 0.5) & (mu <= depth[None, :, None]) & (depth[None, :, None] > 0)
            out[:, k] = np.where(ok, r[None, None, :], 0).max(axis=(1, 2))
        return out

    value = stat(np.arange(n)[None, :])[0]
    return value, _boot(stat, n, cfg)


def zone_by_depth(paths, g, D, cfg) -> list:
    """Per depth band of the tracers' initial depth: the zone's half-width (in D) and the
    lifted cluster's half-width at that depth over the object's passage
    (:func:`reach_at_heights`), each with its interval."""
    z0 = np.concatenate([p["z0"] for p in paths])
    if len(z0) < 3 * N_BANDS:
        return []
    edges = np.quantile(z0, np.linspace(0, 1, N_BANDS + 1))
    bins = np.array(cfg.tracer_bins_D)
    means = [float(np.mean(z0[(z0 >= lo) & (z0 <= hi)])) for lo, hi in zip(edges[:-1], edges[1:])]
    reach = reach_at_heights(g, D, means, cfg)
    out = []
    for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
        def band(p, lo=lo, hi=hi):
            return (p["z0"] >= lo) & (p["z0"] <= hi)
        stat = _half_widths(paths, bins, band)
        out.append({"z_D": means[k] / D,
                    "half_width_D": float(stat(np.arange(len(paths))[None])[0]),
                    "half_width_ci": _boot(stat, len(paths), cfg).tolist(),
                    "reach_D": None if reach is None else float(reach[0][k]),
                    "reach_ci": None if reach is None else reach[1][:, k].tolist()})
    return out


def _size(g, D, cfg, rng):
    # Each run's tracks once, one run at a time: the whole tracks of all runs would
    # not fit in memory where there are many tracers and steps.
    per_run, paths, finals = [], [], []
    for r in g:
        t = tracks(r)
        per_run.append(_passed(t, D, cfg.tracer_y0_min_D))
        paths.append(_path(r, t, D, cfg.tracer_y0_min_D))
        finals.append(_ends(t))
    x = np.concatenate([p[0] for p in per_run])
    dx = np.concatenate([p[1] for p in per_run]).astype(float)
    dy = np.concatenate([p[2] for p in per_run]).astype(float)
    edges = np.array(cfg.tracer_bins_D)
    prof = _profile(x, np.hypot(dx, dy), dy, edges)
    depth0 = np.concatenate([r.h_s - t.y0 for r, t in zip(g, finals)])
    mean_depth = float(np.mean(depth0[depth0 >= 0]))
    reach = _reach(g, D, [mean_depth], cfg)
    wedge = (D + mean_depth / 3) / D if reach is None else float(reach[0][0])
    zones_D = tracer_zones(wedge)
    res, ratio = _zones(per_run, zones_D)
    boot_ratio, boot_dy = _boot_zones(per_run, zones_D,
                                      resample_runs(len(per_run), cfg.n_boot, rng))
    zone = _half_width(edges, np.array(prof["mean_abs"], float), res["near"][0])
    return {
        "n_runs": len(g), "n_tracers": int(len(x)), "profile": prof,
        "zones_D": {k: list(v) for k, v in zones_D.items()},
        "zones": {k: {"mean_abs": v[0], "mean_dy": v[1], "count": v[2]} for k, v in res.items()},
        "ratio_near_far": ratio, "ratio_ci": _ci(boot_ratio, cfg.level),
        "zone_half_width_D": zone, "zone_half_width": zone * D, "wedge_half_width_D": wedge,
        "reach_measured": reach is not None,
        "reach_ci": None if reach is None else reach[1][:, 0].tolist(),
        "circulation": circulation(paths, wedge, cfg),
        "by_depth": zone_by_depth(paths, g, D, cfg),
        "mean_dy_ci": {k: _ci(boot_dy[:, j], cfg.level) for j, k in enumerate(ZONES)},
        "field": field(finals),
    }


@dataclass(frozen=True, kw_only=True)
class TracersSection(BySize):
    """Per size with tracers: each entry's displacement profile, zones, near/far ratio,
    field, convective zone and circulation.

    Attributes
    ----------
    definition : str
        What each quantity is.
    """

    definition: str


def tracers(ctx) -> TracersSection | None:
    """Per size with tracers: the displacement profile, zones, near/far ratio, field."""
    runs = [r for r in ctx.primary if "tracer_x" in r.extras and "tracer_x0" in r.extras]
    if not runs:
        return None
    rng = np.random.default_rng(ctx.cfg.seed)
    return TracersSection(sizes={str(D): _size(g, D, ctx.cfg, rng)
                                 for D, g in by_size(runs).items()},
                          definition=DEFINITION.format(y0_min_D=ctx.cfg.tracer_y0_min_D))


TRACERS = Study(
    "tracers", "tracers", tracers, claims=(claims.CONVECTIVE,), result=TracersSection,
    figures=(paper_figure("fig6_tracer_tracks", "Fig. 6 analogue: tracer tracks around the "
                          "object's path", "tracer_tracks_figure", "one run, no intervals"),
             paper_figure("displacement_field", "mean tracer displacement over initial "
                          "positions", "displacement_field_figure",
                          "arrows: means over runs, no intervals"),
             Figure("convective", "the convective zone's half-width against the lifted "
                    "cluster's half-width at the same depth (bands of initial depth; dashed: "
                    "the rule's bound), and the fraction of tracer paths turning back inside "
                    "the reach and beyond twice it", "tetrisdrag.plot.tracers:convective_plot",
                    intervals=(Intervals("vertical error bars and the fractions'",
                                         method="percentile"),
                               Intervals("horizontal error bars (the reach)")))))
