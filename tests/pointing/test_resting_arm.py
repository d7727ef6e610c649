"""The shipped rule's resting arm (`PointingClassifier.resting_arm`): a forearm leaning a little across
the body on a hanging upper arm is an arm at rest, not a gesture; on hand-made keypoints, and on a
rendered development case through real MediaPipe."""

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks import BodyKeypoints, Keypoint
from hri.pointing import PointingClassifier, pointing_classifier
from hri.pointing.geometry import forearm_angle_deg
from tests.pointing.test_classifier import body

SHIPPED = pointing_classifier()
OFF = PointingClassifier(resting_deg=0.0)


def leaning(theta_deg: float, across: bool, upper_deg: float = 0.0):
    """The person's left arm (image right) with its upper arm `upper_deg` out from the image's down
    direction and a 100 px forearm leaning `theta_deg` across the body (toward the image left) or outward."""
    u, t = np.radians(upper_deg), np.radians(theta_deg)
    elbow = np.array([200.0, 100.0]) + 100.0 * np.array([np.sin(u), np.cos(u)])
    wrist = elbow + 100.0 * np.array([-np.sin(t) if across else np.sin(t), np.cos(t)])
    return body(left_elbow=tuple(elbow), left_wrist=tuple(wrist))


def test_a_forearm_leaning_a_little_across_on_a_hanging_upper_arm_rests():
    rest = leaning(20.0, across=True)  # 8.7 px outside the 15 deg cone: the margin alone lets it point
    assert SHIPPED.resting_arm(rest, "left") and not SHIPPED.classify(rest).pointing
    got = OFF.classify(rest)
    assert (got.pointing, got.hand, got.kind) == (True, "left", "across")
    # the same lean outward, a steeper lean across, and the lean on a raised upper arm all point
    for b, kind in ((leaning(20.0, across=False), "outward"), (leaning(30.0, across=True), "across"),
                    (leaning(20.0, across=True, upper_deg=30.0), "across")):
        got = SHIPPED.classify(b)
        assert (got.pointing, got.hand, got.kind) == (True, "left", kind) and not SHIPPED.resting_arm(b, "left")
    assert not pointing_classifier("paper").resting_arm(rest, "left")  # the paper's rule: off


@pytest.mark.parametrize("kwargs", [dict(resting_deg=-1.0), dict(resting_deg=180.0), dict(hanging_deg=-5.0)])
def test_bad_resting_arm_thresholds_are_input_errors(kwargs):
    with pytest.raises(InputError, match="resting_deg"):
        PointingClassifier(**kwargs)


pytest.importorskip("mediapipe")


def test_a_dark_skinned_persons_resting_arm_at_2_44_m_is_not_pointing():
    # development population, seed 2, per_group=full: Fitzpatrick VI in the default light, arms at
    # rest; the left forearm leans 16 deg across in the true joints and MediaPipe draws it at ~18 deg,
    # its wrist 4 px outside the cone: without the resting arm the shipped rule read a gesture
    from evaluation.populations import bundled_population
    from evaluation.suite import SuiteOptions
    from evaluation.suites.pointing import SUITE

    options = SuiteOptions(seed=2, extra={"population": str(bundled_population("development")), "per_group": "full"})
    case = next(c for c in SUITE.cases(options) if c["case_id"] == "skin_VI/t5/2.44/not_pointing/none/2/10")
    ctx = SUITE.setup(options)
    try:
        row = SUITE.run_case(case, ctx)
    finally:
        SUITE.teardown(ctx)
    true = {n: np.array(row["true_px"][n]) for n in ("left_elbow", "left_wrist")}
    assert forearm_angle_deg(true["left_elbow"], true["left_wrist"]) > 15.0  # the paper's theta_t
    assert row["detected"] and not row["mp_left_pointing"] and not row["mp_right_pointing"]
    rec = row["mp_keypoints"]  # what the classifier saw: name -> [x_px, y_px, visibility]
    seen = BodyKeypoints(**{n: Keypoint(*v) for n, v in rec.items()})
    assert SHIPPED.resting_arm(seen, "left")
    got = OFF.classify(seen)
    assert (got.pointing, got.hand, got.kind) == (True, "left", "across")
