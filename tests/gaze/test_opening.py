"""Eye corners refined on the image: the ends of the opening (white of the eye and iris)."""

import cv2
import numpy as np
import pytest

from hri.errors import InputError
from hri.gaze import refine_corners
from hri.gaze.eye_pixels import eye_reference, opening_mask
from hri.gaze.opening import opening_corners
from hri.landmarks.face import (LEFT_EYE_INNER, LEFT_EYE_OUTER, LEFT_IRIS_CENTER, N_WITH_IRIS, RIGHT_EYE_INNER,
                                RIGHT_EYE_OUTER, RIGHT_IRIS_CENTER, FaceLandmarks)

SKIN, WHITE, IRIS, PUPIL = (200, 150, 120), (235, 232, 228), (92, 56, 26), (10, 10, 10)


def _eye_image(iris_x=(110, 290), size=(400, 200), brow=False):
    """Skin, two white almond openings (corners at x = 60 / 140 and 260 / 340, y = 100), an iris in each."""
    img = np.full((size[1], size[0], 3), SKIN, np.uint8)
    for cx, ix in zip((100, 300), iris_x):
        cv2.ellipse(img, (cx, 100), (40, 12), 0, 0, 360, WHITE, -1)
        mask = np.zeros(img.shape[:2], np.uint8)
        cv2.ellipse(mask, (cx, 100), (40, 12), 0, 0, 360, 1, -1)
        disc = np.zeros_like(mask)
        cv2.circle(disc, (ix, 100), 12, 1, -1)
        img[(disc > 0) & (mask > 0)] = IRIS
        cv2.circle(img, (ix, 100), 4, PUPIL, -1)
        if brow:  # a dark brow above the eye, not connected to it
            cv2.line(img, (cx - 40, 70), (cx + 40, 66), (40, 30, 20), 6)
    return img


def _face(iris_x=(110, 290), corner_error=6.0):
    """FaceLandmarks with lid contours on the openings, irises at `iris_x` and every eye corner
    `corner_error` px off (up and inward)."""
    from hri.gaze.iris import LEFT_EYE_CONTOUR, RIGHT_EYE_CONTOUR

    pts = np.zeros((N_WITH_IRIS, 3))
    for contour, cx in ((RIGHT_EYE_CONTOUR, 100), (LEFT_EYE_CONTOUR, 300)):
        pts[list(contour), :2] = _lids(cx)
    for (a, b, iris), cx, ix in (((RIGHT_EYE_OUTER, RIGHT_EYE_INNER, RIGHT_IRIS_CENTER), 100, iris_x[0]),
                                 ((LEFT_EYE_INNER, LEFT_EYE_OUTER, LEFT_IRIS_CENTER), 300, iris_x[1])):
        pts[a, :2] = (cx - 40 + corner_error, 100 - corner_error)
        pts[b, :2] = (cx + 40 - corner_error, 100 - corner_error)
        pts[iris, :2] = (ix, 100)
    return FaceLandmarks(points_px=pts, image_size=(400, 200))


def _lids(cx=100):
    """(16, 2) lid contour on the almond opening centred at x = cx of `_eye_image`."""
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    return np.c_[cx + 40 * np.cos(t), 100 + 12 * np.sin(t)]


def _mask(img):
    return opening_mask(img, eye_reference(img, _lids(), 80.0))


def test_the_mask_is_the_white_of_the_eye_and_the_iris_not_skin():
    m = _mask(_eye_image())
    assert m[100, 80] and m[100, 110] and m[100, 120]  # white, pupil, iris
    assert not m[20, 20] and not m[100, 200]  # skin


@pytest.mark.parametrize("skin", [(40, 34, 30), (242, 233, 222), (150, 110, 80)])
def test_the_mask_adapts_to_the_skin(skin):
    """Skin darker than any fixed dark threshold, and skin as light and grey as the white of the
    eye (but more yellow), stay skin; the opening stays the opening."""
    img = _eye_image()
    img[np.all(img == SKIN, axis=2)] = skin
    m = _mask(img)
    assert m[100, 80] and m[100, 110] and m[100, 120]
    assert not m[20, 20] and not m[100, 200] and not m[150, 100]


@pytest.mark.parametrize("light", [(0.3, 0.3, 0.3), (1.0, 0.7, 0.4), (0.35, 0.25, 0.15)])
def test_the_mask_is_the_same_in_dim_and_coloured_light(light):
    """A dim, a warm (2700 K-like) and a dim warm light scale the channels: the classes follow."""
    img = _eye_image()
    lit = np.clip(np.round(img * np.array(light)), 0, 255).astype(np.uint8)
    assert np.mean(_mask(lit) != _mask(img)) < 0.01


@pytest.mark.parametrize("iris_x", [(110, 290), (75, 325), (128, 272)])
def test_corners_land_on_the_ends_of_the_opening_wherever_the_iris_is(iris_x):
    img = _eye_image(iris_x, brow=True)
    out = refine_corners(_face(iris_x), img)
    for idx, true in ((RIGHT_EYE_OUTER, (60, 100)), (RIGHT_EYE_INNER, (140, 100)),
                      (LEFT_EYE_INNER, (260, 100)), (LEFT_EYE_OUTER, (340, 100))):
        assert np.linalg.norm(out.points_px[idx, :2] - true) < 1.5, idx


def test_no_opening_around_the_iris_keeps_the_landmarks():
    face = _face()
    out = refine_corners(face, np.full((200, 400, 3), SKIN, np.uint8))
    np.testing.assert_array_equal(out.points_px, face.points_px)
    plain = np.full((200, 400, 3), SKIN, np.uint8)
    assert opening_corners(plain, np.array([100.0, 100.0]), np.array([1.0, 0.0]), 80.0, eye_reference(plain, _lids(), 80.0)) is None


def test_an_opening_that_runs_into_a_white_background_is_not_followed():
    img = _eye_image()
    img[:, 340:] = WHITE  # the face ends at the outer corner of the left eye, a white wall behind
    img[:, 330:340] = WHITE
    face = _face()
    out = refine_corners(face, img)
    np.testing.assert_array_equal(out.points_px[[LEFT_EYE_INNER, LEFT_EYE_OUTER]], face.points_px[[LEFT_EYE_INNER, LEFT_EYE_OUTER]])
    assert np.linalg.norm(out.points_px[RIGHT_EYE_OUTER, :2] - (60, 100)) < 1.5


def test_bad_images_are_reported():
    with pytest.raises(InputError, match="RGB uint8"):
        refine_corners(_face(), np.zeros((200, 400), np.uint8))


def test_a_corner_found_far_from_mediapipes_is_not_believed():
    """An opening that runs on along the axis (the white of the eye leaking onto a lid as light as
    it) ends far beyond MediaPipe's corner: that corner stays MediaPipe's, the other is refined."""
    from hri.gaze.corners import EYES
    from hri.gaze.opening import MAX_CORNER_SHIFT, refine_corners
    from hri.landmarks.face import FaceLandmarks

    rgb = np.full((120, 240, 3), (200, 150, 120), np.uint8)  # skin
    rgb[55:65, 40:200] = (230, 230, 228)  # an opening from x = 40 to 200 ...
    rgb[54:66, 95:105] = (90, 55, 25)  # ... with a brown iris at x = 100
    pts = np.zeros((478, 3))
    (a, b, iris) = EYES[1]
    pts[a, :2], pts[b, :2], pts[iris, :2] = (70.0, 60.0), (130.0, 60.0), (100.0, 60.0)  # MediaPipe: 60 px wide
    face = FaceLandmarks(points_px=pts, image_size=(240, 120))
    assert 30.0 > MAX_CORNER_SHIFT * 60.0  # the opening's end at x = 40 is 30 px from MediaPipe's corner
    out = refine_corners(face, rgb).points_px
    assert out[a, 0] == 70.0  # kept
    assert out[b, 0] == 130.0  # 70 px off: kept
    rgb[55:65, 145:200] = (200, 150, 120)  # the opening now ends at x = 144, 14 px from MediaPipe's
    out = refine_corners(face, rgb).points_px
    assert abs(out[b, 0] - 144.5) < 1.5 and out[a, 0] == 70.0
