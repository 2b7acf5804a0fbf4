"""The scale study's figures: what the finite-size panel draws of the one-omega fit."""

import numpy as np

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.designs import lattice_width
from tetrisdrag.analysis.scale import _fss
from tetrisdrag.analysis.section import plain
from tetrisdrag.plot.scale import fss_plot


def _section(correction, noise, sizes=(4, 8, 16, 32), n=6):
    """The scale section's ``fss`` of ``H0 = 25 D`` runs, ``F/D^2 = (z/D)^2 correction(D)``,
    with relative noise ``noise``."""
    rng = np.random.default_rng(0)
    runs = {}
    for D in sizes:
        H0 = 25 * D
        for s in range(n):
            z = H0 - 2.5 * D - 2.0 * np.arange(int(H0 // 2) - 2 * D)
            F = z**2 * correction(D) * (1 + noise * rng.normal(size=len(z)))
            runs[(lattice_width(H0, D), H0, D, s)] = Run(z=z, F=F, D=D, H0=H0, h_s=H0 - 0.5,
                                                         W=lattice_width(H0, D), seed=s)
    cfg = AnalysisConfig(n_boot=30)
    return type("S", (), {"fss": plain(_fss(runs, cfg)), "level": cfg.level})


def _limit_drawn(section):
    ax = fss_plot(section)
    return any(line.get_label().startswith("limit y") for line in ax[0].get_lines())


def test_the_limit_is_drawn_where_the_fit_describes_the_sizes_only():
    one = _section(lambda D: 1 + 2 / D, noise=0.1)              # the fitted form itself
    fit = one.fss["25"]["fit"]
    assert not fit["at_bound"] and fit["p_value"] >= 0.05 and _limit_drawn(one)
    two = _section(lambda D: 1 + 3 * D**-0.3 - 20 * D**-1.5, noise=0.02)   # two corrections
    fit = two.fss["25"]["fit"]
    assert not fit["at_bound"] and fit["p_value"] < 0.05      # inside its range, rejected
    assert not _limit_drawn(two)
