"""Shards: one of N processes that fill one sweep directory together.

Shard ``I`` of ``N`` (``0 <= I < N``) takes the runs ``I, I + N, I + 2N, ...``
of the sweep's order, so that every shard gets its share of every parameter
combination.  A SLURM job array gives each task its number:
``--shard slurm`` reads ``SLURM_ARRAY_TASK_ID``, ``SLURM_ARRAY_TASK_MIN``
and ``SLURM_ARRAY_TASK_COUNT`` (``sbatch --array=0-3`` makes 4 shards).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from .errors import SweepError

SLURM_VARIABLES = ("SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT")


@dataclass(frozen=True)
class Shard:
    """Shard ``index`` of ``count``.

    >>> Shard.parse("1/4").runs(10)
    [1, 5, 9]
    """

    index: int
    count: int

    def __post_init__(self):
        if not 0 <= self.index < self.count:
            raise SweepError(f"shard {self.index}/{self.count}: give I/N with 0 <= I < N, "
                             f"e.g. 0/4 ... 3/4")

    def runs(self, n: int) -> list[int]:
        """The positions, among ``n`` runs, of this shard's runs."""
        return list(range(self.index, n, self.count))

    def __str__(self):
        return f"{self.index}/{self.count}"

    @classmethod
    def parse(cls, text: str, environ=None) -> "Shard":
        """``"I/N"``, or ``"slurm"`` for the task of a SLURM job array running this."""
        if text == "slurm":
            return cls.from_slurm(os.environ if environ is None else environ)
        match = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", str(text))
        if not match:
            raise SweepError(f"bad shard {text!r}: give I/N (shard I of N, 0 <= I < N), e.g. "
                             f"0/4, or 'slurm' inside a SLURM job array")
        return cls(int(match[1]), int(match[2]))

    @classmethod
    def from_slurm(cls, environ) -> "Shard":
        """The shard of the SLURM array task whose environment is ``environ``."""
        missing = [v for v in SLURM_VARIABLES if not environ.get(v, "").isdecimal()]
        if missing:
            raise SweepError(f"--shard slurm: {missing[0]} is not set; run it inside a job "
                             f"array (sbatch --array=0-3 ...) or give --shard I/N")
        task, first, count = (int(environ[v]) for v in SLURM_VARIABLES)
        return cls(task - first, count)
