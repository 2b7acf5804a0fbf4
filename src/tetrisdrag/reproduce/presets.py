"""The presets of :func:`~tetrisdrag.reproduce.reproduce`: each sizes the registry's studies.

A study declares the ensemble it needs (its ``design``,
:class:`~tetrisdrag.analysis.study.Study`); a :class:`Preset` gives each
study its sizes, seeds and fill heights, and its sweeps are the studies'
sweeps in registry order. A study a preset does not size runs no sweep
(its section stays empty).

Presets: ``quick`` (minutes on two cores, every claim), ``full`` (sized to
reach ``z/D >= 100`` at the smallest D in a history-checked window, with
intervals narrow enough to decide the claims), ``scale`` (the asymptotic
regime: its own study only, analysed from whatever of it has finished) and
``tiny`` (seconds, for the tests).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..analysis.registry import STUDIES, study
from ..model import TetrisError


class ReproduceError(TetrisError, ValueError):
    """A bad preset or output directory."""


@dataclass(frozen=True)
class Preset:
    """What :func:`~tetrisdrag.reproduce.reproduce` runs and how hard it bootstraps.

    Only sizes: the sweeps themselves are the studies' designs.

    Attributes
    ----------
    name : str
    W : int
        Lattice width of every study that does not set its own.
    sizing : dict
        ``{study key: keyword arguments of its design}`` (besides ``W``).
    n_boot, n_boot_exponents : int
        Bootstrap resamples of the analysis (see ``analyze``).
    formats : tuple of str
        Figure formats (the report embeds the PNGs).
    analysed : bool
        Whether :func:`~tetrisdrag.reproduce.reproduce` analyses the runs and
        writes the report; a preset whose analysis is not built runs its
        sweeps and writes their status (:mod:`tetrisdrag.status`).
    studies : tuple of Study, optional
        The studies it sizes (default: the registry's).
    """

    name: str
    W: int
    sizing: dict = field(default_factory=dict)
    n_boot: int = 200
    n_boot_exponents: int = 50
    formats: tuple = ("png",)
    analysed: bool = True
    studies: tuple | None = None

    def sweeps(self, studies=None) -> list:
        """``[(name, base, grid, seeds, options)]`` of the preset's sweeps: its studies'
        (or those of ``studies``), in their order."""
        studies = studies or self.studies or STUDIES
        return [sweep for s in studies for sweep in s.sweeps(self.W, self.sizing.get(s.key))]

    def n_runs(self) -> dict:
        """Runs per sweep and size: ``{(sweep, D): n}`` (every value of the other axes)."""
        out = {}
        for name, base, grid, seeds, _ in self.sweeps():
            a, b = (int(v) for v in seeds.split(":"))
            others = int(np.prod([len(v) for k, v in grid.items() if k != "D"]))
            for D in grid["D"]:
                out[(name, D)] = (b - a) * others
        return out

    @property
    def H0(self) -> int | None:
        """The primary fill height (None for a preset without the force study)."""
        return (self.sizing.get("force") or {}).get("H0")


def preset(name_or_preset) -> Preset:
    """The preset named ``name_or_preset`` (a Preset is returned as is)."""
    if isinstance(name_or_preset, Preset):
        return name_or_preset
    if name_or_preset not in PRESETS:
        raise ReproduceError(f"unknown preset {name_or_preset!r}; choose one of "
                             f"{', '.join(PRESETS)}")
    return PRESETS[name_or_preset]


PRESETS = {
    # Every claim at a glance, within minutes on two cores.
    "quick": Preset("quick", W=1024, n_boot=200, n_boot_exponents=20, sizing={
        "force": dict(H0=420, sizes=(2, 4, 8, 16, 32), seeds=40),
        "history": dict(H0=800, sizes=(2, 4), seeds=24),
        "similar": dict(designs=((50, (2, 4, 8, 16), 40, "similar"),)),
        "interface": dict(H0=420, sizes=(4, 16), seeds=6),
        "history_study": dict(fill_heights=(200, 800), D=4, seeds=8),
        "speed": dict(W=512, H0=200, D=(2, 4), seeds=10),
        "angle": dict(H0=200, D=4, seeds=8),
        "shape": dict(H0=(200, 400), D=(4, 8), seeds=6)}),
    # 200 seeds per size (the standard errors shrink ~3x from quick), a second fill height
    # at every size, a third for D = 2 (z/D >= 100 inside the window where H0 = 800 and
    # 1600 agree; W = 2048 holds its wedge), 64 seeds with extras at D = 4 and 16, and the
    # H0 = c D designs at c = 50 (the collapse), 25 and 100 (F/D^2 = f(z/D, z0/D)).
    "full": Preset("full", W=2048, n_boot=500, n_boot_exponents=100, formats=("png", "pdf"),
                   sizing={
        "force": dict(H0=420, sizes=(2, 4, 8, 16, 32), seeds=200),
        "history": dict(H0=800, sizes=(2, 4, 8, 16, 32), seeds=100, deep_H0=1600,
                        deep_sizes=(2,), deep_seeds=64),
        "similar": dict(designs=((50, (2, 4, 8, 16, 32), 40, "similar"),
                                 (25, (4, 8, 16, 32), 24, "similar25"),
                                 (100, (2, 4, 8, 16), 24, "similar100"))),
        "interface": dict(H0=420, sizes=(4, 16), seeds=64, tracers=(512, 24)),
        "history_study": dict(fill_heights=(200, 800, 1600), D=4, seeds=16),
        "speed": dict(W=1024, H0=400, D=(4, 8), seeds=32),
        "angle": dict(H0=400, D=4, seeds=16),
        "shape": dict(H0=(400, 800), D=(4, 8), seeds=16)}),
    # The asymptotic regime: sizes to D = 128, starts to z0 = 6400; CPU hours.
    "scale": Preset("scale", W=0, sizing={"scale": {}}, n_boot=500, formats=("png", "pdf"),
                    studies=(study("scale"),)),
    # For the tests: seconds.
    "tiny": Preset("tiny", W=64, n_boot=20, n_boot_exponents=3, sizing={
        "force": dict(H0=40, sizes=(2, 4), seeds=3),
        "history": dict(H0=56, sizes=(2,), seeds=3),
        "similar": dict(designs=((12, (1, 2, 3), 3, "similar"),)),
        "interface": dict(H0=40, sizes=(2, 4), seeds=3, tracers=(16, 6)),
        "speed": dict(H0=40, D=2, seeds=3, caps=(1, "none")),
        "shape": dict(H0=40, D=5, seeds=2, shapes=("diamond", "disk"))}),
}
