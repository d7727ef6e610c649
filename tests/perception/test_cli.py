import json
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from hri.errors import InputError
from hri.perception.cli import detect_command, parse_template_spec

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def files(tmp_path_factory, astronaut, mild_scene, K):
    d = tmp_path_factory.mktemp("detect")
    cv2.imwrite(str(d / "astro.png"), cv2.cvtColor(astronaut.image, cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(d / "rgb.png"), cv2.cvtColor(mild_scene.rgb, cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(d / "depth.png"), np.nan_to_num(mild_scene.depth * 1000).round().astype(np.uint16))
    cv2.imwrite(str(d / "depth_bop.png"), np.nan_to_num(mild_scene.depth * 10000).round().astype(np.uint16))
    np.save(d / "depth.npy", mild_scene.depth)
    np.save(d / "small.npy", mild_scene.depth[:100, :100])
    (d / "K.json").write_text(json.dumps({"K": K.tolist()}))
    (d / "K_list.json").write_text(json.dumps(K.tolist()))
    (d / "bad_K.json").write_text(json.dumps([[1, 2], [3, 4]]))
    (d / "not_image.png").write_text("hello")
    return d


def run(args):
    app = typer.Typer()
    app.command()(detect_command)
    return CliRunner().invoke(app, args)


def test_json_output_with_pose_and_overlay(files, mild_scene):
    out = files / "overlay.png"
    res = run(["--template", f"astro={files / 'astro.png'}:0.3", "--rgb", str(files / "rgb.png"),
               "--depth", str(files / "depth.png"), "--K", str(files / "K.json"), "--json", "--overlay", str(out)])
    assert res.exit_code == 0, res.output
    (det,) = json.loads(res.output)
    assert {"name", "corners_px", "inliers", "pose", "euler_deg", "reason"} <= set(det)
    assert det["name"] == "astro" and det["reason"] is None and det["inliers"] >= 30
    assert np.abs(np.array(det["corners_px"]) - mild_scene.corners_px["astronaut"]).max() < 1.5
    T = np.array(det["pose"])
    assert T.shape == (4, 4) and abs(T[2, 3] - 0.6) < 0.01
    assert len(det["euler_deg"]) == 3
    drawn = cv2.imread(str(out))
    assert drawn.shape == (480, 640, 3) and (drawn != cv2.imread(str(files / "rgb.png"))).any()


def test_depth_scale_reads_a_bop_depth_png(files, mild_scene):
    """A BOP export's depth PNG (0.1 mm units) read with --depth-scale 0.1 gives the metres a plain
    millimetre PNG gives; the same file read as millimetres puts the object 10x too far."""
    from hri.perception.cli import load_depth

    mm = load_depth(files / "depth.png")
    bop = load_depth(files / "depth_bop.png", 0.1)
    assert np.nanmax(np.abs(bop - mm)) <= 0.0006
    assert np.nanmedian(load_depth(files / "depth_bop.png") / mm) == pytest.approx(10.0, rel=1e-3)
    with pytest.raises(InputError, match="--depth-scale"):
        load_depth(files / "depth.png", 0.0)


def test_npy_depth_and_missing_K_give_a_reason(files):
    res = run(["--template", f"astro={files / 'astro.png'}:0.3", "--rgb", str(files / "rgb.png"),
               "--depth", str(files / "depth.npy"), "--K", str(files / "K_list.json"), "--pose", "depth_plane", "--json"])
    assert res.exit_code == 0 and json.loads(res.output)[0]["pose"] is not None
    res = run(["--template", f"astro={files / 'astro.png'}:0.3", "--rgb", str(files / "rgb.png"), "--json"])
    (det,) = json.loads(res.output)
    assert det["pose"] is None and "K" in det["reason"]


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--rgb", "{d}/not_image.png"], "not a readable image"),
        (["--rgb", "{d}/missing.png"], "no such file"),
        (["--rgb", "{d}/rgb.png", "--depth", "{d}/small.npy"], "does not match"),
        (["--rgb", "{d}/rgb.png", "--K", "{d}/bad_K.json"], "K must"),
        (["--rgb", "{d}/rgb.png", "--depth", "{d}/K.json"], ".png (uint16 mm) or .npy"),
        (["--rgb", "{d}/rgb.png", "--descriptor", "surf"], "patented"),
        (["--rgb", "{d}/rgb.png", "--second-look", "blur:3"], "expected one of clahe, gamma"),
        (["--rgb", "{d}/rgb.png", "--second-look", "clahe:2@9"], "scale must be in [1, 3]"),
    ],
)
def test_bad_input_raises_input_error(files, extra, message):
    res = run(["--template", f"astro={files / 'astro.png'}:0.3"] + [a.format(d=files) for a in extra])
    assert isinstance(res.exception, InputError) and message in str(res.exception)


def test_second_look_finds_a_dark_object_the_first_look_misses(files, K, background):
    """The cat's face in shadow (a quarter of its light) beside a bright window, as in
    tests/perception/test_second_look.py: found only with --second-look, and said so."""
    from skimage import data

    from hri.perception.synthetic import facing_pose, render_planes
    from hri.perception.template import Template

    chelsea = Template("chelsea", data.chelsea(), 0.3)
    scene = render_planes([(chelsea, facing_pose(0.0, 0.0, 0.7, (8, -10, 5)))], K, background=background,
                          background_depth_m=1.2)
    dark = scene.rgb.astype(float) * 0.25
    dark[:, 480:] = 250.0
    cv2.imwrite(str(files / "chelsea.png"), cv2.cvtColor(data.chelsea(), cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(files / "dark.png"), cv2.cvtColor(dark.astype(np.uint8), cv2.COLOR_RGB2BGR))
    args = ["--template", f"chelsea={files / 'chelsea.png'}:0.3", "--rgb", str(files / "dark.png")]
    assert json.loads(run(args + ["--json"]).output) == []
    (det,) = json.loads(run(args + ["--second-look", "clahe:2", "--json"]).output)
    assert det["name"] == "chelsea" and det["second_look"] is True
    assert np.abs(np.array(det["corners_px"]) - scene.corners_px["chelsea"]).max() < 2.0
    assert "found by the second look" in run(args + ["--second-look", "gamma:0.5", "--second-look", "clahe:2"]).output


def test_template_spec_parsing():
    assert parse_template_spec("box=C:/x/y.png:0.25") == ("box", Path("C:/x/y.png"), 0.25)
    for bad in ("box.png:0.2", "box=box.png", "box=box.png:-1", "box=box.png:wide"):
        with pytest.raises(InputError, match="--template"):
            parse_template_spec(bad)


def test_hri_detect_exits_2_with_one_line(files):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, "-m", "evaluation.cli", "detect", "--template", f"astro={files / 'astro.png'}:0", "--rgb", str(files / "rgb.png")],
        capture_output=True, text=True, env=env, cwd=ROOT, timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "width must be > 0" in proc.stderr


def test_descriptor_by_module_reference(files):
    res = run(["--template", f"astro={files / 'astro.png'}:0.3", "--rgb", str(files / "rgb.png"),
               "--descriptor", "tests.perception.user_modules:RootSift", "--pose", "ippe", "--K", str(files / "K.json"), "--json"])
    assert res.exit_code == 0, res.output
    (det,) = json.loads(res.output)
    assert det["name"] == "astro" and det["inliers"] >= 30 and det["method"] == "ippe"
    res = run(["--template", f"astro={files / 'astro.png'}:0.3", "--rgb", str(files / "rgb.png"), "--descriptor", "nope"])
    assert isinstance(res.exception, InputError) and "unknown feature extractor 'nope'" in str(res.exception)
