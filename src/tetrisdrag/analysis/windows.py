"""Depth windows: where in ``z`` each fit and claim looks.

``z`` is the depth of the object's top below the initial surface before the
step's move. Every fit leaves out the surface layer ``z < z_min_D * D`` and
the start at the floor. Where a size has runs from two fill heights, the
start is cut where the two ``<F>(z)`` stop agreeing (the *history window*,
:func:`history_window`); elsewhere :func:`default_window`,
``z <= h_s - (2 + floor_D) D``, is used and the window is flagged as not
checked for history.
"""

from __future__ import annotations

import numpy as np

from .runs import Run, floor_edge
from .stats import interpolate


def default_window(runs, D, z_min_D, floor_D) -> tuple:
    """Depths fitted without a history check: below the surface layer, ``floor_D`` D
    above the floor (see :func:`~tetrisdrag.analysis.runs.select`)."""
    return z_min_D * D, max(floor_edge(r.h_s, D, floor_D, r.shape) for r in runs)


def window_mask(run: Run, window) -> np.ndarray:
    """The steps of ``run`` with ``window[0] <= z <= window[1]``."""
    return (run.z >= window[0]) & (run.z <= window[1])


def in_windows(runs, windows) -> list[Run]:
    """Each run cut to its size's window ``windows[D]`` (runs without one left out)."""
    return [r.masked(window_mask(r, windows[r.D])) for r in runs if windows[r.D] is not None]


def trim_curve(c, window):
    """The force curve ``c`` restricted to the window."""
    keep = (c.z >= window[0]) & (c.z <= window[1])
    return type(c)(c.z[keep], c.mean[keep], c.se[keep], c.n[keep])


def _empty():
    return {"z": [], "t": [], "window": None, "stretches": [], "fraction_agree": np.nan}


def _stretches(z, parted, min_bins):
    out, start = [], None
    for i, p in enumerate(np.append(parted, True)):
        if not p and start is None:
            start = i
        elif p and start is not None:
            if i - start >= min_bins:
                out.append((float(z[start]), float(z[i - 1])))
            start = None
    return out


def history_window(curve_a, curve_b, z_lo=0.0, threshold=2.0, run_length=2, min_bins=3):
    """Where two ``<F>(z)`` curves agree within their errors.

    The second curve is interpolated onto the bins of the first (inside the
    common range, from ``z_lo`` on); ``t = (m_a - m_b) / sqrt(se_a^2 + se_b^2)``.
    The curves *part* wherever ``|t| > threshold`` in ``run_length`` or more
    consecutive bins (a single bin beyond 2 sigma happens by chance in 1 of
    20 and does not count); the agreement window is the longest stretch in
    ``z`` between partings (at least ``min_bins`` bins).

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
        return _empty()
    keep = np.isfinite(sa) & (za >= max(zb.min(), z_lo)) & (za <= zb.max())
    z = za[keep]
    if len(z) == 0:
        return _empty()
    m2, v2 = interpolate(z, zb, mb, sb**2)
    t = (ma[keep] - m2) / np.sqrt(sa[keep] ** 2 + v2)
    bad = np.abs(t) > threshold
    parted = np.zeros(len(z), bool)
    for i in range(len(z) - run_length + 1):
        if bad[i:i + run_length].all():
            parted[i:i + run_length] = True
    stretches = _stretches(z, parted, min_bins)
    window = max(stretches, key=lambda w: w[1] - w[0]) if stretches else None
    return {"z": z, "t": t, "window": window, "stretches": stretches,
            "fraction_agree": float(np.mean(~bad))}


def agreement_window(curve_a, curve_b, D, z_hi, cfg):
    """The comparison of two curves of size D, and their agreement window cut to
    ``[z_min_D D, z_hi]`` (None if empty)."""
    cmp = history_window(curve_a, curve_b, z_lo=cfg.z_min_D * D, threshold=cfg.history_threshold,
                         run_length=cfg.history_run_length, min_bins=cfg.history_min_bins)
    if cmp["window"] is None:
        return cmp, None
    lo, hi = max(cfg.z_min_D * D, cmp["window"][0]), min(cmp["window"][1], z_hi)
    return cmp, ((lo, hi) if hi > lo else None)


def deep_windows(runs_of, primary_H0, cfg, notes):
    """Per size with two fill heights above the primary: where the two tallest agree.

    ``runs_of[D][H0]`` is ``(runs, <F>(z) curve)``. Returns ``{D: {"H0": (lower,
    taller), "window": (lo, hi) or None, "runs": taller's runs, "default_window":
    ..., "comparison": ...}}``; inside the window the force no longer depends
    on where the run started, so the taller runs are history-free there. No
    window: the two agree at no depth.
    """
    out = {}
    for D, per_h in sorted(runs_of.items()):
        hs = [h for h in sorted(per_h) if h > primary_H0 and len(per_h[h][0]) >= 2]
        if len(hs) < 2:
            continue
        (ha, (runs_a, ca)), (hb, (runs_b, cb)) = ((h, per_h[h]) for h in hs[-2:])
        z_hi = default_window(runs_a, D, cfg.z_min_D, cfg.floor_D)[1]
        cmp, window = agreement_window(ca, cb, D, z_hi, cfg)
        if cmp["window"] is None:
            notes.append(f"D={D}: H0 = {ha} and {hb} agree nowhere; no deep window")
        out[D] = {"H0": [ha, hb], "window": window, "runs": runs_b,
                  "default_window": default_window(runs_b, D, cfg.z_min_D, cfg.floor_D),
                  "comparison": {"z": cmp["z"], "t": cmp["t"], "stretches": cmp["stretches"],
                                 "fraction_agree": cmp["fraction_agree"]}}
    return out
