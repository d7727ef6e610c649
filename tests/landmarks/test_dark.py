"""A dark face's second look (`hri.landmarks.dark`, `FaceMeshLandmarker(dark_relook=True)`): a dark
face in a dim room is searched again on the shadow-lifted image; in video mode the choice carries to
the next frames while the face stays dark."""

from types import SimpleNamespace

import numpy as np
import pytest

from hri.landmarks.contrast import Enhancement
from hri.landmarks.dark import BRIGHT_SURROUND_L, DARK_FACE_L, LIFT_GAMMA, dark_face_enhancement, face_lightness
from hri.landmarks.face import FaceMeshLandmarker


def grey_to_l(level: float) -> int:
    """The grey whose OpenCV CIELAB L is nearest `level`."""
    import cv2

    greys = np.arange(256, dtype=np.uint8).reshape(1, 256, 1).repeat(3, axis=2)
    return int(np.argmin(np.abs(cv2.cvtColor(greys, cv2.COLOR_RGB2LAB)[0, :, 0].astype(float) - level)))


def scene(face_l: float, surround_l: float):
    """A 120 x 160 image: a 30 x 30 'face' of lightness face_l at (60, 40) on a surround_l
    background, and the face's mesh as a grid of points over it."""
    rgb = np.full((120, 160, 3), grey_to_l(surround_l), np.uint8)
    rgb[40:70, 60:90] = grey_to_l(face_l)
    gx, gy = np.meshgrid(np.linspace(61, 88, 26), np.linspace(41, 68, 18))
    mesh = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    return rgb, SimpleNamespace(mesh=mesh)


def test_face_and_surround_lightness():
    import cv2

    rgb, face = scene(30, 180)
    lightness = cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB)[..., 0]
    f, s = face_lightness(lightness, face.mesh[:, :2])
    assert abs(f - 30) < 2 and abs(s - 180) < 2


def test_only_a_dark_face_in_a_dim_room_gets_the_shadow_lift():
    rgb, face = scene(DARK_FACE_L + 40, 170)
    assert dark_face_enhancement(rgb, []) is None  # nobody
    assert dark_face_enhancement(rgb, [face]) is None  # a light face: no second look
    rgb, face = scene(DARK_FACE_L - 10, BRIGHT_SURROUND_L - 30)
    assert dark_face_enhancement(rgb, [face]) == Enhancement("gamma", LIFT_GAMMA)  # dark in a dim room
    light = SimpleNamespace(mesh=face.mesh + [-50, 0, 0])  # on the background: light
    assert dark_face_enhancement(rgb, [light, face]) == Enhancement("gamma", LIFT_GAMMA)  # one dark face is enough
    rgb, face = scene(DARK_FACE_L - 10, BRIGHT_SURROUND_L + 40)
    assert dark_face_enhancement(rgb, [face]) is None  # dark before a bright window: as given


pytest.importorskip("mediapipe")


def test_a_light_face_is_bit_for_bit_the_same_with_dark_relook():
    from evaluation.suites.gaze.photos import load_photo

    rgb = load_photo("grace_hopper")
    with FaceMeshLandmarker(max_faces=2) as plain, FaceMeshLandmarker(max_faces=2, dark_relook=True) as relook:
        a, b = plain.detect(rgb), relook.detect(rgb)
        assert dark_face_enhancement(rgb, a) is None
        assert len(a) == len(b) == 1 and not b[0].enhanced
        assert np.array_equal(a[0].points_px, b[0].points_px)


def test_a_dark_face_in_a_dim_room_is_found_on_the_lifted_image():
    from evaluation.suites.gaze.photos import load_photo

    dim = (load_photo("grace_hopper").astype(np.float64) * 0.25).astype(np.uint8)  # the photograph in a dim room
    with FaceMeshLandmarker(max_faces=2) as plain, FaceMeshLandmarker(max_faces=2, dark_relook=True) as relook:
        a, b = plain.detect(dim), relook.detect(dim)
        assert len(a) == 1 and dark_face_enhancement(dim, a) == Enhancement("gamma", LIFT_GAMMA)
        assert len(b) == 1 and b[0].enhanced and not a[0].enhanced
        lifted = plain.detect(Enhancement("gamma", LIFT_GAMMA).apply(dim))
        assert np.array_equal(b[0].points_px, lifted[0].points_px)  # static mode: the lifted image's own landmarks


def test_video_mode_keeps_the_lift_while_the_face_stays_dark():
    from evaluation.suites.gaze.photos import load_photo

    rgb = load_photo("grace_hopper")
    dim = (rgb.astype(np.float64) * 0.25).astype(np.uint8)
    with FaceMeshLandmarker(max_faces=2, static_image_mode=False, dark_relook=True) as video:
        flags = [[f.enhanced for f in video.detect(img)] for img in (dim, dim, rgb, rgb, dim)]
    assert flags == [[True], [True], [False], [False], [True]]
