import numpy as np
import xarray as xr

from tetrisdrag.analysis.designs import (cap_series, drive_series, finished, other_widths,
                                         shape_series,
                                         similar_design, start_series)
from tetrisdrag.analysis.runs import Run


def ds(D=4, H0=200, seed=0, W=1024, **attrs):
    """A results file's run with these attributes (``max_sweeps=-1``: no cap, as written)."""
    a = {"W": W, "D": D, "H0": H0, "seed": seed, "p_right": 0.5, "max_sweeps": -1, **attrs}
    return Run.from_dataset(xr.Dataset({"z": ("step", [1.0]), "F": ("step", [1])}, attrs=a))


def test_v1_files_read_as_the_v2_defaults():
    d = ds()
    assert d.shape == "diamond" and d.drive == "0:1"
    assert ds(shape="disk").shape == "disk"


def test_finished_leaves_out_failed_runs():
    runs = [ds(), ds(seed=1, error="LatticeOverflow"), ds(seed=2, finished=0)]
    assert [d.seed for d in finished(runs)] == [0]


def test_similar_design_prefers_most_sizes_and_ignores_other_settings():
    runs = [ds(D, 50 * D, s) for D in (2, 4, 8) for s in range(3)]
    runs += [ds(D, 420) for D in (2, 4, 6, 12)]           # 210, 105, 70, 35: one size each
    runs += [ds(D, 25 * D, max_sweeps=4) for D in (2, 4, 8, 16)]  # capped: not the paper's
    runs += [ds(2, 100)]                                   # a duplicate of seed 0
    runs += [ds(16, 800, W=2048)]                          # another width
    c, got = similar_design(runs)
    assert c == 50 and len(got) == 9
    assert similar_design(runs[:3])[0] is None


def test_start_series_keeps_sizes_with_two_fill_heights():
    runs = [ds(2, 100), ds(2, 420), ds(4, 420), ds(2, 800, drive="1:1")]
    got = start_series(runs)
    assert list(got) == [2] and sorted(d.H0 for d in got[2]) == [100, 420]


def test_series_of_one_varied_parameter():
    caps = [ds(max_sweeps=c, seed=s) for c in (1, 4, -1) for s in range(2)]
    drives = [ds(drive=d) for d in ("0:1", "1:1", "-1:1")] + [ds(drive="1:1", max_sweeps=2)]
    shapes = [ds(shape=s) for s in ("diamond", "disk", "plate")] + [ds(shape="disk", drive="1:1")]
    assert len(cap_series(caps + drives)) == 6       # the uncapped 0:1 of `drives` is seed 0's
    assert sorted(d.drive for d in drive_series(drives + caps)) == [
        "-1:1", "0:1", "0:1", "1:1"]
    assert len(shape_series(shapes)) == 3
    assert cap_series(shapes) == [] and shape_series(caps) == []
    np.testing.assert_equal(len(drive_series(shapes)), 2)  # disk at 0:1 and 1:1


def test_other_widths_finds_the_series_drives_at_another_width():
    series = [ds(drive=d, seed=s) for d in ("0:1", "1:1", "2:1") for s in range(2)]
    narrow = [ds(W=512, drive=d, seed=s) for d in ("0:1", "2:1") for s in range(2)]
    others = [ds(W=256, drive="0:1"), ds(W=512, drive="2:1", H0=100),     # one W, other H0
              ds(W=512, drive="1:1", max_sweeps=4), ds(W=512, drive="3:1")]
    got = other_widths(series + narrow + others, series)
    assert sorted((d.drive, d.seed) for d in got) == [
        ("0:1", 0), ("0:1", 1), ("2:1", 0), ("2:1", 1)]
    assert other_widths(series, series) == [] and other_widths(narrow, []) == []
