"""`hri.Pipeline`: histories across calls (Eq. 9 users of interest, Eq. 17 gaze vote), modules from
the registries (names, instances, plugins), checks where it calls them."""

from __future__ import annotations

import numpy as np
import pytest

from hri import Pipeline, PipelineResult
from hri.errors import InputError
from hri.fusion import Feedback
from hri.gaze import GazeEstimator, shipped_eyes
from hri.landmarks.shipped import ShippedFaceMesh
from hri.perception.cli import load_K
from hri.perception.template import read_rgb

K = np.array([[500.0, 0, 159.5], [0, 500.0, 119.5], [0, 0, 1]])
RGB = np.full((240, 320, 3), 128, np.uint8)


def test_the_eq17_gaze_vote_and_the_uoi_history_persist_across_steps(gaze_files):
    f = gaze_files
    frames = [read_rgb(p) for p in f.frames]
    pipe = Pipeline([], load_K(f.K), body_landmarker=None, parser=None, speech=None)
    first, second = pipe.step(frames[0]), pipe.step(frames[1])
    (p1,), (p2,) = first.people, second.people
    assert p1.track_id == p2.track_id and p2.facing is None  # facing needs four frames
    with ShippedFaceMesh() as mesh:  # the Pipeline's face mesh, tracking the face from frame to frame
        faces = [shipped_eyes(mesh.detect(rgb)[0], rgb) for rgb in frames]
    with ShippedFaceMesh() as fresh:  # what a new interaction reads first
        first_read = shipped_eyes(fresh.detect(frames[1])[0], frames[1])
    estimator = GazeEstimator(load_K(f.K))
    np.testing.assert_allclose(p2.gaze.direction_cam, estimator.estimate_sequence(faces).direction_cam, atol=1e-12)
    assert not np.allclose(p2.gaze.direction_cam, estimator.estimate(faces[1]).direction_cam, atol=1e-6)
    for rgb in (frames[0], frames[1]):
        last = pipe.step(rgb)
    assert last.people[0].facing is not None and last.people[0].track_id == p1.track_id
    pipe.reset()
    again = pipe.step(frames[1])
    np.testing.assert_allclose(again.people[0].gaze.direction_cam, estimator.estimate(first_read).direction_cam, atol=1e-12)
    assert again.people[0].facing is None
    assert set(again.timings_ms) >= {"detect", "body", "face", "uoi", "pointing", "gaze", "speech", "parse", "fuse", "total"}


def test_plugin_modules_by_name_fuse_a_spoken_command(toy_distribution):
    pipe = Pipeline([], K, body_landmarker="toy", face_landmarker=None, parser="toy", speech="toy")
    result = pipe.step(RGB, audio=(np.zeros(8000, np.float32), 16000))
    assert isinstance(result, PipelineResult)
    assert result.transcript == "bring me the book" and result.command.object == "book"
    (person,) = result.people
    assert person.pointing_state == "right outward" and result.user == 0 and person.pointed is None
    assert isinstance(result.task, Feedback) and result.task.reason == "no objects in view"


def test_a_broken_plugin_stops_the_step_with_one_line(toy_distribution):
    pipe = Pipeline([], K, body_landmarker="bad", face_landmarker=None, parser=None, speech=None)
    with pytest.raises(InputError, match=r"^body landmarker 'bad': detect returned an array \(9, 2\) float64"):
        pipe.step(RGB)
    with pytest.raises(InputError, match="face landmarker plugin 'broken'"):
        Pipeline([], K, body_landmarker=None, face_landmarker="broken")


def test_bad_arguments():
    with pytest.raises(InputError, match="audio or text, not both"):
        Pipeline([], K, body_landmarker=None, face_landmarker=None, speech=None).step(RGB, audio=(np.zeros(9), 16000), text="x")
    with pytest.raises(InputError, match="K must be"):
        Pipeline([], np.eye(2), body_landmarker=None, face_landmarker=None)
    with pytest.raises(InputError, match="pointing_rule"):
        Pipeline([], K, pointing_rule="closest", body_landmarker=None, face_landmarker=None)


def test_the_result_says_which_templates_were_not_found_and_why():
    """A dark cat beside a bright window: without the second look it is a rejection with the
    detector's reason; with ``detector_params={"second_look": "clahe:2"}`` it is found."""
    from skimage import data

    from hri.perception.synthetic import facing_pose, intrinsics, render_planes
    from hri.perception.template import Template

    cat, book = Template("cat", data.chelsea(), 0.3), Template("book", data.astronaut(), 0.3)
    K640 = intrinsics(640, 480, 62.0)
    scene = render_planes([(cat, facing_pose(0.0, 0.0, 0.7, (8, -10, 5)))], K640, background_depth_m=1.2)
    dark = scene.rgb.astype(float) * 0.25
    dark[:, 480:] = 250.0
    rgb = dark.astype(np.uint8)
    off = dict(pose=None, body_landmarker=None, face_landmarker=None, parser=None, speech=None)
    plain = Pipeline([cat, book], K640, **off).step(rgb)
    assert plain.detections == [] and [r.name for r in plain.rejected] == ["cat", "book"]
    assert plain.to_dict()["rejected"][0]["reason"] == plain.rejected[0].reason
    looked = Pipeline([cat, book], K640, detector_params={"second_look": "clahe:2"}, **off).step(rgb)
    assert [d.name for d in looked.detections] == ["cat"] and looked.detections[0].second_look
    assert [r.name for r in looked.rejected] == ["book"] and "second look (clahe:2)" in looked.rejected[0].reason
