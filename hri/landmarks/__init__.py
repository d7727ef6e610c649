"""Landmarks from images: body keypoints (MediaPipe pose) and face meshes, in pixels.

MediaPipe is imported only when a landmarker is built, so `import hri.landmarks` works without it.
"""

from hri.landmarks.types import BodyKeypoints, Keypoint

__all__ = ["BodyKeypoints", "Keypoint"]
