"""Synthetic runs with known truth, shaped like the simulator's output."""

import time

import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis.report import analyze
from tetrisdrag.analysis.selection import load_results
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, run_to_file


def synthetic_run(rng, D, mean_F, H0=None, W=None, seed=0, noise="poisson", extras=None):
    """A run whose force at depth z is drawn around ``mean_F(z, D)``.

    ``h_s`` gets a random fractional part, so runs of one size share the
    z grid only approximately, as real runs do.
    """
    H0 = 40 * D if H0 is None else H0
    h_s = H0 - rng.uniform(0.0, 2.0)
    z = h_s - 2 * D - 2.0 * np.arange(int((H0 + 2 * D) // 2))
    mu = np.maximum(mean_F(z, D), 0.0)
    F = rng.poisson(mu) if noise == "poisson" else np.round(mu + noise(len(z))).astype(np.int64)
    ds = xr.Dataset(
        {"k": ("step", np.arange(len(z))), "z": ("step", z), "F": ("step", F)},
        attrs={"W": W or 8 * D + 8, "H": H0 + 4 * D, "H0": H0, "D": D, "p_right": 0.5,
               "seed": seed, "h_s": h_s},
    )
    for name, (dims, values) in (extras or {}).items():
        ds[name] = (dims, values)
    return ds


@pytest.fixture
def make_runs():
    """``make_runs(sizes, n_runs, mean_F, seed)``: a list of Datasets."""
    def make(sizes, n_runs, mean_F, seed=0, **kw):
        rng = np.random.default_rng(seed)
        return [synthetic_run(rng, D, mean_F, seed=i, **kw) for D in sizes for i in range(n_runs)]
    return make


# -- a small real ensemble, analysed once for the report and claims tests -----------------

@pytest.fixture(scope="session")
def ensemble(tmp_path_factory):
    """W=64, H0=40, D in {2, 4}, 3 seeds, every extra; plus H0=56 at D=2 (history)."""
    d = tmp_path_factory.mktemp("ens")
    t0 = time.perf_counter()
    for H0, sizes in ((40, (2, 4)), (56, (2,))):
        for D in sizes:
            for seed in range(3):
                spec = RunSpec(Params(W=64, H0=H0, D=D, seed=seed), interface=True,
                               tracers=(16, 6), surface=True, wake=True)
                run_to_file(spec, d / f"H0{H0}_D{D}_s{seed}.nc")
    return d, time.perf_counter() - t0


@pytest.fixture(scope="session")
def result(ensemble):
    d, _ = ensemble
    t0 = time.perf_counter()
    res = analyze(load_results(d), n_boot=30, n_boot_exponents=3)
    return res, time.perf_counter() - t0
