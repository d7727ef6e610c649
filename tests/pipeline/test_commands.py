"""`hri run`, `hri gaze` and `hri uoi` on rendered frames written as PNG give what the API gives;
bad input is one line and exit 2."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from evaluation import cli
from hri.perception.cli import load_K, parse_template_spec
from hri.perception.template import Template, read_rgb


def hri(capsys, monkeypatch, *args) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "argv", ["hri", *map(str, args)])
    with pytest.raises(SystemExit) as done:
        cli.main()
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def templates(files) -> list[Template]:
    return [Template.from_file(*parse_template_spec(spec)) for spec in files.templates]


def without_timings(frame: dict) -> dict:
    return {k: v for k, v in frame.items() if k != "timings_ms"}


@pytest.mark.slow
def test_run_on_a_gaze_sequence_gives_what_the_pipeline_gives(gaze_files, capsys, monkeypatch):
    from hri import Pipeline

    f = gaze_files
    args = ["run", "--K", f.K, "--calibration-frame", f.calibration, "--command", "give me that book",
            "--attr", "red_book=category:book,color:red", "--json"]
    for frame in f.frames:
        args += ["--rgb", frame]
    for spec in f.templates:
        args += ["--template", spec]
    code, out, err = hri(capsys, monkeypatch, *args)
    assert code == 0, err
    printed = json.loads(out)

    pipe = Pipeline(templates(f), load_K(f.K), catalog={"red_book": {"category": "book", "color": "red"}}, pose="ippe")
    assert pipe.calibrate_gaze(read_rgb(f.calibration)) and printed["gaze_calibrated"]
    results = [pipe.step(read_rgb(f.frames[0])), pipe.step(read_rgb(f.frames[1]), text="give me that book")]
    assert [without_timings(r) for r in printed["frames"]] == [without_timings(r.to_dict()) for r in results]
    last = printed["frames"][-1]
    # the gaze line passes the red book and the cracker box; "book" picks the red one
    assert last["task"]["object_id"] == "red_book" and last["task"]["cues"] == ["gaze", "speech"]
    assert "red_book" in last["people"][last["user"]]["gazed"]


def test_run_on_an_rgbd_frame_with_pointing(pointing_files, capsys, monkeypatch):
    from hri import Pipeline

    f = pointing_files
    args = ["run", "--rgb", f.frames[0], "--depth", f.depths[0], "--K", f.K, "--command", "give me that box",
            "--face-landmarker", "none", "--json"] + [a for spec in f.templates for a in ("--template", spec)]
    code, out, err = hri(capsys, monkeypatch, *args)
    assert code == 0, err
    (frame,) = json.loads(out)["frames"]
    pipe = Pipeline(templates(f), load_K(f.K), face_landmarker=None)
    result = pipe.step(read_rgb(f.frames[0]), np.load(f.depths[0]), text="give me that box")
    assert without_timings(frame) == without_timings(result.to_dict())
    assert frame["task"]["object_id"] == "tea_box" and frame["task"]["decided_by"] == "pointing"
    assert all(d["method"] == "paper" for d in frame["detections"])  # depth given: the paper's pose


def test_gaze_command_gives_what_the_estimator_gives(gaze_files, capsys, monkeypatch):
    from hri.gaze import GazeEstimator, calibrate_user, shipped_eyes
    from hri.landmarks.shipped import ShippedFaceMesh

    f = gaze_files
    code, out, err = hri(capsys, monkeypatch, "gaze", "--rgb", f.frames[0], "--rgb", f.frames[1], "--rgb", f.calibration,
                         "--K", f.K, "--calibration-frame", f.calibration, "--json")
    assert code == 0, err
    printed = json.loads(out)
    K = load_K(f.K)
    mesh = ShippedFaceMesh()  # the command's default, fed the same frames in the same order
    cal = read_rgb(f.calibration)
    model, eyes = calibrate_user(shipped_eyes(mesh.detect(cal)[0], cal), K)
    estimator = GazeEstimator(K, method="corners", face_model=model, eye_calibration=eyes)
    faces = []
    for path, row in zip([f.frames[0], f.frames[1], f.calibration], printed["frames"]):
        rgb = read_rgb(path)
        faces.append(shipped_eyes(mesh.detect(rgb)[0], rgb))
        g = estimator.estimate(faces[-1])
        assert row["direction_cam"] == g.direction_cam.round(5).tolist()
        assert row["origin_px"] == g.origin_px.round(2).tolist()
    assert printed["method"] == "corners"
    assert [r["looks_at_camera"] for r in printed["frames"]] == [False, False, True]
    assert printed["voted"]["direction_cam"] == estimator.estimate_sequence(faces).direction_cam.round(5).tolist()


def test_uoi_command_gives_what_the_tracker_gives(gaze_files, capsys, monkeypatch):
    from hri.landmarks.shipped import ShippedFaceMesh
    from hri.uoi import UserOfInterest

    f = gaze_files
    paths = [f.calibration, f.frames[0], f.frames[1], f.calibration, f.calibration]
    code, out, err = hri(capsys, monkeypatch, "uoi", *[a for p in paths for a in ("--rgb", p)], "--json")
    assert code == 0, err
    printed = json.loads(out)["frames"]
    tracker, mesh = UserOfInterest(), ShippedFaceMesh()  # the command's default
    for path, row in zip(paths, printed):
        (state,) = tracker.update(mesh.detect(read_rgb(path)))
        (user,) = row["users"]
        assert (user["track_id"], user["facing"], user["speaking"]) == (state.track_id, state.facing, state.speaking)
        assert user["speaking_score"] == round(state.speaking_score, 4)
    assert [r["users"][0]["facing"] for r in printed][:3] == [None, None, None]  # four frames before facing is known
    assert printed[3]["users"][0]["facing"] is not None


@pytest.mark.parametrize("args, wrong", [
    (["run", "--rgb", "{f0}", "--template", "x=nope.png:0.1"], "nope.png"),
    (["run", "--rgb", "{f0}", "--depth", "{d0}", "--depth", "{d0}", "--template", "{t0}"], "2 depth image(s) for 1 --rgb"),
    (["run", "--rgb", "{f0}", "--template", "{t0}", "--attr", "cup=color:red"], "--attr cup: no --template"),
    (["run", "--rgb", "{f0}", "--template", "{t0}", "--attr", "red_book=red"], "expected NAME=KEY:VALUE"),
    (["run", "--rgb", "{f0}", "--template", "{t0}", "--command", "x", "--audio", "a.wav"], "not both"),
    (["run", "--rgb", "{f0}", "--template", "{t0}", "--parser", "nope"], "unknown command parser 'nope'"),
    (["gaze", "--rgb", "missing.png"], "--rgb missing.png: no such file"),
    (["gaze", "--rgb", "{f0}", "--K", "missing.json"], "--K missing.json: no such file"),
    (["uoi", "--rgb", "{f0}", "--rgb", "{K}"], "not a readable image"),
])
def test_bad_input_is_one_line_and_exit_2(gaze_files, capsys, monkeypatch, args, wrong):
    f = gaze_files
    values = {"f0": f.frames[0], "d0": f.depths[0], "t0": f.templates[0], "K": f.K}
    code, out, err = hri(capsys, monkeypatch, *[a.format(**values) for a in args])
    assert code == 2 and out == "" and err.count("\n") == 1 and wrong in err, err
