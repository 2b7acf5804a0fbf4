"""The paper's proposed extensions in geometry: the drive's angle and the object's shape.

Protocol v2 results files carry ``shape`` (``diamond``, ``disk``,
``plate``; every shape ``2D + 1`` columns wide, so one ``D`` is one width)
and ``drive`` (``"a:b"``: the object moves along a digital line of slope
``b / a``, angle ``atan2(b, a)`` above the horizontal), and per step the
object's column ``xc`` before the move. Group them with
:func:`~tetrisdrag.analysis.grouping.runs_by_attr` (``default="0:1"`` or
``"diamond"`` for protocol v1 files).

A slanted drive lifts on every step but rises by fewer rows (a step is
``(0, 2)``, ``(1, 1)`` or ``(2, 0)``), so beside ``<F>(z)``
:class:`DriveComparison` measures the force per row of vertical progress,
``sum F / sum dy`` over the window, and checks that mirrored drives
(``a:b`` and ``-a:b``) agree, as the model's left-right symmetry at
``p_right = 0.5`` requires.

Examples
--------
>>> from tetrisdrag.analysis.geometry import drive_angle, parse_drive
>>> parse_drive("-1:2"), round(drive_angle("1:1"), 1), drive_angle("0:1")
((-1, 2), 45.0, 90.0)
"""

from __future__ import annotations

import math

import numpy as np

from .config import EXPERIMENT_LAMBDA
from .drives import pushes_sideways
from .errors import AnalysisError
from .grouping import ForceByGroup, GroupSettings, one_size
from .runs import FLOOR_D, Z_MIN_D, select
from .stats import slope


def parse_drive(text: str) -> tuple[int, int]:
    """``"a:b"`` as the integers ``(a, b)``."""
    try:
        a, b = (int(p) for p in str(text).split(":"))
    except ValueError:
        raise AnalysisError(f"a drive is written a:b with integers a and b, got {text!r}") from None
    return a, b


def drive_angle(text: str) -> float:
    """Angle of the drive above the horizontal, in degrees."""
    a, b = parse_drive(text)
    return math.degrees(math.atan2(b, a))


def _rise(run) -> np.ndarray:
    """Rows the object rises in each step but the last (whose rise the records do not show)."""
    return run.z[:-1] - run.z[1:]


def _sideways(run) -> np.ndarray:
    """Columns the object moves in each step but the last, from ``xc`` (periodic, unwrapped)."""
    W = run.W
    dx = np.diff(np.asarray(run.extras["xc"], float))
    return (dx + W / 2) % W - W / 2 if W else dx


def _rise_sums(runs, width):
    """Per run and depth bin of ``width`` rows: sums of ``F``, rows risen, ``z``, steps and
    ``F`` times the rows risen (the work against gravity)."""
    idx = [np.floor(r.z[:-1] / width).astype(np.int64) for r in runs]
    lo = min(i.min() for i in idx)
    nb = max(i.max() for i in idx) - lo + 1
    out = np.zeros((5, len(runs), nb))
    for row, (i, r) in enumerate(zip(idx, runs)):
        for k, w in enumerate((r.F[:-1], _rise(r), r.z[:-1], np.ones(len(i)),
                               r.F[:-1] * _rise(r))):
            out[k, row] = np.bincount(i - lo, weights=np.asarray(w, float), minlength=nb)
    return out


def _per_row_curve(sums, rows=None):
    """Depth of each bin and the force per row risen there, over the runs ``rows``."""
    F, dy, z, n, _ = (x.sum(axis=0) for x in (sums if rows is None else sums[:, rows]))
    ok = (n > 0) & (dy > 0)
    return z[ok] / n[ok], F[ok] / dy[ok]


class DriveComparison(GroupSettings):
    """Force per row of vertical progress, its exponent and the path of each drive, one size.

    A slanted drive rises by fewer rows a step than ``0:1`` (and by none in
    a sideways step), so the force is compared per row risen: in depth bins
    of ``2 bin_width`` rows, the sum of ``F`` over the rows risen, over all
    runs of a drive. Straight up it is ``<F> / 2``.

    Parameters
    ----------
    at_D : sequence of float, default (10, 20, 40)
        Depths ``z / D`` at which the drives are compared.
    n_boot, ci, seed, z_min_D, floor_D, bin_width
        As for :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.

    Attributes
    ----------
    drives : list of str
    angle : ndarray
        Degrees above the horizontal.
    force, force_ci : ndarray, shape (n, n_at), (2, n, n_at)
        Force per row risen at each depth.
    exponent, exponent_ci : ndarray, shape (n,), (2, n)
        ``lambda`` of the force per row risen ``~ z^lambda`` over the window.
    per_row, per_row_ci : ndarray, shape (n,), (2, n)
        Force per row risen over the whole window.
    work, work_ci : ndarray, shape (n,), (2, n)
        Work against gravity per row of vertical progress over the window, ``sum F_k
        dy_k / sum dy_k`` (:func:`~.drives.work_per_row`): the lifted mass times its
        rise; ``<F>`` straight up.
    sideways : ndarray of bool, shape (n,)
        Drives with pushes ``(2g, 0)`` (:func:`~.drives.pushes_sideways`): they push
        rows through the settled bed around the periodic width, outside the model's
        applicability (stress relieved at the open surface).
    fit_from : ndarray, shape (n,)
        The shallowest depth ``z`` of the exponent's fit: the surface layer's edge or
        the breakout's deepest bound (its interval's upper end), whichever is deeper,
        so that the exponent is measured before the object comes out into the open.
    relative_per_row : ndarray
        ``per_row`` over the straight-up drive's (NaN without ``0:1``).
    path_slope : ndarray
        Columns moved per row risen, from ``xc`` (NaN without it); the
        drive's ``a / b`` in the long run.
    breakout, breakout_ci : ndarray, shape (n,), (2, n)
        Mean over runs of the depth ``z / D`` of the last step that lifted
        anything: where the object comes out into the open. A slanted object
        digs a crater ahead of its rise and leaves the bed below the initial
        surface; straight up it lifts dimers until about ``z = 0``.
    curves : list of (ndarray, ndarray)
        Per drive, the bins' mean depth ``z`` and the force per row risen
        there, over all its runs.
    mirror : dict of str to dict
        For each ``a:b`` (``a > 0``) whose mirror ``-a:b`` is present:
        ``force_ratio`` (mirror over it, per depth) with ``force_ratio_ci``,
        and ``exponent_difference``.
    """


    def compute(self, groups: dict) -> "DriveComparison":
        """``groups``: ``{"a:b": runs}`` of one size; returns self."""
        self.D = one_size(groups, "drives")
        self.drives = [str(d) for d in groups]
        self.angle = np.array([drive_angle(d) for d in self.drives])
        runs = [[r for r in select(groups[d], self.z_min_D, self.floor_D) if len(r.z) > 1]
                for d in groups]
        out = [self._breakout(groups[d], i) for i, d in enumerate(groups)]
        self.breakout = np.array([b[0] for b in out])
        self.breakout_ci = np.array([b[1] for b in out]).T
        self.fit_from = np.array([np.nanmax([self.z_min_D * self.D, hi * self.D])
                                  for hi in self.breakout_ci[1]])
        self.sideways = np.array([pushes_sideways(*parse_drive(d)) for d in self.drives])
        parts = [self._one(rs, i) for i, rs in enumerate(runs)]
        self.curves = [p[6] for p in parts]
        for k, name in enumerate(("force", "force_ci", "exponent", "exponent_ci", "per_row",
                                  "per_row_ci", None, "work", "work_ci")):
            if name is None:
                continue
            vals = np.array([p[k] for p in parts])
            setattr(self, name, np.moveaxis(vals, 0, 1) if name.endswith("_ci") else vals)
        up = [i for i, d in enumerate(self.drives) if parse_drive(d)[0] == 0]
        self.relative_per_row = self.per_row / self.per_row[up[0]] if up else \
            np.full_like(self.per_row, np.nan)
        self.path_slope = np.array([self._slope(rs) for rs in runs])
        self.mirror = self._mirrors()
        return self

    def _one(self, runs, i):
        if not runs:
            raise AnalysisError(f"drive {self.drives[i]} has no step in the depth window")
        sums = _rise_sums(runs, 2 * self.bin_width)
        v = self.at_D * self.D
        lo = self.fit_from[i]

        def measure(rows):
            z, f = _per_row_curve(sums, rows)
            at = np.interp(v, z, f, left=np.nan, right=np.nan) if len(z) > 1 else v * np.nan
            fit = (z >= lo) & (f > 0)
            lam = slope(np.log(z[fit]), np.log(f[fit])) if fit.sum() >= 2 else np.nan
            F, dy, _, _, work = (x.sum() for x in (sums if rows is None else sums[:, rows]))
            return at, lam, F / dy, work / dy

        def flat(rows):
            at, lam, whole, work = measure(rows)
            return np.concatenate([np.atleast_1d(at), [lam, whole, work]])

        at, lam, whole, work = measure(None)
        ci = self.interval_of(lambda idx: np.array([flat(r) for r in idx]), len(runs), i)
        return (at, ci[:, :-3], lam, ci[:, -3], whole, ci[:, -2], _per_row_curve(sums), work,
                ci[:, -1])

    def _breakout(self, runs, i):
        last = np.array([r.z[np.flatnonzero(r.F > 0)[-1]] / r.D if np.any(r.F > 0) else np.nan
                         for r in runs])
        ci = self.interval_of(lambda idx: np.nanmean(last[idx], axis=1), len(last), i)
        return np.nanmean(last), ci

    @staticmethod
    def _slope(runs):
        if not all("xc" in r.extras for r in runs):
            return np.nan
        return float(sum(np.sum(_sideways(r)) for r in runs) / sum(np.sum(_rise(r)) for r in runs))

    def _mirrors(self):
        out = {}
        index = {parse_drive(d): i for i, d in enumerate(self.drives)}
        for (a, b), i in index.items():
            j = index.get((-a, b))
            if a > 0 and j is not None:
                with np.errstate(divide="ignore", invalid="ignore"):  # 0 out in the open
                    ratio = self.force[j] / self.force[i]
                    ratio_ci = self.force_ci[:, j] / self.force[i]
                out[self.drives[i]] = {
                    "mirror": self.drives[j],
                    "force_ratio": ratio, "force_ratio_ci": ratio_ci,
                    "exponent_difference": float(self.exponent[j] - self.exponent[i]),
                }
        return out


class ShapeComparison:
    """Prefactor and exponent of each shape at one width, against the experiment's.

    Parameters
    ----------
    target : float, default :data:`~.config.EXPERIMENT_LAMBDA`
    at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width
        As for :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.

    Attributes
    ----------
    shapes : list of str
    force, force_ci, exponent, exponent_ci, prefactor : ndarray
        See :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.
    distance : ndarray
        ``|exponent - target|``.
    nearest : str
        The shape whose exponent is nearest the target.
    separated : bool
        Whether the nearest shape's interval excludes every other shape's
        exponent (otherwise the ranking is within the noise).
    """

    def __init__(self, target=EXPERIMENT_LAMBDA, at_D=(10, 20, 40), n_boot=200, ci=0.95, seed=0,
                 z_min_D=Z_MIN_D, floor_D=FLOOR_D, bin_width=2.0, interval="percentile"):
        self.target = target
        self._fg = ForceByGroup(at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width, interval)

    def compute(self, groups: dict) -> "ShapeComparison":
        """``groups``: ``{shape: runs}`` of one size; returns self."""
        fg = self._fg.compute(groups)
        self.shapes, self.D = [str(s) for s in fg.labels], fg.D
        self.force, self.force_ci = fg.force, fg.force_ci
        self.exponent, self.exponent_ci, self.prefactor = fg.exponent, fg.exponent_ci, fg.prefactor
        self.distance = np.abs(self.exponent - self.target)
        k = int(np.argmin(self.distance))
        self.nearest = self.shapes[k]
        lo, hi = self.exponent_ci[:, k]
        others = np.delete(self.exponent, k)
        self.separated = bool(np.all((others < lo) | (others > hi)))
        return self
