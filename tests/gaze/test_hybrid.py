"""The shipped eyes (`hri.gaze.shipped_eyes`): the mean of the refined and the learned iris centres
and eye corners, every other landmark the refined one's."""

import dataclasses

import numpy as np
import pytest

from hri.errors import InputError
from hri.gaze import blend_eyes, learned_eyes, refine_eyes, shipped_eyes
from hri.gaze.corners import EYES
from hri.landmarks.face import FaceLandmarks

EYE_ROWS = [k for eye in EYES for k in eye]


def _faces():
    rng = np.random.default_rng(0)
    a = FaceLandmarks(rng.uniform(100, 900, (478, 3)), (1000, 1000))
    b = dataclasses.replace(a, points_px=a.points_px + rng.normal(0, 5, (478, 3)))
    return a, b


def test_blend_moves_only_the_eye_points_the_weight_of_the_way():
    a, b = _faces()
    out = blend_eyes(a, b)
    assert np.allclose(out.points_px[EYE_ROWS, :2], 0.5 * (a.points_px[EYE_ROWS, :2] + b.points_px[EYE_ROWS, :2]))
    rest = np.setdiff1d(np.arange(478), EYE_ROWS)
    assert np.array_equal(out.points_px[rest], a.points_px[rest])
    assert np.array_equal(out.points_px[:, 2], a.points_px[:, 2])
    assert np.allclose(blend_eyes(a, b, 0.0).points_px, a.points_px)
    assert np.allclose(blend_eyes(a, b, 1.0).points_px[EYE_ROWS, :2], b.points_px[EYE_ROWS, :2])


def test_blend_refuses_two_different_faces_and_a_weight_off_zero_to_one():
    a, b = _faces()
    with pytest.raises(InputError, match="differ"):
        blend_eyes(a, dataclasses.replace(b, image_size=(640, 480)))
    with pytest.raises(InputError, match="differ"):
        blend_eyes(a, dataclasses.replace(b, points_px=b.points_px[:468]))
    with pytest.raises(InputError, match="weight"):
        blend_eyes(a, b, 1.5)


def test_shipped_eyes_on_a_photograph_lie_midway_between_the_refined_and_learned_ones():
    from evaluation.suites.gaze.photos import load_photo
    from hri.landmarks.face import FaceMeshLandmarker

    rgb = load_photo("grace_hopper")
    mesh = FaceMeshLandmarker(max_faces=1, static_image_mode=True)
    try:
        face = mesh.detect(rgb)[0]
    finally:
        mesh.close()
    refined, learned, shipped = refine_eyes(face, rgb), learned_eyes(face, rgb), shipped_eyes(face, rgb)
    r, l, s = (np.asarray(f.points_px)[EYE_ROWS, :2] for f in (refined, learned, shipped))
    assert np.abs(r - l).max() > 1.0  # the two disagree on this photograph, so the test can tell them apart
    assert np.allclose(s, 0.5 * (r + l))
