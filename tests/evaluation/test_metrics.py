"""Metric functions against hand-computed cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from evaluation import metrics


def pose(R=np.eye(3), t=(0.0, 0.0, 1.0)):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def test_rotation_error_is_the_geodesic_angle():
    R_gt = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True).as_matrix()
    R_est = R_gt @ Rotation.from_rotvec([0, 0, np.radians(7.0)]).as_matrix()
    assert metrics.rotation_error_deg(R_est, R_gt) == pytest.approx(7.0, abs=1e-9)
    assert metrics.rotation_error_deg(R_gt, R_gt) == pytest.approx(0.0, abs=1e-6)
    flip = np.diag([1.0, -1.0, -1.0])  # 180 deg about x
    assert metrics.rotation_error_deg(flip, np.eye(3)) == pytest.approx(180.0)
    assert metrics.rotation_error_deg(pose(R_est), pose(R_gt)) == pytest.approx(7.0, abs=1e-9)


def test_translation_error_in_mm():
    assert metrics.translation_error_mm(pose(t=(0.003, 0.004, 1.0)), pose(t=(0, 0, 1.0))) == pytest.approx(5.0)


def test_mean_corner_error():
    gt = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    est = gt + np.array([[3, 4], [0, 0], [0, 0], [0, 0]])
    assert metrics.mean_corner_error_px(est, gt) == pytest.approx(5.0 / 4)
    with pytest.raises(ValueError):
        metrics.mean_corner_error_px(est[:3], gt)


def test_box_model_points():
    pts = metrics.box_model_points(0.2, 0.1, 0.04)
    assert pts.shape == (8, 3)
    assert pts[:, 0].min() == -0.1 and pts[:, 1].max() == 0.05 and pts[:, 2].min() == -0.04
    assert metrics.box_model_points(0.2, 0.1).shape == (4, 3)


def test_mssd_is_the_max_vertex_distance():
    pts = metrics.box_model_points(0.2, 0.1, 0.0)
    # Pure translation by 3 mm: every vertex moves 3 mm.
    assert metrics.mssd_mm(pose(t=(0.003, 0, 1)), pose(), pts) == pytest.approx(3.0)
    # Rotation by 90 deg about the face normal (z): corner (0.1, 0.05) goes to (-0.05, 0.1);
    # distance sqrt(0.15^2 + 0.05^2) for every corner.
    Rz = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    assert metrics.mssd_mm(pose(Rz), pose(), pts) == pytest.approx(1000 * math.hypot(0.15, 0.05))
    # Rotation about y by 10 deg: the face corners at x = +-0.1 move by 2 * 0.1 * sin(5 deg).
    Ry = Rotation.from_euler("y", 10, degrees=True).as_matrix()
    assert metrics.mssd_mm(pose(Ry), pose(), pts) == pytest.approx(1000 * 2 * 0.1 * math.sin(math.radians(5)))


def test_mspd_projects_with_K():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    pts = metrics.box_model_points(0.2, 0.1, 0.0)
    # Lateral shift of 2 mm at 1 m: 500 * 0.002 = 1 px everywhere.
    assert metrics.mspd_px(pose(t=(0.002, 0, 1)), pose(), pts, K) == pytest.approx(1.0)
    # Moving from 1 m to 2 m: corner (0.1, 0.05) projects 50 px then 25 px right: max over corners
    # of hypot(dx, dy) = hypot(25, 12.5).
    assert metrics.mspd_px(pose(t=(0, 0, 2)), pose(), pts, K) == pytest.approx(math.hypot(25, 12.5))
    # Depth error along the optical axis at the principal point projects to 0 for the centre only:
    # MSPD is a max, so it is still positive.
    assert metrics.mspd_px(pose(t=(0, 0, 1.1)), pose(), pts, K) > 0


def test_epsilon_frame_and_aggregate():
    x, y = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert metrics.epsilon_frame(x, y) == pytest.approx(0.0, abs=1e-12)
    # x tilted by 10 deg toward y in the plane: x' is perpendicular to y, so ||x' - x|| = 2 sin(5 deg).
    d = math.radians(10)
    assert metrics.epsilon_frame(2.0 * np.array([math.cos(d), math.sin(d), 0]), 0.5 * y) == pytest.approx(
        2 * math.sin(d / 2))
    assert metrics.epsilon_aggregate([0.1, 0.3, None, float("nan")]) == pytest.approx(0.2)
    assert math.isnan(metrics.epsilon_aggregate([None]))


def test_max_out_of_plane_rule():
    angles = range(0, 90, 5)
    assert metrics.max_out_of_plane_deg({a: a <= 45 for a in angles}) == 45
    # A gap at 20 deg stops the run even though 25..45 are recognised.
    assert metrics.max_out_of_plane_deg({a: a <= 45 and a != 20 for a in angles}) == 15
    assert metrics.max_out_of_plane_deg({a: True for a in angles}) == 85
    assert metrics.max_out_of_plane_deg({a: 10 <= a <= 40 for a in angles}) == 0
    # Unsorted, sparse table (a --quick grid).
    assert metrics.max_out_of_plane_deg({60: True, 0: True, 40: True, 20: True, 50: False}) == 40
    with pytest.raises(ValueError):
        metrics.max_out_of_plane_deg({5: True})
