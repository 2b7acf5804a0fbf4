"""The errors a sweep raises."""

from __future__ import annotations

from ..model import TetrisError


class SweepError(TetrisError, ValueError):
    """A sweep's definition is wrong, or its directory holds a different sweep."""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a sweep: pending runs were cancelled, finished ones are kept.

    Attributes
    ----------
    finished, not_started : int
        Runs of the sweep with a results file, and the others.
    """

    def __init__(self, finished: int, not_started: int):
        self.finished, self.not_started = finished, not_started
        super().__init__(f"interrupted: {finished} runs finished, {not_started} not started; "
                         f"rerun the same command to resume")


class ClusterLost(TetrisError):
    """The executor cancelled the sweep's runs: a Dask scheduler went away, or the pool
    was shut down by someone else.  Finished runs are kept; ``--resume`` does the rest.

    Attributes
    ----------
    finished, not_finished : int
    """

    def __init__(self, finished: int, not_finished: int):
        self.finished, self.not_finished = finished, not_finished
        super().__init__(f"lost the cluster (its scheduler went away or cancelled the runs): "
                         f"{finished} runs finished, {not_finished} not; start it again and "
                         f"rerun with --resume to finish the sweep")
