import numpy as np
import pytest

from hri.errors import InputError
from hri.uoi import SpeakingDetector, lip_distance

from .synth import face_model_points, head_pose, landmarks


def _lips(open_m, yaw=0.0, distance=0.8):
    return float(lip_distance(landmarks(head_pose(yaw, distance_m=distance), face_model_points(open_m)).points_px))


def test_lip_distance_is_zero_closed_and_grows_with_opening():
    closed, small, wide = _lips(0.0), _lips(0.005), _lips(0.015)
    assert closed == pytest.approx(0.0, abs=1e-9)
    assert 0 < small < wide


def test_lip_distance_does_not_depend_on_distance_or_image_position():
    near, far = _lips(0.01, distance=0.4), _lips(0.01, distance=1.2)
    assert near == pytest.approx(far, rel=0.05)


def test_bilabial_closure_does_not_flip_a_speaking_decision():
    det = SpeakingDetector(theta_s=0.05, n_frames=10)
    speaking = np.array([0.2, 0.3, 0.1, 0.25, 0.3, 0.2, 0.3, 0.25, 0.2, 0.3])
    for closure in ([9], [8, 9], [4, 5], [0, 1, 2]):  # "b"/"p": lips together for 1-3 frames
        seq = speaking.copy()
        seq[closure] = 0.0
        assert det.predict(seq), closure
    # ...but a mouth that stays closed is not speaking
    assert not det.predict(np.r_[speaking[:3], np.zeros(7)])


def test_one_open_frame_in_a_still_face_is_not_speaking():
    det = SpeakingDetector(theta_s=0.05, n_frames=10)
    still = np.full(10, 0.01)
    still[-1] = 0.3
    assert not det.predict(still)
    assert det.score(still) == pytest.approx(det.score(np.r_[np.zeros(9), 1.0]))


def test_vote_uses_eq9_weights_and_batches():
    det = SpeakingDetector(theta_s=0.5, n_frames=3)
    # votes (0, 1, 1): weights 0.328580 + 0.404530
    assert det.score(np.array([0.0, 1.0, 1.0])) == pytest.approx(0.733110, abs=1e-5)
    batch = np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert det.predict(batch).tolist() == [True, False, False]


def test_speaking_rejects_bad_input():
    with pytest.raises(InputError, match="theta_s"):
        SpeakingDetector(theta_s=0.0)
    with pytest.raises(InputError, match="lip distances"):
        SpeakingDetector().score(np.zeros((2, 3, 4)))


def test_lip_motion_ignores_a_constant_bias_and_bridges_closures():
    from hri.uoi import LipMotionDetector

    det = LipMotionDetector(theta_m=0.15, n_frames=10)
    biased_still = np.full(10, 0.2) + np.random.default_rng(0).normal(0, 0.01, 10)  # silent, reads "open"
    assert not det.predict(biased_still)
    assert SpeakingDetector(theta_s=0.05, n_frames=10).predict(biased_still)  # the paper's rule says speaking
    talking = np.array([0.3, 0.05, 0.4, 0.35, 0.0, 0.0, 0.3, 0.45, 0.1, 0.0])  # ends on a closure
    assert det.predict(talking)
    assert det.score(talking) == pytest.approx(0.45)
    with pytest.raises(InputError, match="n_frames must be >= 2"):
        LipMotionDetector(n_frames=1)
