"""Numbers as the report prints them."""

from __future__ import annotations

import math

import numpy as np


def num(v):
    """A float, NaN for None."""
    return np.nan if v is None else float(v)


def fmt(v, p=3):
    """``v`` with ``p`` decimals (scientific when very large or small); "n/a" for NaN/None."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, (int, np.integer)):
        return str(v)
    a = abs(v)
    if a != 0 and (a >= 1e5 or a < 10.0 ** -p):
        return f"{v:.{max(p - 1, 1)}e}"
    return f"{v:.{p}f}"


def fmt_ci(ci, p=3):
    """An interval ``[lo, hi]``; "n/a" if either end is missing."""
    if ci is None or any(c is None for c in ci):
        return "n/a"
    return f"[{fmt(num(ci[0]), p)}, {fmt(num(ci[1]), p)}]"
