"""The paper's pointing geometry (Section 3.5), pure functions over pixel arrays; `ray_angle_deg`
(for `nearest_object`) is ours.

Image frame: pixels, x right, y down. A line is (point (2,), direction (2,)).
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-9


def cross2(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """2D cross product u_x v_y - u_y v_x of (..., 2) arrays."""
    u, v = np.asarray(u, float), np.asarray(v, float)
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def forearm_angle_deg(elbow_px, wrist_px) -> float:
    """Eq. 10: angle theta_a (degrees, 0-180) between the forearm a = wrist - elbow and v = (0, 1).

    v points down the image, so a hanging forearm gives ~0 deg and a horizontal one 90 deg.
    A zero-length forearm (wrist on the elbow) gives NaN.
    """
    a = np.asarray(wrist_px, float) - np.asarray(elbow_px, float)
    n = float(np.linalg.norm(a))
    if n < _EPS:
        return float("nan")
    return float(np.degrees(np.arccos(np.clip(a[1] / n, -1.0, 1.0))))


def pointing_line(elbow_px, wrist_px) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 12: l_p = (a_p, t b_p) with a_p = elbow (x1, y1), b_p = wrist - elbow; -inf < t < inf."""
    a_p = np.asarray(elbow_px, float).reshape(2)
    return a_p, np.asarray(wrist_px, float).reshape(2) - a_p


def ray_angle_deg(line, point_px) -> float:
    """Angle (degrees, 0-180) at the line's origin a_p between its direction b_p and the point:
    0 = the point lies on the ray ahead, 180 = straight behind. NaN when b_p has zero length or
    the point is the origin."""
    a_p, b_p = (np.asarray(x, float).reshape(2) for x in line)
    v = np.asarray(point_px, float).reshape(2) - a_p
    nb, nv = float(np.linalg.norm(b_p)), float(np.linalg.norm(v))
    if nb < _EPS or nv < _EPS:
        return float("nan")
    return float(np.degrees(np.arctan2(abs(cross2(b_p, v)), float(b_p @ v))))


def quad_segments(vertices) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 11: the four segments s_i = (a_i, t b_i) of a quadrilateral (4, 2): a_i = V_i,
    b_i = V_{i+1} - V_i (and V_1 - V_4 for the last), 0 <= t <= 1. Returns (a (4, 2), b (4, 2))."""
    V = np.asarray(vertices, float).reshape(4, 2)
    return V, np.roll(V, -1, axis=0) - V


def segment_parameters(line, a_i, b_i) -> np.ndarray:
    """Eq. 13: t_i = (a_p - a_i) x b_p / (b_i x b_p) for segments (a_i, b_i) of shape (n, 2).

    Where the line meets segment i's supporting line, p_i = a_i + t_i b_i. Parallel segments
    (b_i x b_p = 0) give NaN.
    """
    a_p, b_p = (np.asarray(x, float) for x in line)
    den = cross2(b_i, b_p)
    num = cross2(a_p - np.asarray(a_i, float), b_p)
    scale = np.linalg.norm(b_i, axis=-1) * np.linalg.norm(b_p)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(den) > _EPS * np.maximum(scale, _EPS), num / den, np.nan)


def minimum_object_distance(line, vertices, forward_only: bool = False) -> float | None:
    """Algorithm 3: the least distance delta (pixels) from the quadrilateral's centre to the points
    where the pointing line crosses its boundary; None when the line meets no edge.

    vertices: (4, 2) in order around the quadrilateral. An edge counts when its intersection
    parameter satisfies 0 <= t_i <= 1 (the segment of Eq. 11). An edge lying on the line counts
    with its point nearest the centre. forward_only=True keeps only crossings ahead of the elbow
    (line parameter >= 0), i.e. a ray instead of the paper's infinite line.
    """
    a_p, b_p = (np.asarray(x, float).reshape(2) for x in line)
    if np.linalg.norm(b_p) < _EPS:
        return None
    a, b = quad_segments(vertices)
    centre = a.mean(axis=0)
    t = segment_parameters((a_p, b_p), a, b)
    points = []
    for i in range(4):
        if np.isnan(t[i]):
            # parallel: does the edge lie on the line? (distance of its start from the line)
            if abs(cross2(a[i] - a_p, b_p)) / np.linalg.norm(b_p) > 1e-6:
                continue
            bb = float(b[i] @ b[i])
            tc = 0.0 if bb < _EPS else float(np.clip((centre - a[i]) @ b[i] / bb, 0.0, 1.0))
            points.append(a[i] + tc * b[i])
        elif -1e-9 <= t[i] <= 1.0 + 1e-9:
            points.append(a[i] + t[i] * b[i])
    if forward_only:
        points = [p for p in points if (p - a_p) @ b_p >= 0.0]
    if not points:
        return None
    return float(min(np.linalg.norm(p - centre) for p in points))
