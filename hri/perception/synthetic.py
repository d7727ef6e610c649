"""Analytic renders of textured planes with a pinhole camera, for self-tests and benchmarks.

`render_planes` paints templates at known poses into an RGB frame (perspective warp of the
texture, pre-filtered to the displayed scale) and renders their exact depth (z of the ray/plane
intersection), with the known homographies and corners: ground truth without a simulator.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.geometry.camera import pixel_rays
from hri.geometry.transforms import apply_homography, homography_from_plane_pose, make_transform
from hri.geometry.euler import rotation_from_euler
from hri.perception.template import Template


@dataclass
class PlanarRender:
    """``rgb`` uint8 (H, W, 3), ``depth`` float32 (H, W) metres (NaN = none), ``K`` (3, 3) and per
    template name its true ``homographies`` (template px -> frame px) and ``corners_px`` (4, 2)."""

    rgb: np.ndarray
    depth: np.ndarray
    K: np.ndarray
    homographies: dict[str, np.ndarray]
    corners_px: dict[str, np.ndarray]


def intrinsics(width: int = 640, height: int = 480, fov_x_deg: float = 62.0) -> np.ndarray:
    """K (3, 3) of a centred pinhole camera with the given horizontal field of view."""
    f = width / 2 / np.tan(np.radians(fov_x_deg) / 2)
    return np.array([[f, 0.0, (width - 1) / 2], [0.0, f, (height - 1) / 2], [0.0, 0.0, 1.0]])


def facing_pose(x_m: float, y_m: float, distance_m: float, euler_deg=(0.0, 0.0, 0.0)) -> np.ndarray:
    """T_cam_obj of a face at (x, y, distance) in the camera frame, first facing the camera upright
    (object axes x = cam x, y = -cam y, z = -cam z), then rotated in its own frame by
    Rz(psi) Ry(theta) Rx(phi) with euler_deg = (phi, theta, psi)."""
    facing = np.diag([1.0, -1.0, -1.0])
    R = facing @ rotation_from_euler(*np.radians(euler_deg))
    return make_transform(R, [x_m, y_m, distance_m])


def render_planes(
    items: list[tuple[Template, np.ndarray]],
    K: np.ndarray,
    size: tuple[int, int] = (640, 480),
    background: np.ndarray | None = None,
    background_depth_m: float | None = None,
) -> PlanarRender:
    """Renders each (template, T_cam_obj) in order (later ones occlude earlier ones).

    ``background``: RGB uint8 of ``size`` (w, h) (default mid grey); ``background_depth_m``:
    depth where no template is seen (default NaN, no reading).
    """
    w, h = size
    rgb = np.full((h, w, 3), 128, np.uint8) if background is None else background.copy()
    depth = np.full((h, w), np.nan if background_depth_m is None else background_depth_m, np.float32)
    homs, corners = {}, {}
    for template, T in items:
        H = homography_from_plane_pose(K, T, template.pixels_to_object)
        tw, th = template.size_px
        quad = apply_homography(H, template.corners_px)
        x0, y0 = np.clip(np.floor(quad.min(axis=0)).astype(int) - 1, 0, [w, h])
        x1, y1 = np.clip(np.ceil(quad.max(axis=0)).astype(int) + 2, 0, [w, h])
        if x1 <= x0 or y1 <= y0:
            homs[template.name], corners[template.name] = H, quad
            continue
        pix = np.stack(np.meshgrid(np.arange(x0, x1), np.arange(y0, y1)), axis=-1).reshape(-1, 2)
        # Template coordinates of every pixel: inside [0, w] x [0, h] means the face is seen there.
        uv = apply_homography(np.linalg.inv(H), pix)
        n, t = T[:3, 2], T[:3, 3]
        z = (n @ t) / (pixel_rays(pix, K) @ n)
        seen_box = (uv[:, 0] >= 0) & (uv[:, 0] <= tw) & (uv[:, 1] >= 0) & (uv[:, 1] <= th) & (z > 0)
        seen = np.zeros((h, w), bool)
        seen[y0:y1, x0:x1] = seen_box.reshape(y1 - y0, x1 - x0)
        depth[seen] = z[seen_box]
        # Pre-filter the texture to about the displayed scale, then warp.
        scale = np.sqrt(abs(cv2.contourArea(quad.astype(np.float32))) / (tw * th))
        image, H_img = template.image, H
        if scale < 0.8:
            small = cv2.resize(image, (max(1, round(tw * scale)), max(1, round(th * scale))), interpolation=cv2.INTER_AREA)
            sx, sy = small.shape[1] / tw, small.shape[0] / th
            S = np.array([[sx, 0, 0.5 * sx - 0.5], [0, sy, 0.5 * sy - 0.5], [0, 0, 1]])
            image, H_img = small, H @ np.linalg.inv(S)
        warped = cv2.warpPerspective(image, H_img, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        rgb[seen] = warped[seen]
        homs[template.name], corners[template.name] = H, quad
    return PlanarRender(rgb, depth, np.asarray(K, float), homs, corners)
