import numpy as np
import pytest

from tetrisdrag.analysis import Run
from tetrisdrag.analysis.history import (StartDependence, by_start, by_start_depth_D,
                                         depth_variable)


def runs_of(law, fill_heights=(200, 400, 800), D=4, n_runs=20, seed=0, heave=0.0):
    """Runs whose mean force is ``law(z, z0, immersion)``; the surface rises ``heave`` a row travelled."""
    rng = np.random.default_rng(seed)
    out = []
    for H0 in fill_heights:
        for _ in range(n_runs):
            h_s = H0 - rng.uniform(0, 2)
            z = h_s - 2 * D - 2.0 * np.arange(int(h_s // 2) - D)
            surface = h_s + heave * (z[0] - z)
            imm = z + surface - h_s
            out.append(Run(z=z, F=rng.poisson(law(np.maximum(z, 0), z[0], imm)), D=D, H0=H0,
                           h_s=h_s, extras={"surface_y": surface}))
    return out


def test_grouping_and_variables():
    runs = runs_of(lambda z, z0, i: z, fill_heights=(200, 400), n_runs=2, heave=0.1)
    assert list(by_start(runs)) == [200, 400]
    r = runs[0]
    np.testing.assert_allclose(depth_variable(r, "travelled", r.z[0]), r.z[0] - r.z)
    np.testing.assert_allclose(depth_variable(r, "immersion", r.z[0]),
                               r.z + 0.1 * (r.z[0] - r.z))
    assert list(by_start_depth_D(runs + [Run(z=r.z, F=r.F, D=8, H0=400)])) == [50, 100]
    with pytest.raises(KeyError, match="--surface"):
        depth_variable(Run(z=r.z, F=r.F, D=4), "immersion", 0.0)


def test_no_history_in_z():
    sd = StartDependence("z", at_D=(10, 30), n_boot=50).compute(runs_of(lambda z, z0, i: z**2))
    np.testing.assert_allclose(sd.ratio[4], 1.0, atol=0.03)
    assert np.all(sd.ratio_ci[4][0] < 1) and np.all(sd.ratio_ci[4][1] > 1)
    np.testing.assert_allclose(sd.slope[4], 0.0, atol=0.03)
    assert np.all(sd.mismatch[4] < 0.05)
    np.testing.assert_allclose(sd.starts[4], [47, 97, 197], atol=1)


def test_a_law_of_travelled_distance_collapses_in_it_only():
    runs = runs_of(lambda z, z0, i: (z0 - z) ** 2 + 1)
    in_t = StartDependence("travelled", at_D=(10,), n_boot=20).compute(runs)
    in_z = StartDependence("z", at_D=(10,), n_boot=20).compute(runs)
    assert np.all(in_t.mismatch[4] < 0.05) and np.all(in_z.mismatch[4] > 0.5)


def test_a_law_of_immersion_depth_collapses_in_it():
    runs = runs_of(lambda z, z0, i: i**2, heave=0.05)
    in_i = StartDependence("immersion", at_D=(10, 30), n_boot=20).compute(runs)
    in_z = StartDependence("z", at_D=(10, 30), n_boot=20).compute(runs)
    assert np.all(in_i.mismatch[4] < 0.05) and np.all(in_z.mismatch[4] > 0.1)
    assert np.all(in_z.slope[4] > 0.05)


def test_a_single_start_is_not_compared():
    sd = StartDependence(n_boot=5).compute(runs_of(lambda z, z0, i: z, fill_heights=(200,)))
    assert sd.value == {}
