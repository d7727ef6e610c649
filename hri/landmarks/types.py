"""Keypoint types shared by every landmark source (MediaPipe, ground truth, any other detector)."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True)
class Keypoint:
    """One 2D keypoint: pixels (x right, y down) and a visibility/confidence in [0, 1]."""

    x_px: float
    y_px: float
    visibility: float = 1.0

    @property
    def xy(self) -> np.ndarray:
        """(2,) float array [x_px, y_px]."""
        return np.array([self.x_px, self.y_px], dtype=float)


@dataclass(frozen=True)
class BodyKeypoints:
    """The body joints pointing needs, in pixels. left/right are the PERSON's own left/right
    (for a person facing the camera, the person's left appears on the image's right).

    The nine joints are required; the index fingertips are optional (None when the source has
    no hand points; MediaPipe pose has them).
    """

    nose: Keypoint
    left_shoulder: Keypoint
    right_shoulder: Keypoint
    left_elbow: Keypoint
    right_elbow: Keypoint
    left_wrist: Keypoint
    right_wrist: Keypoint
    left_hip: Keypoint
    right_hip: Keypoint
    left_index: Keypoint | None = None
    right_index: Keypoint | None = None

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The nine required joint names in field order (the rows of `xy()`)."""
        return tuple(f.name for f in fields(cls) if not f.name.endswith("_index"))

    @classmethod
    def from_arrays(cls, xy: np.ndarray, visibility: np.ndarray | None = None, index=None) -> BodyKeypoints:
        """Build from (9, 2) pixels and optional (9,) visibilities, rows in `names()` order;
        index: optional (left_index, right_index) Keypoints."""
        xy = np.asarray(xy, float).reshape(len(cls.names()), 2)
        vis = np.ones(len(xy)) if visibility is None else np.asarray(visibility, float).reshape(len(xy))
        left_index, right_index = index if index is not None else (None, None)
        return cls(*(Keypoint(float(x), float(y), float(v)) for (x, y), v in zip(xy, vis, strict=True)),
                   left_index=left_index, right_index=right_index)

    @classmethod
    def from_dict(cls, points_px: dict[str, np.ndarray], visibility: dict[str, float] | None = None) -> BodyKeypoints:
        """Build from name -> (2,) pixels, visibility name -> [0, 1] (default 1). The index
        fingertips are taken from "left_index"/"right_index" or "left_index_tip"/"right_index_tip"
        when present; other extra names are ignored."""
        vis = visibility or {}

        def kp(key: str, name: str) -> Keypoint:
            return Keypoint(float(points_px[key][0]), float(points_px[key][1]), float(vis.get(name, 1.0)))

        extra = {}
        for name in ("left_index", "right_index"):
            key = next((k for k in (name, f"{name}_tip") if k in points_px), None)
            extra[name] = None if key is None else kp(key, name)
        return cls(*(kp(n, n) for n in cls.names()), **extra)

    def xy(self) -> np.ndarray:
        """(9, 2) pixels in `names()` order."""
        return np.array([getattr(self, n).xy for n in self.names()])

    def visibility(self) -> np.ndarray:
        """(9,) visibilities in `names()` order."""
        return np.array([getattr(self, n).visibility for n in self.names()])

    def bbox(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) pixels around all keypoints."""
        p = self.xy()
        return float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()), float(p[:, 1].max())
