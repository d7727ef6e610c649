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
    (for a person facing the camera, the person's left appears on the image's right)."""

    nose: Keypoint
    left_shoulder: Keypoint
    right_shoulder: Keypoint
    left_elbow: Keypoint
    right_elbow: Keypoint
    left_wrist: Keypoint
    right_wrist: Keypoint
    left_hip: Keypoint
    right_hip: Keypoint

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Joint names in field order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_arrays(cls, xy: np.ndarray, visibility: np.ndarray | None = None) -> BodyKeypoints:
        """Build from (9, 2) pixels and optional (9,) visibilities, rows in `names()` order."""
        xy = np.asarray(xy, float).reshape(len(cls.names()), 2)
        vis = np.ones(len(xy)) if visibility is None else np.asarray(visibility, float).reshape(len(xy))
        return cls(*(Keypoint(float(x), float(y), float(v)) for (x, y), v in zip(xy, vis, strict=True)))

    @classmethod
    def from_dict(cls, points_px: dict[str, np.ndarray], visibility: dict[str, float] | None = None) -> BodyKeypoints:
        """Build from name -> (2,) pixels (extra names are ignored), visibility name -> [0, 1]."""
        vis = visibility or {}
        return cls(*(Keypoint(float(points_px[n][0]), float(points_px[n][1]), float(vis.get(n, 1.0)))
                     for n in cls.names()))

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
