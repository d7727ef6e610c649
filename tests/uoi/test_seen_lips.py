"""The image's look at a turned face's mouth (`hri.landmarks.lips.seen_lips`, `opened_lips`): a speaker turned
45-50 deg whose mouth is open in the image, but whose face mesh puts both inner lips on the upper lip."""

import numpy as np
import pytest

from hri.landmarks import lips
from hri.landmarks.face import INNER_LIP_PAIRS, FaceLandmarks
from hri.landmarks.lips import OPEN_MOUTH, OUTER_LIP, opened_lips, seen_lips
from hri.uoi.features import lip_distance

UPPER, LOWER = [u for u, _ in INNER_LIP_PAIRS], [v for _, v in INNER_LIP_PAIRS]
SKIN, LIP, TEETH, DARK = (200, 160, 130), (170, 50, 50), (235, 235, 225), (40, 10, 10)


def _mouth(gap_px: int, inside=TEETH) -> tuple[FaceLandmarks, np.ndarray]:
    """A 200 x 200 image of skin with a mouth at rows 100-: upper lip 6 px, an opening of gap_px (`inside`),
    lower lip 6 px; and a 'face' over it whose mesh puts every inner-lip point on the upper lip's edge, the
    head upright (eye corners level, forehead above the chin)."""
    rgb = np.full((200, 200, 3), SKIN, np.uint8)
    rgb[100:106, 60:140] = LIP
    rgb[106:106 + gap_px, 60:140] = inside
    rgb[106 + gap_px:112 + gap_px, 60:140] = LIP
    rng = np.random.default_rng(0)
    points = np.c_[rng.uniform(40, 160, 478), rng.uniform(30, 170, 478), np.zeros(478)]
    points[33], points[263], points[10], points[152] = [70, 60, 0], [130, 60, 0], [100, 20, 0], [100, 180, 0]
    xs = np.linspace(70, 130, len(INNER_LIP_PAIRS))
    points[UPPER, :2] = np.c_[xs, np.full(len(xs), 105.0)]
    points[LOWER, :2] = np.c_[xs, np.full(len(xs), 105.0)]
    points[list(OUTER_LIP), :2] = np.c_[np.linspace(62, 138, len(OUTER_LIP)), np.full(len(OUTER_LIP), 102.0)]
    return FaceLandmarks(points_px=points, image_size=(200, 200)), rgb


@pytest.mark.parametrize("inside", [TEETH, DARK])
def test_the_lower_inner_lips_go_where_the_image_shows_the_opening_ends(inside):
    face, rgb = _mouth(14, inside)
    seen = seen_lips(face, rgb, INNER_LIP_PAIRS)
    # each lower point sits the opening's 14 px below its upper point (on half-pixel steps), straight down the head's axis
    assert np.allclose(seen.points_px[LOWER, 1] - seen.points_px[UPPER, 1], 14.0, atol=1.0)
    assert np.allclose(seen.points_px[LOWER, 0], seen.points_px[UPPER, 0])
    rest = np.setdiff1d(np.arange(478), LOWER)
    assert np.array_equal(seen.points_px[rest], face.points_px[rest])  # every other point the mesh's
    assert lip_distance(face.points_px) == pytest.approx(0.0) and lip_distance(seen.points_px) > OPEN_MOUTH
    assert opened_lips(face, rgb, INNER_LIP_PAIRS) is not face


def test_a_shut_mouth_or_one_without_red_lips_reads_no_opening():
    face, rgb = _mouth(0)
    assert np.allclose(seen_lips(face, rgb, INNER_LIP_PAIRS).points_px[LOWER], face.points_px[UPPER])
    assert opened_lips(face, rgb, INNER_LIP_PAIRS) is face
    face, rgb = _mouth(1)  # a slit: open, but not wide open
    assert opened_lips(face, rgb, INNER_LIP_PAIRS) is face
    face, rgb = _mouth(14)
    grey = np.repeat(rgb.mean(axis=2, keepdims=True), 3, axis=2).astype(np.uint8)
    assert seen_lips(face, grey, INNER_LIP_PAIRS) is None and opened_lips(face, grey, INNER_LIP_PAIRS) is face
    # an opening with no lower lip under it (the image ends in the opening) is not a mouth's
    rgb[106:, 60:140] = TEETH
    assert opened_lips(face, rgb, INNER_LIP_PAIRS) is face


def test_a_mouth_the_mesh_reads_more_open_keeps_the_mesh_lips():
    face, rgb = _mouth(14)
    points = face.points_px.copy()
    points[LOWER, 1] += 30.0  # read 30 px open by the mesh
    wide = FaceLandmarks(points_px=points, image_size=(200, 200))
    assert opened_lips(wide, rgb, INNER_LIP_PAIRS) is wide
    assert lips.LIP_RED > lips.GAP_RED  # a pixel cannot be both


pytest.importorskip("mediapipe")


def test_a_turned_speaker_whose_mesh_reads_the_mouth_shut_reads_speaking_in_the_figure_23_scene(monkeypatch):
    """Development population, uoi suite per_group=full seed 3: light_dim_warm's scene c:1 (both face each other
    and speak), whose right person is turned 45-47 deg. Every look of face mesh read its mouth 0.03-0.09 open
    in 8 of the 10 frames its jaw was 0.42-0.59 open and the paper's rule called it silent in all 4 scored
    frames; with the image's look at its mouth the rule is right in all 4, and lip motion still is."""
    from evaluation.context import Context
    from evaluation.suite import SuiteOptions
    from evaluation.suites.uoi.cases import cases
    from evaluation.suites.uoi.run import run_case
    from hri.landmarks import face

    options = SuiteOptions(seed=3, extra={"population": "populations/development.toml", "per_group": "full"})
    case = next(c for c in cases(options) if c["case_id"] == "light_dim_warm/scenario:c_face_each_other_both_speak:1")
    rows = {}
    for on in (False, True):
        if not on:
            monkeypatch.setattr(face, "opened_lips", lambda f, rgb, pairs: f)
        else:
            monkeypatch.undo()
        ctx = Context(options)
        try:
            rows[on] = run_case(case, ctx)
        finally:
            ctx.close()
    assert rows[False]["right_speaking_right_frames"] == 0 and rows[False]["right_speaking_scored_frames"] == 4
    assert rows[True]["right_speaking_right_frames"] == rows[True]["right_speaking_scored_frames"] == 4
    assert rows[True]["right_motion_speaking_right_frames"] == 4
    # its mouth now reads open in more frames
    opened = {k: sum(f is not None and f[2] >= 1.0 for f in r["right_frames"]) for k, r in rows.items()}
    assert opened[True] > opened[False]
