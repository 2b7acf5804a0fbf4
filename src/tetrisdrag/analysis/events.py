"""Events within runs: averages triggered on them, and coincidence tested run by run.

The steps of one run are not independent, so neither are its events: a
test that pools events as if they were would overstate its evidence.
:func:`coincidence_test` keeps each run's own sequence and breaks only the
alignment of the two kinds of event, by shifting one of them circularly by
a random offset within its run (a surrogate that keeps every run's event
count and spacing).

Examples
--------
>>> slips = [np.array([3, 10, 17])]
>>> collapses = [np.array([3, 10, 17, 25])]
>>> t = coincidence_test(slips, collapses, lengths=[40], n_shifts=500, seed=0)
>>> t.observed, t.p_value < 0.05
(1.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TriggeredAverage:
    """A series averaged around events, per run and over all events.

    Attributes
    ----------
    lags : ndarray of int
        Steps relative to the event, ``-before .. after``.
    per_run : ndarray, shape (runs, lags)
        Each run's mean over its events (NaN for a run without events, or
        where no event of the run has that lag inside the run).
    events : ndarray of int, shape (runs,)
        Events per run.
    mean : ndarray, shape (lags,)
        The mean over every event (runs weighed by their events).
    """

    lags: np.ndarray
    per_run: np.ndarray
    events: np.ndarray
    mean: np.ndarray


def triggered_average(series, events, before: int, after: int) -> TriggeredAverage:
    """Average each run's ``series`` at steps ``k + lag`` around its events ``k``.

    Parameters
    ----------
    series : sequence of 1-D arrays, one per run
    events : sequence of int arrays, one per run (steps of the events)
    before, after : int
        Steps before and after each event.
    """
    if before < 0 or after < 0:
        raise ValueError(f"before and after must be >= 0, got {before}, {after}")
    if len(series) != len(events):
        raise ValueError(f"{len(series)} series but {len(events)} event lists")
    lags = np.arange(-before, after + 1)
    sums = np.zeros((len(series), len(lags)))
    counts = np.zeros((len(series), len(lags)))
    for i, (s, ev) in enumerate(zip(series, events)):
        s = np.asarray(s, dtype=float)
        at = np.asarray(ev, dtype=np.int64)[:, None] + lags[None, :]
        inside = (at >= 0) & (at < len(s))
        vals = np.where(inside, s[np.clip(at, 0, max(len(s) - 1, 0))], 0.0) if len(s) else \
            np.zeros(at.shape)
        sums[i], counts[i] = vals.sum(0), inside.sum(0)
    with np.errstate(invalid="ignore", divide="ignore"):
        per_run = sums / counts
        mean = sums.sum(0) / counts.sum(0)
    return TriggeredAverage(lags, per_run, np.array([len(e) for e in events]), mean)


@dataclass(frozen=True)
class CoincidenceTest:
    """How often events of one kind coincide with events of another, against chance.

    Attributes
    ----------
    observed : float
        The fraction of the first kind's events at a step of the second kind.
    chance : float
        Its mean over the circularly shifted surrogates.
    p_value : float
        The fraction of surrogates (counting the observed one) at least as high.
    """

    observed: float
    chance: float
    p_value: float


def coincidence_test(first, second, lengths, n_shifts: int = 1000, seed: int = 0,
                     tolerance: int = 0) -> CoincidenceTest:
    """Test whether events ``first`` fall on events ``second`` more often than by chance.

    Parameters
    ----------
    first, second : sequences of int arrays, one per run
        Steps of the two kinds of event (e.g. slips and wake collapses).
    lengths : sequence of int
        Steps of each run.
    n_shifts : int
        Surrogates: in each, every run's ``second`` shifted circularly by
        its own uniform random offset.
    seed : int
    tolerance : int
        Steps by which a coincidence may miss.
    """
    rng = np.random.default_rng(seed)
    n_first = sum(len(f) for f in first)
    if n_first == 0:
        return CoincidenceTest(float("nan"), float("nan"), float("nan"))
    masks = [_mask(s, n, tolerance) for s, n in zip(second, lengths)]
    firsts = [np.asarray(f, dtype=np.int64) for f in first]
    observed = sum(int(m[f].sum()) for f, m in zip(firsts, masks)) / n_first
    hits = np.zeros(n_shifts)
    for f, m in zip(firsts, masks):
        if not len(f) or not len(m):
            continue
        shifts = rng.integers(0, len(m), n_shifts)
        hits += m[(f[None, :] - shifts[:, None]) % len(m)].sum(1)
    surrogate = hits / n_first
    p = (1 + int((surrogate >= observed).sum())) / (n_shifts + 1)
    return CoincidenceTest(float(observed), float(surrogate.mean()), float(p))


def _mask(steps, n: int, tolerance: int) -> np.ndarray:
    """Steps ``0..n-1`` within ``tolerance`` of an event."""
    m = np.zeros(int(n), dtype=bool)
    for d in range(-tolerance, tolerance + 1):
        at = np.asarray(steps, dtype=np.int64) + d
        m[at[(at >= 0) & (at < n)]] = True
    return m
