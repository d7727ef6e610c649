"""The landmarkers' second look on an enhanced image (`fallback=`): frames where the image as given
yields someone keep exactly that result; otherwise the enhanced image's result, marked. The pose
landmarker's default second look runs for an unsure arm on a dark face only (`fallback_face_below`)."""

from types import MethodType, SimpleNamespace

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks.contrast import Enhancement, lift_shadows
from hri.landmarks.pose import (ARM_INDEX, FACE_INDEX, N_LANDMARKS, PoseLandmarker, PoseLandmarks, arm_confidence,
                                face_box_lightness)


def landmarks(arm_visibility: float) -> PoseLandmarks:
    vis = np.ones(N_LANDMARKS)
    vis[list(ARM_INDEX)] = arm_visibility
    return PoseLandmarks(np.zeros((N_LANDMARKS, 2)), vis, np.ones(N_LANDMARKS, bool), np.zeros((N_LANDMARKS, 3)))


def second_opinion(first, enhanced, below, face_below=None, grey=40):
    """PoseLandmarker's rule with a search that gives `first` on the image as given (uniform
    `grey`) and `enhanced` on the enhanced one; returns (result, images searched)."""
    img = np.full((8, 8, 3), grey, np.uint8)
    seen = []

    def search(im):
        seen.append(im)
        return (first, "full") if im is img else (enhanced, "zoom")

    owner = SimpleNamespace(fallback=Enhancement.parse("gamma:0.5"), fallback_below=below,
                            fallback_face_below=face_below)
    owner._unsure_and_dark = MethodType(PoseLandmarker._unsure_and_dark, owner)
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


def test_pose_second_opinion_needs_a_dark_face():
    unsure, surer = landmarks(0.2), landmarks(0.5)
    (got, how), seen = second_opinion(unsure, surer, 0.6, face_below=80, grey=40)
    assert got is surer and how == "zoom+enhanced" and len(seen) == 2  # dark face: the second look runs
    (got, how), seen = second_opinion(unsure, surer, 0.6, face_below=80, grey=200)
    assert got is unsure and how == "full" and len(seen) == 1  # bright face: nothing else runs
    hidden = landmarks(0.2)
    hidden.image_px[list(FACE_INDEX)] = [-5.0, 3.0]
    (got, _), seen = second_opinion(hidden, surer, 0.6, face_below=80, grey=40)
    assert got is hidden and len(seen) == 1  # no face in the image: no darkness measured, no second look
    (got, _), seen = second_opinion(None, surer, 0.6, face_below=80, grey=200)
    assert got is surer and len(seen) == 2  # nobody found: the second look runs whatever the image


def test_face_lightness_is_the_face_boxes_median_lightness():
    img = np.full((40, 60, 3), 230, np.uint8)
    img[10:20, 20:30] = 30  # a dark face on a bright wall
    lm = landmarks(1.0)
    lm.image_px[list(FACE_INDEX)] = np.array([[20.0, 10.0], [29.0, 19.0]] * 5 + [[24.0, 15.0]])
    dark = face_box_lightness(img, lm)
    img[10:20, 20:30] = 200
    assert dark < 40 < 190 < face_box_lightness(img, lm)
    lm.image_px[0] = [59.0, 39.0]  # one face landmark far off: the box takes the wall in
    assert face_box_lightness(img, lm) > 200
    lm.in_view[list(FACE_INDEX)] = False  # found in a zoom window below the head: the face still counts
    assert face_box_lightness(img, lm) > 200
    lm.image_px[list(FACE_INDEX)] = [70.0, 10.0]  # beside the image
    assert face_box_lightness(img, lm) is None


def test_bad_fallback_options_are_input_errors():
    with pytest.raises(InputError, match="fallback_below"):
        PoseLandmarker(fallback="gamma:0.5", fallback_below=1.5)
    with pytest.raises(InputError, match="KIND:AMOUNT"):
        PoseLandmarker(fallback="gamma")
    with pytest.raises(InputError, match="fallback_face_below"):
        PoseLandmarker(fallback_face_below=0.0)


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
    plain, second = PoseLandmarker(fallback=None), PoseLandmarker(fallback="gamma:0.5", fallback_below=0.0)
    try:
        (a, how_a), (b, how_b) = plain.search_landmarks(rgb), second.search_landmarks(rgb)
        assert how_a == how_b and np.array_equal(a.image_px, b.image_px) and np.array_equal(a.visibility, b.visibility)
        assert second.search_landmarks(np.zeros((120, 160, 3), np.uint8)) == (None, "none")
    finally:
        plain.close()
        second.close()


def test_pose_contrast_takes_any_enhancement_on_every_image():
    rgb = pointing_frame(3.66, "straight", "right", seed=1)
    normalised, plain = PoseLandmarker(contrast="gamma:0.7", fallback=None), PoseLandmarker(fallback=None)
    try:
        (a, how_a), (b, how_b) = normalised.search_landmarks(rgb), plain.search_landmarks(lift_shadows(rgb, 0.7))
        assert how_a == how_b and np.array_equal(a.image_px, b.image_px)
    finally:
        normalised.close()
        plain.close()
    with pytest.raises(InputError, match="contrast"):
        PoseLandmarker(contrast=0.0)


def straight_at_the_camera(group: str | None, hand: str) -> np.ndarray:
    """A frame of the pointing suite at 3.66 m, the person (a development group's, or the default
    mannequin under the scene's lights) pointing straight at the camera with ``hand``."""
    from evaluation.populations import bundled_population, load_population
    from evaluation.suites.pointing import build_world
    from evaluation.suites.pointing.scene import aim_at_person

    g = None if group is None else load_population(bundled_population("development")).group(group)
    world, person = build_world(False, appearance=None if g is None else g.appearance)
    try:
        world.set_lighting(None if g is None else g.lighting)
        aim_at_person(world, person, 3.66, 0.0, 0.0)
        person.set_arm_preset("straight", hand)
        return world.render(seed=1).rgb
    finally:
        world.close()


def test_pose_default_second_look_fires_on_a_dark_face_and_not_on_a_bright_one():
    from hri.pointing import pointing_classifier

    clf = pointing_classifier()
    plain, shipped = PoseLandmarker(fallback=None), PoseLandmarker()
    try:
        # Fitzpatrick VI in the dim warm light: the hand toward the camera is lost as given (both
        # wrists barely visible, the arm drawn hanging), found on the shadow-lifted image
        dark = straight_at_the_camera("skin_VI_dim_warm", "right")
        (a, how_a), (b, how_b) = plain.search_landmarks(dark), shipped.search_landmarks(dark)
        assert face_box_lightness(dark, a) < shipped.fallback_face_below and not how_a.endswith("+enhanced")
        assert not clf.classify(a.body()).pointing
        got = clf.classify(b.body())
        assert how_b.endswith("+enhanced") and (got.pointing, got.hand) == (True, "right")
        # the default mannequin under the scene's lights: its arm is as unsure, its face bright, so
        # the shipped landmarker gives exactly the person of the image as given
        bright = straight_at_the_camera(None, "right")
        (a, how_a), (b, how_b) = plain.search_landmarks(bright), shipped.search_landmarks(bright)
        assert arm_confidence(a) < shipped.fallback_below
        assert face_box_lightness(bright, a) >= shipped.fallback_face_below
        assert how_a == how_b and np.array_equal(a.image_px, b.image_px) and np.array_equal(a.visibility, b.visibility)
    finally:
        plain.close()
        shipped.close()
