"""Where a site is relative to the object's path: across it and along it.

The object's path is the straight line through its centre in the drive's
direction ``(a, b)`` (MODEL.md section 7: the digital line stays within one
push of it).  For a site ``(x, y)`` and a point ``(xc, yc)`` on the path,

- ``across`` is the signed distance from the line, perpendicular to it,
  positive on the right of the direction of motion: for the vertical drive,
  ``x - xc``, the column offset of protocol v1;
- ``along`` is the distance along the line, positive ahead of the point:
  for the vertical drive, ``y - yc``.

Columns are periodic: of the images ``x + n W`` the one nearest the line
counts.  Both are in lattice units (the unit of ``x`` and ``y``), and exact
integers for the vertical drive.
"""

from __future__ import annotations

import math

import numpy as np


def path_coordinates(x, y, xc: int, yc: int, drive, W: int) -> tuple[np.ndarray, np.ndarray]:
    """``(across, along)`` of the sites ``(x, y)`` relative to the path through
    ``(xc, yc)`` with direction ``drive = (a, b)`` (see the module's docstring).

    Examples
    --------
    >>> path_coordinates([3, 30], [5, 5], 0, 0, (0, 1), 32)
    (array([ 3., -2.]), array([5., 5.]))
    >>> across, along = path_coordinates([2], [2], 0, 0, (1, 1), 64)
    >>> float(across[0]), round(float(along[0]), 6)
    (0.0, 2.828427)
    """
    a, b = (int(v) for v in drive)
    dx = np.asarray(x, dtype=np.int64) - xc
    dy = np.asarray(y, dtype=np.int64) - yc
    # b*dx - a*dy grows by b*W for each image to the right: pick the one nearest 0.
    cross = b * dx - a * dy
    dx = dx - W * np.floor_divide(cross + (b * W) // 2, b * W)
    norm = math.hypot(a, b)
    return (b * dx - a * dy) / norm, (a * dx + b * dy) / norm


def rear_extent(offsets: np.ndarray, drive) -> float:
    """How far the object reaches behind its centre along the path: ``D`` for the
    diamond and the disk pulled straight up, 0 for the plate."""
    _, along = path_coordinates(offsets[:, 0], offsets[:, 1], 0, 0, drive, 1 << 30)
    return float(-along.min()) + 0.0  # not -0.0
