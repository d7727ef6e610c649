"""Face mesh's `fill_windows`: with fewer faces than max_faces in the whole image, the zoom windows
give the rest (rendered people through the real MediaPipe face mesh)."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
pytest.importorskip("mediapipe")

from evaluation.scenes_shared import FACE_OFFSET_M, match_face  # noqa: E402
from hri.landmarks.face import NOSE_TIP, FaceMeshLandmarker  # noqa: E402

SKIN_I = (0.953, 0.906, 0.859, 1.0)  # development.toml's skin_I, whose farther face MediaPipe misses


@pytest.fixture(scope="module")
def stage():
    from evaluation.suites.uoi import stage as make_stage
    from sim.appearance import PersonAppearance

    st = make_stage(1.85, PersonAppearance(skin_rgba=SKIN_I))
    yield st
    st.close()


def _frame(stage, places):
    from sim.face_motion import FaceScript

    for name, (distance_m, bearing_deg) in places.items():
        stage.people[name].place(distance_m, bearing_deg, 0.0)
    [(frame, truth)] = list(stage.motion.play({n: FaceScript(look="camera") for n in stage.people}, 1, 0))
    return frame, truth


def test_the_farther_of_two_faces_is_found_only_in_the_windows(stage):
    frame, truth = _frame(stage, {"left": (1.0 + FACE_OFFSET_M, -14.0), "right": (1.05 + FACE_OFFSET_M, 12.0)})
    nose = stage.people["right"].truth(frame).points_px["nose_tip"]
    for static in (True, False):
        with FaceMeshLandmarker(max_faces=2, static_image_mode=static) as mesh:
            plain = mesh.detect(frame.rgb)
        assert match_face(plain, truth["left"].head_center_px) is not None
        assert match_face(plain, truth["right"].head_center_px) is None, "the far face is found without the windows"
        with FaceMeshLandmarker(max_faces=2, static_image_mode=static, fill_windows=True) as mesh:
            # video mode takes its turns of windows: the whole grid within three frames
            faces = next(f for f in (mesh.detect(frame.rgb) for _ in range(3)) if len(f) == 2)
        assert len(faces) == 2 and faces[0].center_px[0] < faces[1].center_px[0]  # left to right, no duplicate
        far = match_face(faces, truth["right"].head_center_px)
        assert far is not None and far is faces[1]
        assert np.linalg.norm(far.points_px[NOSE_TIP, :2] - nose) < 6.0  # in the whole image's pixels
        assert far.image_size == (frame.rgb.shape[1], frame.rgb.shape[0])


def test_no_face_in_an_empty_room(stage):
    frame, _ = _frame(stage, {"left": (3.0, 180.0), "right": (3.2, 170.0)})  # both behind the camera
    for static in (True, False):
        with FaceMeshLandmarker(max_faces=2, static_image_mode=static, fill_windows=True) as mesh:
            assert all(mesh.detect(frame.rgb) == [] for _ in range(3))  # every window searched, nothing found
