"""How far a preset's sweeps have got: done, in flight, pending, and the CPU time left.

Read from the files alone (results files, checkpoints, ``index.csv``), so it
answers while a sweep is running, after one was killed, or on another
machine that sees the directory.

The estimate of the CPU time left: a run's cost grows as ``H0**3`` (the
force grows as the square of the depth over ``H0`` steps), so a pending run
costs its own sweep's mean CPU time per finished run, or, where its sweep
has none finished, ``H0**3`` times the rate of the finished runs at the
largest fill height measured (smaller runs are dominated by fixed costs),
or, with nothing finished, :data:`PRIOR_S_PER_ROW3`.  A run in flight has
``(1 - k / H0)**3`` of its cost left after ``k`` steps (its checkpoint's):
the deepest steps, the first, are the dearest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pandas as pd

#: CPU seconds per run per ``H0**3`` before any run is measured: about 1e9
#: processed dimers at ``H0 = 3200``, at 90 ns a processed dimer.
PRIOR_S_PER_ROW3 = 1e9 * 90e-9 / 3200**3


@dataclass(frozen=True)
class SweepStatus:
    """One sweep of a preset: its runs by state, and CPU seconds spent and left."""

    name: str
    W: int
    H0: int
    D: tuple
    runs: int
    done: int
    in_flight: int
    cpu_done_s: float
    cpu_left_s: float
    basis: str

    @property
    def pending(self) -> int:
        return self.runs - self.done - self.in_flight


def preset_status(preset, runs_dir) -> list[SweepStatus]:
    """The status of every sweep of ``preset`` under ``runs_dir`` (``OUT/runs``)."""
    from .sweep import Sweep, checkpoint_path
    runs_dir = Path(runs_dir)
    scans = []
    for name, base, grid, seeds, options in preset.sweeps():
        sweep = Sweep(base, grid, seeds, runs_dir / name, **options)
        paths = [path for _, path in sweep.specs()]
        done = [p for p in paths if p.is_file()]
        flying = [checkpoint_path(p) for p in paths
                  if not p.is_file() and checkpoint_path(p).is_file()]
        scans.append((name, base, grid, paths, len(done), _cpu_times(runs_dir / name, done),
                      flying))
    rate = _rate(scans)
    return [_status(*scan, rate) for scan in scans]


def _cpu_times(sweep_dir: Path, done: list) -> np.ndarray:
    """CPU seconds of the finished runs ``done``, from ``index.csv`` (wall time where no CPU)."""
    index = sweep_dir / "index.csv"
    if not done or not index.is_file():
        return np.zeros(0)
    rows = pd.read_csv(index).set_index("file")
    rows = rows.loc[[p.name for p in done if p.name in rows.index]]
    cpu = rows.get("cpu_time_s", pd.Series(np.nan, index=rows.index))
    t = cpu.fillna(rows.wall_time_s).to_numpy(dtype=float)
    return t[np.isfinite(t)]


def _rate(scans) -> tuple[float, str]:
    """CPU seconds per ``H0**3`` from the finished runs at the largest fill height measured."""
    measured = [(base["H0"], cpu) for _, base, _, _, _, cpu, _ in scans if len(cpu)]
    if not measured:
        return PRIOR_S_PER_ROW3, "prior: 90 ns per dimer, 1e9 dimers at H0 = 3200"
    top = max(h for h, _ in measured)
    rates = np.concatenate([cpu / top**3 for h, cpu in measured if h == top])
    return float(np.mean(rates)), f"scaled as H0^3 from the runs at H0 = {top}"


def _status(name, base, grid, paths, n_done, cpu, flying, rate) -> SweepStatus:
    H0 = base["H0"]
    if len(cpu):
        per_run, basis = float(cpu.mean()), "this sweep's finished runs"
    else:
        per_run, basis = rate[0] * H0**3, rate[1]
    left_in_flight = sum((1 - min(_steps_of(c), H0) / H0) ** 3 for c in flying)
    pending = len(paths) - n_done - len(flying)
    spent = float(cpu.mean()) * n_done if len(cpu) else 0.0
    return SweepStatus(name, base["W"], H0, tuple(grid["D"]), len(paths), n_done, len(flying),
                       spent, per_run * (pending + left_in_flight), basis)


def _steps_of(checkpoint: Path) -> int:
    """Steps a checkpoint has made (0 if it cannot be read)."""
    try:
        with h5py.File(checkpoint, "r") as f:
            return int(f["records/k"].shape[0])
    except (OSError, KeyError):
        return 0


def _hours(s: float) -> str:
    return f"{s / 3600:.2f}" if math.isfinite(s) else "n/a"


def render_status(rows: list[SweepStatus]) -> str:
    """A Markdown table of ``rows`` and their totals."""
    lines = ["| sweep | W | H0 | D | runs | done | in flight | pending | CPU h spent | "
             "CPU h left | estimate from |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r.name} | {r.W} | {r.H0} | {', '.join(map(str, r.D))} | {r.runs} | "
                     f"{r.done} | {r.in_flight} | {r.pending} | {_hours(r.cpu_done_s)} | "
                     f"{_hours(r.cpu_left_s)} | {r.basis} |")
    runs, done = sum(r.runs for r in rows), sum(r.done for r in rows)
    spent, left = sum(r.cpu_done_s for r in rows), sum(r.cpu_left_s for r in rows)
    lines += ["", f"{done} of {runs} runs done, {sum(r.in_flight for r in rows)} in flight; "
                  f"CPU time spent on the finished runs {_hours(spent)} h, estimated left "
                  f"{_hours(left)} h."]
    return "\n".join(lines)
