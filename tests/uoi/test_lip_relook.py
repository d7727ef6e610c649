"""The lips' second look (`FaceMeshLandmarker(lip_relook=True)`, `hri.landmarks.lips`): a silent face
whose lips rest slightly parted must not read open in one frame and shut in the next."""

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks.face import INNER_LIP_PAIRS, FaceLandmarks
from hri.landmarks.lips import OPEN_MOUTH, closer_lips

UPPER, LOWER = [u for u, _ in INNER_LIP_PAIRS], [v for _, v in INNER_LIP_PAIRS]


def _face(x0: float, gap_px: float) -> FaceLandmarks:
    """A 100 x 100 px square 'face' at x0 whose inner lips are gap_px apart."""
    rng = np.random.default_rng(0)
    points = np.c_[x0 + rng.uniform(0, 100, 478), rng.uniform(0, 100, 478), np.zeros(478)]
    points[LOWER, :2] = points[UPPER, :2] + [0.0, gap_px]
    return FaceLandmarks(points_px=points, image_size=(640, 480))


def test_a_face_takes_the_inner_lips_of_the_look_that_reads_its_mouth_less_open():
    assert 9 * 3.0 / 40.8 < OPEN_MOUTH < 9 * 10.0 / 40.8  # the RMS radius of 478 points uniform over 100 x 100 px: ~40.8
    # a slit read 3 px open (0.66 of the face's RMS radius, under OPEN_MOUTH), another, one read 1 px, one read 10 px
    tracked = [_face(0, 3.0), _face(300, 3.0), _face(150, 1.0), _face(450, 10.0)]
    # the first read shut; the second not found; the third read more open; the wide-open fourth read shut
    fresh = [_face(2, 0.5), _face(152, 2.0), _face(452, 0.0)]
    out = closer_lips(tracked, fresh, INNER_LIP_PAIRS)
    lips = UPPER + LOWER
    assert np.array_equal(out[0].points_px[lips], fresh[0].points_px[lips])
    rest = np.setdiff1d(np.arange(478), lips)
    assert np.array_equal(out[0].points_px[rest], tracked[0].points_px[rest])  # every other point the tracked one's
    assert out[1] is tracked[1] and out[2] is tracked[2] and out[3] is tracked[3]
    assert np.allclose(tracked[0].points_px[LOWER, 1] - tracked[0].points_px[UPPER, 1], 3.0)  # the input is left alone


pytest.importorskip("mediapipe")


def test_lip_relook_needs_video_mode():
    from hri.landmarks.face import FaceMeshLandmarker

    with pytest.raises(InputError, match="video mode"):
        FaceMeshLandmarker(static_image_mode=True, lip_relook=True)


def test_a_silent_face_with_parted_lips_reads_silent_in_the_figure_23_scene():
    """Development population, uoi suite per_group=full seed 1: glasses_thin_slim_short's scene a:1, whose
    silent left person rests with the jaw 0.03-0.04 open (a slit showing the teeth). Tracked alone, face
    mesh read its mouth 0.02-0.67 open and the paper's rule called it speaking in all 4 scored frames;
    with the lips' second look it reads at most 0.30 and the rule is right in all 4."""
    from evaluation.context import Context
    from evaluation.suite import SuiteOptions
    from evaluation.suites.uoi.cases import cases
    from evaluation.suites.uoi.run import run_case

    options = SuiteOptions(seed=1, extra={"population": "populations/development.toml", "per_group": "full"})
    case = next(c for c in cases(options) if c["case_id"] == "glasses_thin_slim_short/scenario:a_both_face_robot_right_speaks:1")
    rows = {}
    for relook in (False, True):
        ctx = Context(SuiteOptions(seed=1, extra={**options.extra, "face_landmarker_params": {"lip_relook": relook}}))
        try:
            rows[relook] = run_case(case, ctx)
        finally:
            ctx.close()
    lips = {k: np.array([f[2] for f in r["left_frames"] if f is not None]) for k, r in rows.items()}
    assert lips[False].max() > 0.6 and lips[True].max() < 0.4  # the flicker, halved
    assert rows[False]["left_speaking_right_frames"] == 0
    assert rows[True]["left_speaking_right_frames"] == rows[True]["left_speaking_scored_frames"] == 4
    # the speaker beside it still reads speaking in every scored frame, by both rules
    assert rows[True]["right_speaking_right_frames"] == rows[True]["right_speaking_scored_frames"] == 4
    assert rows[True]["right_motion_speaking_right_frames"] == 4
