import numpy as np
import pytest

from hri.errors import InputError
from hri.gaze import GazeEstimator
from tests.uoi.synth import K, face_model_points, gaze_direction_model, head_pose, landmarks


def _angle_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))


CASES = [(0, 0, 0, 0), (0, 0, 20, 0), (0, 0, -20, 10), (25, -10, 0, 0), (-30, 5, 15, -10), (20, 0, -25, 0)]


@pytest.mark.parametrize("head_yaw,head_pitch,eye_yaw,eye_pitch", CASES)
def test_sphere_method_recovers_3d_gaze_of_synthetic_eyes(head_yaw, head_pitch, eye_yaw, eye_pitch):
    T = head_pose(head_yaw, head_pitch, distance_m=0.7)
    face = landmarks(T, face_model_points(eye_yaw_deg=eye_yaw, eye_pitch_deg=eye_pitch))
    truth = T[:3, :3] @ gaze_direction_model(eye_yaw, eye_pitch)
    res = GazeEstimator(K, method="sphere").estimate(face)
    assert _angle_deg(res.direction_cam, truth) < 1.0


@pytest.mark.parametrize("eye_yaw,eye_pitch,sign_x,sign_y", [(25, 0, 1, 0), (-25, 0, -1, 0), (0, 20, 0, 1), (0, -20, 0, -1)])
def test_paper_method_2d_gaze_line_points_where_the_eyes_turn(eye_yaw, eye_pitch, sign_x, sign_y):
    # frontal head; eyes to the person's left (+x in the image), right, down (+y), up
    face = landmarks(head_pose(0, distance_m=0.7), face_model_points(eye_yaw_deg=eye_yaw, eye_pitch_deg=eye_pitch))
    res = GazeEstimator(K, method="paper").estimate(face)
    d = res.direction_px
    if sign_x:
        assert np.sign(d[0]) == sign_x and abs(d[0]) > 0.9
    if sign_y:
        assert np.sign(d[1]) == sign_y and abs(d[1]) > 0.9
    np.testing.assert_allclose(res.pupils_px, face.points_px[[473, 468], :2])


def test_head_motion_compensation_keeps_straight_gaze_with_the_head():
    # head turned 30 deg, eyes straight ahead in the head: the gaze turns with the head
    T = head_pose(30, distance_m=0.7)
    res = GazeEstimator(K, method="paper").estimate(landmarks(T, face_model_points()))
    assert _angle_deg(res.direction_cam, T[:3, :3] @ [0, 0, -1]) < 10.0
    assert res.direction_px[0] < -0.9  # the face turned toward the image left: so does the gaze line


def test_weighted_vote_over_frames_favours_recent_frames():
    T = head_pose(0, distance_m=0.7)
    left = landmarks(T, face_model_points(eye_yaw_deg=25))
    right = landmarks(T, face_model_points(eye_yaw_deg=-25))
    est = GazeEstimator(K, method="sphere", n_frames=3)
    # two old frames looking right, the newest left: weights (0.267, 0.329, 0.405) -> net right
    assert est.estimate_sequence([right, right, left]).direction_px[0] < 0
    assert est.estimate_sequence([left, right, left]).direction_px[0] > 0
    # frames older than n are dropped
    assert est.estimate_sequence([right, right, right, left, left, left]).direction_px[0] > 0


def test_gaze_estimator_rejects_bad_arguments():
    with pytest.raises(InputError, match="3x3"):
        GazeEstimator(np.eye(4))
    with pytest.raises(InputError, match="unknown gaze method"):
        GazeEstimator(K, method="neural")
    with pytest.raises(InputError, match="at least one frame"):
        GazeEstimator(K).estimate_sequence([])


def test_calibrated_model_reads_its_own_frame_as_looking_at_the_camera_and_follows_the_eyes():
    from hri.gaze import calibrate_face_model

    T0 = head_pose(0, distance_m=0.7)
    eye_to_cam = -(T0[:3, :3] @ face_model_points()[[473, 468]].mean(axis=0) + T0[:3, 3])
    calib = landmarks(T0, face_model_points())
    model = calibrate_face_model(calib, K)
    est = GazeEstimator(K, method="sphere", face_model=model)
    assert _angle_deg(est.estimate(calib).direction_cam, eye_to_cam) < 0.5
    # later: head turned 20 deg, eyes another 15 deg the same way
    T = head_pose(20, distance_m=0.7)
    res = est.estimate(landmarks(T, face_model_points(eye_yaw_deg=-15)))
    truth = T[:3, :3] @ gaze_direction_model(-15, 0)
    assert _angle_deg(res.direction_cam, truth) < 4.0


def test_shared_head_poses_give_every_estimator_its_own_result_and_solve_each_pose_once():
    from hri.gaze import calibrate_face_model

    T = head_pose(15, -5, distance_m=0.7)
    faces = [landmarks(T, face_model_points(eye_yaw_deg=y)) for y in (-10, 0, 10)]
    other = landmarks(head_pose(-20, distance_m=0.8), face_model_points())
    models = {"generic": {}, "calibrated": {"face_model": calibrate_face_model(faces[1], K)}}
    poses = {}
    for method in ("paper", "sphere"):
        for model in models.values():
            own = GazeEstimator(K, method=method, **model).estimate_sequence(faces + [other])
            shared = GazeEstimator(K, method=method, poses=poses, **model).estimate_sequence(faces + [other])
            for field in ("T_cam_face", "direction_cam", "direction_px", "origin_cam", "gaze_points_px"):
                np.testing.assert_array_equal(getattr(shared, field), getattr(own, field))
    # the three looks share one head: one pose per face model for them, one for the other head
    assert len(poses) == 2 * 2
    shared.T_cam_face[:] = 0.0  # a caller's change to its result does not reach the shared pose
    again = GazeEstimator(K, method="sphere", poses=poses, **models["calibrated"]).estimate(other)
    np.testing.assert_array_equal(again.T_cam_face, own.T_cam_face)
