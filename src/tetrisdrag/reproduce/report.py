"""The Markdown of ``report.md`` and the versions it records."""

from __future__ import annotations

import datetime
import importlib.metadata
import os
import platform
from pathlib import Path

import numpy as np

from ..analysis.claims.experiment import ExperimentThresholds
from ..analysis.config import AnalysisConfig
from ..analysis.registry import figures as registered_figures
from ..analysis.text import format_table
from .presets import Preset

#: The packages whose installed versions a report names. tetrisdrag's own is its
#: provenance's (the version, commit and dirty flag of the code imported), not the
#: package metadata's, which an editable install wrote when it was installed.
VERSIONS = ("numpy", "scipy", "numba", "xarray", "h5py", "h5netcdf", "pandas", "matplotlib")


def versions() -> dict:
    from .._provenance import provenance
    out = {**provenance(), "python": platform.python_version(), "platform": platform.platform()}
    for name in VERSIONS:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _md_escape(s: str) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def _hms(s: float) -> str:
    if not np.isfinite(s):
        return "n/a"
    s = int(round(s))
    return f"{s // 3600}h {s % 3600 // 60:02d}m {s % 60:02d}s" if s >= 3600 else \
        f"{s // 60}m {s % 60:02d}s"


def claims_table(rows, beside=None, label: str = "beside") -> list:
    """Markdown lines: the claim rows ``rows`` as a table, each with the verdict of the row
    of the same key in ``beside`` (rows of another preset's ``claims.json``, as dicts) in
    a last column ``label``, then how each verdict is decided (once a claim)."""
    others = {r["key"]: r["verdict"] for r in beside or ()}
    L = ["| claim | paper | measured | interval | verdict |" + (f" {label} |" if beside else ""),
         "|---|---|---|---|---|" + ("---|" if beside else "")]
    for c in rows:
        L.append(f"| {_md_escape(c.claim)} | {_md_escape(c.paper)} | {_md_escape(c.measured)} | "
                 f"{_md_escape(c.interval)} | **{_md_escape(c.verdict)}** |"
                 + (f" {_md_escape(others.get(c.key, '-'))} |" if beside else ""))
    rules = {}
    for c in rows:
        rules.setdefault(c.key, (c.claim, c.rule))
    return L + ["", "### How each verdict is decided", ""] + [
        f"- **{claim}**: {rule}." for claim, rule in rules.values()] + [""]


def render_report(res, claim_rows, *, preset: Preset, figures, timings: dict, estimate=None,
                  sweeps=None, out_dir=None) -> str:
    """The Markdown of ``report.md``."""
    experiment = ExperimentThresholds()
    r = res.to_dict()
    cfg = AnalysisConfig.from_dict(r.get("config"))
    captions = {f.stem: f.caption_for(cfg) for _, f in registered_figures()}
    out_dir = Path(out_dir) if out_dir else None
    L = [f"# Tetris model for granular drag: the paper's claims, reproduced ({preset.name})", ""]
    ran = sum((s.get("ledger") or {}).get("wall_s", 0.0) for s in (sweeps or {}).values())
    rest = sum(timings.get(k, 0.0) for k in ("load_s", "analysis_s", "figures_s"))
    L.append(f"Generated {datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')} "
             f"by `tetrisdrag reproduce{' --quick' if preset.name == 'quick' else ''}`; "
             f"wall time of this call {_hms(timings.get('total_s', float('nan')))} on "
             f"{timings.get('workers', '?')} worker(s); the sweeps took {_hms(ran)} when "
             f"they ran, so sweeps and this analysis come to {_hms(ran + rest)}. Data: "
             f"`runs/` (one sweep directory each; rerunning resumes them); numbers: "
             f"`analysis.json`, `claims.json`.")
    L.append("")
    if claim_rows:
        L += ["## Claims", ""] + claims_table(claim_rows)
        L.append(f"The experiment's exponent, lambda ~ {experiment.lambda_:g}, is the one the "
                 f"paper quotes from {experiment.reference} (a horizontal bar of width D "
                 f"withdrawn from a bed of glass beads); it is shown for comparison, not tested.")
        L.append("")
        L.append("Depth windows: the surface layer z < 2D is left out of every fit. The start at "
                 "the floor is cut where the curves from two fill heights stop agreeing (the "
                 "history window: the primary fill height against the next taller one, for the "
                 "sizes that have one), otherwise 2D above the floor (z > h_s - 4D), flagged as "
                 "not checked for history. Where a size has two taller fill heights (the `deep` "
                 "sweep), the window where those two agree is history-free too, reaching much "
                 "deeper; the exponent lambda and the interface are also fitted there, in the "
                 "tallest runs.")
        L.append("")
    for study in preset.studies or ():
        if study.summary is not None:
            L += [f"## {study.label[0].upper()}{study.label[1:]}", "",
                  study.summary(res.read(study.key)), ""]
    # figures
    L.append("## Figures")
    L.append("")
    if not figures:
        L.append("No figures were written (see the notes).")
    for p in figures:
        p = Path(p)
        if p.suffix != ".png":
            continue
        rel = os.path.relpath(p, out_dir) if out_dir else p.name
        cap = captions.get(p.stem, p.stem)
        L.append(f"![{cap}]({rel})")
        L.append("")
        L.append(f"*{cap}* (`{rel}`)")
        L.append("")
    # parameters
    L.append("## Parameters and seeds")
    L.append("")
    L.append("| sweep | W | H0 | D | also swept | seeds | recorded |")
    L.append("|---|---|---|---|---|---|---|")
    for name, base, grid, seeds, options in preset.sweeps():
        rec = ", ".join(f"{k}={v}" if not isinstance(v, bool) else k
                        for k, v in options.items()) or "per-step records only"
        more = "; ".join(f"{k} {', '.join(map(str, v))}" for k, v in grid.items() if k != "D")
        L.append(f"| {name} (`runs/{name}/`) | {base['W']} | {base['H0']} | "
                 f"{', '.join(map(str, grid['D']))} | {more or '-'} | {seeds} (half-open) | "
                 f"{rec} |")
    L.append("")
    L.append("All runs: p_right = 0.5, the default lattice height H = H0 + 4D + 16 + H0//4, "
             "the fast engine; full relaxation (max_sweeps none), the diamond and the drive "
             "0:1 (straight up) unless the sweep says otherwise. Each run is redone alone by "
             "`tetrisdrag run --W W --H0 H0 --D D --seed S` (and `--max-sweeps`).")
    L.append(f"Analysis: {preset.n_boot} bootstrap resamples of runs for the intervals, "
             f"{preset.n_boot_exponents} for the collapse exponents (a, b); bootstrap seed 0.")
    L.append("")
    # runtime
    L.append("## Runtime")
    L.append("")
    L.append("| phase | wall time now | runs run now | when the runs ran (all calls) |")
    L.append("|---|---|---|---|")
    for name, s in (sweeps or {}).items():
        led = s.get("ledger") or {}
        L.append(f"| sweep {name} | {_hms(s['wall_s'])} | {s['ran']} | "
                 f"{_hms(led.get('wall_s', float('nan')))} for {led.get('ran', '?')} runs |")
    for k in ("load_s", "analysis_s", "figures_s", "total_s"):
        if k in timings:
            L.append(f"| {k[:-2]} | {_hms(timings[k])} | | |")
    if sweeps:
        L.append(f"| sweeps when they ran, plus this analysis | | | {_hms(ran + rest)} |")
    L.append("")
    if sweeps:
        L.append("Mean wall time per run (from each sweep's `index.csv`):")
        L.append("")
        L.append("| sweep | D | runs | s per run |")
        L.append("|---|---|---|---|")
        for name, s in sweeps.items():
            idx = s["index"]
            done = idx[idx.status == "done"]
            for D, g in done.groupby("D"):
                L.append(f"| {name} | {int(D)} | {len(g)} | {g.wall_time_s.mean():.2f} |")
        L.append("")
    if estimate:
        L.append(f"Estimated wall time of the `{estimate['target']}` preset on "
                 f"{estimate['workers']} worker(s): **{_hms(estimate['total_s'])}** "
                 f"(sweeps {_hms(estimate['sweeps_s'])}, analysis and figures "
                 f"{_hms(estimate['analysis_s'])}; {estimate['method']}; measured pool "
                 f"overhead x{estimate['overhead']:.2f}).")
        L.append("")
        L.append("| sweep | D | runs | s per run | basis |")
        L.append("|---|---|---|---|---|")
        for row in estimate["rows"]:
            L.append(f"| {row['sweep']} | {row['D']} | {row['runs']} | "
                     f"{row['s_per_run']:.2f} | {row['how']} |")
        L.append("")
    # versions
    L.append("## Versions")
    L.append("")
    L.append(", ".join(f"{k} {v}" for k, v in versions().items()))
    L.append("")
    # details
    if r.get("force"):            # the force study's numbers (a study's page is above)
        L += ["## The numbers", "", "```", format_table(res), "```", ""]
    if r.get("notes") or timings.get("notes"):
        L.append("## Notes")
        L.append("")
        for n in list(r.get("notes") or []) + list(timings.get("notes") or []):
            L.append(f"- {n}")
        L.append("")
    return "\n".join(L)
