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

from .grouping import ForceByGroup, percentile_interval
from .runs import FLOOR_D, Z_MIN_D

#: The experiment's withdrawal exponent (Hill, Yeung & Koehler, EPL 72, 137 (2005)).
EXPERIMENT_LAMBDA = 1.6


def parse_drive(text: str) -> tuple[int, int]:
    """``"a:b"`` as the integers ``(a, b)``."""
    try:
        a, b = (int(p) for p in str(text).split(":"))
    except ValueError:
        raise ValueError(f"a drive is written a:b with integers a and b, got {text!r}") from None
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


class DriveComparison:
    """``<F>(z)``, exponent, force per row risen and path of each drive, one size.

    Parameters
    ----------
    at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width
        As for :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.

    Attributes
    ----------
    drives : list of str
    angle : ndarray
        Degrees above the horizontal.
    force, force_ci, exponent, exponent_ci : ndarray
        See :class:`~tetrisdrag.analysis.grouping.ForceByGroup`.
    per_row, per_row_ci : ndarray, shape (n,), (2, n)
        Force per row of vertical progress in the window, mean over runs.
    relative_per_row : ndarray
        ``per_row`` over the straight-up drive's (NaN without ``0:1``).
    path_slope : ndarray
        Columns moved per row risen, from ``xc`` (NaN without it); the
        drive's ``a / b`` in the long run.
    mirror : dict of str to dict
        For each ``a:b`` (``a > 0``) whose mirror ``-a:b`` is present:
        ``force_ratio`` (mirror over it, per depth) with ``force_ratio_ci``,
        and ``exponent_difference``.
    """

    def __init__(self, at_D=(10, 20, 40), n_boot=200, ci=0.95, seed=0, z_min_D=Z_MIN_D,
                 floor_D=FLOOR_D, bin_width=2.0):
        self._fg = ForceByGroup(at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width)

    def compute(self, groups: dict) -> "DriveComparison":
        """``groups``: ``{"a:b": runs}`` of one size; returns self."""
        fg = self._fg.compute(groups)
        self.drives, self.D = [str(d) for d in fg.labels], fg.D
        self.angle = np.array([drive_angle(d) for d in self.drives])
        self.force, self.force_ci = fg.force, fg.force_ci
        self.exponent, self.exponent_ci = fg.exponent, fg.exponent_ci
        per = [self._per_row(runs, i) for i, runs in enumerate(fg.runs)]
        self.per_row = np.array([p[0] for p in per])
        self.per_row_ci = np.array([p[1] for p in per]).T
        up = [i for i, d in enumerate(self.drives) if parse_drive(d)[0] == 0]
        self.relative_per_row = self.per_row / self.per_row[up[0]] if up else \
            np.full_like(self.per_row, np.nan)
        self.path_slope = np.array([self._slope(runs) for runs in fg.runs])
        self.mirror = self._mirrors(fg)
        return self

    def _per_row(self, runs, i):
        F = np.array([float(np.sum(r.F[:-1])) for r in runs])
        dy = np.array([float(np.sum(_rise(r))) for r in runs])
        rng = np.random.default_rng(self._fg.seed + i)
        n = len(runs)
        boot = []
        for _ in range(self._fg.n_boot):
            rows = rng.integers(n, size=n)
            boot.append(np.mean(F[rows] / dy[rows]))
        return float(np.mean(F / dy)), percentile_interval(np.array(boot), self._fg.ci)

    @staticmethod
    def _slope(runs):
        if not all("xc" in r.extras for r in runs):
            return np.nan
        return float(sum(np.sum(_sideways(r)) for r in runs) / sum(np.sum(_rise(r)) for r in runs))

    def _mirrors(self, fg):
        out = {}
        index = {parse_drive(d): i for i, d in enumerate(self.drives)}
        for (a, b), i in index.items():
            j = index.get((-a, b))
            if a > 0 and j is not None:
                out[self.drives[i]] = {
                    "mirror": self.drives[j],
                    "force_ratio": fg.force[j] / fg.force[i],
                    "force_ratio_ci": fg.force_ci[:, j] / fg.force[i],
                    "exponent_difference": float(fg.exponent[j] - fg.exponent[i]),
                }
        return out


class ShapeComparison:
    """Prefactor and exponent of each shape at one width, against the experiment's.

    Parameters
    ----------
    target : float, default :data:`EXPERIMENT_LAMBDA`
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
                 z_min_D=Z_MIN_D, floor_D=FLOOR_D, bin_width=2.0):
        self.target = target
        self._fg = ForceByGroup(at_D, n_boot, ci, seed, z_min_D, floor_D, bin_width)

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
