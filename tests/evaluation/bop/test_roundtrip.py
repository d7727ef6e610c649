"""BOP round trip: a dataset written by sim.bop, results written by evaluation.bop.results, scored
by evaluation.bop.score; ground truth scores 1, known perturbations give hand-computed errors."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from evaluation.bop import pose_error
from evaluation.bop.dataset import load_dataset
from evaluation.bop.results import Estimate, read_results, write_results
from evaluation.bop.score import evaluate
from hri.errors import InputError
from scenes import bundled_scene
from sim.bop import write_bop
from sim.scene import TableConfig
from sim.scene_file import load_scene
from sim.world import World


def _write(scene_name: str, out, place=None):
    scene = load_scene(bundled_scene(scene_name))
    world = World(dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, profile="ideal"),
                                      table=TableConfig(enabled=False) if place else scene.table))
    if place:
        place(world)
    frame = world.render(seed=0, noise=False)
    world.close()
    write_bop([frame], scene.objects, out)
    return load_dataset(out)


@pytest.fixture(scope="module")
def facing(tmp_path_factory):
    """The astronaut book (190 x 243 x 30 mm) squarely facing the camera at 1 m, nothing else."""
    return _write("single_object", tmp_path_factory.mktemp("facing"),
                  lambda w: w.place_in_front_of_camera("astronaut", 1.0))


@pytest.fixture(scope="module")
def six(tmp_path_factory):
    return _write("six_objects", tmp_path_factory.mktemp("six"))


def _gt_estimates(dataset, score=1.0):
    return [Estimate(s, i, g.obj_id, score, g.R, g.t, 0.5)
            for (s, i), im in dataset.images.items() for g in im.gts]


def test_ground_truth_as_results_scores_one_per_object(six, tmp_path):
    csv = tmp_path / "gt.csv"
    write_results(csv, _gt_estimates(six))
    scores = evaluate(six, read_results(csv))
    assert scores.targets == 6 and scores.average_recall == 1.0
    assert scores.obj_average_recall == {o: 1.0 for o in range(1, 7)}
    assert all(r == 1.0 for e in scores.errors.values() for r in e.recalls)


def test_only_the_top_scored_estimate_per_target_counts(six):
    wrong = [dataclasses.replace(e, t=e.t + [0.0, 0.0, 400.0]) for e in _gt_estimates(six)[:1]]
    below = evaluate(six, _gt_estimates(six, score=1.0) + [dataclasses.replace(wrong[0], score=0.5)])
    above = evaluate(six, _gt_estimates(six, score=1.0) + [dataclasses.replace(wrong[0], score=2.0)])
    assert below.average_recall == 1.0 and below.estimates_ignored == 1
    assert above.obj_average_recall[1] == 0.0 and above.obj_average_recall[2] == 1.0


def test_five_mm_shift_and_three_degree_turn_give_the_hand_computed_errors(facing):
    im = facing.images[(0, 0)]
    gt, model = im.gts[0], facing.models[1]
    pts, f = model.mesh.vertices, 525.0
    assert gt.t == pytest.approx([0.0, 0.0, 1000.0], abs=1e-6)
    shift = gt.t + [0.0, 5.0, 0.0]
    assert pose_error.mssd(gt.R, shift, gt.R, gt.t, pts) == pytest.approx(5.0)
    assert pose_error.mspd(gt.R, shift, gt.R, gt.t, im.K, pts) == pytest.approx(f * 5.0 / 1000.0)  # face at 1 m
    # the 5 mm shift moves the face 2.625 px down: rows 176..303 become 179..305 (columns 270..369
    # both), both at 1000 mm, so VSD = (130 - 125) rows / 130 rows for every tau
    from evaluation.bop.dataset import depth_mm
    vsd = pose_error.vsd(gt.R, shift, gt.R, gt.t, depth_mm(im), im.K, model.mesh, 15.0, [0.05, 0.5], model.diameter)
    assert vsd == pytest.approx([5 / 130, 5 / 130])
    turned = gt.R @ Rotation.from_euler("z", 3, degrees=True).as_matrix()  # about the face normal
    chord = 2 * np.hypot(95.0, 121.5) * np.sin(np.radians(1.5))  # the far corners move 2 r sin(1.5 deg)
    assert pose_error.mssd(turned, gt.t, gt.R, gt.t, pts) == pytest.approx(chord)
    assert pose_error.mspd(turned, gt.t, gt.R, gt.t, im.K, pts) == pytest.approx(f * chord / 1000.0)


def test_a_fifty_mm_shift_scores_the_hand_computed_recalls(facing):
    gt = facing.images[(0, 0)].gts[0]
    scores = evaluate(facing, [Estimate(0, 0, 1, 1.0, gt.R, gt.t + [50.0, 0.0, 0.0], -1.0)])
    # MSSD 50 / 309.92 = 0.161: correct at 0.2..0.5 (7 of 10); MSPD 26.25 px: at 30..50 (5 of 10);
    # VSD: columns 270..369 vs 296..395 -> (126 - 74) / 126 = 0.413, correct at 0.45, 0.5 (2 of 10)
    assert scores.errors["mssd"].average_recall == pytest.approx(0.7)
    assert scores.errors["mspd"].average_recall == pytest.approx(0.5)
    assert scores.errors["vsd"].average_recall == pytest.approx(0.2)
    assert scores.average_recall == pytest.approx((0.7 + 0.5 + 0.2) / 3)


def test_a_malformed_row_names_its_line(tmp_path):
    csv = tmp_path / "bad.csv"
    csv.write_text("scene_id,im_id,obj_id,score,R,t,time\n0,0,1,1.0,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n"
                   "0,0,1,1.0,1 0 0 0 1 0 0 0,0 0 1000,-1\n")
    with pytest.raises(InputError, match=r"line 3: R needs 9 numbers"):
        read_results(csv)


def test_hri_bop_eval_scores_and_rejects_in_one_line(six, tmp_path):
    csv = tmp_path / "gt.csv"
    write_results(csv, _gt_estimates(six))
    cmd = [sys.executable, "-m", "evaluation.cli", "bop-eval", str(six.root)]
    ok = subprocess.run(cmd + [str(csv), "--out", str(tmp_path / "s.json")], capture_output=True, text=True,
                        timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.splitlines()[-1].split()[:2] == ["all", "1.000"]
    csv.write_text(csv.read_text() + "0,0,1,high,1 0 0 0 1 0 0 0 1,0 0 1000,0.5\n")
    bad = subprocess.run(cmd + [str(csv)], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "line 8" in bad.stderr
