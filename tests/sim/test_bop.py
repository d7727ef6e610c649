"""The BOP export holds what the frame holds, in BOP's units and layout."""

from __future__ import annotations

import json

import subprocess
import sys

import cv2
import numpy as np
import pytest

from scenes import bundled_scene
from sim.bop import DEPTH_SCALE, write_bop


def test_bop_layout_and_values(single_world, tmp_path):
    world = single_world
    world.place_in_front_of_camera("astronaut", 1.1, yaw_deg=25.0)
    frame = world.render(seed=0, noise=False)
    scene_dir = write_bop([frame], world.scene.objects, tmp_path)
    assert scene_dir == tmp_path / "test" / "000000"
    cam = json.loads((scene_dir / "scene_camera.json").read_text())["0"]
    np.testing.assert_allclose(np.reshape(cam["cam_K"], (3, 3)), frame.K)
    gt = json.loads((scene_dir / "scene_gt.json").read_text())["0"][0]
    T = frame.objects["astronaut"].T_cam_obj
    assert gt["obj_id"] == 1
    np.testing.assert_allclose(np.reshape(gt["cam_R_m2c"], (3, 3)), T[:3, :3])
    np.testing.assert_allclose(gt["cam_t_m2c"], T[:3, 3] * 1000.0)
    depth = cv2.imread(str(scene_dir / "depth" / "000000.png"), cv2.IMREAD_UNCHANGED)
    assert depth.dtype == np.uint16
    valid = np.isfinite(frame.depth)
    np.testing.assert_allclose(depth[valid] * cam["depth_scale"] / 1000.0, frame.depth[valid], atol=DEPTH_SCALE / 1000)
    assert (depth[~valid] == 0).all()
    rgb = cv2.imread(str(scene_dir / "rgb" / "000000.png"))[..., ::-1]
    assert np.array_equal(rgb, frame.rgb)
    visib = cv2.imread(str(scene_dir / "mask_visib" / "000000_000000.png"), cv2.IMREAD_GRAYSCALE) > 0
    full = cv2.imread(str(scene_dir / "mask" / "000000_000000.png"), cv2.IMREAD_GRAYSCALE) > 0
    assert np.array_equal(visib, frame.masks["astronaut"])
    # unoccluded: the analytic silhouette equals the rendered mask up to a few rasterisation ties
    assert (visib ^ full).sum() <= 0.01 * full.sum()
    info = json.loads((scene_dir / "scene_gt_info.json").read_text())["0"][0]
    assert info["px_count_visib"] == visib.sum() and info["visib_fract"] > 0.99
    models = json.loads((tmp_path / "models" / "models_info.json").read_text())
    assert models["1"]["size_x"] == 190.0 and (tmp_path / "models" / "obj_000001.ply").is_file()


def test_hri_render_writes_a_bop_scene(tmp_path):
    result = subprocess.run([sys.executable, "-m", "evaluation.cli", "render", str(bundled_scene("single_object")),
                             "--out", str(tmp_path), "--seed", "5", "--frames", "2"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    scene_dir = tmp_path / "test" / "000000"
    gt = json.loads((scene_dir / "scene_gt.json").read_text())
    assert set(gt) == {"0", "1"} and gt["0"][0]["cam_t_m2c"][2] == pytest.approx(1000.0)
    d0, d1 = (cv2.imread(str(scene_dir / "depth" / f"00000{i}.png"), cv2.IMREAD_UNCHANGED) for i in (0, 1))
    assert not np.array_equal(d0, d1)  # seeds 5 and 6: different noise
    assert (scene_dir / "mask_visib" / "000001_000000.png").is_file()
