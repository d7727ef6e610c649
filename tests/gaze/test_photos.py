"""Real photographs (scikit-image's astronaut, matplotlib's Grace Hopper): both people look into the
camera, so face mesh finds them, the facing classifier says facing and the uncalibrated shipped
gaze method reads mutual gaze."""

import dataclasses

import numpy as np
import pytest

from evaluation.suites.gaze.photos import PHOTOS, load_photo, photo_intrinsics, read_photo


@pytest.fixture(scope="module")
def readers():
    from hri.landmarks.face import FaceMeshLandmarker
    from hri.uoi import FacingClassifier

    mesh = FaceMeshLandmarker(max_faces=2, static_image_mode=True)
    yield mesh.detect, FacingClassifier.load()
    mesh.close()


@pytest.mark.parametrize("name", PHOTOS)
def test_people_looking_into_the_camera_read_as_mutual_gaze(name, readers):
    row = read_photo(load_photo(name), *readers)
    assert row["face_found"] and row["facing"]
    assert row["mutual_gaze"], f"{name}: gaze {row['camera_angle_deg']:.1f} deg from the camera"


def test_a_look_away_is_not_mutual_gaze(readers):
    """With the pupils pushed to one side of each eye opening the same photograph is no longer
    mutual gaze: the method reads the eyes, not only the head."""
    from hri.gaze import camera_angle_deg, shipped_estimator, shipped_eyes
    from hri.gaze.corners import EYES

    rgb = load_photo("grace_hopper")
    face = max(readers[0](rgb), key=lambda f: f.bbox_px[2] - f.bbox_px[0])
    K = photo_intrinsics(rgb.shape[1], rgb.shape[0])
    eyes = shipped_eyes(face, rgb)
    pts = np.array(eyes.points_px)
    for a, b, iris in EYES:  # each pupil moved 35 % of the eye width toward the corner on the image right
        pts[iris, :2] += 0.35 * (pts[b, :2] - pts[a, :2]) * np.sign(pts[b, 0] - pts[a, 0])
    looked = shipped_estimator(K).estimate(dataclasses.replace(eyes, points_px=pts))
    assert camera_angle_deg(looked.origin_cam, looked.direction_cam) > 20.0
