"""The wall time of a preset, estimated from the per-run times another one measured."""

from __future__ import annotations

import numpy as np

from .presets import Preset


def estimate_runtime(sweeps: dict, preset: Preset, target: Preset, workers: int,
                     analysis_s: float, n_files: int) -> dict:
    """Estimate ``target``'s wall time from the per-run times measured for ``preset``.

    Per (sweep, D): the mean ``wall_time_s`` of the finished runs in the
    index. A (sweep, D) not measured is scaled from the same sweep's nearest
    size by the force sweep's ratio of the two sizes' times; a sweep measured
    at another fill height (or not at all), from the time measured for the
    nearest size at the nearest fill height, times the cube of the fill
    heights' ratio (rough). The sweeps' wall
    time is the sum of run times over ``workers``, times the overhead
    measured here (wall over ideal, at least 1). Analysis scales with the
    number of files.
    """
    times, ideal, wall = {}, 0.0, 0.0
    for name, s in sweeps.items():
        idx = s["index"]
        done = idx[idx.status == "done"]
        for D, g in done.groupby("D"):
            times[(name, int(D))] = float(g.wall_time_s.mean())
        if s["ran"]:
            ideal += float(done.wall_time_s.sum()) / workers
            wall += s["wall_s"]
    overhead = max(1.0, wall / ideal) if ideal > 0 else 1.2
    force = {D: t for (n, D), t in times.items() if n == "force"}

    h0_meas = {name: base["H0"] for name, base, *_ in preset.sweeps()}
    h0_target = {name: base["H0"] for name, base, *_ in target.sweeps()}

    def per_run(name, D):
        if (name, D) in times and h0_meas.get(name) == h0_target[name]:
            return times[(name, D)], "measured"
        same = {d: t for (n, d), t in times.items() if n == name}
        if same and force and h0_meas.get(name) == h0_target[name]:
            near = min(same, key=lambda d: abs(np.log(d / D)))
            if D in force and near in force:
                return same[near] * force[D] / force[near], f"scaled from D={near}"
            return same[near], f"taken from D={near}"
        if times:
            # The nearest size, then the nearest fill height measured; the work of a
            # withdrawal grows like H0^3 (F ~ z^2 over H0 steps).
            h0 = h0_target[name]
            n, d = min(times, key=lambda k: (abs(np.log(k[1] / D)),
                                             abs(np.log(h0_meas[k[0]] / h0))))
            ratio = h0 / h0_meas[n]
            how = f"{n} sweep's D={d}" + (" x (H0 ratio)^3: rough" if ratio != 1 else "")
            return times[(n, d)] * ratio**3, how
        return float("nan"), "no measurement"

    rows, total = [], 0.0
    for (name, D), n in sorted(target.n_runs().items()):
        t, how = per_run(name, D)
        rows.append({"sweep": name, "D": D, "runs": n, "s_per_run": t, "how": how})
        total += n * t
    sweeps_s = total / workers * overhead
    ana = analysis_s * max(1.0, target_files(target) / max(n_files, 1))
    return {"rows": rows, "overhead": overhead, "workers": workers, "sweeps_s": sweeps_s,
            "analysis_s": ana, "total_s": sweeps_s + ana,
            "method": "mean measured wall time per run and (sweep, D), times runs, over "
                      "workers, times the measured pool overhead; analysis and figures "
                      "scaled by the number of files (the load dominates)"}


def target_files(p: Preset) -> int:
    """The number of runs (results files) of a preset."""
    return sum(p.n_runs().values())
