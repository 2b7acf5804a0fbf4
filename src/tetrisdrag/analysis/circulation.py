"""Circulation in tracer tracks: the area each path encloses, and paths that turn back.

Final displacements up near the track and down on its flanks follow from
mass balance alone: the lifted material must come from somewhere.  A
convection roll is more: material goes up *and* comes back down.  Two
measures of that, per tracer, from its whole path:

- :func:`enclosed_area`: the signed area between the path and the chord
  from its end back to its start (the shoelace formula), positive
  counter-clockwise.  A displacement without circulation encloses little;
  rolls on the two sides of the track turn opposite ways, so the area's
  sign follows the side.
- :func:`turned_back`: whether the path's height went one way by at least
  ``min_rows`` and then back by at least ``min_rows``.

Examples
--------
>>> x = np.array([[0, 2, 2, 0, 0]]).T; y = np.array([[0, 0, 2, 2, 0]]).T
>>> enclosed_area(x, y)
array([4.])
>>> turned_back(y, min_rows=2)
array([ True])
"""

from __future__ import annotations

import numpy as np

from . import _kernels


def unwrap(x, W: int | None) -> np.ndarray:
    """Columns along each path (axis 0) without the jumps of the periodic boundary."""
    x = np.asarray(x, dtype=float)
    if W is None:
        return x
    steps = np.diff(x, axis=0)
    steps = (steps + W / 2) % W - W / 2
    return np.concatenate([x[:1], x[:1] + np.cumsum(steps, axis=0)])


def enclosed_area(x, y, W: int | None = None) -> np.ndarray:
    """The signed area each path encloses with its closing chord, in lattice units squared.

    Parameters
    ----------
    x, y : ndarray, shape (points, tracers)
        Positions along each path, the initial one first.
    W : int, optional
        The period of ``x`` (columns), if it is periodic.

    Returns
    -------
    ndarray, shape (tracers,)
        Positive where the path turns counter-clockwise (``x`` right, ``y`` up).
    """
    x, y = unwrap(x, W), np.asarray(y, dtype=float)
    x, y = x - x[:1], y - y[:1]
    xs, ys = np.vstack([x, x[:1]]), np.vstack([y, y[:1]])
    return 0.5 * (xs[:-1] * ys[1:] - xs[1:] * ys[:-1]).sum(axis=0)


def turned_back(y, min_rows: float = 2.0) -> np.ndarray:
    """Whether each path moved ``min_rows`` one way in height and then ``min_rows`` back.

    Parameters
    ----------
    y : ndarray, shape (points, tracers)
    min_rows : float
        The least excursion and return that count (a dimer moves by one row
        at a time, so 2 is the least beyond a single back-and-forth).
    """
    if not min_rows > 0:
        raise ValueError(f"min_rows must be > 0, got {min_rows}")
    y = np.ascontiguousarray(y, dtype=float)
    if y.ndim != 2:
        raise ValueError(f"y must be (points, tracers), got shape {y.shape}")
    out = np.empty(y.shape[1], dtype=bool)
    _kernels.turned_back(y, float(min_rows), out)
    return out
