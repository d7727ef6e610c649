"""Ground-truth corners projected with K agree with the rendered masks (sub-pixel)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sim.camera import pose_matrix
from sim.world import FACING_CAMERA


def mask_edge_points(mask: np.ndarray) -> np.ndarray:
    """(N, 2) midpoints between 4-neighbour pixel pairs across the mask boundary (x, y)."""
    pts = []
    horizontal = mask[:, 1:] != mask[:, :-1]
    ys, xs = np.nonzero(horizontal)
    pts.append(np.column_stack([xs + 0.5, ys]))
    vertical = mask[1:] != mask[:-1]
    ys, xs = np.nonzero(vertical)
    pts.append(np.column_stack([xs, ys + 0.5]))
    return np.vstack(pts).astype(float)


def corners_from_mask(mask: np.ndarray, approx_corners: np.ndarray) -> np.ndarray:
    """Fit a line to the boundary points of each side (middle 80%, near the approximate side),
    intersect neighbouring lines: (4, 2) corners in the order of ``approx_corners``."""
    points = mask_edge_points(mask)
    lines = []
    for a, b in zip(approx_corners, np.roll(approx_corners, -1, axis=0)):
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])
        t = (points - a) @ d / np.linalg.norm(b - a)
        near = (np.abs((points - a) @ n) < 2.0) & (t > 0.1) & (t < 0.9)
        side = points[near]
        centre = side.mean(axis=0)
        direction = np.linalg.svd(side - centre)[2][0]
        lines.append((centre, direction))
    corners = []
    for (p1, d1), (p2, d2) in zip(lines[-1:] + lines[:-1], lines):
        s = np.linalg.solve(np.column_stack([d1, -d2]), p2 - p1)
        corners.append(p1 + s[0] * d1)
    return np.array(corners, float)


@pytest.mark.parametrize("distance, yaw, pitch, roll, offset", [
    (1.0, 0.0, 0.0, 7.0, (0.0, 0.0)),
    (0.8, 35.0, 0.0, 5.0, (0.1, -0.05)),
    (1.2, -25.0, 30.0, -12.0, (-0.15, 0.08)),
    (1.5, 60.0, -20.0, 20.0, (0.0, 0.1)),
])
def test_projected_corners_match_rendered_mask(single_world, distance, yaw, pitch, roll, offset):
    world = single_world
    R = FACING_CAMERA @ Rotation.from_euler("YXZ", [yaw, pitch, roll], degrees=True).as_matrix()
    world.set_object_pose("astronaut", world.T_world_cam() @ pose_matrix(R, [offset[0], offset[1], distance]))
    frame = world.render(noise=False)
    truth = frame.objects["astronaut"]
    mask = frame.face_masks["astronaut"]
    assert mask.sum() > 2000
    measured = corners_from_mask(mask, truth.corners_px)
    assert np.abs(measured - truth.corners_px).max() < 0.5


def test_facing_pose_is_the_papers_convention(single_world):
    world = single_world
    world.place_in_front_of_camera("astronaut", 1.25)
    T = world.render(noise=False).objects["astronaut"].T_cam_obj
    expected = np.array([[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 1.25], [0, 0, 0, 1.0]])
    np.testing.assert_allclose(T, expected, atol=1e-9)


def test_yaw_and_pitch_turn_the_expected_edges_away(single_world):
    world = single_world
    world.place_in_front_of_camera("astronaut", 1.0, yaw_deg=40.0)
    corners = world.render(noise=False).objects["astronaut"].corners_px
    # positive yaw: right edge further away, so it looks shorter than the left edge
    assert (corners[2, 1] - corners[1, 1]) < (corners[3, 1] - corners[0, 1])
    world.place_in_front_of_camera("astronaut", 1.0, pitch_deg=40.0)
    corners = world.render(noise=False).objects["astronaut"].corners_px
    # positive pitch: top edge closer, so it looks longer than the bottom edge
    assert (corners[1, 0] - corners[0, 0]) > (corners[2, 0] - corners[3, 0])


def test_visible_fraction_drops_when_half_outside_the_image(single_world):
    world = single_world
    world.place_in_front_of_camera("astronaut", 1.0)
    assert world.render(noise=False).objects["astronaut"].visible_fraction > 0.99
    # move the face centre onto the image's left border: about half of it is outside
    world.place_in_front_of_camera("astronaut", 1.0, offset_m=(-world.K[0, 2] / world.K[0, 0], 0.0))
    fraction = world.render(noise=False).objects["astronaut"].visible_fraction
    assert 0.4 < fraction < 0.6
