"""Reproduce the paper's claims: sweep -> analyze -> figures -> ``report.md``.

:func:`reproduce` runs the sweeps of a :class:`~.presets.Preset` (each
study's design, sized by the preset) under ``OUT/runs/``, one sweep
directory each, analyses them with
:func:`tetrisdrag.analysis.report.analyze`, draws every registered figure
with :func:`tetrisdrag.plot.figures.make_figures` and writes
``OUT/report.md`` (figures beside it, linked relatively),
``OUT/analysis.json`` and ``OUT/claims.json``. Every run is fixed by its
parameters and seed; a second call with the same preset resumes the sweeps
(finished runs are kept) and redoes the analysis.

>>> reproduce("report", preset="quick", workers=2)      # doctest: +SKIP
PosixPath('report/report.md')
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import time
from pathlib import Path

from .estimate import estimate_runtime
from .presets import PRESETS, Preset, ReproduceError
from .presets import preset as _preset
from .report import _hms, claims_table, render_report, versions

log = logging.getLogger(__name__)

__all__ = ["Preset", "ReproduceError", "publish_study", "report_runs", "reproduce", "run_sweeps"]


def run_sweeps(preset: Preset, runs_dir, workers: int | None = 2, progress: bool = True,
               shard=None, client=None) -> dict:
    """Run (or resume) the preset's sweeps; ``{name: {"wall_s", "ran", "index", "ledger"}}``.

    ``ledger`` is the sweep's wall time and runs summed over every call that
    ran some of its runs, kept in ``runs_dir/timings.json``: a resumed or
    repeated call reports the time the runs took when they ran, not ~0.
    ``shard`` (a :class:`~tetrisdrag.sweep.Shard`) runs only its share of
    every sweep, so that the tasks of a job array fill ``runs_dir`` together;
    ``client`` (a ``dask.distributed.Client``) runs them on its cluster.
    """
    from ..sweep import Sweep
    runs_dir = Path(runs_dir)
    out = {}
    for name, base, grid, seeds, options in preset.sweeps():
        sweep = Sweep(base, grid, seeds, runs_dir / name, **options)
        t0 = time.perf_counter()
        result = sweep.run(workers=None if client is not None else workers, client=client,
                           progress=progress, shard=shard)
        wall = time.perf_counter() - t0
        entry = _ledger(runs_dir, name, wall, result.ran, workers)
        out[name] = {"wall_s": wall, "ran": result.ran, "index": result.index, "ledger": entry}
        log.info("sweep %s: %d runs ran in %.1f s", name, result.ran, wall)
    return out


def _ledger(runs_dir: Path, name: str, wall: float, ran: int, workers) -> dict:
    """Add a call's wall time and runs to sweep ``name``'s entry of ``timings.json``.

    Read and written under the directory's lock, as shards of one preset
    write it at once.
    """
    from ..io import atomic_write
    from ..sweep.directory import locked
    path = runs_dir / "timings.json"
    runs_dir.mkdir(parents=True, exist_ok=True)
    with locked(runs_dir):
        ledger = json.loads(path.read_text()) if path.is_file() else {}
        entry = ledger.setdefault(name, {"wall_s": 0.0, "ran": 0, "workers": workers})
        if ran:
            entry.update(wall_s=entry["wall_s"] + wall, ran=entry["ran"] + ran, workers=workers)
            with atomic_write(path) as tmp:
                tmp.write_text(json.dumps(ledger, indent=1) + "\n")
    return dict(entry)


def reproduce(out_dir, preset="quick", workers: int | None = None, progress: bool = True,
              estimate_for: str | None = "full", shard=None, client=None) -> Path:
    """Sweep, analyze, draw and write ``out_dir/report.md``; returns its path.

    Parameters
    ----------
    out_dir : path
        Created if needed; the runs go to ``out_dir/runs/``.
    preset : str or Preset
        ``"quick"``, ``"full"``, ``"tiny"`` or a :class:`Preset`.
    workers : int, optional
        Worker processes (default: the number of cores).
    progress : bool
        Progress bars of the sweeps; the phases are logged (logger
        ``tetrisdrag.reproduce``) either way.
    estimate_for : str, optional
        A preset whose wall time to estimate from this run's per-run times
        (skipped when it is the preset being run).
    shard : tetrisdrag.sweep.Shard, optional
        Run only this shard's share of every sweep and write the preset's
        status (``status.md``), not the report: the tasks of a job array each
        run one shard, and one call without a shard, once they are done,
        analyses (it finds every run finished).
    client : dask.distributed.Client, optional
        Run the sweeps on its cluster instead of a local pool.
    """
    preset = _preset(preset)
    workers = workers or os.cpu_count() or 1
    out = _output_dir(out_dir)
    t_all = time.perf_counter()

    log.info("preset %s: sweeps into %s", preset.name, out / "runs")
    sweeps = run_sweeps(preset, out / "runs", workers=workers, progress=progress, shard=shard,
                        client=client)
    if shard is not None or not preset.analysed:
        return _status(preset, out)
    return report_runs(out, preset, sweeps=sweeps, workers=workers, estimate_for=estimate_for,
                  started=t_all)


def report_runs(out_dir, preset="quick", runs_dir=None, *, sweeps=None, workers=None,
           estimate_for=None, started=None) -> Path:
    """Analyse the runs already in ``runs_dir`` (default ``out_dir/runs``), draw the figures
    and write ``out_dir/report.md``; run nothing. ``runs_dir`` is only read, so a report
    can be made of a directory another process is still filling (what has finished).
    """
    from ..analysis.selection import load_results
    preset = _preset(preset)
    out = _output_dir(out_dir)
    runs_dir = Path(runs_dir) if runs_dir is not None else out / "runs"
    t_all = time.perf_counter() if started is None else started
    timings = {"workers": workers or os.cpu_count() or 1, "notes": []}
    with _timed(timings, "load_s"):
        log.info("loading the runs")
        datasets = load_results(runs_dir, timings["workers"])
    with _timed(timings, "analysis_s"):
        res, rows = _analyze(datasets, preset, out, timings["workers"])
    with _timed(timings, "figures_s"):
        figures = _figures(datasets, res, preset, out, timings["notes"])
    timings["total_s"] = time.perf_counter() - t_all
    estimate = (_estimate(sweeps, preset, estimate_for, timings["workers"], timings,
                          len(datasets)) if sweeps else None)
    text = render_report(res, rows, preset=preset, figures=figures, timings=timings,
                         estimate=estimate, sweeps=sweeps, out_dir=out)
    _write(out / "report.md", text + "\n")
    _write(out / "reproduce.json", json.dumps(
        _record(preset, timings, sweeps or {}, estimate, figures, out), indent=1, default=str)
        + "\n")
    log.info("wrote %s in %s", out / "report.md", _hms(timings["total_s"]))
    return out / "report.md"


def publish_study(analysis, out_dir, key: str = "scale", beside=None,
                  beside_label: str = "full preset") -> Path:
    """The page of one study with a ``summary`` (its verdicts, results and figures, PNG) in
    ``out_dir/results.md``, from ``analysis`` (``analysis.json``'s path or dict, or the
    results): what the docs publish of a preset's report.

    ``beside``: another preset's ``claims.json`` (its path or rows), whose verdicts the
    page's verdict table shows in a column ``beside_label``; ``out_dir/claims.json`` gets
    the study's own rows.
    """
    from ..analysis.registry import claims, study
    from ..analysis.results import AnalysisResults
    from ..plot.figures import draw_study
    if isinstance(analysis, (str, Path)):
        analysis = json.loads(Path(analysis).read_text())
    if isinstance(beside, (str, Path)):
        beside = json.loads(Path(beside).read_text())
    res = AnalysisResults.from_dict(analysis) if isinstance(analysis, dict) else analysis
    s, out = study(key), _output_dir(out_dir)
    section = res.read(key)
    partial = " (partial)" if section and section.missing else ""
    L = [f"# {s.label[0].upper()}{s.label[1:]}: results{partial}", ""]
    rows = claims(res, studies=(s,))
    if rows:
        L += ["## Verdicts", ""]
        if partial:
            L += ["From the finished runs only (the sweeps not complete are named below).", ""]
        L += claims_table(rows, beside, beside_label)
        _write(out / "claims.json", json.dumps([dataclasses.asdict(c) for c in rows],
                                               indent=1) + "\n")
    L += [s.summary(section), "", "## Figures", ""]
    for path, caption in draw_study(s, res, out):
        caption = caption.replace("<", "\\<")       # <F> is not an HTML tag
        L += [f"![{caption}]({Path(path).name})", "", f"*{caption}*", ""]
    _write(out / "results.md", "\n".join(L))
    return out / "results.md"


def _status(preset, out) -> Path:
    """``status.md`` of a shard's call, or of a preset whose analysis is not built."""
    from ..status import preset_status, render_status
    _write(out / "status.md", render_status(preset_status(preset, out / "runs")) + "\n")
    log.info("the %s preset's runs are in %s; %s", preset.name, out / "runs",
             "its analysis is not built" if not preset.analysed else
             "once every shard is done, the same call without --shard analyses them")
    return out / "status.md"


def _output_dir(out_dir) -> Path:
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ReproduceError(f"{out}: exists and is not a directory; give a directory for the "
                             f"report")
    out.mkdir(parents=True, exist_ok=True)
    return out


class _timed:
    """``with _timed(timings, key):`` records the block's wall time in ``timings[key]``."""

    def __init__(self, timings, key):
        self.timings, self.key = timings, key

    def __enter__(self):
        self.t0 = time.perf_counter()

    def __exit__(self, *exc):
        self.timings[self.key] = time.perf_counter() - self.t0


def _write(path, text):
    from ..io import atomic_write
    with atomic_write(path) as tmp:
        tmp.write_text(text)


def _analyze(datasets, preset, out, workers=1):
    """The analysis and the claims table, written to ``analysis.json`` and ``claims.json``."""
    from ..analysis.report import analyze, claims
    log.info("analyzing %d runs", len(datasets))
    res = analyze(datasets, n_boot=preset.n_boot, n_boot_exponents=preset.n_boot_exponents,
                  seed=0, progress=lambda s: log.info("  %s", s), studies=_studies(preset),
                  workers=workers)
    rows = claims(res, studies=_studies(preset))
    res.to_json(out / "analysis.json")
    _write(out / "claims.json", json.dumps([dataclasses.asdict(c) for c in rows], indent=1)
           + "\n")
    return res, rows


def _studies(preset):
    from ..analysis.registry import STUDIES
    return preset.studies or STUDIES


def _figures(datasets, res, preset, out, notes) -> list:
    """Every registered figure; a failure is a note (the report must still appear)."""
    from ..analysis.selection import select_runs
    log.info("figures")
    try:
        from ..plot.figures import make_figures
        logging.getLogger("tetrisdrag.plot.figures").setLevel(logging.ERROR)
        return make_figures(select_runs(datasets).primary, out, formats=preset.formats,
                            analysis=res, studies=_studies(preset))
    except Exception as e:  # noqa: BLE001 -- any failure of the drawing is reported
        notes.append(f"make_figures failed: {type(e).__name__}: {e}")
        log.warning("make_figures failed: %s", e)
        return []


def _estimate(sweeps, preset, estimate_for, workers, timings, n_files):
    if not estimate_for or estimate_for == preset.name or estimate_for not in PRESETS:
        return None
    spent = sum(timings[k] for k in ("load_s", "analysis_s", "figures_s"))
    estimate = estimate_runtime(sweeps, preset, PRESETS[estimate_for], workers, spent, n_files)
    estimate["target"] = estimate_for
    return estimate


def _record(preset, timings, sweeps, estimate, figures, out) -> dict:
    """The contents of ``reproduce.json``."""
    return {"preset": dataclasses.asdict(preset), "timings": timings,
            "sweeps": {k: {"wall_s": v["wall_s"], "ran": v["ran"], "ledger": v["ledger"]}
                       for k, v in sweeps.items()},
            "estimate": estimate, "versions": versions(),
            "figures": [str(Path(p).relative_to(out)) if Path(p).is_relative_to(out)
                        else str(p) for p in figures]}
