"""The lips of a face turned away (`hri.landmarks.lips.turned`, `wider_lips`): a speaker turned 40-50 deg
whose tracked mesh reads the mouth nearly shut gets the lips of a static look at the zoom window around it
when that reads the mouth more open."""

import numpy as np
import pytest

from hri.landmarks.face import INNER_LIP_PAIRS, FaceLandmarks
from hri.landmarks import lips
from hri.landmarks.lips import OPEN_MOUTH, TURNED_DEG, eye_yaw_deg, turned, wider_lips

UPPER, LOWER = [u for u, _ in INNER_LIP_PAIRS], [v for _, v in INNER_LIP_PAIRS]


def _face(x0: float, gap_px: float, yaw_deg: float = 0.0) -> FaceLandmarks:
    """A 100 x 100 px square 'face' at x0 whose inner lips are gap_px apart and whose outer eye corners
    (33, 263) lie 40 px apart across the image and as far in depth as a head turned yaw_deg."""
    rng = np.random.default_rng(0)
    points = np.c_[x0 + rng.uniform(0, 100, 478), rng.uniform(0, 100, 478), np.zeros(478)]
    points[LOWER, :2] = points[UPPER, :2] + [0.0, gap_px]
    points[33] = [x0 + 30, 40, 0.0]
    points[263] = [x0 + 70, 40, 40 * np.tan(np.radians(yaw_deg))]
    return FaceLandmarks(points_px=points, image_size=(640, 480))


def test_the_eye_corners_depth_gives_the_yaw():
    for yaw in (0.0, 10.0, 45.0, 60.0):
        assert eye_yaw_deg(_face(0, 1.0, yaw).points_px) == pytest.approx(yaw)
    assert not turned(_face(0, 1.0, TURNED_DEG - 1)) and turned(_face(0, 1.0, TURNED_DEG + 1))


def test_a_turned_face_takes_the_inner_lips_of_the_look_that_reads_its_mouth_most_and_wide_open():
    assert 9 * 3.0 / 40.8 < OPEN_MOUTH < 9 * 8.0 / 40.8  # the RMS radius of 478 points uniform over 100 x 100 px: ~40.8
    face = _face(0, 1.0, 45.0)
    wide, wider, slit, elsewhere = _face(3, 8.0), _face(2, 10.0), _face(3, 3.0), _face(300, 10.0)
    idx = UPPER + LOWER
    for looks, taken in (([[elsewhere, wide]], wide), ([[wide], [wider, elsewhere]], wider), ([[wider], [wide]], wider)):
        out = wider_lips(face, looks, INNER_LIP_PAIRS)
        assert np.array_equal(out.points_px[idx], taken.points_px[idx])
        rest = np.setdiff1d(np.arange(478), idx)
        assert np.array_equal(out.points_px[rest], face.points_px[rest])  # every other point the tracked one's
    assert wider_lips(face, [[slit]], INNER_LIP_PAIRS) is None  # more open, but not wide open: not taken
    assert wider_lips(_face(0, 10.0, 45.0), [[wide]], INNER_LIP_PAIRS) is None  # less open than the tracked look
    assert wider_lips(face, [[elsewhere], []], INNER_LIP_PAIRS) is None  # another face's look is not taken


pytest.importorskip("mediapipe")


def test_a_turned_speaker_reads_speaking_in_the_figure_23_scene(monkeypatch):
    """Development population, uoi suite per_group=full seed 1: glasses_thin_slim_short's scene c:2 (both
    face each other and speak), whose right person is turned 41-42 deg. Without the window's look its
    tracked mouth read 0.03-0.19 open in 3 of the 4 scored frames (jaw 0.44-0.61 of its range) and the
    paper's rule called it silent in all 4; with it the rule is right in all 4."""
    from evaluation.context import Context
    from evaluation.suite import SuiteOptions
    from evaluation.suites.uoi.cases import cases
    from evaluation.suites.uoi.run import run_case

    options = SuiteOptions(seed=1, extra={"population": "populations/development.toml", "per_group": "full"})
    case = next(c for c in cases(options) if c["case_id"] == "glasses_thin_slim_short/scenario:c_face_each_other_both_speak:2")
    rows = {}
    for on in (False, True):
        monkeypatch.setattr(lips, "TURNED_DEG", TURNED_DEG if on else float("inf"))
        ctx = Context(options)
        try:
            rows[on] = run_case(case, ctx)
        finally:
            ctx.close()
    assert rows[False]["right_speaking_right_frames"] == 0
    assert rows[True]["right_speaking_right_frames"] == rows[True]["right_speaking_scored_frames"] == 4
    assert rows[True]["right_motion_speaking_right_frames"] == 4
