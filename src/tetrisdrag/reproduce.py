"""Reproduce the paper's claims: sweep -> analyze -> figures -> ``report.md``.

:func:`reproduce` runs the ensembles of a :class:`Preset` as sweeps under
``OUT/runs/`` (one sweep directory each: ``force`` -- every size at one fill
height, no extras; ``history`` -- a second fill height; ``deep`` -- a third,
taller one for the smallest size; ``extras`` -- more seeds with the interface, tracers, surface and wake recorded), analyses
them with :func:`tetrisdrag.analysis.report.analyze`, draws the figures with
:func:`tetrisdrag.plot.figures.make_figures` and writes ``OUT/report.md``
(figures beside it, linked relatively), ``OUT/analysis.json`` and
``OUT/claims.json``. Every run is fixed by its parameters and seed; a
second call with the same preset resumes the sweeps (finished runs are kept)
and redoes the analysis.

Presets: ``quick`` (minutes on two cores), ``full`` (sized to reach
``z/D >= 100`` at the smallest D in a history-checked window, with
intervals narrow enough to decide the claims), and ``tiny`` (seconds, for
the tests).

>>> reproduce("report", preset="quick", workers=2)      # doctest: +SKIP
PosixPath('report/report.md')
"""

from __future__ import annotations

import dataclasses
import datetime
import importlib.metadata
import json
import logging
import os
import platform
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Preset:
    """What :func:`reproduce` runs and how hard it bootstraps.

    Attributes
    ----------
    W, H0 : int
        Width and (primary) fill height of every run.
    sizes : tuple of int
        Object sizes of the ``force`` sweep; seeds ``0 .. seeds - 1``.
    history_H0, history_sizes, history_seeds : int, tuple, int
        The ``history`` sweep: the same W at a second fill height.
    deep_H0, deep_sizes, deep_seeds : int, tuple, int
        The ``deep`` sweep: a third, taller fill height (interface recorded),
        checked against ``history_H0``: where the two agree the force is
        history-free much deeper, at large ``z / D``.
    extras_sizes, extras_seeds, extras_seed0 : tuple, int, int
        The ``extras`` sweep (interface, tracers, surface, wake), seeds
        ``extras_seed0 ..``: distinct from the force sweep's, so they add runs.
    tracers : (nx, ny)
        Tracer grid of the extras runs.
    n_boot, n_boot_exponents : int
        Bootstrap resamples of the analysis (see ``analyze``).
    formats : tuple of str
        Figure formats (the report embeds the PNGs).
    analysed : bool
        Whether :func:`reproduce` analyses the runs and writes the report;
        a preset whose analysis is not built runs its sweeps and writes
        their status (:mod:`tetrisdrag.status`).
    studies : tuple
        The sweeps of the studies beyond the paper's figures (issue 8), in the
        form of :meth:`sweeps`; build them with :func:`similar_sweeps` and
        :func:`study_sweep`.
    """

    name: str
    W: int
    H0: int
    sizes: tuple
    seeds: int
    history_H0: int | None
    history_sizes: tuple
    history_seeds: int
    extras_sizes: tuple
    extras_seeds: int
    extras_seed0: int = 10_000
    deep_H0: int | None = None
    deep_sizes: tuple = ()
    deep_seeds: int = 0
    tracers: tuple = (128, 24)
    n_boot: int = 200
    n_boot_exponents: int = 50
    formats: tuple = ("png",)
    studies: tuple = ()
    analysed: bool = True

    def sweeps(self):
        """``[(name, base, grid, seeds, options)]`` of the preset's sweeps."""
        out = [("force", {"W": self.W, "H0": self.H0}, {"D": list(self.sizes)},
                f"0:{self.seeds}", {})] if self.sizes and self.seeds else []
        if self.history_H0 and self.history_sizes and self.history_seeds:
            out.append(("history", {"W": self.W, "H0": self.history_H0},
                        {"D": list(self.history_sizes)}, f"0:{self.history_seeds}", {}))
        if self.deep_H0 and self.deep_sizes and self.deep_seeds:
            out.append(("deep", {"W": self.W, "H0": self.deep_H0}, {"D": list(self.deep_sizes)},
                        f"0:{self.deep_seeds}", {"interface": True}))
        if self.extras_sizes and self.extras_seeds:
            out.append(("extras", {"W": self.W, "H0": self.H0}, {"D": list(self.extras_sizes)},
                        f"{self.extras_seed0}:{self.extras_seed0 + self.extras_seeds}",
                        {"interface": True, "tracers": tuple(self.tracers), "surface": True,
                         "wake": True}))
        return out + list(self.studies)

    def n_runs(self) -> dict:
        """Runs per sweep and size: ``{(sweep, D): n}`` (every value of the other axes)."""
        out = {}
        for name, base, grid, seeds, _ in self.sweeps():
            a, b = (int(v) for v in seeds.split(":"))
            others = int(np.prod([len(v) for k, v in grid.items() if k != "D"]))
            for D in grid["D"]:
                out[(name, D)] = (b - a) * others
        return out


def similar_sweeps(c: int, W: int, sizes, seeds: int, tag: str = "similar") -> tuple:
    """The design ``H0 = c D``: one sweep per size (``{tag}-D{D}``), seeds ``0..seeds-1``.

    Every size starts at the same depth in units of D, so sizes compare at
    one ``z0 / D``; designs at two or more ``c`` test ``F / D^2 = f(z / D, z0 / D)``.
    The seeds are the force sweep's: where a size's ``c D`` is another
    sweep's fill height, the runs are the same ones.
    """
    return tuple((f"{tag}-D{D}", {"W": W, "H0": c * D}, {"D": [D]}, f"0:{seeds}", {})
                 for D in sizes)


def study_sweep(name: str, W: int, H0: int, D: int, seeds: int, seed0: int = 0, grid=None,
                H: int | None = None, **options) -> tuple:
    """One study's sweep of one ``(W, H0, D)`` over ``grid`` (e.g. ``{"max_sweeps": [...]}``),
    on a lattice of height ``H`` (default: the runs' default)."""
    base = {"W": W, "H0": H0} if H is None else {"W": W, "H0": H0, "H": H}
    return (name, base, {"D": [D], **(grid or {})}, f"{seed0}:{seed0 + seeds}", options)


#: The drives of the angle study (90 degrees down to 27, and their mirrors) and the shapes.
DRIVES = ("0:1", "1:4", "-1:4", "1:2", "-1:2", "1:1", "-1:1", "2:1", "-2:1")
SHAPES = ("diamond", "disk", "plate")
#: The drives repeated at half the width: straight up, along the lattice axis, and one with
#: sideways steps (2, 0).
WIDTH_DRIVES = ("0:1", "1:1", "2:1")


def geometry_sweeps(W: int, angle: tuple, shape: tuple, seeds: int) -> tuple:
    """The angle sweep at ``angle = (H0, D)`` and the shape sweep at ``shape = (H0, D)``.

    A slanted drive heaps the lifted material higher than a vertical one
    (the 1:1 drive overflows the default height at H0 = 200, D = 4), so the
    angle sweep's lattice is ``2 H0 + 4 D + 16`` rows high; the height
    changes nothing else in a run. The angle runs record the lifted
    cluster's interface, for its shape at each angle; ``angle-width`` repeats
    three drives at half the width, half the seeds: a force that halves with the
    width is rows pushed around the periodic boundary, not drag.
    """
    (H0a, Da), (H0s, Ds) = angle, shape
    return (study_sweep("angle", W, H0a, Da, seeds, grid={"drive": list(DRIVES)},
                        H=2 * H0a + 4 * Da + 16, interface=True),
            study_sweep("angle-width", W // 2, H0a, Da, max(2, seeds // 2),
                        grid={"drive": list(WIDTH_DRIVES)}, H=2 * H0a + 4 * Da + 16),
            study_sweep("shape", W, H0s, Ds, seeds, grid={"shape": list(SHAPES)}))


def start_sweeps(W: int, fill_heights, D: int, seeds: int, seed0: int = 20_000) -> tuple:
    """Runs of one size from several fill heights with the surface recorded (``starts-H0-*``).

    With the extras sweep's runs at the primary fill height they give the
    force against the immersion depth below the heaved surface, per start.
    """
    return tuple(study_sweep(f"starts-H0-{H0}", W, H0, D, seeds, seed0, surface=True)
                 for H0 in fill_heights)


def lattice_width(H0: int, D: int) -> int:
    """The narrowest power of two ``>= H0 + 4 D``: the scale study's widths.

    >>> lattice_width(3200, 128), lattice_width(100, 2)
    (4096, 128)
    """
    return 1 << (H0 + 4 * D - 1).bit_length()


def scale_sweeps() -> tuple:
    """The scale study's designs, cheapest fill heights first.

    - ``fss25-D{D}`` and ``fss50-D{D}``: finite-size scaling at ``H0 = 25 D``
      (D = 4 .. 128) and ``H0 = 50 D`` (D = 2 .. 64), 40 seeds (24 at the
      largest size);
    - ``z0-D{D}-H0-{H0}``: the start depth, D = 2, 4, 8 from H0 = 400, 800,
      1600 and 3200 (32 seeds), and D = 4 from H0 = 6400 (8 seeds), with the
      column above the object recorded (its packing and heave);
    - ``width2x-...``: the largest design of each family with ``H0 <= 3200``
      at twice its width, 8 seeds: the force per row must not change.

    The widths are :func:`lattice_width`'s.
    """
    out = []
    for c, sizes in ((25, (4, 8, 16, 32, 64, 128)), (50, (2, 4, 8, 16, 32, 64))):
        out += [study_sweep(f"fss{c}-D{D}", lattice_width(c * D, D), c * D, D,
                            24 if D == sizes[-1] else 40) for D in sizes]
    for D in (2, 4, 8):
        out += [study_sweep(f"z0-D{D}-H0-{H0}", lattice_width(H0, D), H0, D,
                            32 if H0 == 3200 else 40, column=True)
                for H0 in (400, 800, 1600, 3200)]
    out.append(study_sweep("z0-D4-H0-6400", 8192, 6400, 4, 8, column=True))
    widest = {"fss25-D128": (3200, 128), "fss50-D64": (3200, 64), "z0-D8-H0-3200": (3200, 8)}
    out += [study_sweep(f"width2x-{name}", 2 * lattice_width(H0, D), H0, D, 8)
            for name, (H0, D) in widest.items()]
    return tuple(sorted(out, key=lambda sw: (sw[1]["H0"], sw[1]["W"], sw[2]["D"][0])))


#: The caps of the speed study: a sweep per step up to no cap at all.
CAPS = (1, 2, 4, 8, 16, 64, "none")

PRESETS = {
    # Every claim at a glance: 3 min 56 s measured on 2 idle cores (the limit is 8 minutes).
    "quick": Preset("quick", W=1024, H0=420, sizes=(2, 4, 8, 16, 32), seeds=40,
                    history_H0=800, history_sizes=(2, 4), history_seeds=24,
                    extras_sizes=(4, 16), extras_seeds=6, n_boot=200, n_boot_exponents=20,
                    studies=similar_sweeps(50, 1024, (2, 4, 8, 16), 40)
                    + start_sweeps(1024, (200, 800), 4, 8)
                    + (study_sweep("speed", 512, 200, 4, 12, grid={"max_sweeps": list(CAPS)},
                                   surface=True, wake=True),)
                    + geometry_sweeps(1024, (200, 4), (400, 8), 8)),
    # 200 seeds per size (the standard errors shrink ~3x from quick), a second fill height
    # at every size, a third for D = 2 (z/D >= 100 inside the window where H0 = 800 and
    # 1600 agree; W = 2048 holds its wedge), 64 seeds with extras at D = 4 and 16, and the
    # H0 = c D designs at c = 50 (the collapse), 25 and 100 (F/D^2 = f(z/D, z0/D)).
    "full": Preset("full", W=2048, H0=420, sizes=(2, 4, 8, 16, 32), seeds=200,
                   history_H0=800, history_sizes=(2, 4, 8, 16, 32), history_seeds=100,
                   deep_H0=1600, deep_sizes=(2,), deep_seeds=64,
                   extras_sizes=(4, 16), extras_seeds=64, tracers=(512, 24),
                   n_boot=500, n_boot_exponents=100, formats=("png", "pdf"),
                   studies=similar_sweeps(50, 2048, (2, 4, 8, 16, 32), 40)
                   + similar_sweeps(25, 2048, (4, 8, 16, 32), 24, tag="similar25")
                   + similar_sweeps(100, 2048, (2, 4, 8, 16), 24, tag="similar100")
                   + start_sweeps(2048, (200, 800, 1600), 4, 16)
                   + (study_sweep("speed", 1024, 400, 4, 32, grid={"max_sweeps": list(CAPS)},
                                  surface=True, wake=True),)
                   + geometry_sweeps(2048, (400, 4), (800, 8), 16)),
    # The asymptotic regime: sizes to D = 128, starts to z0 = 6400; CPU hours.
    "scale": Preset("scale", W=0, H0=0, sizes=(), seeds=0, history_H0=None, history_sizes=(),
                    history_seeds=0, extras_sizes=(), extras_seeds=0, n_boot=500,
                    formats=("png", "pdf"), studies=scale_sweeps(), analysed=False),
    # For the tests: seconds.
    "tiny": Preset("tiny", W=64, H0=40, sizes=(2, 4), seeds=3, history_H0=56,
                   history_sizes=(2,), history_seeds=3, extras_sizes=(2, 4), extras_seeds=3,
                   tracers=(16, 6), n_boot=20, n_boot_exponents=3,
                   studies=similar_sweeps(12, 64, (1, 2, 3), 3)
                   + (study_sweep("speed", 64, 40, 2, 3, grid={"max_sweeps": [1, "none"]},
                                  surface=True, wake=True),
                      study_sweep("shape", 64, 40, 5, 2, grid={"shape": ["diamond", "disk"]}))),
}


class ReproduceError(ValueError):
    """A bad preset or output directory."""


# -- sweeps ----------------------------------------------------------------------------

def run_sweeps(preset: Preset, runs_dir, workers: int = 2, progress: bool = True) -> dict:
    """Run (or resume) the preset's sweeps; ``{name: {"wall_s", "ran", "index", "ledger"}}``.

    ``ledger`` is the sweep's wall time and runs summed over every call that
    ran some of its runs, kept in ``runs_dir/timings.json``: a resumed or
    repeated call reports the time the runs took when they ran, not ~0.
    """
    from .io import atomic_write
    from .sweep import Sweep
    runs_dir = Path(runs_dir)
    ledger_path = runs_dir / "timings.json"
    ledger = json.loads(ledger_path.read_text()) if ledger_path.is_file() else {}
    out = {}
    for name, base, grid, seeds, options in preset.sweeps():
        sweep = Sweep(base, grid, seeds, runs_dir / name, **options)
        t0 = time.perf_counter()
        result = sweep.run(workers=workers, progress=progress)
        wall = time.perf_counter() - t0
        entry = ledger.setdefault(name, {"wall_s": 0.0, "ran": 0, "workers": workers})
        if result.ran:
            entry.update(wall_s=entry["wall_s"] + wall, ran=entry["ran"] + result.ran,
                         workers=workers)
            with atomic_write(ledger_path) as tmp:
                tmp.write_text(json.dumps(ledger, indent=1) + "\n")
        out[name] = {"wall_s": wall, "ran": result.ran, "index": result.index,
                     "ledger": dict(entry)}
        log.info("sweep %s: %d runs ran in %.1f s", name, result.ran, wall)
    return out


# -- runtime estimate ------------------------------------------------------------------

def estimate_runtime(sweeps: dict, preset: Preset, target: Preset, workers: int,
                     analysis_s: float, n_files: int) -> dict:
    """Estimate ``target``'s wall time from the per-run times measured for ``preset``.

    Per (sweep, D): the mean ``wall_time_s`` of the finished runs in the
    index. A (sweep, D) not measured is scaled from the same sweep's nearest
    size by the force sweep's ratio of the two sizes' times; a sweep measured
    at another fill height (or not at all), from the time measured for the
    nearest size at the nearest fill height, times the cube of the fill
    heights' ratio (rough). The sweeps' wall
    time is the sum of run times over ``workers``, times the overhead
    measured here (wall over ideal, at least 1). Analysis scales with the
    number of files.
    """
    times, ideal, wall = {}, 0.0, 0.0
    for name, s in sweeps.items():
        idx = s["index"]
        done = idx[idx.status == "done"]
        for D, g in done.groupby("D"):
            times[(name, int(D))] = float(g.wall_time_s.mean())
        if s["ran"]:
            ideal += float(done.wall_time_s.sum()) / workers
            wall += s["wall_s"]
    overhead = max(1.0, wall / ideal) if ideal > 0 else 1.2
    force = {D: t for (n, D), t in times.items() if n == "force"}

    h0_meas = {name: base["H0"] for name, base, *_ in preset.sweeps()}
    h0_target = {name: base["H0"] for name, base, *_ in target.sweeps()}

    def per_run(name, D):
        if (name, D) in times and h0_meas.get(name) == h0_target[name]:
            return times[(name, D)], "measured"
        same = {d: t for (n, d), t in times.items() if n == name}
        if same and force and h0_meas.get(name) == h0_target[name]:
            near = min(same, key=lambda d: abs(np.log(d / D)))
            if D in force and near in force:
                return same[near] * force[D] / force[near], f"scaled from D={near}"
            return same[near], f"taken from D={near}"
        if times:
            # The nearest size, then the nearest fill height measured; the work of a
            # withdrawal grows like H0^3 (F ~ z^2 over H0 steps).
            h0 = h0_target[name]
            n, d = min(times, key=lambda k: (abs(np.log(k[1] / D)),
                                             abs(np.log(h0_meas[k[0]] / h0))))
            ratio = h0 / h0_meas[n]
            how = f"{n} sweep's D={d}" + (" x (H0 ratio)^3: rough" if ratio != 1 else "")
            return times[(n, d)] * ratio**3, how
        return float("nan"), "no measurement"

    rows, total = [], 0.0
    for (name, D), n in sorted(target.n_runs().items()):
        t, how = per_run(name, D)
        rows.append({"sweep": name, "D": D, "runs": n, "s_per_run": t, "how": how})
        total += n * t
    sweeps_s = total / workers * overhead
    ana = analysis_s * max(1.0, target_files(target) / max(n_files, 1))
    return {"rows": rows, "overhead": overhead, "workers": workers, "sweeps_s": sweeps_s,
            "analysis_s": ana, "total_s": sweeps_s + ana,
            "method": "mean measured wall time per run and (sweep, D), times runs, over "
                      "workers, times the measured pool overhead; analysis and figures "
                      "scaled by the number of files (the load dominates)"}


def target_files(p: Preset) -> int:
    return sum(p.n_runs().values())


# -- report ----------------------------------------------------------------------------

VERSIONS = ("tetrisdrag", "numpy", "scipy", "numba", "xarray", "h5py", "h5netcdf", "pandas",
            "matplotlib")


def versions() -> dict:
    from ._provenance import provenance
    out = {**provenance(), "python": platform.python_version(), "platform": platform.platform()}
    for name in VERSIONS:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


FIGURE_CAPTIONS = {
    "fig2_snapshots": "Fig. 2 analogue: the lifted cluster, the relaxation, the next lift",
    "fig3_force_collapse": "Fig. 3 analogue: <F>(z) per size and F/D^2 vs z/D",
    "fig3_collapse_effective": "collapse in the effective size D + d0",
    "fig4_fluctuations": "Fig. 4 analogue: dF/F between consecutive steps of one run",
    "fig5_stick_slip": "Fig. 5 analogue: force and wake void around the largest slip",
    "fig6_tracer_tracks": "Fig. 6 analogue: tracer tracks around the object's path",
    "lambda_eff": "local exponent dln<F>/dln z vs z/D, bootstrap bands",
    "interface": "interface z_I(r) with poweroid fits",
    "residual_acf": "autocorrelation of the force residuals, 95 % white-noise band",
    "displacement_field": "mean tracer displacement over initial positions",
    "history": "<F>(z) from two fill heights and their difference in standard errors",
    "depth_heave": "force vs the depth below the current surface, and the surface heave",
    "study_step_changes": "autocorrelation of dF/F (the paper's Fig. 4 quantity) with the "
                          "white-noise-on-a-trend reference; the residual's slow part and the "
                          "step noise per size",
    "study_similar_collapse": "F/D^2 at fixed z/D across sizes started at H0 = c D, and its "
                              "relative spread (also in D + d0)",
    "study_history": "<F> at fixed depth against the start depth z0/D; mismatch of consecutive "
                     "starts' curves in z, distance travelled and immersion depth",
    "study_speed": "force, exponent, wake void and heave against the relaxation cap max_sweeps",
    "study_angle": "force per row risen and exponent against the drive's angle",
    "study_shape": "exponent and prefactor of each shape at one width, beside the experiment's",
}


def _md_escape(s: str) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def _hms(s: float) -> str:
    if not np.isfinite(s):
        return "n/a"
    s = int(round(s))
    return f"{s // 3600}h {s % 3600 // 60:02d}m {s % 60:02d}s" if s >= 3600 else \
        f"{s // 60}m {s % 60:02d}s"


def render_report(res, claim_rows, *, preset: Preset, figures, timings: dict, estimate=None,
                  sweeps=None, out_dir=None) -> str:
    """The Markdown of ``report.md``."""
    from .analysis.claims.experiment import ExperimentThresholds
    from .analysis.report import format_table
    experiment = ExperimentThresholds()
    out_dir = Path(out_dir) if out_dir else None
    r = res.to_dict()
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
    L.append("## Claims")
    L.append("")
    L.append("| claim | paper | measured | interval | verdict |")
    L.append("|---|---|---|---|---|")
    for c in claim_rows:
        L.append(f"| {_md_escape(c.claim)} | {_md_escape(c.paper)} | {_md_escape(c.measured)} | "
                 f"{_md_escape(c.interval)} | **{_md_escape(c.verdict)}** |")
    L.append("")
    L.append("### How each verdict is decided")
    L.append("")
    for c in claim_rows:
        L.append(f"- **{c.claim}**: {c.rule}.")
    L.append("")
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
        cap = FIGURE_CAPTIONS.get(p.stem, p.stem)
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
    L.append("## The numbers")
    L.append("")
    L.append("```")
    L.append(format_table(res))
    L.append("```")
    L.append("")
    if r.get("notes") or timings.get("notes"):
        L.append("## Notes")
        L.append("")
        for n in list(r.get("notes") or []) + list(timings.get("notes") or []):
            L.append(f"- {n}")
        L.append("")
    return "\n".join(L)


# -- the pipeline ----------------------------------------------------------------------

def reproduce(out_dir, preset="quick", workers: int | None = None, progress: bool = True,
              estimate_for: str | None = "full") -> Path:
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
        Progress bars and phase messages on stderr.
    estimate_for : str, optional
        A preset whose wall time to estimate from this run's per-run times
        (skipped when it is the preset being run).
    """
    from .analysis.report import analyze, claims
    from .analysis.selection import load_results, select_runs
    from .io import atomic_write
    if isinstance(preset, str):
        if preset not in PRESETS:
            raise ReproduceError(f"unknown preset {preset!r}; choose one of {', '.join(PRESETS)}")
        preset = PRESETS[preset]
    workers = workers or os.cpu_count() or 1
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ReproduceError(f"{out}: exists and is not a directory; give a directory for the "
                             f"report")
    out.mkdir(parents=True, exist_ok=True)
    say = (lambda s: print(f"reproduce: {s}", flush=True, file=__import__("sys").stderr)) \
        if progress else (lambda s: None)
    notes = []
    t_all = time.perf_counter()

    say(f"preset {preset.name}: sweeps into {out / 'runs'}")
    sweeps = run_sweeps(preset, out / "runs", workers=workers, progress=progress)
    if not preset.analysed:
        from .status import preset_status, render_status
        with atomic_write(out / "status.md") as tmp:
            tmp.write_text(render_status(preset_status(preset, out / "runs")) + "\n")
        say(f"the {preset.name} preset's analysis is not built; its runs are in {out / 'runs'}")
        return out / "status.md"
    t0 = time.perf_counter()
    say("loading the runs")
    datasets = load_results(out / "runs")
    t_load = time.perf_counter() - t0

    t0 = time.perf_counter()
    say(f"analyzing {len(datasets)} runs")
    res = analyze(datasets, n_boot=preset.n_boot, n_boot_exponents=preset.n_boot_exponents,
                  seed=0, progress=(lambda s: say(f"  {s}")) if progress else None)
    rows = claims(res)
    res.to_json(out / "analysis.json")
    with atomic_write(out / "claims.json") as tmp:
        tmp.write_text(json.dumps([dataclasses.asdict(c) for c in rows], indent=1) + "\n")
    t_ana = time.perf_counter() - t0

    t0 = time.perf_counter()
    say("figures")
    figures = []
    try:
        from .plot.figures import make_figures
        primary = select_runs(datasets).primary
        logging.getLogger("tetrisdrag.plot.figures").setLevel(logging.ERROR)
        figures += make_figures(primary, out, formats=preset.formats, analysis=res)
    except Exception as e:  # the figures are a bonus; the report must still appear
        notes.append(f"make_figures failed: {type(e).__name__}: {e}")
        log.warning("make_figures failed: %s", e)
    from .plot.history import depth_figure, history_figure
    from .plot.studies import study_figures
    for extra in (history_figure, depth_figure, study_figures):
        try:
            figures += extra(res, out, preset.formats)
        except Exception as e:
            notes.append(f"{extra.__name__} failed: {type(e).__name__}: {e}")
    t_fig = time.perf_counter() - t0

    total = time.perf_counter() - t_all
    timings = {"load_s": t_load, "analysis_s": t_ana, "figures_s": t_fig, "total_s": total,
               "workers": workers, "notes": notes}
    estimate = None
    if estimate_for and estimate_for != preset.name and estimate_for in PRESETS:
        estimate = estimate_runtime(sweeps, preset, PRESETS[estimate_for], workers,
                                    t_load + t_ana + t_fig, len(datasets))
        estimate["target"] = estimate_for
    text = render_report(res, rows, preset=preset, figures=figures, timings=timings,
                         estimate=estimate, sweeps=sweeps, out_dir=out)
    with atomic_write(out / "report.md") as tmp:
        tmp.write_text(text + "\n")
    meta = {"preset": dataclasses.asdict(preset), "timings": timings,
            "sweeps": {k: {"wall_s": v["wall_s"], "ran": v["ran"], "ledger": v["ledger"]}
                       for k, v in sweeps.items()},
            "estimate": estimate, "versions": versions(),
            "figures": [str(Path(p).relative_to(out)) if Path(p).is_relative_to(out) else str(p)
                        for p in figures]}
    with atomic_write(out / "reproduce.json") as tmp:
        tmp.write_text(json.dumps(meta, indent=1, default=str) + "\n")
    say(f"wrote {out / 'report.md'} in {_hms(total)}")
    return out / "report.md"
