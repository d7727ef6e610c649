"""ASIFT never below SIFT: its view set includes the identity view, so a face SIFT recognises
ASIFT recognises too, also when the face has little texture (issue 19, item 3)."""

import cv2
import numpy as np
import pytest

from hri.perception.detector import ObjectDetector
from hri.perception.synthetic import facing_pose, render_planes
from hri.perception.template import Template


def low_texture_template(seed: int, size: int = 384) -> Template:
    """A flat grey face with six discs and three strokes: ~20-40 SIFT keypoints, several of them
    alike (discs of one grey), so that a descriptor's copies from the simulated views crowd its
    neighbours."""
    rng = np.random.default_rng(seed)
    img = np.full((size, size), 170, np.uint8)
    for _ in range(6):
        centre = tuple(int(v) for v in rng.uniform(40, size - 40, 2))
        cv2.circle(img, centre, int(rng.uniform(8, 30)), int(rng.choice([40, 90, 230])), -1, cv2.LINE_AA)
    for _ in range(3):
        p = rng.uniform(30, size - 30, (2, 2)).astype(int)
        cv2.line(img, tuple(map(int, p[0])), tuple(map(int, p[1])), int(rng.choice([30, 250])), int(rng.uniform(3, 8)),
                 cv2.LINE_AA)
    img = cv2.GaussianBlur(img, (0, 0), 1.0)
    return Template("low", np.dstack([img] * 3), 0.2)


def recognised(detector, render) -> bool:
    """The rotation suite's rule: detected with a mean corner error <= 5 px."""
    dets = detector.detect(render.rgb)
    return bool(dets) and float(np.linalg.norm(dets[0].corners_px - render.corners_px["low"], axis=1).mean()) <= 5.0


@pytest.mark.parametrize("seed", range(8))
def test_asift_recognises_every_low_texture_face_sift_recognises(seed, K):
    # Seed 3 is the failure of issue 19: pooled over all views, the face-on face's true matches had
    # all k neighbours copies of their own point, or their second neighbour a steep view's copy of
    # another point, and failed Lowe's ratio; the identity view's own test keeps them.
    template = low_texture_template(seed)
    render = render_planes([(template, facing_pose(0.0, 0.0, 1.0))], K)  # ~110 px wide, face-on
    sift = recognised(ObjectDetector([template], "sift", pose=None), render)
    asift = recognised(ObjectDetector([template], "asift", pose=None), render)
    assert asift or not sift
    if seed == 3:
        assert sift and asift


def test_asift_smaller_template_levels_hold_the_identity_view_alone_described_as_sift(astronaut):
    """With a template pyramid, asift's identity view is described on every level exactly as its
    base describes the template (so asift keeps every match SIFT makes), its simulated views on the
    full-size level only."""
    from hri.perception.describe import make_describer

    scales = (1.0, 0.5, 0.25)
    asift = make_describer("asift", template_scales=scales, template_max_side=256).describe_template(astronaut.gray)
    sift = make_describer("sift", template_scales=scales, template_max_side=256).describe_template(astronaut.gray)
    identity = asift.view == 0
    np.testing.assert_array_equal(asift.descriptors[identity], sift.descriptors)
    np.testing.assert_array_equal(asift.level[identity], sift.level)
    assert set(np.unique(sift.level)) == {1.0, 0.5, 0.25}
    tilts = {1 / t for t in (2**0.5, 2.0, 2 * 2**0.5)}
    assert np.all(asift.level[~identity] < 1.0) and np.isin(asift.level[~identity], list(tilts)).all()


@pytest.mark.parametrize("yaw_deg", [0.0, 50.0])
def test_asift_over_a_template_pyramid_keeps_every_match_sift_makes_with_it(astronaut, K, background, yaw_deg):
    """SIFT's template levels are in asift's identity view, whose test is exactly SIFT's own: asift's
    matches hold all of SIFT's with the same levels (issue 14: ASIFT at least as far as SIFT)."""
    from hri.perception.describe import make_describer
    from hri.perception.matching import FeatureMatcher

    render = render_planes([(astronaut, facing_pose(0.0, 0.0, 1.0, (0.0, yaw_deg, 0.0)))], K, background=background)
    gray = cv2.cvtColor(render.rgb, cv2.COLOR_RGB2GRAY)
    out = {}
    for name in ("sift", "asift"):
        describer = make_describer(name, template_scales=(1.0, 0.5, 0.25), template_max_side=256)
        template = describer.describe_template(astronaut.gray)
        m = FeatureMatcher("shared").fit([template], views_per_point=describer.views_per_point()).match(
            describer.describe(gray))[0]
        out[name] = {(int(f), tuple(np.round(template.xy[t], 6))) for f, t in zip(m.frame_idx, m.template_idx)}
    assert len(out["sift"]) >= 10
    assert out["sift"] <= out["asift"]


@pytest.mark.parametrize("seed", range(4))
def test_asift_fits_the_identity_views_matches_first_so_it_detects_what_sift_detects_as_sift(seed, K):
    """A pooled match the RANSAC threshold admits can move a low-texture face's corners by pixels
    (hard_textures, face-on: 5.5 px against SIFT's 1.1), so asift fits its identity view's matches,
    SIFT's own in SIFT's order, first: wherever SIFT detects, asift's homography is SIFT's."""
    from hri.perception.describe import make_describer
    from hri.perception.matching import FeatureMatcher

    template = low_texture_template(seed)
    for pitch_deg in (0.0, 30.0):
        render = render_planes([(template, facing_pose(0.0, 0.0, 1.0, (pitch_deg, 0.0, 0.0)))], K)
        gray = cv2.cvtColor(render.rgb, cv2.COLOR_RGB2GRAY)
        matches = {}
        for name in ("sift", "asift"):
            describer = make_describer(name)
            t = describer.describe_template(template.gray)
            m = FeatureMatcher("shared").fit([t], views_per_point=describer.views_per_point()).match(describer.describe(gray))[0]
            matches[name] = (m, t)
        (ms, ts), (ma, ta) = matches["sift"], matches["asift"]
        assert ms.identity is None and ma.identity is not None
        np.testing.assert_array_equal(ma.frame_idx[ma.identity], ms.frame_idx)
        np.testing.assert_array_equal(ta.xy[ma.template_idx[ma.identity]], ts.xy[ms.template_idx])
        sift = ObjectDetector([template], "sift", pose=None).detect(render.rgb)
        asift = ObjectDetector([template], "asift", pose=None).detect(render.rgb)
        if sift:
            assert asift
            np.testing.assert_array_equal(asift[0].corners_px, sift[0].corners_px)
