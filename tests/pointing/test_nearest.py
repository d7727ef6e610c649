"""The object nearest the pointing ray (angle rule), unobserved keypoints, and PoseLandmarks,
against hand-computed cases."""

import math

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks import BodyKeypoints
from hri.landmarks.pose import MEDIAPIPE_INDEX, MIRROR_INDEX, N_LANDMARKS, PoseLandmarks
from hri.pointing import (PointingClassifier, nearest_object, object_angles, object_of_interest, pointing_classifier,
                          ray_angle_deg)


def square(cx, cy, half=5.0):
    """Axis-aligned square TL, TR, BR, BL around (cx, cy)."""
    return np.array([[cx - half, cy - half], [cx + half, cy - half], [cx + half, cy + half], [cx - half, cy + half]])


@pytest.mark.parametrize(
    "point, expected",
    [((1, 0), 0.0), ((1, 1), 45.0), ((1, -1), 45.0), ((0, 2), 90.0), ((-1, 0), 180.0),
     ((3, math.sqrt(3)), 30.0), ((-1, math.sqrt(3)), 120.0)],
)
def test_ray_angle_hand_computed(point, expected):
    assert ray_angle_deg(((0, 0), (2, 0)), point) == pytest.approx(expected, abs=1e-9)


def test_ray_angle_measured_at_the_line_origin():
    # origin (10, 20), direction (0, 1): the point (13, 24) is atan(3/4) = 36.87 deg off the ray
    assert ray_angle_deg(((10, 20), (0, 1)), (13, 24)) == pytest.approx(math.degrees(math.atan2(3, 4)))


def test_ray_angle_undefined_is_nan():
    assert math.isnan(ray_angle_deg(((0, 0), (0, 0)), (1, 1)))  # zero-length direction
    assert math.isnan(ray_angle_deg(((3, 4), (1, 0)), (3, 4)))  # the point is the origin


def test_nearest_object_where_algorithm3_finds_nothing():
    # elbow (0, 0), direction (10, 3): 16.70 deg below the x axis (y down). At x = 100 the line is at
    # y = 30, so it misses the box around (100, 0) and the book around (100, 100): Algorithm 3 gives
    # none. The box is 16.70 deg off the ray, the book 45 - 16.70 = 28.30 deg.
    quads = {"box": square(100, 0), "book": square(100, 100)}
    line = (np.array([0.0, 0.0]), np.array([10.0, 3.0]))
    assert object_of_interest(line, quads) is None
    a = object_angles(line, quads)
    off = math.degrees(math.atan2(3, 10))
    assert a["box"] == pytest.approx(off) and a["book"] == pytest.approx(45.0 - off)
    assert nearest_object(line, quads) == "box"
    # tilted further down (direction (10, 7), 34.99 deg) the book is nearer: 10.01 deg vs 34.99 deg
    assert nearest_object((line[0], np.array([10.0, 7.0])), quads) == "book"


def test_nearest_object_ignores_objects_behind_the_elbow():
    quads = {"behind": square(-100, 0), "side": square(0, 100)}  # 180 deg and exactly 90 deg
    line = ((0.0, 0.0), (1.0, 0.0))
    assert object_angles(line, quads) == {"behind": pytest.approx(180.0), "side": pytest.approx(90.0)}
    assert nearest_object(line, quads) is None
    assert nearest_object(line, quads | {"ahead": square(50, 60)}) == "ahead"  # 50.19 deg: ahead, however far off
    assert nearest_object(None, quads) is None
    assert nearest_object(line, {}) is None


def test_object_angles_rejects_bad_input():
    with pytest.raises(InputError, match="line is None"):
        object_angles(None, {"a": square(0, 0)})
    with pytest.raises(InputError, match="quad 'x'"):
        object_angles(((0, 0), (1, 0)), {"x": np.zeros((4, 3))})
    with pytest.raises(InputError, match="quad 'y'"):
        nearest_object(((0, 0), (1, 0)), {"y": np.full((4, 2), np.nan)})


def _body(vis: dict[str, float], left_wrist=(200, 300), right_wrist=(100, 300), right_index=None):
    pts = dict(nose=(150, 50), left_shoulder=(200, 100), right_shoulder=(100, 100), left_elbow=(200, 200),
               right_elbow=(100, 200), left_wrist=left_wrist, right_wrist=right_wrist, left_hip=(180, 350),
               right_hip=(120, 350))
    if right_index is not None:
        pts["right_index"] = right_index
    return BodyKeypoints.from_dict({k: np.array(v, float) for k, v in pts.items()}, vis)


def test_a_hand_with_an_unobserved_wrist_never_points():
    raised = dict(right_wrist=(0, 210))  # 84 deg from image-down: points when observed
    assert PointingClassifier().classify(_body({}, **raised)).hand == "right"
    r = PointingClassifier().classify(_body({"right_wrist": 0.0}, **raised))  # outside the image
    assert not r.pointing and not r.hands["right"].visible and r.hands["right"].theta_deg is None
    # a low but non-zero visibility is still used at the default min_visibility = 0
    assert PointingClassifier().classify(_body({"right_wrist": 0.05}, **raised)).hand == "right"


def test_an_unobserved_forearm_gives_no_rho():
    # left forearm 79 px, right 100 px: rho_left = 0.79 < 0.8 (the paper's rho_t) points straight while
    # both are observed, not when the right wrist is outside the image (its length is not measured)
    paper = pointing_classifier("paper")
    assert paper.classify(_body({}, left_wrist=(200, 279))).kind == "straight"
    r = paper.classify(_body({"right_wrist": 0.0}, left_wrist=(200, 279)))
    assert not r.pointing and r.hands["left"].rho is None and r.hands["right"].rho is None
    assert r.hands["left"].visible and not r.hands["right"].visible


def test_index_line_uses_the_fingertip_only_when_observed():
    clf = PointingClassifier(line_end="index")
    seen = clf.classify(_body({}, right_wrist=(0, 210), right_index=(-50, 230)))
    np.testing.assert_allclose(seen.line[1], [-150, 30])
    unseen = clf.classify(_body({"right_index": 0.0}, right_wrist=(0, 210), right_index=(-50, 230)))
    np.testing.assert_allclose(unseen.line[1], [-100, 10])


def test_pose_landmarks_outside_the_image_get_visibility_zero():
    image = np.tile([300.0, 200.0], (N_LANDMARKS, 1))
    image[MEDIAPIPE_INDEX["left_wrist"]] = [310.0, 730.0]  # below a 720-row image
    vis = np.full(N_LANDMARKS, 0.6)
    in_view = np.ones(N_LANDMARKS, bool)
    in_view[MEDIAPIPE_INDEX["left_wrist"]] = False
    lm = PoseLandmarks(image, vis, in_view, np.zeros((N_LANDMARKS, 3)))
    body = lm.body()
    assert body.left_wrist.visibility == 0.0 and body.left_wrist.y_px == 730.0
    assert body.right_wrist.visibility == pytest.approx(0.6)
    moved = lm.shifted(10, -5).body()
    assert (moved.left_wrist.x_px, moved.left_wrist.y_px, moved.left_wrist.visibility) == (320.0, 725.0, 0.0)


def test_a_wrist_beside_the_image_stays_observed_while_its_elbow_is_inside():
    """A forearm reaching out past the image's side keeps its wrist (MediaPipe's extrapolation along
    it); a wrist below the image, or beside it with its elbow outside too, is not observed."""
    image = np.tile([300.0, 200.0], (N_LANDMARKS, 1))
    image[MEDIAPIPE_INDEX["left_wrist"]] = [1290.0, 400.0]  # right of a 1280-column image
    image[MEDIAPIPE_INDEX["right_wrist"]] = [-30.0, 400.0]  # left of it, its elbow outside too
    image[MEDIAPIPE_INDEX["right_elbow"]] = [-5.0, 380.0]
    vis = np.full(N_LANDMARKS, 0.6)
    in_view = np.ones(N_LANDMARKS, bool)
    beside = np.zeros(N_LANDMARKS, bool)
    for name in ("left_wrist", "right_wrist", "right_elbow"):
        in_view[MEDIAPIPE_INDEX[name]], beside[MEDIAPIPE_INDEX[name]] = False, True
    body = PoseLandmarks(image, vis, in_view, np.zeros((N_LANDMARKS, 3)), beside).body()
    assert body.left_wrist.visibility == pytest.approx(0.6)
    assert body.right_wrist.visibility == 0.0 and body.right_elbow.visibility == 0.0
    assert PoseLandmarks(image, vis, in_view, np.zeros((N_LANDMARKS, 3))).body().left_wrist.visibility == 0.0
    assert PointingClassifier().classify(PoseLandmarks(image, vis, in_view, np.zeros((N_LANDMARKS, 3)),
                                                       beside).body()).hands["left"].visible


def test_mirror_index_swaps_left_and_right():
    m = np.array(MIRROR_INDEX)
    assert len(m) == N_LANDMARKS and np.array_equal(m[m], np.arange(N_LANDMARKS))  # an involution
    assert m[0] == 0  # nose
    for name, i in MEDIAPIPE_INDEX.items():
        side, _, joint = name.partition("_")
        if side in ("left", "right"):
            other = ("right" if side == "left" else "left") + "_" + joint
            assert m[i] == MEDIAPIPE_INDEX[other]
    assert (m[2], m[5], m[7], m[9]) == (5, 2, 8, 10)  # eyes, ears, mouth corners
