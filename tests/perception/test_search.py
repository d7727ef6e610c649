import numpy as np
import pytest

from hri.errors import InputError
from hri.perception import ObjectDetector
from hri.perception.describe import make_describer
from hri.perception.search import Crop, describe_regions, detector_options, merge_boxes
from hri.perception.synthetic import facing_pose, render_planes


def test_merge_boxes_joins_overlapping_boxes_only():
    assert merge_boxes([(0, 0, 10, 10), (5, 5, 20, 20), (30, 30, 40, 40)]) == [(0, 0, 20, 20), (30, 30, 40, 40)]
    assert merge_boxes([(0, 0, 10, 10), (10, 0, 20, 10)]) == [(0, 0, 10, 10), (10, 0, 20, 10)]  # touching, not overlapping
    assert merge_boxes([(0, 0, 10, 10), (20, 0, 30, 10), (5, 0, 25, 5)]) == [(0, 0, 30, 10)]  # a chain
    crops = merge_boxes([Crop(0, 0, 10, 10, ((2, 2, 8, 8),)), Crop(5, 5, 20, 20, ((7, 7, 18, 18),))])
    assert crops == [Crop(0, 0, 20, 20, ((2, 2, 8, 8), (7, 7, 18, 18)))]  # both crops' kept boxes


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
    assert det.regions.boxes(cv2.cvtColor(six_scene.rgb, cv2.COLOR_RGB2GRAY)) is None
    full = ObjectDetector(six_templates).run(six_scene.rgb, six_scene.depth, K)
    got = det.run(six_scene.rgb, six_scene.depth, K)
    assert sorted(d.name for d in got.detections) == sorted(d.name for d in full.detections)
    assert len(got.detections) >= 5


def test_depth_patches_split_at_depth_jumps():
    """A 1 m square in front of a 2 m wall: two patches (wall, square), the square's box exact;
    NaN holes belong to no patch; a smooth slope is one patch."""
    from hri.perception.depth_regions import patches

    depth = np.full((120, 160), 2.0, np.float32)
    depth[30:70, 40:100] = 1.0
    depth[0:5, 0:5] = np.nan
    stats, z = patches(depth, 0.03)
    square = [i for i, s in enumerate(stats) if tuple(s[:4]) == (40, 30, 60, 40)]
    assert len(stats) == 2 and len(square) == 1 and abs(z[square[0]] - 1.0) < 1e-6
    slope = np.tile(np.linspace(1.0, 1.5, 160, dtype=np.float32), (120, 1))
    assert len(patches(slope, 0.03)[0]) == 1


def test_depth_roi_finds_what_the_full_search_finds(astronaut, K, background):
    """Depth regions: one crop around the face (in front of a 2 m background), its kept box holding
    the face, the crop's corner on the ALIGN_PX grid, the same detection as the full search; no
    depth or no K: the whole frame is described, the object still found."""
    import cv2

    from hri.perception.depth_regions import ALIGN_PX

    mild_scene = render_planes([(astronaut, facing_pose(0.05, 0.02, 1.0, (20, 10, 5)))], K, background=background,
                               background_depth_m=2.0)
    det = ObjectDetector([astronaut], **detector_options("sift_depth"))
    gray = cv2.cvtColor(mild_scene.rgb, cv2.COLOR_RGB2GRAY)
    boxes = det.regions.boxes(gray, mild_scene.depth, K)
    quad = mild_scene.corners_px["astronaut"]
    assert len(boxes) == 1 and len(boxes[0].keep) == 1
    x0, y0, x1, y1 = boxes[0].keep[0]
    assert x0 <= quad[:, 0].min() and y0 <= quad[:, 1].min() and x1 >= quad[:, 0].max() and y1 >= quad[:, 1].max()
    x0, y0, x1, y1 = boxes[0][:4]
    assert (x1 - x0) * (y1 - y0) < 0.5 * gray.size and x0 % ALIGN_PX == 0 and y0 % ALIGN_PX == 0
    full = ObjectDetector([astronaut]).run(mild_scene.rgb, mild_scene.depth, K)
    got = det.run(mild_scene.rgb, mild_scene.depth, K)
    assert [d.name for d in got.detections] == [d.name for d in full.detections] == ["astronaut"]
    assert np.abs(got.detections[0].corners_px - full.detections[0].corners_px).max() < 1.0
    assert det.regions.boxes(gray, None, K) is None and det.regions.boxes(gray, mild_scene.depth, None) is None
    assert [d.name for d in det.run(mild_scene.rgb).detections] == ["astronaut"]


def test_depth_roi_ignores_patches_of_no_template_size(astronaut, K, background):
    """A face far larger than any template allows (a wall-sized patch): no region, so with the
    fallback the whole frame is described, without it nothing is."""
    import cv2

    depth = np.full((480, 640), 3.0, np.float32)
    depth[100:400, 100:600] = 1.0  # 500 px at 1 m: ~1 m wide, the template is 0.3 m
    gray = cv2.cvtColor(background, cv2.COLOR_RGB2GRAY)
    assert ObjectDetector([astronaut], search="depth_roi").regions.boxes(gray, depth, K) == []
    with pytest.raises(InputError, match="unknown parameter"):
        ObjectDetector([astronaut], search="depth_roi", search_params={"scale": 0.5})
    with pytest.raises(InputError, match="step"):
        ObjectDetector([astronaut], search="depth_roi", search_params={"step": 0})
    with pytest.raises(InputError, match="min_extent"):
        ObjectDetector([astronaut], search="depth_roi", search_params={"min_extent": 2.0})


def test_an_aligned_crop_has_the_whole_frame_s_keypoints(mild_scene):
    """A crop whose corner is on the ALIGN_PX grid samples the frame's own SIFT pyramid: every
    keypoint well inside it (the descriptor support inside the crop) is one of the frame's."""
    import cv2

    from hri.perception.depth_regions import ALIGN_PX

    gray = cv2.cvtColor(mild_scene.rgb, cv2.COLOR_RGB2GRAY)
    sift = make_describer("sift")
    full = sift.describe(gray)
    x0, y0 = 3 * ALIGN_PX, 2 * ALIGN_PX
    part = describe_regions(sift, gray, [(x0, y0, x0 + 320, y0 + 256)], 128)
    inner = (part.xy[:, 0] > x0 + 60) & (part.xy[:, 0] < x0 + 260) & (part.xy[:, 1] > y0 + 60) & (part.xy[:, 1] < y0 + 196)
    dist = np.linalg.norm(part.xy[inner][:, None] - full.xy[None], axis=2).min(axis=1)
    assert inner.sum() > 50 and np.mean(dist < 0.01) > 0.98


def test_depth_regions_keep_the_whole_frame_s_keypoints(astronaut, K, background):
    """The depth path's keypoints are the whole frame's: on a rendered frame (a turned face in
    front of a brick wall 1 m behind it), every whole-frame SIFT keypoint of octaves -1 to 1 (size
    < 14 px, 99 % of SIFT's inliers on the rotation suite) inside a kept box comes back with the
    same position and descriptor, and nothing comes back from outside the kept boxes. (With a
    24 px pad and every keypoint of the crop kept, octave-1 keypoints near its edge differ.)"""
    import cv2

    scene = render_planes([(astronaut, facing_pose(0.02, 0.01, 1.0, (35, 10, 5)))], K, background=background,
                          background_depth_m=2.0)
    gray = cv2.cvtColor(scene.rgb, cv2.COLOR_RGB2GRAY)
    det = ObjectDetector([astronaut], **detector_options("sift_depth"))
    crops = det.regions.boxes(gray, scene.depth, K)
    assert crops and all(isinstance(c, Crop) for c in crops)
    keep = [k for c in crops for k in c.keep]
    got = describe_regions(det.features, gray, crops, 128)
    keypoints, descriptors = cv2.SIFT_create().detectAndCompute(gray, None)
    xy, size = cv2.KeyPoint_convert(keypoints).astype(np.float64), np.array([k.size for k in keypoints])

    def kept(points):
        return np.any([(points[:, 0] >= x0) & (points[:, 0] < x1) & (points[:, 1] >= y0) & (points[:, 1] < y1)
                       for x0, y0, x1, y1 in keep], axis=0)

    fine = kept(xy) & (size < 14)
    assert fine.sum() > 100 and kept(got.xy).all()
    same_place = np.linalg.norm(xy[fine][:, None] - got.xy[None], axis=2) < 1e-3
    same_descriptor = np.linalg.norm(descriptors[fine][:, None] - got.descriptors[None], axis=2) < 1e-3
    assert np.all(np.any(same_place & same_descriptor, axis=1))
