"""The duplicated-forearm rule of PointingClassifier and the mirror check's confidence, on
hand-made keypoints (a person facing the camera: their left shoulder on the image's right)."""

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks import BodyKeypoints
from hri.landmarks.pose import ARM_INDEX, N_LANDMARKS, PoseLandmarks, arm_confidence
from hri.pointing import PointingClassifier

# left forearm pointing across the body, toward the image's left (theta_a 63 deg)
LEFT_ACROSS = dict(left_elbow=(620, 360), left_wrist=(520, 410))


def body(**arms) -> BodyKeypoints:
    """Shoulders 140 px apart at y = 300; `arms` gives elbow/wrist pixels (defaults: hanging)."""
    pts = dict(nose=(630, 230), left_shoulder=(700, 300), right_shoulder=(560, 300),
               left_elbow=(705, 400), left_wrist=(710, 500), right_elbow=(555, 400), right_wrist=(550, 500),
               left_hip=(680, 500), right_hip=(580, 500))
    pts.update(arms)
    return BodyKeypoints.from_dict({k: np.array(v, float) for k, v in pts.items()})


def test_a_forearm_lying_on_the_other_raised_forearm_is_a_duplicate_and_does_not_point():
    # MediaPipe's failure: the hanging right arm's elbow and wrist put onto the left forearm that
    # points across; the duplicate (131.6 deg) is steeper than the real gesture (63.4 deg).
    dup = body(**LEFT_ACROSS, right_elbow=(540, 420), right_wrist=(585, 380))
    assert PointingClassifier().duplicated_forearm(dup) == "right"
    r = PointingClassifier().classify(dup)
    assert (r.pointing, r.hand, r.kind) == (True, "left", "across")
    assert not r.hands["right"].pointing
    assert r.hands["right"].theta_deg == pytest.approx(131.63, abs=0.01)
    # without the rule the paper's one-hand choice (the larger theta_a) takes the wrong hand
    assert PointingClassifier(duplicate_tol=0.0, one_hand_by="theta").classify(dup).hand == "right"


def test_one_segment_drawn_from_either_end_belongs_to_the_straighter_arm():
    # the duplicate spans the whole left forearm, elbow and wrist swapped: each forearm lies on the
    # other. The left arm is nearly straight at the elbow (shoulder (700, 300) -> (620, 360) ->
    # (520, 410)); the right one would be folded back up from a hanging upper arm (~120 deg).
    for wrist in ((635, 360), (600, 372)):  # longer than the left forearm, and shorter
        dup = body(**LEFT_ACROSS, right_elbow=(525, 412), right_wrist=wrist)
        assert PointingClassifier().duplicated_forearm(dup) == "right"
        assert PointingClassifier().classify(dup).hand == "left"
    # mirrored roles: the right arm points across, the left one is folded back onto it
    dup = body(right_elbow=(640, 360), right_wrist=(740, 410), left_elbow=(745, 412), left_wrist=(645, 365))
    assert PointingClassifier().duplicated_forearm(dup) == "left"
    assert (PointingClassifier().classify(dup).hand, PointingClassifier().classify(dup).kind) == ("right", "across")


def test_the_rule_keeps_both_hands_when_the_other_forearm_only_reaches_the_tolerance():
    # the duplicate's wrist 0.35 shoulder widths (49 px) off the left forearm's line: still on it;
    # moved to 0.40 (56 px): not a duplicate, and the larger theta_a counts again
    n = np.array([50.0, 100.0]) / np.hypot(50.0, 100.0)  # unit normal of the left forearm
    on = np.array([585.0, 377.5])  # on the left forearm's line, t = 0.35
    for off, expected in ((0.35 * 140 - 0.5, "right"), (0.40 * 140, None)):
        wrist = tuple(on + off * n)
        b = body(**LEFT_ACROSS, right_elbow=(540, 420), right_wrist=wrist)
        assert PointingClassifier().duplicated_forearm(b) == expected


def test_a_correct_skeleton_is_untouched():
    clf, off = PointingClassifier(), PointingClassifier(duplicate_tol=0.0)
    cases = [
        body(**LEFT_ACROSS),  # across, the right arm hanging
        body(left_wrist=(800, 360), left_elbow=(720, 380), right_elbow=(540, 380), right_wrist=(460, 340)),  # both out
        # across ending at the other (raised) elbow: neither forearm lies on the other
        body(**LEFT_ACROSS, right_elbow=(540, 400), right_wrist=(450, 370)),
        body(right_elbow=(560, 330), right_wrist=(562, 340)),  # straight toward the camera
    ]
    for b in cases:
        assert clf.duplicated_forearm(b) is None
        r, r0 = clf.classify(b), off.classify(b)
        assert (r.pointing, r.hand, r.direction, r.kind) == (r0.pointing, r0.hand, r0.direction, r0.kind)
        assert r.pointing
    # both raised: the paper's choice is the larger theta_a (108 deg), the shipped one the farther
    # sideways reach (100 px against 90)
    assert PointingClassifier(one_hand_by="theta").classify(cases[2]).hand == "right"
    assert clf.classify(cases[2]).hand == "left"


def test_the_rule_needs_observed_shoulders_and_forearms():
    dup = body(**LEFT_ACROSS, right_elbow=(540, 420), right_wrist=(585, 380))
    pts = {n: getattr(dup, n).xy for n in BodyKeypoints.names()}
    for name in ("left_shoulder", "right_elbow"):
        hidden = BodyKeypoints.from_dict(pts, {name: 0.0})
        assert PointingClassifier().duplicated_forearm(hidden) is None


@pytest.mark.parametrize("kwargs", [dict(duplicate_tol=-0.1), dict(duplicate_slack=-1.0)])
def test_bad_duplicate_parameters_are_refused(kwargs):
    with pytest.raises(InputError, match="duplicate_tol"):
        PointingClassifier(**kwargs)


def test_arm_confidence_is_the_least_visible_elbow_or_wrist():
    vis = np.full(N_LANDMARKS, 0.9)
    vis[0] = 0.01  # the nose does not count
    vis[ARM_INDEX[3]] = 0.2  # the right wrist
    lm = PoseLandmarks(np.zeros((N_LANDMARKS, 2)), vis, np.ones(N_LANDMARKS, bool), np.zeros((N_LANDMARKS, 3)))
    assert arm_confidence(lm) == pytest.approx(0.2)
