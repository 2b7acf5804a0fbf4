"""The angle row: a comparison within the model's reach."""

from tetrisdrag.analysis.claims.angle import ANGLE, AngleThresholds
from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.results import AnalysisResults


def _angle():
    return {"D": 4, "H0": 200, "drives": ["0:1", "1:1", "2:1"], "angle": [90.0, 45.0, 26.6],
            "exponent": [1.6, 1.7, 1.2], "exponent_ci": [[1.5, 1.6, 1.1], [1.7, 1.8, 1.3]],
            "per_row": [10.0, 24.0, 500.0], "per_row_ci": [[9, 22, 450], [11, 26, 550]],
            "work": [20.0, 24.0, 400.0], "work_ci": [[18, 22, 350], [22, 26, 450]],
            "force": [[100.0, 120.0], [110.0, 125.0], [111.0, 124.0]],
            "relative_per_row": [1.0, 2.4, 50.0], "path_slope": [0.0, 1.0, 2.0],
            "sideways": [False, False, True], "fit_from": [8.0, 80.0, 8.0],
            "breakout": [0.2, 20.0, 1.0], "breakout_ci": [[0.1, 19, 0.5], [0.3, 21, 1.5]],
            "mirror": {}, "at_D": [10, 20, 40]}


def _row(a, claim=ANGLE):
    return claim.row(AnalysisResults.from_dict({"config": {}, "angle": a}), "angle")


def test_sideways_drives_are_flagged_and_kept_out_of_the_conclusions():
    r = _row(_angle())
    assert r.verdict == ("comparison: 2:1 outside the model's applicability (sideways pushes); "
                         "work per row within the model 0:1 1.00x, 1:1 1.20x")
    assert "2:1 (27 deg, outside the model: pushes (2g, 0))" in r.measured
    assert "work per row 24.0 [22.0, 26.0] = 1.20 x straight up" in r.measured
    assert "(fitted from z/D = 20.0)" in r.measured
    assert r.numbers["outside_model"] == ["2:1"] and r.numbers["within_model"] == ["0:1", "1:1"]
    assert "mirror" not in r.verdict and "mirror" not in r.numbers


def test_the_width_check_concludes_only_within_the_model():
    a = _angle()
    a["width"] = {"W": 2048, "other_W": 1024, "drives": ["0:1", "1:1", "2:1"],
                  "ratio": [1.01, 1.3, 1.98], "ratio_ci": [[0.95, 1.2, 1.9], [1.06, 1.4, 2.05]]}
    r = _row(a)
    assert "; 1:1 scale with the width;" in r.verdict and "2:1 scale" not in r.verdict
    assert r.numbers["width_scaling"] == ["1:1", "2:1"]
    loose = ANGLE.with_thresholds(AngleThresholds(width_tolerance=0.5))
    assert "scale with the width" not in _row(a, loose).verdict
    assert "1 + 0.5" in loose.rule(AnalysisConfig())
