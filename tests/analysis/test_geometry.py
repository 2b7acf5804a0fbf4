import numpy as np
import pytest
import xarray as xr

from tetrisdrag.analysis.geometry import (DriveComparison, ShapeComparison, drive_angle,
                                          parse_drive)
from tetrisdrag.analysis.grouping import runs_by_attr

W = 512


def v2_dataset(rng, drive, shape="diamond", D=4, H0=200, lam=2.0, c=0.1, seed=0):
    """A protocol-v2-like file: the path of MODEL.md 7's digital line, F = c z^lam per row risen."""
    a, b = parse_drive(drive)
    g = int(np.sign(a))
    cands = [(0, 2)] if a == 0 else ([(0, 2), (g, 1)] if abs(a) <= b else [(g, 1), (2 * g, 0)])
    h_s = H0 - rng.uniform(0, 2)
    y_top, X, Y, xc = 2 * D, 0, 0, W // 2
    zs, xs, Fs = [], [], []
    while y_top - 2 * D <= h_s:
        m = min(cands, key=lambda m: abs(a * (Y + m[1]) - b * (X + m[0])))
        z = h_s - y_top
        zs.append(z), xs.append(xc), Fs.append(rng.poisson(c * max(z, 0) ** lam * m[1] / 2))
        X, Y, y_top, xc = X + m[0], Y + m[1], y_top + m[1], (xc + m[0]) % W
    return xr.Dataset({"z": ("step", zs), "F": ("step", Fs), "xc": ("step", xs)},
                      attrs={"D": D, "H0": H0, "W": W, "h_s": h_s, "seed": seed, "shape": shape,
                             "drive": drive, "protocol": 2})


def test_drive_text():
    assert parse_drive("3:1") == (3, 1) and drive_angle("-1:1") == pytest.approx(135)
    with pytest.raises(ValueError, match="a:b"):
        parse_drive("up")


def test_drives_force_per_row_path_and_mirror():
    rng = np.random.default_rng(0)
    drives = ["0:1", "1:2", "-1:2", "1:1", "2:1"]
    dss = [v2_dataset(rng, d, seed=s) for d in drives for s in range(8)]
    dc = DriveComparison(at_D=(10, 20), n_boot=30).compute(runs_by_attr(dss, "drive"))
    assert sorted(dc.drives) == sorted(drives)
    i = {d: dc.drives.index(d) for d in drives}
    # F per step is c z^2 v_y / 2, so per row risen it is c z^2 / 2 whatever the angle.
    np.testing.assert_allclose(dc.relative_per_row, 1.0, atol=0.08)
    np.testing.assert_allclose(dc.exponent, 2.0, atol=0.05)
    np.testing.assert_allclose(dc.force[:, 0], dc.force[i["0:1"], 0], rtol=0.1)
    np.testing.assert_allclose(dc.force[i["0:1"], 1], 0.1 * 80**2 / 2, rtol=0.1)  # z = 20 D
    np.testing.assert_allclose([dc.path_slope[i[d]] for d in drives], [0, 0.5, -0.5, 1, 2],
                               atol=0.02)
    m = dc.mirror["1:2"]
    assert m["mirror"] == "-1:2" and list(dc.mirror) == ["1:2"]
    np.testing.assert_allclose(m["force_ratio"], 1.0, atol=0.1)
    assert np.all(m["force_ratio_ci"][0] < 1.02) and np.all(m["force_ratio_ci"][1] > 0.98)
    np.testing.assert_allclose(dc.angle[i["2:1"]], np.degrees(np.arctan2(1, 2)))


def test_shapes_nearest_the_experiment():
    rng = np.random.default_rng(1)
    lams = {"diamond": 2.0, "disk": 1.85, "plate": 1.6}
    dss = [v2_dataset(rng, "0:1", shape=s, lam=lam, seed=k)
           for s, lam in lams.items() for k in range(8)]
    sc = ShapeComparison(n_boot=30).compute(runs_by_attr(dss, "shape"))
    np.testing.assert_allclose(sc.exponent, [lams[s] for s in sc.shapes], atol=0.03)
    np.testing.assert_allclose(sc.prefactor, 0.1, rtol=0.2)
    assert sc.nearest == "plate" and sc.separated
    assert sc.distance[sc.shapes.index("diamond")] == pytest.approx(0.4, abs=0.03)


def test_breakout_is_where_the_object_stops_lifting():
    rng = np.random.default_rng(3)
    up = [v2_dataset(rng, "0:1", seed=s) for s in range(6)]
    crater = [v2_dataset(rng, "1:2", seed=s) for s in range(6)]
    for ds in crater:                         # nothing lifted above z = 40 (= 10 D)
        ds["F"] = ds["F"].where(ds["z"] >= 40, 0)
    dc = DriveComparison(at_D=(20,), n_boot=20).compute(runs_by_attr(up + crater, "drive"))
    i = {d: dc.drives.index(d) for d in ("0:1", "1:2")}
    assert 0 <= dc.breakout[i["0:1"]] < 1
    assert 10 <= dc.breakout[i["1:2"]] < 10.5
    lo, hi = dc.breakout_ci[:, i["1:2"]]
    assert lo <= dc.breakout[i["1:2"]] <= hi


def test_work_per_row_sideways_flag_and_the_fit_before_the_breakout():
    rng = np.random.default_rng(4)
    drives = ["0:1", "1:1", "2:1"]
    dss = [v2_dataset(rng, d, seed=s) for d in drives for s in range(6)]
    for ds in dss:
        if ds.attrs["drive"] == "1:1":        # a crater: nothing lifted above z = 40 (10 D)
            ds["F"] = ds["F"].where(ds["z"] >= 40, 0)
    dc = DriveComparison(at_D=(20,), n_boot=20).compute(runs_by_attr(dss, "drive"))
    i = {d: dc.drives.index(d) for d in drives}
    assert list(dc.sideways) == [False, False, True]
    # straight up the work per row is <F> (every step rises 2 rows): twice the force per row
    assert dc.work[i["0:1"]] == pytest.approx(2 * dc.per_row[i["0:1"]])
    # 1:1 rises one row a step, so its work per row is its force per row
    assert dc.work[i["1:1"]] == pytest.approx(dc.per_row[i["1:1"]])
    lo, hi = dc.work_ci[:, i["1:1"]]
    assert lo <= dc.work[i["1:1"]] <= hi
    # the exponent is fitted below the breakout (z > 40), where F = c z^2 per row risen
    assert dc.fit_from[i["1:1"]] >= 40 and dc.fit_from[i["0:1"]] == pytest.approx(8)
    assert dc.exponent[i["1:1"]] == pytest.approx(2.0, abs=0.1)
