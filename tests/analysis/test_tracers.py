import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis import DisplacementField, Run, tracks

W = 16  # axis at x = 8


def tracer_run(x0, y0, xs, ys):
    return Run(z=np.zeros(len(xs)), F=np.zeros(len(xs), np.int64), D=1, W=W,
               extras={"tracer_x0": np.asarray(x0), "tracer_y0": np.asarray(y0),
                       "tracer_x": np.asarray(xs), "tracer_y": np.asarray(ys)})


def test_tracks_unwrap_the_periodic_boundary():
    # A tracer at x = 14 walks right by 1 per step across x = 15 -> 0.
    xs = [[15], [0], [1], [2]]
    t = tracks(tracer_run([14], [3], xs, [[3], [5], [5], [4]]))
    np.testing.assert_array_equal(t.x0, [6])
    np.testing.assert_array_equal(t.dx[:, 0], [1, 2, 3, 4])
    np.testing.assert_array_equal(t.dy[:, 0], [0, 2, 2, 1])


def test_axis_follows_the_model_when_half_width_is_odd():
    # W = 18: W/2 = 9 is odd, so the object's axis is at x = 10 (MODEL.md section 3).
    run = Run(z=[0.0], F=[0], D=1, W=18,
              extras={"tracer_x0": np.array([10, 0]), "tracer_y0": np.array([0, 0]),
                      "tracer_x": np.array([[10, 0]]), "tracer_y": np.array([[0, 0]])})
    np.testing.assert_array_equal(tracks(run).x0, [0, 8])


def test_tracks_from_dataset():
    ds = xr.Dataset({"z": ("step", [1.0]), "F": ("step", [0]),
                     "tracer_x": (("step", "tracer"), [[9, 2]]),
                     "tracer_y": (("step", "tracer"), [[4, 4]]),
                     "tracer_x0": ("tracer", [8, 1]), "tracer_y0": ("tracer", [2, 2])},
                    attrs={"D": 1, "W": W, "h_s": 3.0})
    t = tracks(ds)
    np.testing.assert_array_equal(t.x0, [0, -7])
    np.testing.assert_array_equal(t.dx, [[1, 1]])


def symmetric_field_run(rng, n=400):
    """Tracers move outward by 1 and up by 2 near the axis, nothing far away."""
    x0 = rng.integers(0, W, n)
    y0 = rng.integers(0, 12, n)
    off = (x0 - 8 + W // 2) % W - W // 2
    near = np.abs(off) < 4
    dx = np.where(near, np.sign(off + 0.5), 0).astype(int)
    dy = np.where(near, 2, 0)
    xs = np.stack([x0, (x0 + dx) % W])            # step 0: nothing; step 1: displaced
    ys = np.stack([y0, y0 + dy])
    return tracer_run(x0, y0, xs, ys)


def test_folded_field_points_outward():
    run = symmetric_field_run(np.random.default_rng(0))
    f = DisplacementField(cell=(4, 6)).compute(run)
    np.testing.assert_array_equal(f.x_edges, [0, 4, 8, 12])
    np.testing.assert_array_equal(f.y_edges, [0, 6, 12])
    np.testing.assert_allclose(f.dx[0], 1)
    np.testing.assert_allclose(f.dy[0], 2)
    np.testing.assert_allclose(f.dx[1:], 0)
    np.testing.assert_allclose(f.dy[1:], 0)
    assert f.count.sum() == 400


def test_unfolded_field_and_step():
    run = symmetric_field_run(np.random.default_rng(1))
    f = DisplacementField(cell=(4, 12), fold=False).compute(run)
    np.testing.assert_array_equal(f.x_edges, [-8, -4, 0, 4, 8])
    t = tracks(run)
    for i, lo in enumerate(f.x_edges[:-1]):
        cell = (t.x0 >= lo) & (t.x0 < lo + 4)
        assert f.count[i, 0] == cell.sum()
        assert f.dx[i, 0] == pytest.approx(np.mean(t.dx[-1, cell]))
    assert -1 < f.dx[1, 0] < 0 and f.dx[2, 0] == 1      # x0 = -4 is not "near"
    first = DisplacementField(cell=(4, 12), fold=False, step=0).compute(run)
    np.testing.assert_allclose(first.dx, 0)
    # Two runs pool their tracers.
    both = DisplacementField(cell=(4, 12), fold=False).compute([run, run])
    np.testing.assert_array_equal(both.count, 2 * f.count)
