"""Rendered faces through real MediaPipe face mesh: the zoom retry finds a small face in a full-HD
frame, and the refined iris centres lie nearer the true pupils than MediaPipe's."""

import os
from contextlib import closing

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from evaluation.context import Context  # noqa: E402
from evaluation.suite import SuiteOptions  # noqa: E402
from evaluation.suites import fusion  # noqa: E402
from hri.gaze import refine_iris  # noqa: E402
from hri.landmarks.face import LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER, FaceMeshLandmarker  # noqa: E402
from sim.camera import project  # noqa: E402
from sim.builders.person import PUPIL_X  # noqa: E402


@pytest.fixture(scope="module")
def looking_down_frame():
    """The fusion suite's gaze layout (C920, 1920x1080): the user 1.25 m away turns the head 70 %
    of the way to the red book and looks at it."""
    with closing(Context(SuiteOptions())) as ctx:
        world, person = fusion.e2e_world("gaze", ctx, {})
        yield _looking_down(world, person)


def _looking_down(world, person):
    person.set_arm_preset("not_pointing")
    frame0 = world.render(seed=0, noise=False)
    cam = frame0.T_world_cam[:3, 3]
    target = (frame0.T_world_cam @ frame0.objects["red_book"].T_cam_obj)[:3, 3]
    person.look_at(cam + 0.7 * (target - cam), head=True)
    person.look_at(target)
    frame = world.render(seed=0)
    return frame, person.truth(frame)


def test_zoom_retry_finds_the_small_face(looking_down_frame):
    frame, _ = looking_down_frame
    with FaceMeshLandmarker(max_faces=1, zoom_retry=False) as mesh:
        assert mesh.detect(frame.rgb) == []  # the face is ~8 % of the image width: too small whole
    with FaceMeshLandmarker(max_faces=1) as mesh:
        faces = mesh.detect(frame.rgb)
    assert len(faces) == 1 and faces[0].image_size == (1920, 1080)
    _, truth = looking_down_frame
    assert np.linalg.norm(faces[0].center_px - truth.points_px["head_centre"]) < 60


def test_refined_iris_is_nearer_the_true_pupils(looking_down_frame):
    frame, truth = looking_down_frame
    with FaceMeshLandmarker(max_faces=1) as mesh:
        face = mesh.detect(frame.rgb)[0]
    refined = refine_iris(face, frame.rgb)
    for side, idx in (("left", LEFT_IRIS_CENTER), ("right", RIGHT_IRIS_CENTER)):
        pupil = project(frame.K, truth.points_cam[f"{side}_eye"] + PUPIL_X * truth.eye_dirs_cam[side])
        raw_err = np.linalg.norm(face.points_px[idx, :2] - pupil)
        refined_err = np.linalg.norm(refined.points_px[idx, :2] - pupil)
        assert refined_err < raw_err, (side, raw_err, refined_err)
