import numpy as np
import pytest

from hri.geometry.transforms import rotation_angle_deg
from hri.perception.detector import ObjectDetector
from hri.interfaces import POSE_ESTIMATORS
from hri.perception.pose import DepthPlanePose, IppePose, PaperPose
from hri.perception.synthetic import facing_pose, render_planes
from hri.errors import InputError

POSES = [(0, 0, 0), (20, 0, 0), (0, 35, 0), (15, -25, 10), (30, 30, 30), (-40, 10, -60)]
ESTIMATORS = [PaperPose(), PaperPose(lift="median", window_px=0), IppePose(), DepthPlanePose()]


def errors(pose, T):
    return rotation_angle_deg(pose.T_cam_obj[:3, :3], T[:3, :3]), 1000 * np.linalg.norm(pose.T_cam_obj[:3, 3] - T[:3, 3])


@pytest.mark.parametrize("euler", POSES)
def test_estimators_recover_the_pose_of_an_analytic_plane(euler, astronaut, K):
    """Exact homography and exact depth: rotation < 0.5 deg, translation < 2 mm (no noise)."""
    T = facing_pose(0.03, -0.02, 0.8, euler)
    scene = render_planes([(astronaut, T)], K, background_depth_m=1.5)
    H, corners = scene.homographies["astronaut"], scene.corners_px["astronaut"]
    for est in ESTIMATORS:
        pose, reason = est.estimate(H, astronaut, K, scene.depth, corners)
        if est.name == "paper" and est.window_px == 0:
            # A single pixel at the face's edge may round onto the background: a reason, or a pose.
            if pose is None:
                assert "no valid depth" in reason
                continue
        assert reason is None and pose is not None, (est.name, reason)
        rot, trans = errors(pose, T)
        assert rot < 0.5 and trans < 2.0, (est.name, euler, rot, trans)
        assert pose.method == est.name
        np.testing.assert_allclose(pose.T_cam_obj[3], [0, 0, 0, 1])
        assert np.linalg.det(pose.T_cam_obj[:3, :3]) == pytest.approx(1.0)


def test_facing_object_has_the_convention_pose(astronaut, K):
    T = facing_pose(0.0, 0.0, 1.0)
    np.testing.assert_allclose(T, [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 1], [0, 0, 0, 1]])
    scene = render_planes([(astronaut, T)], K)
    pose, _ = PaperPose().estimate(scene.homographies["astronaut"], astronaut, K, scene.depth)
    np.testing.assert_allclose(pose.T_cam_obj, T, atol=1e-6)
    assert abs(abs(pose.euler_deg[0]) - 180) < 1e-3 and abs(pose.euler_deg[1]) < 1e-3 and abs(pose.euler_deg[2]) < 1e-3


def test_paper_epsilon_is_zero_on_exact_data_and_grows_with_a_skewed_y(astronaut, K):
    T = facing_pose(0.0, 0.0, 0.8, (10, 20, 0))
    scene = render_planes([(astronaut, T)], K)
    H = scene.homographies["astronaut"]
    pose, _ = PaperPose().estimate(H, astronaut, K, scene.depth)
    assert pose.epsilon < 1e-4
    # A homography error that skews the face (y no longer perpendicular to x) shows up in epsilon:
    # ||unit(x') - unit(x)|| = 2 sin(delta / 2) for the skew angle delta.
    w, h = astronaut.size_px
    skew = np.array([[1.0, 0.1, -0.1 * h / 2], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])  # shears about the centre
    pose_skewed, _ = PaperPose().estimate(H @ skew, astronaut, K, scene.depth)
    assert 0.02 < pose_skewed.epsilon < 0.3


def test_detector_end_to_end_pose(astronaut, K, background):
    T = facing_pose(0.02, -0.01, 0.7, (10, 20, 5))
    scene = render_planes([(astronaut, T)], K, background=background, background_depth_m=1.3)
    for method in ("paper", "ippe", "depth_plane"):
        (det,) = ObjectDetector([astronaut], "sift", pose=method).detect(scene.rgb, scene.depth, K)
        rot, trans = errors(det.pose, T)
        assert rot < 1.5 and trans < 5.0, (method, rot, trans)


def test_pose_reasons_instead_of_exceptions(astronaut, K):
    T = facing_pose(0.0, 0.0, 0.8)
    scene = render_planes([(astronaut, T)], K)
    H = scene.homographies["astronaut"]
    nan_depth = np.full_like(scene.depth, np.nan)
    for est in (PaperPose(), DepthPlanePose()):
        pose, reason = est.estimate(H, astronaut, None, scene.depth)
        assert pose is None and "K" in reason
        pose, reason = est.estimate(H, astronaut, K, None)
        assert pose is None and "depth" in reason
        pose, reason = est.estimate(H, astronaut, K, nan_depth)
        assert pose is None and "depth" in reason
    pose, reason = IppePose().estimate(H, astronaut, None)
    assert pose is None and "K" in reason
    # Part of the face outside the frame: p_x is not in the image.
    shifted = np.array([[1, 0, 400], [0, 1, 0], [0, 0, 1.0]]) @ H
    pose, reason = PaperPose().estimate(shifted, astronaut, K, scene.depth)
    assert pose is None and "outside the frame" in reason
    # A homography sending p_c to infinity (w = 0 there): p_c is reported, before any depth is read.
    w, h = astronaut.size_px
    to_infinity = np.array([[1, 0, 0], [0, 1, 0], [2 / w, 2 / h, -2.0]])
    pose, reason = PaperPose().estimate(to_infinity, astronaut, K, scene.depth, corners_px=scene.corners_px["astronaut"])
    assert pose is None and reason.startswith("p_c") and "outside the frame" in reason
    with pytest.raises(InputError, match="unknown pose"):
        POSE_ESTIMATORS.create("pnp")


def test_inside_quadrilateral_agrees_with_opencv():
    """The vectorised test of the paper pose's depth windows matches cv2.pointPolygonTest (edges
    included), for convex quadrilaterals of both orientations and for non-convex ones."""
    import cv2

    from hri.perception.pose import _polygon_test

    rng = np.random.default_rng(0)
    for i in range(60):
        c, r = rng.uniform(50, 200, 2), rng.uniform(5, 60)
        ang = rng.uniform(0, 6.28) + (np.sort(rng.uniform(0, 6.28, 4)) if i % 3 else np.array([0, 1.57, 3.14, 4.71]))
        quad = (c + r * np.c_[np.cos(ang), np.sin(ang)]).astype(np.float32)
        quad = quad[::-1].copy() if i % 2 else quad
        vv, uu = np.mgrid[int(c[1]) - 70:int(c[1]) + 70, int(c[0]) - 70:int(c[0]) + 70]
        ref = [cv2.pointPolygonTest(quad, (float(a), float(b)), False) >= 0 for a, b in zip(uu.ravel(), vv.ravel())]
        np.testing.assert_array_equal(_polygon_test(quad)(uu, vv), np.reshape(ref, uu.shape))
