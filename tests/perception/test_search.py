import numpy as np
import pytest

from hri.errors import InputError
from hri.perception import ObjectDetector
from hri.perception.describe import make_describer
from hri.perception.search import describe_regions, detector_options, merge_boxes
from hri.perception.synthetic import facing_pose, render_planes


def test_merge_boxes_joins_overlapping_boxes_only():
    assert merge_boxes([(0, 0, 10, 10), (5, 5, 20, 20), (30, 30, 40, 40)]) == [(0, 0, 20, 20), (30, 30, 40, 40)]
    assert merge_boxes([(0, 0, 10, 10), (10, 0, 20, 10)]) == [(0, 0, 10, 10), (10, 0, 20, 10)]  # touching, not overlapping
    assert merge_boxes([(0, 0, 10, 10), (20, 0, 30, 10), (5, 0, 25, 5)]) == [(0, 0, 30, 10)]  # a chain


def test_regions_describe_keypoints_in_frame_pixels(mild_scene):
    """A crop's keypoints, shifted by its corner, are the whole frame's keypoints well inside it."""
    import cv2

    gray = cv2.cvtColor(mild_scene.rgb, cv2.COLOR_RGB2GRAY)
    sift = make_describer("sift")
    full = sift.describe(gray)
    box = (200, 120, 440, 360)
    part = describe_regions(sift, gray, [box], 128)
    inner = (full.xy[:, 0] > 240) & (full.xy[:, 0] < 400) & (full.xy[:, 1] > 160) & (full.xy[:, 1] < 320)
    dist = np.linalg.norm(full.xy[inner][:, None] - part.xy[None], axis=2).min(axis=1)
    assert inner.sum() > 50 and np.mean(dist < 0.01) > 0.95
    assert part.xy[:, 0].min() >= 200 and part.xy[:, 1].max() < 360
    assert len(describe_regions(sift, gray, [], 128)) == 0


def test_coarse_to_fine_finds_what_the_full_search_finds(astronaut, K, background):
    """Coarse-to-fine: the same object, corners within a pixel of the full search's, and nothing
    where the coarse pass finds nothing (a blank frame)."""
    scene = render_planes([(astronaut, facing_pose(0.05, 0.02, 0.9, (20, 10, 5)))], K, background=background)
    full = ObjectDetector([astronaut], "sift").run(scene.rgb, scene.depth, K)
    c2f = ObjectDetector([astronaut], **detector_options("sift_coarse")).run(scene.rgb, scene.depth, K)
    assert [d.name for d in c2f.detections] == [d.name for d in full.detections] == ["astronaut"]
    assert np.abs(c2f.detections[0].corners_px - full.detections[0].corners_px).max() < 1.0
    assert c2f.detections[0].pose is not None
    blank = np.full((480, 640, 3), 128, np.uint8)
    assert ObjectDetector([astronaut], search="coarse_to_fine").run(blank).detections == []


def test_search_options_are_checked(astronaut):
    with pytest.raises(InputError, match="unknown search"):
        ObjectDetector([astronaut], search="tiles")
    with pytest.raises(InputError, match="unknown parameter"):
        ObjectDetector([astronaut], search="coarse_to_fine", search_params={"zoom": 2})
    with pytest.raises(InputError, match="scale"):
        ObjectDetector([astronaut], search="coarse_to_fine", search_params={"scale": 1.0})
    with pytest.raises(InputError, match="search_params"):
        ObjectDetector([astronaut], search_params={"scale": 0.5})
    assert detector_options("orb") == {"descriptor": "orb"}


def test_regions_covering_much_of_the_frame_give_the_whole_frame(six_templates, six_scene, K):
    """Regions over more than max_region_fraction of the frame: boxes() is None and the whole
    frame is described, so the detections are the full search's."""
    import cv2

    det = ObjectDetector(six_templates, search="coarse_to_fine", search_params={"max_region_fraction": 0.05})
    assert det.coarse.boxes(cv2.cvtColor(six_scene.rgb, cv2.COLOR_RGB2GRAY)) is None
    full = ObjectDetector(six_templates).run(six_scene.rgb, six_scene.depth, K)
    got = det.run(six_scene.rgb, six_scene.depth, K)
    assert sorted(d.name for d in got.detections) == sorted(d.name for d in full.detections)
    assert len(got.detections) >= 5
