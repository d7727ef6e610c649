import numpy as np
import pytest

from hri.perception.homography import HomographyEstimator, quad_problem
from hri.geometry.transforms import apply_homography
from hri.errors import InputError

SQUARE = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]])


def test_quad_problems_each_have_their_reason():
    assert quad_problem(SQUARE, 100) is None
    assert "self-intersecting" in quad_problem(SQUARE[[0, 1, 3, 2]], 100)
    assert "non-convex" in quad_problem(np.array([[0, 0], [100, 0], [30, 30], [0, 100.0]]), 100)
    assert "mirrored" in quad_problem(SQUARE[::-1], 100)
    assert "area" in quad_problem(SQUARE * 0.05, 100)


def test_estimate_recovers_a_homography_despite_outliers():
    rng = np.random.default_rng(0)
    H = np.array([[0.8, 0.1, 120.0], [-0.05, 0.9, 80.0], [2e-4, -1e-4, 1.0]])
    src = rng.uniform(0, 400, size=(200, 2))
    dst = apply_homography(H, src) + rng.normal(scale=0.3, size=(200, 2))
    dst[:60] = rng.uniform(0, 640, size=(60, 2))  # 30 % outliers
    corners = SQUARE * 4
    for method in ("ransac", "magsac"):
        res = HomographyEstimator(method=method).estimate(src, dst, corners)
        assert res.reason is None, res.reason
        assert res.inliers >= 130 and res.matches == 200
        assert not res.inlier_mask[:60].any() or res.inlier_mask[:60].sum() < 3
        np.testing.assert_allclose(res.corners_px, apply_homography(H, corners), atol=1.0)


def test_rejections_with_reasons():
    rng = np.random.default_rng(1)
    est = HomographyEstimator()
    src = rng.uniform(0, 400, size=(9, 2))
    assert "9 good matches < min_matches 10" == est.estimate(src, src, SQUARE).reason
    # Random correspondences: too few inliers or too low a ratio.
    src = rng.uniform(0, 400, size=(80, 2))
    res = est.estimate(src, rng.uniform(0, 640, size=(80, 2)), SQUARE * 4)
    assert res.reason is not None and ("inlier" in res.reason or "quadrilateral" in res.reason)
    # A mirror image of the template.
    flip = np.array([[-1.0, 0.0, 500.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    res = est.estimate(src, apply_homography(flip, src), SQUARE * 4)
    assert "mirrored" in res.reason
    # All points collinear: OpenCV finds no model, we report it.
    line = np.column_stack([np.linspace(0, 300, 30), np.linspace(0, 300, 30)])
    res = est.estimate(line, line * 2, SQUARE)
    assert res.reason is not None and res.H is None or "quadrilateral" in (res.reason or "")
    with pytest.raises(InputError):
        HomographyEstimator(method="lmeds")


def test_quad_problem_degenerate_and_borderline_shapes():
    # Collinear corners (zero area) and a repeated corner are no convex quadrilateral.
    assert "non-convex" in quad_problem(np.array([[0, 0], [50, 0], [100, 0], [150, 0.0]]), 1)
    assert "non-convex" in quad_problem(SQUARE[[0, 1, 1, 3]], 1)
    # The area in the reason; an area equal to the limit is accepted.
    assert quad_problem(SQUARE * 0.05, 100) == "quadrilateral area 25 px^2 < min_area_px 100"
    assert quad_problem(SQUARE * 0.05, 25) is None
    # A projective (non-parallelogram) convex quadrilateral, clockwise on screen, and its mirror.
    q = np.array([[10, 20], [300, 5], [280, 260], [30, 200.0]])
    assert quad_problem(q, 100) is None and "mirrored" in quad_problem(q[::-1], 100)
    assert quad_problem(q.astype(np.float32), 100) is None  # any float dtype
