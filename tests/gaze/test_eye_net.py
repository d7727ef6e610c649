"""The learned eye landmarks (`hri.gaze.eye_net`): shipped weights, crop geometry, bad input,
determinism, and real renders of development-population faces through real MediaPipe."""

import os
from contextlib import closing

os.environ.setdefault("MUJOCO_GL", "egl")

import dataclasses  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import torch  # noqa: E402

from hri.errors import InputError  # noqa: E402
from hri.gaze import learned_eyes  # noqa: E402
from hri.gaze.corners import EYES  # noqa: E402
from hri.gaze.eye_net import CROP_SIZE, WEIGHTS, crop_affine, eye_crops, load_net, predict_crops  # noqa: E402
from hri.landmarks.face import FaceLandmarks  # noqa: E402

# Two gaze-suite cases of the development population at validation seed 1 (never a training seed,
# >= 100): a light face in default light and a dark face in side light.
GROUPS = ("skin_II", "skin_VI_side")
# The learned eyes' error on these frames (worse eye of the two), with the shipped weights: pupils
# 1.9 / 2.3 px, corners 0.7 / 2.8 px (MediaPipe's: pupils 2.7 / 12.8, corners 4.5 / 18.0).
MAX_PUPIL_PX = MAX_CORNER_PX = 5.0


def _face(width_px=40.0, centre=(600.0, 400.0), size=(1280, 720)) -> FaceLandmarks:
    """A face whose eye corners and iris centres alone are set: two eyes 2.5 widths apart."""
    pts = np.zeros((478, 3))
    cx, cy = centre
    for (a, b, iris), dx in zip(EYES, (1.25 * width_px, -1.25 * width_px)):  # the person's left eye on the image's right
        pts[a, :2], pts[b, :2], pts[iris, :2] = (cx + dx + 0.5 * width_px, cy), (cx + dx - 0.5 * width_px, cy), (cx + dx, cy)
    return FaceLandmarks(points_px=pts, image_size=size)


def test_weights_load_as_plain_tensors_and_are_small():
    state = torch.load(WEIGHTS, map_location="cpu", weights_only=True)
    assert state and all(isinstance(v, torch.Tensor) for v in state.values())
    assert WEIGHTS.stat().st_size < 1_000_000
    assert not load_net().training


def test_weights_that_are_not_an_eye_net_are_an_input_error(tmp_path):
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a torch file")
    wrong = tmp_path / "wrong.pt"
    torch.save({"conv.weight": torch.zeros(3, 3)}, wrong)
    for path, what in ((garbage, "garbage.pt"), (wrong, "wrong.pt"), (tmp_path / "none.pt", "no weights")):
        with pytest.raises(InputError, match=what):
            load_net(str(path))


def test_crop_is_centred_on_the_eye_and_mirrors_the_right_eye():
    face = _face()
    for eye, (a, b, _) in enumerate(EYES):
        A = crop_affine(face, eye)
        pa, pb = (A @ np.append(face.points_px[i, :2], 1.0) for i in (a, b))
        np.testing.assert_allclose(0.5 * (pa + pb), np.array(CROP_SIZE) / 2.0, atol=1e-9)
        inner, outer = (pb, pa) if eye == 0 else (pa, pb)  # the inner corner on the crop's left for both eyes
        assert inner[0] < outer[0]
        assert abs(outer[0] - inner[0]) == pytest.approx(CROP_SIZE[0] / 2.5)


def test_predictions_lie_inside_the_crop_and_repeat_exactly():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, size=(720, 1280, 3), dtype=np.uint8)
    crops, _ = eye_crops(_face(), rgb)
    first, second = predict_crops(crops), predict_crops(crops)
    np.testing.assert_array_equal(first, second)
    assert first.shape == (2, 3, 2)
    assert np.all(first >= 0) and np.all(first[..., 0] <= CROP_SIZE[0]) and np.all(first[..., 1] <= CROP_SIZE[1])


def test_an_eye_outside_the_image_is_refused():
    rgb = np.zeros((720, 1280, 3), np.uint8)
    with pytest.raises(InputError, match="outside the 1280x720 image"):
        learned_eyes(_face(centre=(1400.0, 400.0)), rgb)
    with pytest.raises(InputError, match="mesh corners are"):
        learned_eyes(_face(width_px=1.0), rgb)
    with pytest.raises(InputError, match="RGB uint8"):
        learned_eyes(_face(), rgb.astype(np.float32))
    with pytest.raises(InputError, match="found on a"):
        learned_eyes(dataclasses.replace(_face(), image_size=(640, 480)), rgb)


@pytest.fixture(scope="module")
def rendered_eyes():
    """[(face, rgb, true (6, 2) pupils and corners)]: the look at the camera of one gaze-suite case
    per GROUPS group (development population, seed 1), read by the suite's face mesh."""
    from evaluation.context import Context
    from evaluation.scenes_shared import match_face
    from evaluation.suite import SuiteOptions
    from evaluation.suites.gaze import cases, run
    from evaluation.suites.gaze.eye_data import POPULATION
    from sim.face_motion import FaceScript

    options = SuiteOptions(seed=1, extra={"population": str(POPULATION)})
    out = []
    with closing(Context(options)) as ctx:
        for group in GROUPS:
            case = next(c for c in cases.cases(options) if c["population_group"] == group and c["band"] == "near")
            world, person, motion, *_ = run._place(case, ctx)
            cam = world.T_world_cam()[:3, 3]
            frame, truth = next(motion.play({"user": FaceScript(look="camera", gaze=cam)}, 1, case["seed"]))
            face = match_face(run.find_faces(frame.rgb, ctx), truth["user"].head_center_px)
            assert face is not None, group
            out.append((face, frame.rgb, run._true_eyes(person, frame, run.person_height(case.get("appearance") or {}))))
    return out


def test_learned_pupils_lie_near_the_true_ones_on_rendered_faces(rendered_eyes):
    from evaluation.suites.gaze.run import _eye_errors

    for (face, rgb, truth), group in zip(rendered_eyes, GROUPS):
        pupil_px, corner_px = _eye_errors(learned_eyes(face, rgb), truth)
        mesh_pupil_px, mesh_corner_px = _eye_errors(face, truth)
        assert pupil_px < min(MAX_PUPIL_PX, mesh_pupil_px), (group, pupil_px, mesh_pupil_px)
        assert corner_px < min(MAX_CORNER_PX, mesh_corner_px), (group, corner_px, mesh_corner_px)
