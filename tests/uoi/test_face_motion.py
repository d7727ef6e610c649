import numpy as np
import pytest

from sim.errors import SceneError
from sim.face_motion import FaceScript, facing_angle_deg, speech_jaw, still_jaw


def test_speech_jaw_moves_within_range_and_has_bilabial_closures():
    jaw = speech_jaw(300, seed=0)
    assert jaw.shape == (300,) and jaw.min() >= 0.0 and jaw.max() <= 0.8
    closed = jaw == 0.0
    assert 5 < closed.sum() < 150  # lips shut now and then, mostly open
    runs = np.diff(np.flatnonzero(np.diff(np.r_[0, closed.astype(int), 0])))[::2]
    assert runs.max() <= 6  # closures are short
    np.testing.assert_array_equal(jaw, speech_jaw(300, seed=0))


def test_still_jaw_stays_nearly_closed():
    jaw = still_jaw(100, seed=3)
    assert jaw.max() < 0.06 and jaw.std() < 0.01


def test_facing_angle_of_head_poses():
    T = np.eye(4)
    T[:3, 3] = (0.0, 0.0, 1.0)
    T[:3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # head x (forward) = camera -z: facing the camera
    assert facing_angle_deg(T) == pytest.approx(0.0, abs=1e-9)
    a = np.radians(40)
    T[:3, 0] = (np.sin(a), 0.0, -np.cos(a))
    assert facing_angle_deg(T) == pytest.approx(40.0)


def test_face_script_checks_its_fields():
    with pytest.raises(SceneError, match="look"):
        FaceScript(look="sideways")
    with pytest.raises(SceneError, match="needs point"):
        FaceScript(look="point")
