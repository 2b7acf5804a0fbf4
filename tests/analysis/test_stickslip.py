import numpy as np
import pytest

from tetrisdrag.analysis import Run, SlipEvents

SLIPS = [20, 55, 90, 130, 170]


def stick_slip_run(seed, with_void=True):
    """Smooth F with multiplicative noise; at SLIPS the force drops by 60 % for one step."""
    rng = np.random.default_rng(seed)
    z = 400.0 - 2.0 * np.arange(200)
    F = 0.01 * z**2 + 20
    F = F * (1 + 0.03 * rng.normal(size=len(z)))
    F[np.array(SLIPS) + 1] *= 0.4
    void = np.full(len(z), 5.0)
    # wake_void[k] is measured after step k's relaxation: the relaxation that
    # makes F drop from step k to k + 1 is step k's, and fills the void then.
    void[np.array(SLIPS)] = 0.0
    void[rng.choice(len(z), 10)] = 1.0        # and shrinks at random other steps
    extras = {"wake_void": void} if with_void else {}
    return Run(z=z, F=np.round(F).astype(np.int64), D=4, extras=extras)


def test_planted_slips_are_the_largest_events():
    ev = SlipEvents(quantile=0.95).compute(stick_slip_run(0))
    assert set(SLIPS) <= set(ev.k)
    biggest = ev.k[np.argsort(ev.relative_size)[-len(SLIPS):]]
    assert set(biggest) == set(SLIPS)
    assert np.all(ev.relative_size > ev.threshold) and np.all(ev.size > 0)
    np.testing.assert_array_equal(ev.z, 400.0 - 2.0 * ev.k)
    run = stick_slip_run(0)
    np.testing.assert_array_equal(ev.size, run.F[ev.k] - run.F[ev.k + 1])


def test_void_collapse_selects_the_planted_slips():
    runs = [stick_slip_run(0), stick_slip_run(1)]
    ev = SlipEvents(quantile=0.9, require_void_collapse=True).compute(runs)
    assert ev.void_collapse.all()
    for i in (0, 1):
        assert set(SLIPS) <= set(ev.k[ev.run == i])
    loose = SlipEvents(quantile=0.9).compute(runs)
    assert len(loose.k) > len(ev.k) and not loose.void_collapse.all()
    # Filtering keeps exactly the loose events at which the void shrank.
    shrank = [k > 0 and runs[i].extras["wake_void"][k] < runs[i].extras["wake_void"][k - 1]
              for i, k in zip(loose.run, loose.k)]
    assert set(zip(ev.run, ev.k)) == set(zip(loose.run[shrank], loose.k[shrank]))
    np.testing.assert_array_equal(loose.void_collapse, shrank)


def test_void_required_but_missing():
    with pytest.raises(KeyError):
        SlipEvents(require_void_collapse=True).compute(stick_slip_run(0, with_void=False))
    assert SlipEvents().compute(stick_slip_run(0, with_void=False)).void_collapse is None


def test_quantile_sets_the_rate_of_events():
    rng = np.random.default_rng(3)
    run = Run(z=np.arange(4000.0)[::-1], F=rng.poisson(1000, 4000), D=1)
    ev = SlipEvents(quantile=0.8).compute(run)
    # |dF| above its 80 % quantile: 20 % of steps, half of them drops.
    assert len(ev.k) == pytest.approx(0.1 * 3999, rel=0.15)


def test_size_distribution_log_bins():
    rng = np.random.default_rng(4)
    ev = SlipEvents(quantile=0.5).compute(Run(z=np.arange(5000.0)[::-1],
                                              F=rng.poisson(1000, 5000), D=1))
    edges, density = ev.size_distribution(n_bins=10)
    assert edges[0] == ev.size.min() and edges[-1] >= ev.size.max()
    np.testing.assert_allclose(np.diff(np.log(edges)), np.log(edges[1] / edges[0]))
    assert np.sum(density * np.diff(edges)) == pytest.approx(1.0)
    edges, density = ev.size_distribution(relative=True)
    assert edges[0] == pytest.approx(ev.relative_size.min()) and len(density) == 12
