"""The short summary ``tetrisdrag run`` prints: the bed, the force, the exponent."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SlopeFit:
    slope: float
    zmin: float
    zmax: float
    n: int


def force_at_depths(z, F, fractions=(0.9, 0.75, 0.5, 0.25, 0.1)):
    """``(z, F)`` of the steps nearest the given fractions of the starting depth."""
    z, F = np.asarray(z), np.asarray(F)
    if len(z) == 0 or z[0] <= 0:
        return []
    picks = dict.fromkeys(int(np.argmin(np.abs(z - f * z[0]))) for f in fractions)
    return [(float(z[i]), int(F[i])) for i in picks]


def loglog_slope(z, F, D):
    """Least-squares slope of ``log F`` on ``log z``, away from the surface and the floor.

    The window is ``2D <= z <= z_0 - 2D`` (``z_0`` the starting depth): the
    surface layer and the start at the floor bend the curve.  None if fewer
    than 3 steps with ``F > 0`` fall in it.
    """
    z, F = np.asarray(z, dtype=float), np.asarray(F, dtype=float)
    if len(z) == 0:
        return None
    zmin, zmax = 2.0 * D, z[0] - 2.0 * D
    keep = (z >= zmin) & (z <= zmax) & (F > 0)
    if keep.sum() < 3:
        return None
    slope = np.polyfit(np.log(z[keep]), np.log(F[keep]), 1)[0]
    return SlopeFit(float(slope), zmin, zmax, int(keep.sum()))


def summary(sim, wall: float) -> str:
    """The lines ``tetrisdrag run`` prints after a run."""
    p, s, rec = sim.params, sim.settled, sim.records
    cap = "none" if p.max_sweeps is None else p.max_sweeps
    v2 = "" if p.is_v1 else f" shape={p.shape} drive={p.drive_text}"
    lines = [f"tetrisdrag run: W={p.W} H={p.H} H0={p.H0} D={p.D} seed={p.seed} "
             f"p_right={p.p_right} max_sweeps={cap}{v2} ({sim.engine_name} engine)",
             f"bed: h_s = {s.h_s:.2f} rows, {s.n_dimers} dimers, packing fraction "
             f"{sim.packing_fraction:.4f} (settled in {s.settle_moves} moves, "
             f"{s.settle_sweeps} sweeps)",
             f"withdrawal: {sim.k} steps{'' if sim.finished else ' (stopped early)'} in "
             f"{wall:.2f} s, {int(rec.F.sum())} dimers lifted, {int(rec.moves.sum())} moves"]
    rows = force_at_depths(rec.z, rec.F)
    if rows:
        lines.append("  depth z   force F")
        lines += [f"  {z:7.1f}   {F:7d}" for z, F in rows]
    fit = loglog_slope(rec.z, rec.F, p.D)
    if fit is None:
        lines.append("log-log slope of F vs z: too few steps to fit")
    else:
        lines.append(f"log-log slope of F vs z: {fit.slope:.3f} (least squares of log F on "
                     f"log z over {fit.zmin:.1f} <= z <= {fit.zmax:.1f}, {fit.n} steps)")
    return "\n".join(lines)
