"""Object of interest from gaze: the nearest object within theta_d of the gaze line (Section 4.5)."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError


def gaze_distances(origin: np.ndarray, direction: np.ndarray, centers: dict[str, np.ndarray]) -> dict[str, float]:
    """Distance of each object centre from the gaze ray (origin + s * direction, s >= 0).

    Works in the image (pixels, (2,) arrays) or in 3D (metres, (3,) arrays); centres behind the
    origin are at their distance from the origin.
    """
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    norm = np.linalg.norm(d)
    if norm < 1e-12:
        raise InputError("the gaze direction has zero length")
    d = d / norm
    out = {}
    for name, c in centers.items():
        c = np.asarray(c, dtype=np.float64)
        if c.shape != o.shape:
            raise InputError(f"object {name!r} centre has shape {c.shape}, the gaze origin {o.shape}")
        v = c - o
        s = max(float(v @ d), 0.0)
        out[name] = float(np.linalg.norm(v - s * d))
    return out


def gaze_object(origin: np.ndarray, direction: np.ndarray, centers: dict[str, np.ndarray], theta_d: float) -> str | None:
    """Name of the object whose centre is nearest the gaze ray, if within theta_d; else None.

    centers: name -> (2,) pixel or (3,) camera-frame centre (same space as origin and direction);
    theta_d: the threshold distance in that space's unit.
    """
    if theta_d <= 0:
        raise InputError(f"theta_d must be > 0, got {theta_d}")
    dist = gaze_distances(origin, direction, centers)
    if not dist:
        return None
    name = min(dist, key=dist.get)
    return name if dist[name] <= theta_d else None
