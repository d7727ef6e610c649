import numpy as np
import pytest

from hri.errors import InputError
from hri.gaze import gaze_distances, gaze_object

CENTERS = {"book": np.array([100.0, 300.0]), "box": np.array([300.0, 300.0]), "can": np.array([500.0, 300.0])}


def test_nearest_object_within_theta_d_is_chosen():
    origin = np.array([300.0, 100.0])
    assert gaze_object(origin, np.array([0.0, 1.0]), CENTERS, theta_d=40) == "box"
    to_can = CENTERS["can"] - origin + np.array([0.0, 15.0])
    assert gaze_object(origin, to_can, CENTERS, theta_d=40) == "can"


def test_no_object_when_none_is_within_theta_d():
    assert gaze_object(np.array([300.0, 100.0]), np.array([0.0, -1.0]), CENTERS, theta_d=40) is None  # looking up
    assert gaze_object(np.array([300.0, 100.0]), np.array([1.0, 0.0]), CENTERS, theta_d=40) is None
    assert gaze_object(np.array([0.0, 0.0]), np.array([1.0, 0.0]), {}, theta_d=40) is None


def test_objects_behind_the_eye_do_not_count_and_3d_works():
    d = gaze_distances(np.zeros(3), np.array([0.0, 0.0, 1.0]), {"front": np.array([0.05, 0, 1.0]), "behind": np.array([0, 0, -1.0])})
    assert d["front"] == pytest.approx(0.05)
    assert d["behind"] == pytest.approx(1.0)


def test_bad_input_is_reported():
    with pytest.raises(InputError, match="zero length"):
        gaze_object(np.zeros(2), np.zeros(2), CENTERS, theta_d=10)
    with pytest.raises(InputError, match="theta_d"):
        gaze_object(np.zeros(2), np.ones(2), CENTERS, theta_d=0)
    with pytest.raises(InputError, match="centre has shape"):
        gaze_object(np.zeros(3), np.ones(3), CENTERS, theta_d=10)


def test_theta_d_is_a_visual_angle():
    from hri.gaze import theta_d_pixels

    K = np.array([[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]])
    assert theta_d_pixels(45.0, K) == pytest.approx(525.0)
    assert theta_d_pixels(4.9, 2 * K) == pytest.approx(2 * theta_d_pixels(4.9, K))
    with pytest.raises(InputError, match="theta_d_deg"):
        theta_d_pixels(0.0, K)
