"""Planar pose estimators (Section 3.2.3-3.2.4): a 4x4 T_cam_obj in the paper's object frame.

Object frame: origin at the centre of the textured face, x toward the texture's right edge, y
toward its top edge, z = x cross y out of the face toward the viewer. Camera frame: OpenCV.
Every estimator follows `hri.interfaces.PoseEstimator` (``estimate(H, template, K, depth,
corners_px) -> (PlanarPose | None, reason)``, exactly one of the two None) and is registered in
`hri.interfaces.POSE_ESTIMATORS` under its name; build one with ``POSE_ESTIMATORS.create(name)``.
Euler angles follow Eq. 8 (R = Rz Ry Rx, `hri.geometry.euler`).

- `PaperPose` (``"paper"``): Eq. 1-8 as written, with epsilon (Eq. 18) per frame.
- `IppePose` (``"ippe"``): RGB only, OpenCV's IPPE planar PnP on the 4 corners.
- `DepthPlanePose` (``"depth_plane"``): robust plane fit to the depth inside the quadrilateral,
  in-plane axes from the homography.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.geometry.camera import back_project, depth_to_points, intersect_rays_with_plane, pixel_rays
from hri.geometry.euler import euler_deg_from_rotation
from hri.geometry.transforms import apply_homography, make_transform
from hri.interfaces import POSE_ESTIMATORS
from hri.perception.template import Template


@dataclass
class PlanarPose:
    """``T_cam_obj`` 4x4 (metres); ``euler_deg`` (phi, theta, psi) of its rotation by Eq. 8;
    ``epsilon`` the Eq. 18 per-frame quantity (``paper`` only, else None); ``method``."""

    T_cam_obj: np.ndarray
    euler_deg: np.ndarray
    epsilon: float | None
    method: str


_EPS = np.finfo(float).eps


def _pose(R: np.ndarray, t: np.ndarray, method: str, epsilon: float | None = None) -> PlanarPose:
    return PlanarPose(make_transform(R, t), euler_deg_from_rotation(R), epsilon, method)


def _unit(v: np.ndarray) -> np.ndarray | None:
    n = math.sqrt(float(v @ v))  # np.linalg.norm's arithmetic for a real vector, without its overhead
    return v / n if n > 1e-12 and np.isfinite(n) else None


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross's result, without its overhead of a few tens of us)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _inside_image(pts: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Per point (n, 2): finite and within the frame's pixel area (n,) bool."""
    u, v = pts[:, 0], pts[:, 1]
    return np.isfinite(pts).all(axis=1) & (u >= -0.5) & (u < shape[1] - 0.5) & (v >= -0.5) & (v < shape[0] - 0.5)


def _polygon_test(quad: np.ndarray):
    """A function (uu, vv) -> whether those pixels (arrays of any one shape) lie inside or on the
    quadrilateral (4, 2): for a convex one (every accepted detection's), the sign of the cross
    product edge x (pixel - edge start) on all four edges; otherwise cv2.pointPolygonTest per pixel."""
    q = quad.astype(np.float64)
    nxt = q[[1, 2, 3, 0]]
    edges = nxt - q
    turn = edges[:, 0] * edges[[1, 2, 3, 0], 1] - edges[:, 1] * edges[[1, 2, 3, 0], 0]
    if not (np.all(turn > 0) or np.all(turn < 0)):
        return lambda uu, vv: np.array([cv2.pointPolygonTest(quad, (float(a), float(b)), False) >= 0
                                        for a, b in zip(uu.ravel(), vv.ravel())]).reshape(uu.shape)
    ex, ey = (edges * np.sign(turn[0])).T
    x0, y0 = q.T
    return lambda uu, vv: np.all(ex * (vv[..., None] - y0) - ey * (uu[..., None] - x0) >= 0, axis=-1)


def eq3_points(template: Template) -> np.ndarray:
    """Eq. 3 in template pixels (3, 2): p_c = (w/2, h/2), p_x = (w, h/2), p_y = (w/2, 0)."""
    w, h = template.size_px
    return np.array([[w / 2, h / 2], [w, h / 2], [w / 2, 0.0]])


@POSE_ESTIMATORS.register("paper")
class PaperPose:
    """The paper's estimator (Algorithm 1, lines 27-42; Eq. 1-8).

    p_c, p_x, p_y (Eq. 3) are mapped into the frame through H (Eq. 1-2) and lifted to 3D points
    c, X, Y from the depth in a (2 r + 1)^2 pixel window around each (r = ``window_px``),
    counting only valid readings inside the detected quadrilateral (p_x and p_y lie on the face's
    edges, where half the window sees the background) and within ``outlier_m`` of the window's
    median depth. ``lift="plane"`` (default): the depth at the exact sub-pixel point from a
    least-squares fit z = a + b du + c dv over those readings (du, dv pixel offsets from the
    point); ``lift="median"``: their median depth. The point is back-projected with K at that
    depth. The median is biased at the edge points, where only the inner half of the window
    counts (about 0.5 deg of rotation error at 30-40 deg of tilt on exact depth); the plane fit
    is unbiased there (exact to second order on planar depth) and averages noise over the window.
    Then x = X - c, y = Y - c, z = x cross y, x' = y cross z, Eq. 4 (j = y/|y|, k = z/|z|,
    i = x'/|x'|), Eq. 5 R = [i j k], translation c.

    epsilon (Eq. 18, per frame): ||x'/|x'| - x/|x||| between the UNIT vectors of the recomputed
    and the original x, dimensionless, = 2 sin(delta/2) for the angle delta between them (0 when
    the lifted x and y are orthogonal). Unit vectors because x' = y cross (x cross y) has length
    |y|^2 |x| sin(angle), not a length comparable with |x|. Averaging over frames is the caller's.
    """

    name = "paper"
    needs_depth = True

    def __init__(self, window_px: int = 4, lift: str = "plane", outlier_m: float = 0.03) -> None:
        if window_px < 0:
            raise InputError(f"window_px must be >= 0, got {window_px}")
        if lift not in ("plane", "median"):
            raise InputError(f"lift must be 'plane' or 'median', got {lift!r}")
        self.window_px = int(window_px)
        self.lift = lift
        self.outlier_m = float(outlier_m)
        self._du, self._dv = np.meshgrid(np.arange(-self.window_px, self.window_px + 1),
                                         np.arange(-self.window_px, self.window_px + 1))  # window offsets (2r+1, 2r+1)

    def _lift(self, depth: np.ndarray, K: np.ndarray, pts: np.ndarray, inside_quad) -> list[np.ndarray | None]:
        """The points (n, 2) lifted to 3D (class docstring), all windows at once (n, 2r+1, 2r+1);
        None for a point whose window has no valid reading. Points must be finite."""
        h, w = depth.shape
        centre = np.rint(pts).astype(np.int64)  # half to even, as Python's round
        uu, vv = centre[:, 0, None, None] + self._du, centre[:, 1, None, None] + self._dv
        in_frame = (uu >= 0) & (uu < w) & (vv >= 0) & (vv < h)
        patch = depth[np.minimum(np.maximum(vv, 0), h - 1), np.minimum(np.maximum(uu, 0), w - 1)]  # clipped to the frame
        ok = in_frame & np.isfinite(patch) & (patch > 0) & inside_quad(uu, vv)
        n = len(pts)
        count = ok.reshape(n, -1).sum(axis=1)
        # The median of each window's valid readings (np.median's: the mean of the two middle values).
        ranked = np.sort(np.where(ok, patch, np.nan).reshape(n, -1), axis=1)
        rows = np.arange(n)
        lo, hi = ranked[rows, np.maximum(count - 1, 0) // 2], ranked[rows, count // 2]
        median = (lo + hi) / 2  # in the depth's dtype, as np.median
        z = median.astype(float)
        ok &= np.abs(patch - median[:, None, None]) <= self.outlier_m  # e.g. background pixels inside a loose quad
        if self.lift == "plane":
            # Least-squares depth plane z = a + b du + c dv over each window, evaluated at p (du = dv = 0):
            # np.linalg.lstsq's SVD solution, the rows of unused pixels zeroed (they change neither
            # the solution nor the singular values).
            du, dv = uu - pts[:, 0, None, None], vv - pts[:, 1, None, None]
            A = (np.stack([np.ones_like(du), du, dv], axis=-1) * ok[..., None]).reshape(n, -1, 3)
            b = np.where(ok, patch, 0).astype(float).reshape(n, -1)
            U, S, Vt = np.linalg.svd(A, full_matrices=False)
            used = ok.reshape(n, -1).sum(axis=1)
            full_rank = (S > _EPS * np.maximum(used, 3)[:, None] * S[:, :1]).all(axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                a = np.einsum("nk,nk->n", Vt[:, :, 0], np.einsum("njk,nj->nk", U, b) / S)
            plane = (used >= 3) & full_rank & (a > 0)
            z = np.where(plane, a, z)
        lifted = back_project(pts, z, K)
        return [lifted[i] if count[i] else None for i in range(n)]

    def estimate(self, H, template, K, depth=None, corners_px=None):
        if K is None:
            return None, "pose 'paper' needs the camera intrinsics K"
        if depth is None:
            return None, "pose 'paper' needs a depth image"
        pts = apply_homography(H, eq3_points(template))
        quad = np.asarray(corners_px if corners_px is not None else apply_homography(H, template.corners_px), np.float32)
        inside_quad = _polygon_test(quad)
        inside = _inside_image(pts, depth.shape)
        lifted = self._lift(depth, K, np.where(inside[:, None], pts, 0.0), inside_quad)
        for name, p, p_in, q in zip(("p_c", "p_x", "p_y"), pts, inside, lifted):
            if not p_in:
                return None, f"{name} ({p[0]:.0f}, {p[1]:.0f}) is outside the frame"
            if q is None:
                return None, f"no valid depth within {self.window_px} px of {name} ({p[0]:.0f}, {p[1]:.0f})"
        c, X, Y = lifted
        x, y = X - c, Y - c
        z = _cross(x, y)
        x_new = _cross(y, z)
        i, j, k, x_unit = _unit(x_new), _unit(y), _unit(z), _unit(x)
        if i is None or j is None or k is None or x_unit is None:
            return None, "degenerate axes: the lifted points p_c, p_x, p_y coincide or are collinear"
        R = np.column_stack([i, j, k])
        return _pose(R, c, self.name, float(np.linalg.norm(i - x_unit))), None


@POSE_ESTIMATORS.register("ippe")
class IppePose:
    """RGB-only planar PnP: OpenCV's IPPE (Collins and Bartoli) on the 4 corners mapped by H and
    the template's physical corners (width_m x height_m); depth is ignored."""

    name = "ippe"
    needs_depth = False

    def estimate(self, H, template, K, depth=None, corners_px=None):
        if K is None:
            return None, "pose 'ippe' needs the camera intrinsics K"
        img = apply_homography(H, template.corners_px)
        obj = template.corners_obj
        K = np.asarray(K, float)
        best = None
        try:
            # OpenCV 4.14's IPPE is off by up to a few degrees even on exact corners (and wrong on
            # float64 input): take both IPPE solutions from float32 input, refine each with
            # Levenberg-Marquardt in double precision, keep the lower reprojection error.
            _, rvecs, tvecs, _ = cv2.solvePnPGeneric(
                obj.astype(np.float32), img.astype(np.float32), K, None, flags=cv2.SOLVEPNP_IPPE
            )
            for rvec, tvec in zip(rvecs, tvecs):
                rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, None, rvec.astype(float), tvec.astype(float))
                err = np.linalg.norm(cv2.projectPoints(obj, rvec, tvec, K, None)[0].reshape(-1, 2) - img, axis=1).mean()
                if tvec[2, 0] > 0 and np.all(np.isfinite(tvec)) and (best is None or err < best[0]):
                    best = (err, rvec, tvec)
        except cv2.error as err:
            return None, f"IPPE failed: {str(err).strip()[-80:]}"
        if best is None:
            return None, "IPPE found no pose in front of the camera"
        return _pose(cv2.Rodrigues(best[1])[0], best[2].ravel(), self.name), None


@POSE_ESTIMATORS.register("depth_plane")
class DepthPlanePose:
    """Plane fitted to the depth points inside the quadrilateral, axes from the homography.

    Pixels inside the quadrilateral shrunk by ``margin`` (fraction of the template size on each
    side, to keep off the edges) with a valid depth are back-projected (at most ``max_points``,
    evenly subsampled); RANSAC (``iterations``, inlier distance ``threshold_m``, seeded) finds
    the plane, refined by least squares (SVD) on its inliers, twice. The normal, turned toward the
    camera, is z. Rays through H(p_c), H(p_x), H(p_y) (Eq. 3) meet the plane at c, X, Y; with
    a = (X - c)/|X - c| and b = (Y - c)/|Y - c|: x = unit(a + b cross z) (the in-plane direction
    agreeing best with both), y = z cross x, translation c.
    """

    name = "depth_plane"
    needs_depth = True

    def __init__(
        self,
        margin: float = 0.1,
        min_points: int = 50,
        max_points: int = 3000,
        iterations: int = 100,
        threshold_m: float = 0.01,
        seed: int = 0,
    ) -> None:
        if not 0 <= margin < 0.5:
            raise InputError(f"margin must be in [0, 0.5), got {margin}")
        if min_points < 3:
            raise InputError(f"min_points must be >= 3, got {min_points}")
        self.margin = float(margin)
        self.min_points = int(min_points)
        self.max_points = int(max_points)
        self.iterations = int(iterations)
        self.threshold_m = float(threshold_m)
        self.seed = int(seed)

    def _fit_plane(self, pts: np.ndarray) -> tuple[np.ndarray, float] | None:
        rng = np.random.default_rng(self.seed)
        tri = pts[rng.integers(0, len(pts), size=(self.iterations, 3))]
        normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norms = np.linalg.norm(normals, axis=1)
        ok = norms > 1e-12
        if not ok.any():
            return None
        normals = normals[ok] / norms[ok, None]
        offsets = -np.einsum("ij,ij->i", normals, tri[ok, 0])
        counts = (np.abs(pts @ normals.T + offsets) < self.threshold_m).sum(axis=0)
        n, d = normals[counts.argmax()], offsets[counts.argmax()]
        for _ in range(2):
            inl = pts[np.abs(pts @ n + d) < self.threshold_m]
            if len(inl) < 3:
                return None
            centroid = inl.mean(axis=0)
            n = np.linalg.svd(inl - centroid, full_matrices=False)[2][2]
            d = -float(n @ centroid)
        if d < 0:  # make n point toward the camera: n . X + d = 0 with the camera at the origin on the n side
            n, d = -n, -d
        return n, d

    def estimate(self, H, template, K, depth=None, corners_px=None):
        if K is None:
            return None, "pose 'depth_plane' needs the camera intrinsics K"
        if depth is None:
            return None, "pose 'depth_plane' needs a depth image"
        w, h = template.size_px
        m = self.margin
        inner = apply_homography(H, np.array([[m * w, m * h], [(1 - m) * w, m * h], [(1 - m) * w, (1 - m) * h], [m * w, (1 - m) * h]]))
        mask = np.zeros(depth.shape, np.uint8)
        cv2.fillConvexPoly(mask, np.round(inner * 16).astype(np.int32), 1, lineType=cv2.LINE_8, shift=4)
        pts, _ = depth_to_points(depth, K, mask.astype(bool))
        if len(pts) < self.min_points:
            return None, f"only {len(pts)} valid depth points inside the quadrilateral (< {self.min_points})"
        if len(pts) > self.max_points:
            pts = pts[np.linspace(0, len(pts) - 1, self.max_points).astype(int)]
        plane = self._fit_plane(pts)
        if plane is None:
            return None, "no plane fits the depth inside the quadrilateral"
        k, d = plane
        c, X, Y = intersect_rays_with_plane(pixel_rays(apply_homography(H, eq3_points(template)), K), k, d)
        if not (np.all(np.isfinite([c, X, Y])) and min(c[2], X[2], Y[2]) > 0):
            return None, "the fitted plane is edge-on to the camera rays"
        a, b = _unit(X - c), _unit(Y - c)
        if a is None or b is None:
            return None, "degenerate in-plane axes"
        i = _unit(a + np.cross(b, k))
        if i is None:
            return None, "degenerate in-plane axes"
        R = np.column_stack([i, np.cross(k, i), k])
        return _pose(R, c, self.name), None
