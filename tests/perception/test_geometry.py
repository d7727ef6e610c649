import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hri.geometry.camera import back_project, intersect_rays_with_plane, pixel_rays, project
from hri.geometry.euler import euler_deg_from_rotation, euler_from_rotation, rotation_from_euler
from hri.geometry.transforms import (
    apply_homography,
    homography_from_plane_pose,
    invert_transform,
    make_transform,
    rotation_angle_deg,
    transform_points,
)


def test_rotation_matches_eq7_and_scipy_zyx():
    rng = np.random.default_rng(0)
    for phi, theta, psi in rng.uniform([-np.pi, -np.pi / 2, -np.pi], [np.pi, np.pi / 2, np.pi], size=(200, 3)):
        R = rotation_from_euler(phi, theta, psi)
        c, s = np.cos, np.sin
        eq7 = np.array(
            [
                [c(theta) * c(psi), s(phi) * s(theta) * c(psi) - c(phi) * s(psi), c(phi) * s(theta) * c(psi) + s(phi) * s(psi)],
                [c(theta) * s(psi), s(phi) * s(theta) * s(psi) + c(phi) * c(psi), c(phi) * s(theta) * s(psi) - s(phi) * c(psi)],
                [-s(theta), s(phi) * c(theta), c(phi) * c(theta)],
            ]
        )
        np.testing.assert_allclose(R, eq7, atol=1e-12)
        np.testing.assert_allclose(R, Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix(), atol=1e-12)


def test_euler_round_trip_against_scipy_for_random_rotations():
    rotations = Rotation.random(2000, random_state=1)
    for R in rotations.as_matrix():
        phi, theta, psi = euler_from_rotation(R)
        np.testing.assert_allclose(rotation_from_euler(phi, theta, psi), R, atol=1e-9)
        np.testing.assert_allclose(Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix(), R, atol=1e-9)
        assert -np.pi / 2 <= theta <= np.pi / 2
    # Away from gimbal lock the angles themselves agree with scipy's ZYX decomposition.
    zyx = rotations.as_euler("ZYX")
    ours = np.array([euler_from_rotation(R) for R in rotations.as_matrix()])
    ok = np.abs(zyx[:, 1]) < np.radians(89)
    np.testing.assert_allclose(ours[ok][:, ::-1], zyx[ok], atol=1e-9)


def test_euler_degrees_of_a_known_rotation():
    R = Rotation.from_euler("ZYX", [30, -20, 10], degrees=True).as_matrix()
    np.testing.assert_allclose(euler_deg_from_rotation(R), [10, -20, 30], atol=1e-9)


def test_projection_round_trip_and_rays(K):
    rng = np.random.default_rng(2)
    pts = rng.uniform([-1, -1, 0.5], [1, 1, 4], size=(50, 3))
    uv = project(pts, K)
    np.testing.assert_allclose(back_project(uv, pts[:, 2], K), pts, atol=1e-12)
    np.testing.assert_allclose(pixel_rays(uv, K)[:, 2], 1.0)
    n = np.array([0.0, 0.0, -1.0])  # plane z = 2 written as n.X + 2 = 0
    hit = intersect_rays_with_plane(pixel_rays(uv, K), n, 2.0)
    np.testing.assert_allclose(hit[:, 2], 2.0)
    np.testing.assert_allclose(project(hit, K), uv, atol=1e-9)


def test_transforms_and_plane_homography(K, astronaut):
    T = make_transform(Rotation.from_euler("ZYX", [20, 30, 160], degrees=True).as_matrix(), [0.1, -0.05, 0.9])
    pts = np.random.default_rng(3).normal(size=(10, 3))
    np.testing.assert_allclose(transform_points(invert_transform(T), transform_points(T, pts)), pts, atol=1e-12)
    assert rotation_angle_deg(T[:3, :3], T[:3, :3]) == pytest.approx(0.0, abs=1e-6)
    # The homography maps template corners where the pose projects the object-frame corners.
    H = homography_from_plane_pose(K, T, astronaut.pixels_to_object)
    expected = project(transform_points(T, astronaut.corners_obj), K)
    np.testing.assert_allclose(apply_homography(H, astronaut.corners_px), expected, atol=1e-9)
