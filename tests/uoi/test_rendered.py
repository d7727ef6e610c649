"""A rendered mannequin through the real MediaPipe face mesh, and the shipped facing model."""

import os
import zipfile

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from hri.uoi import FacingClassifier, SpeakingDetector, UserOfInterest, lip_distance  # noqa: E402
from hri.uoi.facing import DEFAULT_MODEL  # noqa: E402
from sim.builders.person import PUPIL_X  # noqa: E402


@pytest.fixture(scope="module")
def stage():
    from evaluation.suites.uoi import stage as make_stage

    st = make_stage(1.85)
    st.people["right"].place(3.0, 180.0, 0.0)
    return st


@pytest.fixture(scope="module")
def mesh():
    from hri.landmarks.face import FaceMeshLandmarker

    with FaceMeshLandmarker(max_faces=2) as m:
        yield m


def _play(stage, n, seed, **script):
    from sim.face_motion import FaceScript

    return list(stage.motion.play({"left": FaceScript(**script)}, n, seed))


def test_rendered_face_through_real_face_mesh(stage, mesh):
    stage.people["left"].place(0.8, 5.0, 0.0)
    cam = stage.world.T_world_cam()[:3, 3]
    [(frame, truth)] = _play(stage, 1, 0, gaze=cam)
    faces = mesh.detect(frame.rgb)
    assert len(faces) == 1
    face = faces[0]
    assert face.points_px.shape == (478, 3)
    gt = stage.people["left"].truth(frame)
    # MediaPipe's nose tip and iris centres land on the painted ones
    assert np.linalg.norm(face.points_px[1, :2] - gt.points_px["nose_tip"]) < 6.0
    for side, idx in (("left", 473), ("right", 468)):
        pupil = gt.points_cam[f"{side}_eye"] + PUPIL_X * stage.people["left"].scale * gt.eye_dirs_cam[side]
        uv = frame.K @ pupil
        assert np.linalg.norm(face.points_px[idx, :2] - uv[:2] / uv[2]) < 4.0
    assert truth["left"].facing and truth["left"].facing_angle_deg < 5.0


def test_shipped_theta_s_splits_an_open_from_a_closed_jaw_facing_and_turned(stage, mesh):
    theta = SpeakingDetector().theta_s
    for yaw in (0.0, 40.0):
        closed, opened = [], []
        for d in (0.5, 0.8, 1.0):
            stage.people["left"].place(d, 0.0, 0.0)
            _play(stage, 1, 1, head_jitter_deg=0.0, yaw_deg=yaw)
            for jaw, out in ((0.0, closed), (0.35, opened)):
                stage.people["left"].set_jaw(jaw)
                out.append(lip_distance(mesh.detect(stage.world.render(noise=False).rgb)[0].points_px))
        assert max(closed) < theta < min(opened), (yaw, closed, opened)


def test_shipped_facing_model_on_rendered_sequences(stage, mesh):
    model = FacingClassifier.load()
    stage.people["left"].place(0.85, -5.0, 0.0)
    out = {}
    for yaw, label in ((0.0, True), (45.0, False)):
        seq = [mesh.detect(f.rgb)[0].mesh for f, _ in _play(stage, model.n_frames, 2, yaw_deg=yaw)]
        out[label] = bool(model.predict(np.stack(seq)[None])[0])
    assert out == {True: True, False: False}


def test_user_of_interest_needs_facing_and_speaking(stage, mesh):
    stage.people["left"].place(0.8, 0.0, 0.0)
    states = {}
    for speaking, yaw in ((True, 0.0), (False, 0.0), (True, 45.0)):
        uoi = UserOfInterest()
        for frame, _ in _play(stage, 14, 3, speaking=speaking, yaw_deg=yaw):
            found = uoi.update(mesh.detect(frame.rgb))
        states[(speaking, yaw)] = found[0].is_user_of_interest if found else False
    assert states == {(True, 0.0): True, (False, 0.0): False, (True, 45.0): False}


def test_shipped_model_file_is_safe_to_load():
    with zipfile.ZipFile(DEFAULT_MODEL) as z:
        names = z.namelist()
    assert "schema.json" in names
    assert all(n.endswith((".json", ".npy")) for n in names), names  # no pickled members
    model = FacingClassifier.load()
    assert model.n_frames >= 1 and model.n_components >= 1
