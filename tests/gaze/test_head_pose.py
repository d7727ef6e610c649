import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hri.errors import InputError
from hri.gaze import GENERIC_FACE, image_to_model_affine, project, solve_head_pose
from tests.uoi.synth import K, head_pose


@pytest.mark.parametrize("yaw,pitch,roll,dist", [(0, 0, 0, 0.8), (25, -10, 5, 0.6), (-40, 15, -8, 1.1), (60, 5, 0, 0.4)])
def test_solvepnp_recovers_head_pose_of_projected_model_points_within_1deg(yaw, pitch, roll, dist):
    T = head_pose(yaw, pitch, roll, distance_m=dist, offset_m=(0.05, -0.03))
    px = project(GENERIC_FACE.points, T, K)
    est = solve_head_pose(GENERIC_FACE.points, px, K)
    err = np.degrees(Rotation.from_matrix(est[:3, :3].T @ T[:3, :3]).magnitude())
    assert err < 1.0
    np.testing.assert_allclose(est[:3, 3], T[:3, 3], atol=1e-3)


def test_head_pose_with_pixel_noise_stays_close():
    T = head_pose(20, -5, 0, distance_m=0.8)
    px = project(GENERIC_FACE.points, T, K) + np.random.default_rng(0).normal(0, 0.5, (6, 2))
    est = solve_head_pose(GENERIC_FACE.points, px, K)
    assert np.degrees(Rotation.from_matrix(est[:3, :3].T @ T[:3, :3]).magnitude()) < 5.0


def test_image_to_model_affine_is_exact_for_a_frontal_planar_face():
    flat = GENERIC_FACE.points * np.array([1.0, 1.0, 0.0])  # a planar model: the affine maps it exactly
    px = 320 + 1000 * flat[:, :2]
    A = image_to_model_affine(px, flat)
    np.testing.assert_allclose(np.c_[px, np.zeros(6), np.ones(6)] @ A.T, flat, atol=1e-12)
    assert np.all(A[:, 2] == 0)


def test_too_few_points_are_rejected():
    with pytest.raises(InputError, match=">= 4 matching"):
        solve_head_pose(GENERIC_FACE.points[:3], np.zeros((3, 2)), K)
