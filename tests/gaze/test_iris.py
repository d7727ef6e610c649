"""Iris refinement: the pupil blob enclosed by iris colour, else the darkest pupil-sized disc, inside the lid contour."""

import cv2
import numpy as np
import pytest

from hri.errors import InputError
from hri.gaze import refine_iris
from hri.gaze.eye_pixels import eye_reference
from hri.gaze.iris import LEFT_EYE_CONTOUR, RING_SCALE, RIGHT_EYE_CONTOUR, darkest_disc, pupil_blob, pupil_contrast
from hri.landmarks.face import LEFT_IRIS_CENTER, N_WITH_IRIS, RIGHT_IRIS_CENTER, FaceLandmarks


def _eye_image(iris_centres, radius=9, size=(400, 200)):
    """Skin-grey image, two white almond openings, a dark iris in each at `iris_centres`."""
    img = np.full((size[1], size[0], 3), 170, np.uint8)
    for cx in (100, 300):
        cv2.ellipse(img, (cx, 100), (40, 16), 0, 0, 360, (235, 235, 235), -1)
    for c in iris_centres:
        cv2.circle(img, tuple(int(v) for v in c), radius, (60, 40, 30), -1)
    return img


def _face(iris_guess, radius=9):
    """FaceLandmarks with lid contours on the two openings and iris landmarks at `iris_guess`."""
    pts = np.zeros((N_WITH_IRIS, 3))
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    for contour, cx in ((RIGHT_EYE_CONTOUR, 100), (LEFT_EYE_CONTOUR, 300)):
        pts[list(contour), 0] = cx + 40 * np.cos(t)
        pts[list(contour), 1] = 100 + 16 * np.sin(t)
    for centre, g in zip((RIGHT_IRIS_CENTER, LEFT_IRIS_CENTER), iris_guess):
        pts[centre, :2] = g
        pts[centre + 1 : centre + 5, :2] = np.asarray(g) + radius * np.array([[1, 0], [0, 1], [-1, 0], [0, -1]])
    return FaceLandmarks(points_px=pts, image_size=(400, 200))


def test_iris_moves_to_the_dark_disc():
    true = [(118.0, 104.0), (283.0, 97.0)]
    face = _face([(100.0, 100.0), (300.0, 100.0)])  # landmarks left in the middle of the eyes
    out = refine_iris(face, _eye_image(true))
    assert np.linalg.norm(out.points_px[RIGHT_IRIS_CENTER, :2] - true[0]) < 1.0
    assert np.linalg.norm(out.points_px[LEFT_IRIS_CENTER, :2] - true[1]) < 1.0
    # only the two centres change, and the input is not modified
    changed = np.flatnonzero(np.any(out.points_px != face.points_px, axis=1))
    assert set(changed) <= {RIGHT_IRIS_CENTER, LEFT_IRIS_CENTER}
    assert face.points_px[RIGHT_IRIS_CENTER, 0] == 100.0


def test_darkest_disc_is_sub_pixel():
    img = np.full((60, 60), 200.0, np.float32)
    yy, xx = np.mgrid[:60, :60]
    img[(xx - 30.5) ** 2 + (yy - 28.0) ** 2 <= 36] = 20.0
    contour = np.array([[15, 15], [45, 15], [45, 45], [15, 45]], float)
    assert darkest_disc(img, contour, 6.0) == pytest.approx([30.5, 28.0], abs=0.3)


def _lashed_eye(pupil, lash_value=0):
    """One eye: a white almond opening, a lash line along its top (thicker than the pupil and at
    least as dark) and a brown iris with a black limbus and a smaller, dimmer black pupil at `pupil`."""
    img = _eye_image([(300.0, 100.0)])  # the other eye, plain
    cv2.ellipse(img, (100, 100), (40, 16), 0, 0, 360, (235, 235, 235), -1)
    cv2.ellipse(img, (100, 100), (40, 16), 0, 180, 360, (lash_value,) * 3, 7)  # the upper half of the outline
    cv2.circle(img, (104, 99), 13, (16, 10, 5), -1)  # limbus
    cv2.circle(img, (104, 99), 11, (120, 60, 20), -1)  # iris
    yy, xx = np.mgrid[:200, :400]
    img[(xx - pupil[0]) ** 2 + (yy - pupil[1]) ** 2 <= 3.2**2] = 10
    return img


def test_pupil_blob_finds_the_pupil_beside_a_darker_lash_line():
    pupil = (105.0, 101.0)
    img = _lashed_eye(pupil)
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    lids = np.c_[100 + 40 * np.cos(t), 100 + 16 * np.sin(t)]
    gray = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
    disc = darkest_disc(gray, lids, 3.0)
    assert np.linalg.norm(disc - pupil) > 5.0  # the darkest disc alone lands on the lash line
    assert pupil_blob(img, lids, disc, 5.0, eye_reference(img, lids, 80.0)) == pytest.approx(pupil, abs=0.3)
    face = _face([(100.0, 100.0), (300.0, 100.0)], radius=10)
    out = refine_iris(face, img)
    assert out.points_px[RIGHT_IRIS_CENTER, :2] == pytest.approx(pupil, abs=0.3)


def test_no_pupil_blob_without_an_iris():
    """A grey dark disc (no iris colour around it) is no pupil blob; refine_iris keeps the darkest disc."""
    img = _eye_image([(118.0, 104.0), (283.0, 97.0)])
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    lids = np.c_[100 + 40 * np.cos(t), 100 + 16 * np.sin(t)]
    assert pupil_blob(img, lids, np.array([118.0, 104.0]), 5.0, eye_reference(img, lids, 80.0)) is None


def test_bad_images_are_reported():
    face = _face([(100.0, 100.0), (300.0, 100.0)])
    with pytest.raises(InputError, match="RGB uint8"):
        refine_iris(face, np.zeros((200, 400), np.uint8))
    with pytest.raises(InputError, match="landmarks are of a"):
        refine_iris(face, np.zeros((100, 400, 3), np.uint8))


def test_an_eye_too_small_to_resolve_its_pupil_keeps_mediapipes_centre():
    from hri.gaze.iris import MIN_IRIS_RADIUS_PX

    true = [(110.0, 100.0), (290.0, 100.0)]
    guess = [(104.0, 100.0), (296.0, 100.0)]
    small = refine_iris(_face(guess, radius=MIN_IRIS_RADIUS_PX - 1), _eye_image(true, radius=4))
    assert np.allclose(small.points_px[[RIGHT_IRIS_CENTER, LEFT_IRIS_CENTER], :2], guess)
    large = refine_iris(_face(guess, radius=MIN_IRIS_RADIUS_PX + 1), _eye_image(true, radius=6))
    assert np.linalg.norm(large.points_px[RIGHT_IRIS_CENTER, :2] - true[0]) < 1.0


def test_pupil_contrast_reads_the_ring_and_disc_of_the_whole_image():
    """Ring mean less disc mean over every pixel of the image, centres anywhere (also off the image)."""
    rng = np.random.default_rng(3)
    gray = rng.integers(0, 256, (90, 160), dtype=np.uint8)
    x, y = np.meshgrid(np.arange(160), np.arange(90), sparse=True)
    cases = [((80.3, 45.6), 4.2), ((1.5, 88.0), 6.0), ((159.9, 0.2), 2.7), ((-8.0, 40.0), 5.0), ((300.0, 40.0), 5.0)]
    for centre, r in cases:
        d = np.hypot(x - centre[0], y - centre[1])
        disc, ring = d <= r, (d >= RING_SCALE[0] * r) & (d <= RING_SCALE[1] * r)
        expected = gray[ring].mean() - gray[disc].mean() if disc.any() and ring.any() else -np.inf
        assert pupil_contrast(gray, np.array(centre), r) == expected
    assert pupil_contrast(gray, np.array([np.nan, 3.0]), 4.0) == -np.inf
