"""`ObjectDetector(second_look=...)`: templates not found are looked for again on a contrast-normalised frame."""

import numpy as np
import pytest
from skimage import data

from hri.errors import InputError
from hri.landmarks.contrast import Enhancement
from hri.perception.detector import ObjectDetector
from hri.perception.synthetic import facing_pose, render_planes
from hri.perception.template import Template


@pytest.fixture(scope="module")
def chelsea():
    return Template("chelsea", data.chelsea(), 0.3)


@pytest.fixture(scope="module")
def backlit(chelsea, K, background):
    """The cat's face in shadow (a quarter of its light, 8-bit) beside a bright window."""
    scene = render_planes([(chelsea, facing_pose(0.0, 0.0, 0.7, (8, -10, 5)))], K, background=background,
                          background_depth_m=1.2)
    dark = scene.rgb.astype(float) * 0.25
    dark[:, 480:] = 250.0
    return scene, dark.astype(np.uint8)


def test_a_dark_low_contrast_object_is_found_only_by_the_second_look(chelsea, astronaut, backlit):
    scene, rgb = backlit
    first = ObjectDetector([chelsea, astronaut], pose=None).run(rgb)
    assert first.detections == [] and [r.name for r in first.rejected] == ["chelsea", "astronaut"]
    result = ObjectDetector([chelsea, astronaut], pose=None, second_look="clahe:2").run(rgb)
    (det,) = result.detections
    assert det.name == "chelsea" and det.second_look
    assert np.abs(det.corners_px - scene.corners_px["chelsea"]).max() < 2.0
    (missing,) = result.rejected  # the astronaut is not in the frame: both looks' reasons
    assert missing.name == "astronaut" and "; second look (clahe:2): " in missing.reason
    assert result.timings_ms["second_look"] > 0


def test_a_frame_where_everything_is_found_is_the_first_looks(astronaut, mild_scene, K):
    plain = ObjectDetector([astronaut], pose="ippe").run(mild_scene.rgb, None, K)
    looked = ObjectDetector([astronaut], pose="ippe", second_look=["clahe:2", "gamma:0.5"]).run(mild_scene.rgb, None, K)
    (a,), (b,) = plain.detections, looked.detections
    assert not b.second_look and "second_look" not in looked.timings_ms
    np.testing.assert_array_equal(a.homography, b.homography)
    np.testing.assert_array_equal(a.pose.T_cam_obj, b.pose.T_cam_obj)


def test_an_enlarged_look_finds_a_small_dim_object_the_others_miss(K, background):
    """The coffee cup 0.3 m wide at 2.5 m (about 70 px) in a quarter of its light: neither the frame
    nor its CLAHE gives 10 inliers; CLAHE on the frame enlarged 1.5 times does."""
    coffee = Template("coffee", data.coffee(), 0.3)
    scene = render_planes([(coffee, facing_pose(0.0, 0.0, 2.5, (8, -10, 5)))], K, background=background,
                          background_depth_m=3.0)
    dark = scene.rgb.astype(float) * 0.25
    dark[:, 480:] = 250.0
    rgb = dark.astype(np.uint8)
    assert ObjectDetector([coffee], pose=None, second_look="clahe:2").detect(rgb) == []
    detector = ObjectDetector([coffee], pose=None, second_look=["clahe:2", "clahe:4@1.5"])
    assert [str(look) for look in detector.second_look] == ["clahe:2", "clahe:4@1.5"]
    (det,) = detector.detect(rgb)
    assert det.second_look and np.abs(det.corners_px - scene.corners_px["coffee"]).max() < 2.5


def test_several_looks_are_tried_in_turn(chelsea, backlit):
    _, rgb = backlit
    detector = ObjectDetector([chelsea], pose=None, second_look=["gamma:1", Enhancement("clahe", 2.0)])
    assert [str(e) for e in detector.second_look] == ["gamma:1", "clahe:2"]
    (det,) = detector.detect(rgb)  # gamma 1 changes nothing; CLAHE finds the cat
    assert det.second_look


@pytest.mark.parametrize("bad, message", [("clahe", "KIND:AMOUNT"), ("sharpen:2", "expected one of"),
                                          ("clahe:0", "clip_limit must be > 0"), (["gamma:2"], "gamma must be in"),
                                          ([3], "KIND:AMOUNT"), (3, "second_look must be"),
                                          ("clahe:2@big", "scale after @"), ("clahe:2@0.5", r"scale must be in \[1, 3\]"),
                                          ("clahe:2@4", "scale must be in")])
def test_bad_second_looks_raise_input_error(astronaut, bad, message):
    with pytest.raises(InputError, match=message):
        ObjectDetector([astronaut], second_look=bad)


def test_the_mode_sift_look_is_sift_with_the_chosen_looks(chelsea, backlit):
    from hri.perception.search import SECOND_LOOK, detector_options

    detector = ObjectDetector([chelsea], pose=None, **detector_options("sift_look"))
    assert detector.descriptor == "sift" and tuple(str(look) for look in detector.second_look) == SECOND_LOOK
    (det,) = detector.detect(backlit[1])
    assert det.second_look
