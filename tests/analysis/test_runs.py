import numpy as np
import pytest

from tetrisdrag.analysis import Run, as_runs, by_size, select


def test_from_dataset_keeps_attrs_and_extras(make_runs):
    (ds,) = make_runs([3], 1, lambda z, D: z)
    ds["surface_y"] = ("step", np.arange(ds.sizes["step"], dtype=float))
    run = as_runs(ds)[0]
    assert run.D == 3 and run.h_s == ds.attrs["h_s"] and run.W == ds.attrs["W"]
    np.testing.assert_array_equal(run.F, ds["F"].values)
    assert set(run.extras) == {"surface_y"}  # records (k, yc, ...) are not extras


def test_default_h_s_is_start_depth_plus_2D():
    assert Run(z=[7.5, 5.5], F=[1, 0], D=3).h_s == 13.5


def test_mismatched_lengths_raise():
    with pytest.raises(ValueError):
        Run(z=[1.0, 2.0], F=[1], D=1)


def test_select_window_and_per_step_extras_only():
    z = 20.0 - 2.0 * np.arange(12)            # h_s = 24, D = 2
    run = Run(z=z, F=np.arange(12), D=2,
              extras={"wake_void": np.arange(12), "tracer_x0": np.arange(12) * 10})
    (out,) = select(run, z_min_D=2.0, floor_D=2.0)
    # keep 4 <= z <= 24 - 4*2 = 16
    np.testing.assert_array_equal(out.z, [16, 14, 12, 10, 8, 6, 4])
    np.testing.assert_array_equal(out.extras["wake_void"], out.F)
    np.testing.assert_array_equal(out.extras["tracer_x0"], np.arange(12) * 10)


def test_by_size_sorted():
    runs = [Run(z=[1.0], F=[0], D=D) for D in (4, 1, 4)]
    assert {D: len(g) for D, g in by_size(runs).items()} == {1: 1, 4: 2}
    assert list(by_size(runs)) == [1, 4]


def test_from_results_file_surface_before_each_move(tmp_path):
    """A real file's surface becomes the surface above the object before each move."""
    from tetrisdrag.io import read_results
    from tetrisdrag.model import Params
    from tetrisdrag.runner import RunSpec, run_to_file

    p = Params(W=48, H0=30, D=3, seed=2)
    run_to_file(RunSpec(p, surface=True, tracers=(2, 2), snapshot_every=4), tmp_path / "r.nc")
    ds = read_results(tmp_path / "r.nc")
    run = as_runs(ds)[0]
    cols = (p.xc + np.arange(-3, 4)) % p.W
    assert run.extras["surface_y"][0] == ds.surface_y0.values[cols].mean()
    np.testing.assert_array_equal(run.extras["surface_y"][1:], ds.surface_above_object[:-1])
    assert "snapshot_x" not in run.extras and "tracer_x0" in run.extras
    (kept,) = select(run, z_min_D=2.0, floor_D=2.0)  # extras of other shapes do not break it
    assert len(kept.extras["surface_y"]) == len(kept.z)


def test_a_results_file_is_one_typed_run():
    """Its parameters are fields (-1 reads none, a protocol-1 file is the diamond pulled
    straight up); the file's other variables stay reachable through the run."""
    import xarray as xr
    from tetrisdrag.analysis.runs import Run
    ds = xr.Dataset({"z": ("step", [6.0, 4.0]), "F": ("step", [3, 1]),
                     "sweeps": ("step", [2, 1]), "surface_y0": ("x", [5, 5, 5, 5])},
                    attrs={"D": 1, "H0": 8, "W": 4, "seed": 3, "max_sweeps": -1, "steps": -1,
                           "p_right": 0.5, "finished": 1})
    run = Run.from_dataset(ds)
    assert (run.D, run.H0, run.W, run.seed) == (1, 8, 4, 3)
    assert (run.shape, run.drive, run.max_sweeps, run.steps) == ("diamond", "0:1", None, None)
    assert run.finished and run.error is None
    assert list(run.extras) == ["sweeps"] and run.has("surface_y0")
    assert run.variable("surface_y0").tolist() == [5, 5, 5, 5]
    assert run.dims("surface_y0") == ("x",) and run.dims("sweeps") == ("step",)
    capped = Run.from_dataset(ds.assign_attrs(max_sweeps=4, drive="1:2", error="stopped"))
    assert (capped.max_sweeps, capped.drive, capped.error) == (4, "1:2", "stopped")


def test_extras_are_made_when_first_asked_for_and_masked_with_the_run():
    from tetrisdrag.analysis.runs import Extras, Run
    made = []

    def load(name):
        made.append(name)
        return np.arange(4.0) if name == "a" else np.ones(2)

    run = Run(z=np.arange(4.0)[::-1] * 2, F=np.arange(4), D=1,
              extras=Extras(("a", "r"), load))
    part = run.masked(np.array([True, False, True, True]))
    assert made == [] and set(part.extras) == {"a", "r"}
    assert "a" in part.extras and "b" not in part.extras and made == []   # asked, not made
    assert part.extras["a"].tolist() == [0.0, 2.0, 3.0] and made == ["a"]
    assert part.extras["r"].tolist() == [1.0, 1.0]          # static: not cut to the steps
    assert run.extras["a"].tolist() == [0.0, 1.0, 2.0, 3.0] and made == ["a", "r"]


def test_a_variables_dimensions_read_alike_from_a_file_and_its_dataset(tmp_path):
    from tetrisdrag.analysis.runs import Run
    from tetrisdrag.header import read_header
    from tetrisdrag.io import read_results
    from tetrisdrag.model import Params
    from tetrisdrag.runner import RunSpec, run_to_file
    path = run_to_file(RunSpec(Params(W=32, H0=20, D=2, seed=1), surface=True),
                       tmp_path / "run.nc").path
    a, b = Run.from_header(read_header(path)), Run.from_dataset(read_results(path))
    for name in ("surface_y", "surface_y0", "F"):
        assert a.dims(name) == b.dims(name) == read_results(path)[name].dims
    assert len(a.dims("surface_y")) == 2
