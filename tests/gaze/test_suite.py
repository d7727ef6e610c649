"""The gaze suite's scoring: looks at the camera and away expect no object; errors leave the looks away out."""

import pytest

from evaluation.suite import SuiteOptions
from evaluation.suites import gaze


def _row(target, expected, err, paper, cone):
    row = {"case_id": target, "target": target, "expected": expected, "eye_in_head_deg": 10.0}
    for v in gaze.VARIANTS:
        row.update({f"{v}_error_deg": err, f"{v}_ooi_2d": paper, f"{v}_ooi_cone": cone, f"{v}_ooi_3d": paper,
                    f"{v}_nearest": "coins", f"{v}_nearest_deg": 3.0, f"{v}_camera_angle_deg": 40.0})
    return row


def test_cases_include_looks_at_the_camera_and_away():
    targets = {c["target"] for c in gaze.SUITE.cases(SuiteOptions(quick=True))}
    assert targets == {*gaze.OBJECTS, "camera", "away"}


def test_summary_scores_our_cone_and_the_paper_rule_and_keeps_looks_away_out_of_the_error():
    rows = [_row("coins", "coins", 4.0, "none", "coins"), _row("rocket", "rocket", 6.0, "rocket", "rocket"),
            _row("camera", "none", 2.0, "none", "none"), _row("away", "none", 40.0, "none", "coins")]
    s = gaze.SUITE.summarize(rows, SuiteOptions())
    assert s["ooi_accuracy"] == pytest.approx(0.75) and s["ooi_accuracy_paper"] == pytest.approx(0.75)
    assert s["angular_error_deg_median"] == pytest.approx(4.0)  # 2, 4, 6: the look away (40) is not in it
    assert s["corners_refined"]["angular_error_deg_median_away"] == pytest.approx(40.0)


def test_the_far_band_is_scored_beside_the_headline_and_not_in_it():
    near = gaze.SUITE.cases(SuiteOptions(seed=3))
    assert {c["band"] for c in near} == {"near", "far"}
    assert all(gaze.DISTANCE_M[0] <= c["distance_m"] <= gaze.DISTANCE_M[1] for c in near if c["band"] == "near")
    assert all(gaze.FAR_DISTANCE_M[0] <= c["distance_m"] <= gaze.FAR_DISTANCE_M[1] for c in near if c["band"] == "far")
    assert {c["band"] for c in gaze.SUITE.cases(SuiteOptions(seed=3, quick=True))} == {"near"}
    rows = [_row("coins", "coins", 4.0, "coins", "coins"), {**_row("rocket", "rocket", 30.0, "none", "coins"), "band": "far"}]
    s = gaze.SUITE.summarize(rows, SuiteOptions())
    assert s["angular_error_deg_median"] == pytest.approx(4.0) and s["ooi_accuracy"] == pytest.approx(1.0) and s["cases"] == 1
    assert s["far"]["angular_error_deg_median"] == pytest.approx(30.0) and s["far"]["ooi_accuracy"] == pytest.approx(0.0)
