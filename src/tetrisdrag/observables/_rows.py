"""Helpers the observers share: compact dtypes and per-step rows."""

from __future__ import annotations

import numpy as np


def position_dtype(W: int, H: int):
    """int16 when every column and row fits, else int32 (-1 must fit too)."""
    return np.int16 if max(W, H) < 2**15 else np.int32


def stack(rows: list, width: int, dtype) -> np.ndarray:
    """The rows as one ``(len(rows), width)`` array, also when there are none."""
    return np.array(rows, dtype=dtype).reshape(len(rows), width)
