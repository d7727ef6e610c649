"""A rendered RGB-D frame with its ground truth (plain data)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class ObjectTruth:
    """Ground truth of one planar object in a frame.

    T_cam_obj: 4x4 pose of the paper's object frame (origin at the face centre, x right, y up,
    z out of the face) in the OpenCV camera frame, metres. corners_px: (4, 2) projected face
    corners TL, TR, BR, BL. visible_fraction: visible face pixels / projected face area (0-1).
    """

    name: str
    T_cam_obj: np.ndarray
    corners_px: np.ndarray
    visible_fraction: float
    width_m: float
    height_m: float
    texture_path: Path
    attributes: dict[str, str]


@dataclass
class Frame:
    """One RGB-D frame. rgb: (H, W, 3) uint8; depth: (H, W) float32 metres along the optical axis,
    NaN = no reading; masks: per object, (H, W) bool of its visible pixels (any part of the box);
    face_masks: per object, visible pixels of its textured face only; K: 3x3; T_world_cam: 4x4
    (OpenCV camera frame: x right, y down, z forward). A colour-only render
    (`sim.world.World.render` with ``depth_and_masks=False``) has depth None, no masks and NaN
    visible fractions."""

    rgb: np.ndarray
    depth: np.ndarray | None
    masks: dict[str, np.ndarray]
    K: np.ndarray
    T_world_cam: np.ndarray
    objects: dict[str, ObjectTruth]
    profile: str
    seed: int
    face_masks: dict[str, np.ndarray] = field(default_factory=dict)
