"""PointingClassifier on hand-made keypoints: thresholds, hands, directions, visibility."""

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks import BodyKeypoints, Keypoint
from hri.pointing import PointingClassifier, pointing_classifier


def body(left_wrist=(200, 300), right_wrist=(100, 300), left_elbow=(200, 200), right_elbow=(100, 200),
         facing_camera=True, vis=None):
    """A person facing the camera: their right shoulder on the image's left (x = 100)."""
    rs, ls = ((100, 100), (200, 100)) if facing_camera else ((200, 100), (100, 100))
    pts = dict(nose=(150, 50), left_shoulder=ls, right_shoulder=rs, left_elbow=left_elbow, right_elbow=right_elbow,
               left_wrist=left_wrist, right_wrist=right_wrist, left_hip=(180, 350), right_hip=(120, 350))
    return BodyKeypoints.from_dict({k: np.array(v, float) for k, v in pts.items()}, vis)


CLF = pointing_classifier("paper")  # the paper's thresholds (15 deg, 0.8); the shipped rule: test_shipped_rule.py


def test_arms_down_is_not_pointing():
    r = CLF.classify(body())
    assert not r.pointing and r.hand is None and r.line is None
    assert r.hands["left"].theta_deg == pytest.approx(0.0)


def test_right_arm_to_image_left_is_outward_to_the_persons_right():
    r = CLF.classify(body(right_wrist=(0, 210)))
    assert (r.pointing, r.hand, r.direction, r.kind) == (True, "right", "right", "outward")
    np.testing.assert_allclose(r.line[0], [100, 200])
    np.testing.assert_allclose(r.line[1], [-100, 10])
    assert not r.hands["left"].pointing


def test_right_arm_to_image_right_is_across():
    r = CLF.classify(body(right_wrist=(200, 220)))
    assert (r.hand, r.direction, r.kind) == ("right", "left", "across")


def test_left_arm_outward_and_across():
    assert (CLF.classify(body(left_wrist=(300, 230))).hand, CLF.classify(body(left_wrist=(300, 230))).kind) == ("left", "outward")
    assert CLF.classify(body(left_wrist=(120, 240))).kind == "across"


def test_direction_follows_the_shoulders_for_a_person_facing_away():
    # back to the camera: the person's right shoulder is on the image's right, so image-left is their left
    r = CLF.classify(body(right_wrist=(0, 210), facing_camera=False))
    assert (r.hand, r.direction, r.kind) == ("right", "left", "across")


def test_theta_threshold():
    below = CLF.classify(body(right_wrist=(100 - 100 * np.tan(np.radians(14.5)), 300)))
    above = CLF.classify(body(right_wrist=(100 - 100 * np.tan(np.radians(15.5)), 300)))
    assert not below.pointing
    assert above.pointing and above.hand == "right"


def test_rho_straight_toward_the_camera():
    r = CLF.classify(body(left_wrist=(200, 279)))  # 79 px vs the right forearm's 100 px
    assert (r.pointing, r.hand, r.direction, r.kind) == (True, "left", "straight", "straight")
    assert r.hands["left"].rho == pytest.approx(0.79)
    assert not CLF.classify(body(left_wrist=(200, 281))).pointing


def test_raised_arm_suppresses_the_length_test_on_the_other_arm():
    # the right arm is raised (long), the left hangs: rho_left = 100/141 < 0.8 but the left arm does not point
    r = CLF.classify(body(right_wrist=(0, 300)))
    assert r.hand == "right" and not r.hands["left"].pointing


def test_one_hand_at_a_time_keeps_the_larger_angle():
    b = body(right_wrist=(0, 250), left_wrist=(300, 200))  # theta right ~63 deg, left 90 deg
    r = CLF.classify(b)
    assert r.hand == "left" and not r.hands["right"].pointing
    both = PointingClassifier(one_hand=False).assess(b)
    assert both["left"].pointing and both["right"].pointing


def test_invisible_joints_are_ignored_with_min_visibility():
    vis = {n: 1.0 for n in BodyKeypoints.names()} | {"right_wrist": 0.1}
    b = body(right_wrist=(0, 210), vis=vis)
    assert CLF.classify(b).hand == "right"  # default min_visibility = 0: every keypoint is used
    r = PointingClassifier(min_visibility=0.5).classify(b)
    assert not r.pointing and not r.hands["right"].visible


def test_bad_thresholds_raise_input_error():
    with pytest.raises(InputError, match="theta_t_deg"):
        PointingClassifier(theta_t_deg=0)
    with pytest.raises(InputError, match="rho_t"):
        PointingClassifier(rho_t=1.5)


def test_body_keypoints_round_trip():
    b = body()
    b2 = BodyKeypoints.from_arrays(b.xy(), b.visibility())
    assert b2 == b
    assert b.left_wrist == Keypoint(200.0, 300.0, 1.0)
    assert b.bbox() == (100.0, 50.0, 200.0, 350.0)


def test_index_line_end_uses_the_fingertip_when_present():
    pts = {n: getattr(body(right_wrist=(0, 210)), n).xy for n in BodyKeypoints.names()}
    pts["right_index_tip"] = np.array([-50.0, 230.0])
    b = BodyKeypoints.from_dict(pts)
    assert b.right_index == Keypoint(-50.0, 230.0, 1.0) and b.left_index is None
    paper = CLF.classify(b)
    index = PointingClassifier(line_end="index").classify(b)
    np.testing.assert_allclose(paper.line[1], [-100, 10])
    np.testing.assert_allclose(index.line[1], [-150, 30])
    assert (index.hand, index.kind) == (paper.hand, paper.kind)
    # without a fingertip the index option falls back to the wrist
    np.testing.assert_allclose(PointingClassifier(line_end="index").classify(body(right_wrist=(0, 210))).line[1], [-100, 10])
    with pytest.raises(InputError, match="line_end"):
        PointingClassifier(line_end="thumb")
