"""Seeds and the names of a sweep's results files."""

from __future__ import annotations

import itertools
import numbers
import re

import numpy as np

from ..model import Params, parse_drive
from .errors import SweepError


def parse_seeds(seeds) -> list[int]:
    """Seeds from ``"A:B"`` (A..B-1, half-open), integers, or a mix; repeats dropped.

    Parameters
    ----------
    seeds : str, int or iterable of str and int
        A string may hold several items separated by spaces or commas.

    Raises
    ------
    SweepError

    Examples
    --------
    >>> parse_seeds("0:3 7")
    [0, 1, 2, 7]
    >>> parse_seeds([5, "0:2", 1])
    [5, 0, 1]
    """
    if isinstance(seeds, str):
        items = seeds.replace(",", " ").split()
    elif isinstance(seeds, numbers.Integral):
        items = [seeds]
    else:
        items = list(seeds)
    out = []
    for item in items:
        text = str(item).strip()
        if not re.fullmatch(r"\d+(:\d+)?", text):
            raise SweepError(f"bad seeds item {item!r}: use A:B (seeds A..B-1), integers >= 0, "
                             f"or both, e.g. 0:100 or 0 1 5")
        a, _, b = text.partition(":")
        if b and int(b) <= int(a):
            raise SweepError(f"seeds {text!r} is empty: A:B means A..B-1, so B must exceed A")
        out.extend(range(int(a), int(b)) if b else [int(a)])
    if not out:
        raise SweepError("no seeds given: use A:B (seeds A..B-1) or integers, e.g. 0:100")
    return list(dict.fromkeys(out))


def seed_ranges(seeds) -> list:
    """``seeds`` as short as :func:`parse_seeds` reads it back: runs of 3+ as ``"A:B"``.

    >>> seed_ranges([0, 1, 2, 3, 7, 9, 10])
    ['0:4', 7, 9, 10]
    """
    out = []
    for _, group in itertools.groupby(enumerate(seeds), lambda t: t[1] - t[0]):
        run = [s for _, s in group]
        out.extend([f"{run[0]}:{run[-1] + 1}"] if len(run) >= 3 else run)
    return out


def run_file_name(params: Params) -> str:
    """The results file of a run in a sweep, fixed by its parameters.

    A shape other than the diamond and a drive other than ``0:1`` are in the
    name (``m`` for a minus sign); v1 runs keep their v1 names.

    >>> run_file_name(Params(W=1024, H0=400, D=16, seed=3, max_sweeps=2))
    'W1024_H0-400_H580_D16_p0.5_ms-2_seed3.nc'
    >>> run_file_name(Params(W=1024, H0=400, D=16, seed=3, shape="disk", drive=(-1, 2)))
    'W1024_H0-400_H580_D16_p0.5_ms-none_disk_drivem1x2_seed3.nc'
    """
    ms = "none" if params.max_sweeps is None else params.max_sweeps
    return (f"W{params.W}_H0-{params.H0}_H{params.H}_D{params.D}_p{params.p_right!r}_ms-{ms}"
            f"{params.v2_tag}_seed{params.seed}.nc")


def param_value(key, value):
    """A parameter's value as Params and sweep.toml take it (a drive as "a:b")."""
    if isinstance(value, np.generic):
        return value.item()
    if key == "drive":
        return "{}:{}".format(*parse_drive(value))
    return None if key in ("max_sweeps", "steps") and value == "none" else value
