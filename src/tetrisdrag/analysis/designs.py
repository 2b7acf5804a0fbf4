"""The ensembles of the studies beyond the primary sweep, found by their parameters.

A study is a set of runs that differ in one parameter and agree in every
other one that shapes the force, so each finder groups the results files
by everything but that parameter and keeps the largest group with at
least two values of it:

- :func:`similar_design`: ``H0 = c D`` for one ``c`` (the same start depth
  ``z0 / D`` for every size), at least three sizes;
- :func:`start_series`: per size, several fill heights;
- :func:`cap_series`, :func:`drive_series`, :func:`shape_series`: one
  ``(W, H0, D)`` with several ``max_sweeps``, drives or shapes (:func:`cap_sizes`
  and :func:`shape_groups`: every size, and fill height, of such a series);
- :func:`other_widths`: the runs of a drive series' drives at another ``W``.

Each finder takes :class:`~.runs.Run` objects and reads their parameters
as fields (a protocol-1 file's run is the diamond pulled straight up).
Runs that stopped early are left out.

Examples
--------
>>> from tetrisdrag.analysis import Run
>>> from tetrisdrag.analysis.designs import similar_design
>>> def run(D, H0, seed=0):
...     return Run(z=[], F=[], D=D, H0=H0, W=1024, seed=seed)
>>> c, runs = similar_design([run(2, 100), run(4, 200), run(8, 400), run(8, 420), run(16, 420)])
>>> c, sorted(r.D for r in runs)
(50, [2, 4, 8])
"""

from __future__ import annotations

import numpy as np

def finished(runs) -> list:
    """The runs that completed (no ``error``, not stopped early)."""
    return [r for r in runs if r.error is None and r.finished]


def _straight_up(run) -> bool:
    a, b = (int(p) for p in run.drive.split(":"))
    return a == 0


def _plain(run) -> bool:
    """Uncapped, straight up, the diamond: the paper's setting."""
    return run.max_sweeps is None and run.shape == "diamond" and _straight_up(run)


def _params(run, keys) -> tuple:
    return tuple(getattr(run, k) for k in keys)


def _dedup(runs, keys=("H0", "D", "seed", "W")) -> list:
    """One run per ``keys``, the copy with the most variables (extras)."""
    best = {}
    for run in runs:
        key = _params(run, keys)
        if key not in best or run.n_variables > best[key].n_variables:
            best[key] = run
    return list(best.values())


def similar_design(datasets, min_sizes: int = 3):
    """The runs with ``H0 = c D`` for the ``c`` shared by the most sizes (then runs), one ``W``.

    Returns
    -------
    c : int or None
        ``H0 / D``; ``None`` if no ``c`` has ``min_sizes`` sizes.
    runs : list of Dataset
    """
    groups: dict = {}
    for ds in _dedup([d for d in finished(datasets) if _plain(d)]):
        H0, D = ds.H0, ds.D
        if H0 % D == 0:
            groups.setdefault((H0 // D, ds.W, ds.p_right), []).append(ds)

    def rank(item):
        (c, _, _), dss = item
        return len({d.D for d in dss}), len(dss), -c

    ok = [item for item in groups.items() if rank(item)[0] >= min_sizes]
    if not ok:
        return None, []
    (c, _, _), dss = max(ok, key=rank)
    return c, dss


def start_series(datasets) -> dict:
    """``{D: [Dataset]}`` of the sizes with two or more fill heights (paper's setting, one W)."""
    plain = _dedup([d for d in finished(datasets) if _plain(d)])
    if not plain:
        return {}
    fams: dict = {}
    for ds in plain:
        fams.setdefault((ds.W, ds.p_right), []).append(ds)
    family = max(fams.values(), key=len)
    by_D: dict = {}
    for ds in family:
        by_D.setdefault(ds.D, []).append(ds)
    return {D: dss for D, dss in sorted(by_D.items())
            if len({d.H0 for d in dss}) >= 2}


def _series(datasets, varied: str, others: tuple):
    """The largest group of runs equal in ``others`` with two or more values of ``varied``."""
    groups: dict = {}
    for ds in _dedup(finished(datasets), others + (varied, "seed")):
        groups.setdefault(_params(ds, others), []).append(ds)
    ok = [dss for dss in groups.values() if len({getattr(d, varied) for d in dss}) >= 2]
    if not ok:
        return []
    return max(ok, key=lambda dss: (len({getattr(d, varied) for d in dss}), len(dss)))


def cap_series(datasets) -> list:
    """Runs of one ``(W, H0, D)``, straight up, diamond, with several ``max_sweeps``."""
    return _series([d for d in datasets if d.shape == "diamond" and _straight_up(d)],
                   "max_sweeps", ("W", "H0", "D", "p_right"))


def cap_sizes(datasets) -> dict:
    """``{D: runs}``: the cap series (as :func:`cap_series`) of every size run at the
    ``(W, H0)`` of the largest one."""
    first = cap_series(datasets)
    if not first:
        return {}
    ref = {k: getattr(first[0], k) for k in ("W", "H0", "p_right")}
    like = [d for d in datasets if all(getattr(d, k) == v for k, v in ref.items())]
    out = {}
    for D in sorted({d.D for d in like}):
        dss = cap_series([d for d in like if d.D == D])
        if dss:
            out[D] = dss
    return out


def drive_series(datasets) -> list:
    """Runs of one ``(W, H0, D, shape)``, uncapped, with several drives."""
    return _series([d for d in datasets if d.max_sweeps is None], "drive",
                   ("W", "H0", "D", "p_right", "shape"))


def shape_series(datasets) -> list:
    """Runs of one ``(W, H0, D)``, uncapped and straight up, with several shapes."""
    return _series([d for d in datasets if d.max_sweeps is None and _straight_up(d)],
                   "shape", ("W", "H0", "D", "p_right"))


def shape_groups(datasets) -> dict:
    """``{(H0, D): runs}``: every fill height and size with several shapes at the ``W`` (and
    ``p_right``) of the largest shape series."""
    first = shape_series(datasets)
    if not first:
        return {}
    ref = {k: getattr(first[0], k) for k in ("W", "p_right")}
    like = [d for d in datasets if all(getattr(d, k) == v for k, v in ref.items())]
    out = {}
    for key in sorted({(d.H0, d.D) for d in like}):
        dss = shape_series([d for d in like if (d.H0, d.D) == key])
        if dss:
            out[key] = dss
    return out


def other_widths(datasets, series) -> list:
    """Runs like ``series``' (one ``H0, D, shape``, uncapped) at the most common other ``W``.

    A drive whose force changes with the lattice's width is pushing rows around
    the periodic boundary, not dragging through the bed.
    """
    if not series:
        return []
    ref = {k: getattr(series[0], k) for k in ("H0", "D", "p_right", "shape", "W")}
    drives = {d.drive for d in series}
    like = [d for d in finished(datasets)
            if all(getattr(d, k) == ref[k] for k in ("H0", "D", "p_right", "shape"))
            and d.max_sweeps is None and d.W != ref["W"]
            and d.drive in drives]
    by_W: dict = {}
    for d in _dedup(like, ("W", "drive", "seed")):
        by_W.setdefault(d.W, []).append(d)
    return max(by_W.values(), key=len) if by_W else []


# -- the sweeps that make each design ----------------------------------------------------

#: The caps of the speed study: a sweep per step up to no cap at all, about two per octave
#: (so that a non-monotonic response between neighbouring caps is resolved).
CAPS = (1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 64, "none")
#: The drives of the angle study (90 degrees down to 27, and their mirrors) and the shapes.
DRIVES = ("0:1", "1:4", "-1:4", "1:2", "-1:2", "1:1", "-1:1", "2:1", "-2:1")
SHAPES = ("diamond", "disk", "plate")
#: The drives repeated at half the width: straight up, along the lattice axis, and one with
#: sideways steps (2, 0).
WIDTH_DRIVES = ("0:1", "1:1", "2:1")


def _sizes(D) -> list:
    """One size or several, as the list of a sweep's ``D`` axis."""
    return [int(d) for d in np.atleast_1d(D)]


def study_sweep(name: str, W: int, H0: int, D, seeds: int, seed0: int = 0, grid=None,
                H: int | None = None, **options) -> tuple:
    """One sweep ``(name, base, grid, seeds, options)`` of one ``(W, H0)`` and the size ``D``
    (or sizes) over ``grid`` (e.g. ``{"max_sweeps": [...]}``), on a lattice of height ``H``
    (default: the runs')."""
    base = {"W": W, "H0": H0} if H is None else {"W": W, "H0": H0, "H": H}
    return (name, base, {"D": _sizes(D), **(grid or {})}, f"{seed0}:{seed0 + seeds}", options)


def similar_sweeps(W: int, designs) -> list:
    """The designs ``H0 = c D``, ``designs`` = ``[(c, sizes, seeds, tag)]``: one sweep per
    size (``{tag}-D{D}``), seeds ``0 .. seeds - 1``.

    Every size starts at the same depth in units of D, so sizes compare at
    one ``z0 / D``; designs at two or more ``c`` test ``F / D^2 = f(z / D, z0 / D)``.
    The seeds are the primary sweep's: where a size's ``c D`` is another
    sweep's fill height, the runs are the same ones.
    """
    return [(f"{tag}-D{D}", {"W": W, "H0": c * D}, {"D": [D]}, f"0:{seeds}", {})
            for c, sizes, seeds, tag in designs for D in sizes]


def start_sweeps(W: int, fill_heights, D: int, seeds: int, seed0: int = 20_000) -> list:
    """Runs of one size from several fill heights with the surface recorded (``starts-H0-*``).

    With the extras sweep's runs at the primary fill height they give the
    force against the immersion depth below the heaved surface, per start.
    """
    return [study_sweep(f"starts-H0-{H0}", W, H0, D, seeds, seed0, surface=True)
            for H0 in fill_heights]


def speed_sweeps(W: int, H0: int, D, seeds: int, caps=CAPS) -> list:
    """The speed study: one ``(W, H0)`` and one size or more (``D``) at every relaxation cap,
    surface and wake recorded.

    The bed is settled without a cap (MODEL.md), so the runs of one seed share
    their bed at every cap: the force's ratios between caps are paired.
    """
    return [study_sweep("speed", W, H0, D, seeds, grid={"max_sweeps": list(caps)},
                        surface=True, wake=True)]


def angle_sweeps(W: int, H0: int, D: int, seeds: int) -> list:
    """The angle sweep and ``angle-width``, three drives at half the width and half the seeds.

    A slanted drive heaps the lifted material higher than a vertical one
    (the 1:1 drive overflows the default height at H0 = 200, D = 4), so the
    lattice is ``2 H0 + 4 D + 16`` rows high; the height changes nothing else
    in a run. The angle runs record the lifted cluster's interface, for its
    shape at each angle. A force that halves with the width is rows pushed
    around the periodic boundary, not drag.
    """
    H = 2 * H0 + 4 * D + 16
    return [study_sweep("angle", W, H0, D, seeds, grid={"drive": list(DRIVES)}, H=H,
                        interface=True),
            study_sweep("angle-width", W // 2, H0, D, max(2, seeds // 2),
                        grid={"drive": list(WIDTH_DRIVES)}, H=H)]


def shape_sweeps(W: int, H0, D, seeds: int, shapes=SHAPES) -> list:
    """The shape study: each shape at one fill height ``H0`` or several, at one size ``D``
    or several (one sweep ``shape`` for one fill height, else ``shape-H0-{H0}`` each).

    The shapes of one seed share their bed, so their prefactor ratios are paired.
    """
    heights = _sizes(H0)
    return [study_sweep("shape" if len(heights) == 1 else f"shape-H0-{h}", W, h, D, seeds,
                        grid={"shape": list(shapes)}) for h in heights]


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
