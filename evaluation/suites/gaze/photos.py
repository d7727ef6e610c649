"""Real photographs as a sanity check: people who look into the camera must read as mutual gaze.

The photographs of people that installed packages ship: scikit-image's astronaut (Eileen Collins,
`skimage.data.astronaut()`) and matplotlib's sample portrait of Grace Hopper
(`matplotlib.cbook.get_sample_data("grace_hopper.jpg")`); both look into the camera. Each goes
through face mesh, the facing classifier (`hri.uoi.FacingClassifier.load()` on a sequence of the
same still repeated) and the shipped gaze method uncalibrated (`hri.gaze.shipped_estimator(K)`,
no look at the camera to calibrate on), with K of an assumed camera (`photo_intrinsics`).
"""

from __future__ import annotations

import numpy as np

PHOTOS = ("astronaut", "grace_hopper")
# The photographs' cameras are unknown: a portrait lens of this horizontal field of view is assumed
# (the principal point at the image centre, square pixels).
ASSUMED_HFOV_DEG = 40.0  # the report states it


def load_photo(name: str) -> np.ndarray:
    """(H, W, 3) RGB uint8 of one of PHOTOS."""
    if name == "astronaut":
        from skimage import data

        return np.ascontiguousarray(data.astronaut()[..., :3])
    if name == "grace_hopper":
        from matplotlib import cbook
        from PIL import Image

        with cbook.get_sample_data("grace_hopper.jpg") as f:
            return np.asarray(Image.open(f).convert("RGB"))
    raise ValueError(f"unknown photo {name!r}; photos: {', '.join(PHOTOS)}")


def photo_intrinsics(width: int, height: int, hfov_deg: float = ASSUMED_HFOV_DEG) -> np.ndarray:
    """3x3 K of a pinhole camera of horizontal field of view `hfov_deg` for a width x height image."""
    f = 0.5 * width / np.tan(np.radians(0.5 * hfov_deg))
    return np.array([[f, 0.0, 0.5 * width], [0.0, f, 0.5 * height], [0.0, 0.0, 1.0]])


def read_photo(rgb: np.ndarray, find_faces, facing) -> dict:
    """Face landmarks (``find_faces(rgb) -> list[FaceLandmarks]``), facing and uncalibrated shipped
    gaze on one photograph (`hri.gaze.shipped_eyes`): a result row (`refined_*`, `learned_*`: the
    same on `hri.gaze.refine_eyes` and `hri.gaze.learned_eyes` alone)."""
    from hri.gaze import blend_eyes, camera_angle_deg, learned_eyes, looks_at_camera, refine_eyes, shipped_estimator

    faces = find_faces(rgb)
    row = {"face_found": bool(faces), "facing": None, **{f"{pre}{k}": v for pre in ("", "refined_", "learned_")
                                                        for k, v in (("camera_angle_deg", None), ("mutual_gaze", False))}}
    if not faces:
        return row
    face = max(faces, key=lambda f: (f.bbox_px[2] - f.bbox_px[0]))
    row["facing"] = bool(facing.predict(np.stack([face.mesh] * facing.n_frames))[0])
    K = photo_intrinsics(rgb.shape[1], rgb.shape[0])
    refined, learned = refine_eyes(face, rgb), learned_eyes(face, rgb)
    for pre, eyes in (("", blend_eyes(refined, learned, mesh=face)), ("refined_", refined), ("learned_", learned)):
        g = shipped_estimator(K).estimate(eyes)
        row[pre + "camera_angle_deg"] = camera_angle_deg(g.origin_cam, g.direction_cam)
        row[pre + "mutual_gaze"] = bool(looks_at_camera(g.origin_cam, g.direction_cam))
    return row
