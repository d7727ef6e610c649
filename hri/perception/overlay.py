"""Drawing detections as in the paper's Figures 3 and 15: the quadrilateral and the object axes."""

from __future__ import annotations

import cv2
import numpy as np

from hri.geometry.camera import project
from hri.geometry.transforms import apply_homography, transform_points
from hri.perception.detector import Detection
from hri.perception.pose import eq3_points
from hri.perception.template import Template

AXIS_COLOURS = ((255, 0, 0), (0, 255, 0), (0, 0, 255))  # x red, y green, z blue (RGB)


def draw_detections(
    rgb: np.ndarray,
    detections: list[Detection],
    templates: dict[str, Template],
    K: np.ndarray | None = None,
    axis_fraction: float = 0.5,
) -> np.ndarray:
    """A copy of ``rgb`` (H, W, 3) with each detection's quadrilateral (yellow), name and axes.

    With a pose and K the object axes x, y, z (red, green, blue; length ``axis_fraction`` of the
    face's smaller side) are projected from T_cam_obj; without, the in-plane axes p_c -> p_x and
    p_c -> p_y of Eq. 3 are drawn through the homography.
    """
    out = np.ascontiguousarray(rgb.copy())
    for det in detections:
        quad = np.round(det.corners_px).astype(np.int32)
        cv2.polylines(out, [quad], True, (255, 255, 0), 2, cv2.LINE_AA)
        template = templates[det.name]
        if det.pose is not None and K is not None:
            length = axis_fraction * min(template.width_m, template.height_m)
            pts = transform_points(det.pose.T_cam_obj, np.vstack([np.zeros(3), np.eye(3) * length]))
            if np.all(pts[:, 2] > 0):
                px = project(pts, K)
                for end, colour in zip(px[1:], AXIS_COLOURS):
                    cv2.arrowedLine(out, _pt(px[0]), _pt(end), colour, 2, cv2.LINE_AA, tipLength=0.15)
        else:
            c, x, y = apply_homography(det.homography, eq3_points(template))
            for end, colour in zip((x, y), AXIS_COLOURS):
                cv2.arrowedLine(out, _pt(c), _pt(end), colour, 2, cv2.LINE_AA, tipLength=0.15)
        top = quad[np.argmin(quad[:, 1])]
        cv2.putText(out, det.name, (int(top[0]), int(top[1]) - 6), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1, cv2.LINE_AA)
    return out


def _pt(p: np.ndarray) -> tuple[int, int]:
    return int(round(float(np.clip(p[0], -1e5, 1e5)))), int(round(float(np.clip(p[1], -1e5, 1e5))))
