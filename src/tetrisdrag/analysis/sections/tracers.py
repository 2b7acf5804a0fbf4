"""The tracer section: displacement against the initial distance from the track."""

from __future__ import annotations

import numpy as np

from .. import claims
from ..runs import by_size
from ..stats import percentile_interval, resample_runs
from ..study import Figure, Study
from ..tracers import DisplacementField, tracks

ZONES = ("axis", "near", "flank", "far")
DEFINITION = ("displacement after the last step of tracers with y0 >= {y0_min_D:g}D, binned "
              "by initial distance |x0| from the axis in units of D; zones (see "
              "zones_D) scale with the wedge half-width w: near |x0| < max(2D, w/3), "
              "flank up to max(6D, w), far beyond max(6D, 2w); ratio = mean "
              "|displacement| near over far (floored at "
              "1 / number of far tracers); zone_half_width: |x0| where the mean "
              "|displacement| falls to half its value near the track; "
              "wedge_half_width: D + z/3 at the tracers' mean initial depth; "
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


def _per_run(g, D, y0_min_D):
    """Per run: ``|x0| / D, dx, dy`` of the tracers the object passed under."""
    out = []
    for r in g:
        t = tracks(r)
        # Only tracers the object passed under: below the surface, above its start.
        keep = t.y0 >= y0_min_D * D
        out.append((np.abs(t.x0[keep]) / D, t.dx[-1][keep], t.dy[-1][keep]))
    return out


def _profile(x, d, dy, edges):
    prof = {"edges_D": edges, "mean_abs": [], "mean_dy": [], "count": []}
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (x >= lo) & (x < hi)
        prof["count"].append(int(m.sum()))
        prof["mean_abs"].append(float(d[m].mean()) if m.any() else np.nan)
        prof["mean_dy"].append(float(dy[m].mean()) if m.any() else np.nan)
    return prof


def _zones(parts, zones_D):
    """Mean |d|, mean dy and count per zone, and the near/far ratio."""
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
    return res, (res["near"][0] / far if n_far else np.nan)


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


def field(g) -> dict:
    """The mean displacement by the end of the runs ``g`` on the tracer grid, sides folded.

    One cell per grid point of the tracers' initial positions (every run picks
    them on the same grid); ``x_mean, y_mean`` are the mean initial position
    of each cell's tracers, where its arrow starts.
    """
    parts = [tracks(r) for r in g]
    x0 = np.abs(np.concatenate([t.x0 for t in parts]).astype(float))
    y0 = np.concatenate([t.y0 for t in parts]).astype(float)
    cell = (grid_spacing(x0), grid_spacing(y0))
    f = DisplacementField(cell=cell).compute(g)
    bins = (f.x_edges, f.y_edges)
    with np.errstate(invalid="ignore", divide="ignore"):
        x_mean = np.histogram2d(x0, y0, bins, weights=x0)[0] / f.count
        y_mean = np.histogram2d(x0, y0, bins, weights=y0)[0] / f.count
    return {"cell": list(cell), "folded": True, "x_edges": f.x_edges, "y_edges": f.y_edges,
            "x_mean": x_mean, "y_mean": y_mean, "dx": f.dx, "dy": f.dy, "count": f.count}


def _size(g, D, cfg, rng):
    per_run = _per_run(g, D, cfg.tracer_y0_min_D)
    x = np.concatenate([p[0] for p in per_run])
    dx = np.concatenate([p[1] for p in per_run]).astype(float)
    dy = np.concatenate([p[2] for p in per_run]).astype(float)
    edges = np.array(cfg.tracer_bins_D)
    prof = _profile(x, np.hypot(dx, dy), dy, edges)
    depth0 = np.concatenate([r.h_s - tracks(r).y0 for r in g])
    wedge = (D + float(np.mean(depth0[depth0 >= 0])) / 3) / D
    zones_D = tracer_zones(wedge)
    res, ratio = _zones(per_run, zones_D)
    boot_ratio, boot_dy = [], []
    for rows in resample_runs(len(per_run), cfg.n_boot, rng):
        rb, qb = _zones([per_run[i] for i in rows], zones_D)
        boot_ratio.append(qb)
        boot_dy.append([rb[k][1] for k in ZONES])
    boot_ratio, boot_dy = np.array(boot_ratio, float), np.array(boot_dy, float)
    zone = _half_width(edges, np.array(prof["mean_abs"], float), res["near"][0])
    return {
        "n_runs": len(g), "n_tracers": int(len(x)), "profile": prof,
        "zones_D": {k: list(v) for k, v in zones_D.items()},
        "zones": {k: {"mean_abs": v[0], "mean_dy": v[1], "count": v[2]} for k, v in res.items()},
        "ratio_near_far": ratio, "ratio_ci": _ci(boot_ratio, cfg.level),
        "zone_half_width_D": zone, "zone_half_width": zone * D, "wedge_half_width_D": wedge,
        "mean_dy_ci": {k: _ci(boot_dy[:, j], cfg.level) for j, k in enumerate(ZONES)},
        "field": field(g),
    }


def tracers(ctx) -> dict | None:
    """Per size with tracers: the displacement profile, zones, near/far ratio, field."""
    runs = [r for r in ctx.primary if "tracer_x" in r.extras and "tracer_x0" in r.extras]
    if not runs:
        return None
    rng = np.random.default_rng(ctx.cfg.seed)
    out = {str(D): _size(g, D, ctx.cfg, rng) for D, g in by_size(runs).items()}
    out["definition"] = DEFINITION.format(y0_min_D=ctx.cfg.tracer_y0_min_D)
    return out


TRACERS = Study(
    "tracers", "tracers", tracers, claims=(claims.CONVECTIVE,),
    figures=(Figure("fig6_tracer_tracks", "Fig. 6 analogue: tracer tracks around the object's "
                    "path", "tetrisdrag.plot.paper:tracer_tracks_figure", "inputs"),
             Figure("displacement_field", "mean tracer displacement over initial positions",
                    "tetrisdrag.plot.paper:displacement_field_figure", "inputs")))
