"""The landmarkers' second look on an enhanced image (`fallback=`): frames where the image as given
yields someone keep exactly that result; otherwise the enhanced image's result, marked."""

from types import SimpleNamespace

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks.contrast import Enhancement, lift_shadows
from hri.landmarks.pose import ARM_INDEX, N_LANDMARKS, PoseLandmarker, PoseLandmarks


def landmarks(arm_visibility: float) -> PoseLandmarks:
    vis = np.ones(N_LANDMARKS)
    vis[list(ARM_INDEX)] = arm_visibility
    return PoseLandmarks(np.zeros((N_LANDMARKS, 2)), vis, np.ones(N_LANDMARKS, bool), np.zeros((N_LANDMARKS, 3)))


def second_opinion(first, enhanced, below):
    """PoseLandmarker's rule with a search that gives `first` on the image as given and
    `enhanced` on the enhanced one; returns (result, images searched)."""
    img = np.full((8, 8, 3), 40, np.uint8)
    seen = []

    def search(im):
        seen.append(im)
        return (first, "full") if im is img else (enhanced, "zoom")

    owner = SimpleNamespace(fallback=Enhancement.parse("gamma:0.5"), fallback_below=below)
    return PoseLandmarker._second_opinion(owner, search, img), seen


def test_pose_second_opinion_rule():
    sure, unsure, surer = landmarks(0.9), landmarks(0.2), landmarks(0.5)
    (got, how), seen = second_opinion(sure, surer, 0.6)
    assert got is sure and how == "full" and len(seen) == 1  # sure enough: nothing else runs
    (got, how), seen = second_opinion(unsure, surer, 0.6)
    assert got is surer and how == "zoom+enhanced" and len(seen) == 2
    assert np.array_equal(seen[1], lift_shadows(seen[0], 0.5))
    (got, how), _ = second_opinion(surer, unsure, 0.6)
    assert got is surer and how == "full"  # the enhanced person is less sure: the first is kept
    (got, how), _ = second_opinion(None, unsure, 0.0)
    assert got is unsure and how == "zoom+enhanced"  # nobody found: any person of the second look
    (got, how), seen = second_opinion(unsure, surer, 0.0)
    assert got is unsure and len(seen) == 1  # below 0: only when nobody is found
    (got, how), _ = second_opinion(None, None, 0.6)
    assert got is None and how == "full"


def test_bad_fallback_options_are_input_errors():
    with pytest.raises(InputError, match="fallback_below"):
        PoseLandmarker(fallback="gamma:0.5", fallback_below=1.5)
    with pytest.raises(InputError, match="KIND:AMOUNT"):
        PoseLandmarker(fallback="gamma")


pytest.importorskip("mediapipe")


def test_face_found_as_given_is_bit_for_bit_the_same_with_the_fallback():
    from evaluation.suites.gaze.photos import load_photo
    from hri.landmarks.face import FaceMeshLandmarker

    rgb = load_photo("grace_hopper")
    with FaceMeshLandmarker(max_faces=2) as plain, FaceMeshLandmarker(max_faces=2, fallback="gamma:0.5") as second:
        a, b = plain.detect(rgb), second.detect(rgb)
        assert len(a) == len(b) == 1 and not b[0].enhanced
        assert np.array_equal(a[0].points_px, b[0].points_px)
        assert second.detect(np.zeros((120, 160, 3), np.uint8)) == []


def pointing_frame(distance_m: float, preset: str, hand: str, seed: int) -> np.ndarray:
    """An RGB frame of the pointing suite's person at ``distance_m`` with one arm in ``preset``."""
    from evaluation.suites.pointing import build_world

    world, person = build_world(False)
    try:
        person.place(distance_m)
        person.set_arm_preset(preset, hand)
        return world.render(seed=seed).rgb
    finally:
        world.close()


def test_pose_found_as_given_is_bit_for_bit_the_same_with_the_fallback():
    rgb = pointing_frame(2.44, "extended_outward", "left", seed=2)
    plain, second = PoseLandmarker(), PoseLandmarker(fallback="gamma:0.5")
    try:
        (a, how_a), (b, how_b) = plain.search_landmarks(rgb), second.search_landmarks(rgb)
        assert how_a == how_b and np.array_equal(a.image_px, b.image_px) and np.array_equal(a.visibility, b.visibility)
        assert second.search_landmarks(np.zeros((120, 160, 3), np.uint8)) == (None, "none")
    finally:
        plain.close()
        second.close()


def test_pose_contrast_takes_any_enhancement_on_every_image():
    rgb = pointing_frame(3.66, "straight", "right", seed=1)
    normalised, plain = PoseLandmarker(contrast="gamma:0.7"), PoseLandmarker()
    try:
        (a, how_a), (b, how_b) = normalised.search_landmarks(rgb), plain.search_landmarks(lift_shadows(rgb, 0.7))
        assert how_a == how_b and np.array_equal(a.image_px, b.image_px)
    finally:
        normalised.close()
        plain.close()
    with pytest.raises(InputError, match="contrast"):
        PoseLandmarker(contrast=0.0)
