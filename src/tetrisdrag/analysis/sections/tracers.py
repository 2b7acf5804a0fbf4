"""The tracer section: displacement against the initial distance from the track."""

from __future__ import annotations

import numpy as np

from ..runs import by_size
from ..tracers import DisplacementField, tracks

#: Edges (|x0| / D) of the displacement profile.
TRACER_BINS_D = (0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 64.0)
ZONES = ("axis", "near", "flank", "far")
DEFINITION = ("displacement after the last step of tracers with y0 >= 2D, binned "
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


def _per_run(g, D):
    """Per run: ``|x0| / D, dx, dy`` of the tracers the object passed under."""
    out = []
    for r in g:
        t = tracks(r)
        # Only tracers the object passed under: below the surface, above its start.
        keep = t.y0 >= 2 * D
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


def _ci(a):
    a = a[np.isfinite(a)]
    return list(np.percentile(a, [2.5, 97.5])) if len(a) >= 10 else [np.nan, np.nan]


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


def _size(g, D, n_boot, rng):
    per_run = _per_run(g, D)
    x = np.concatenate([p[0] for p in per_run])
    dx = np.concatenate([p[1] for p in per_run]).astype(float)
    dy = np.concatenate([p[2] for p in per_run]).astype(float)
    edges = np.array(TRACER_BINS_D)
    prof = _profile(x, np.hypot(dx, dy), dy, edges)
    depth0 = np.concatenate([r.h_s - tracks(r).y0 for r in g])
    wedge = (D + float(np.mean(depth0[depth0 >= 0])) / 3) / D
    zones_D = tracer_zones(wedge)
    res, ratio = _zones(per_run, zones_D)
    boot_ratio, boot_dy = [], []
    for _ in range(n_boot):
        rb, qb = _zones([per_run[i] for i in rng.integers(len(per_run), size=len(per_run))],
                        zones_D)
        boot_ratio.append(qb)
        boot_dy.append([rb[k][1] for k in ZONES])
    boot_ratio, boot_dy = np.array(boot_ratio, float), np.array(boot_dy, float)
    zone = _half_width(edges, np.array(prof["mean_abs"], float), res["near"][0])
    field_ = DisplacementField(cell=(max(2.0, float(D)), 16.0)).compute(g)
    return {
        "n_runs": len(g), "n_tracers": int(len(x)), "profile": prof,
        "zones_D": {k: list(v) for k, v in zones_D.items()},
        "zones": {k: {"mean_abs": v[0], "mean_dy": v[1], "count": v[2]} for k, v in res.items()},
        "ratio_near_far": ratio, "ratio_ci": _ci(boot_ratio),
        "zone_half_width_D": zone, "zone_half_width": zone * D, "wedge_half_width_D": wedge,
        "mean_dy_ci": {k: _ci(boot_dy[:, j]) for j, k in enumerate(ZONES)},
        "field": {"x_edges": field_.x_edges, "y_edges": field_.y_edges,
                  "dx": field_.dx, "dy": field_.dy, "count": field_.count},
    }


def tracers(ctx) -> dict | None:
    """Per size with tracers: the displacement profile, zones, near/far ratio, field."""
    runs = [r for r in ctx.primary if "tracer_x" in r.extras and "tracer_x0" in r.extras]
    if not runs:
        return None
    rng = np.random.default_rng(ctx.cfg.seed)
    out = {str(D): _size(g, D, ctx.cfg.n_boot, rng) for D, g in by_size(runs).items()}
    out["definition"] = DEFINITION
    return out
