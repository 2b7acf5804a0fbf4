"""Tests of tetrisdrag.plot.style."""


import matplotlib

matplotlib.use("Agg")


from tetrisdrag.plot.style import as_runs, size_colors  # noqa: E402

# -- the run conversion -------------------------------------------------------------

def test_as_runs_keeps_per_step_extras_and_survives_select(datasets):
    from tetrisdrag.analysis import select
    runs = as_runs(datasets)
    assert {"interface_y", "r", "tracer_x", "tracer_x0", "wake_void",
            "surface_y"} <= set(runs[0].extras)
    assert runs[0].extras["surface_y"].ndim == 1  # the surface above the object, per step
    assert "surface_y0" not in runs[0].extras and "tracer_id" not in runs[0].extras
    out = select(runs, 2.0, 2.0)  # indexes every extra but the static ones by step
    assert all(len(r.z) == len(r.extras["wake_void"]) for r in out)


def test_as_runs_reads_paths(full_dir):
    runs = as_runs(sorted(full_dir.glob("*.nc"))[:2])
    assert [r.D for r in runs] == [2, 2] and len(runs[0].z) > 5


def test_size_colors_distinct_and_sequential():
    c = size_colors([16, 4, 8])
    assert list(c) == [4, 8, 16]
    assert len({tuple(v) for v in c.values()}) == 3
