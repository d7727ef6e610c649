"""One pointing case: render the case's person and gesture, find the body (`find_body`), classify
both hands from MediaPipe and from noisy ground-truth keypoints with the shipped gesture rule
(`hri.pointing.SHIPPED_RULE`, keys `mp_*`, `kp_*`) and the paper's (`paper_mp_*`, `paper_kp_*`),
pick the pointed object (four rules), and keep the keypoints each rule saw (`mp_keypoints`,
`kp_keypoints`, `true_px`, ...) so a rule can be re-scored on the stored rows; the timing cases
render RGB only (`run_case`)."""

from __future__ import annotations

import time

import numpy as np

from evaluation import modules
from evaluation.context import Context
from evaluation.suites.pointing.cases import HANDS
from evaluation.suites.pointing.scene import CAMERA, OOI_PERSON_M, aim_at_person, case_world, default_world

KEYPOINT_NOISE_PX = 3.0
JITTER_DEG = 12.0


def find_body(rgb, ctx: Context):
    """(one person's BodyKeypoints or None, how they were found) with the chosen body landmarker
    (``--set body_landmarker=NAME``): the built-in MediaPipe landmarker's `PoseLandmarker.search`
    ("full", "mirror", "zoom", ...), any other landmarker's first person ("detect")."""
    body, _, how = find_person(rgb, ctx)
    return body, how


def find_person(rgb, ctx: Context):
    """`find_body` with MediaPipe's metric world landmarks of the BodyKeypoints joints
    (name -> (3,) metres, `PoseLandmarks.world_m`; None from any other landmarker):
    (BodyKeypoints or None, world or None, how)."""
    from hri.interfaces import call_body_landmarker
    from hri.landmarks.pose import MEDIAPIPE_INDEX, PoseLandmarker

    landmarker = modules.module(ctx, "body_landmarker")
    if isinstance(landmarker, PoseLandmarker):
        found, how = landmarker.search_landmarks(rgb)
        if found is None:
            return None, None, how
        return found.body(), {n: found.world_m[i] for n, i in MEDIAPIPE_INDEX.items()}, how
    bodies = call_body_landmarker(landmarker, rgb)
    return (bodies[0], None, "detect") if bodies else (None, None, "none")


def _keypoint_record(body) -> dict:
    """name -> [x_px, y_px, visibility] of every BodyKeypoints joint present (the row's record of
    what the classifier saw, for re-scoring a rule on stored rows)."""
    names = (*body.names(), "left_index", "right_index")
    return {n: [k.x_px, k.y_px, k.visibility] for n in names if (k := getattr(body, n)) is not None}


def run_case(case: dict, ctx: Context) -> dict:
    """The row of one case (Table 5, object of interest or timing)."""
    if case["part"] == "timing":
        return _timing_case(case, ctx)
    from hri.landmarks import BodyKeypoints, Keypoint
    from hri.pointing import nearest_object, object_angles, object_of_interest, pointing_classifier

    # the shipped gesture rule (the headline), the paper's beside it, the shipped one with the index line
    clf, clf_paper = pointing_classifier(), pointing_classifier("paper")
    clf_index = pointing_classifier(line_end="index")
    ooi = case["part"] == "ooi"
    world, person = case_world(case, ctx)
    distance = OOI_PERSON_M if ooi else case["distance_m"]
    if ooi:
        person.place(distance, case["bearing_deg"], case["yaw_deg"])
        target = world.T_world_obj(case["target"])[:3, 3]
        person.point_at(target, case["hand"], bent=case["bent"], target=case["target"])
    else:  # Table 5: the camera looks at the person, whatever their height (`aim_at_person`)
        aim_at_person(world, person, distance, case["bearing_deg"], case["yaw_deg"])
        person.set_arm_preset(case["preset"], case["hand"] or "right", jitter_deg=JITTER_DEG, seed=case["seed"])
    t0 = time.perf_counter()
    frame = world.render(seed=case["seed"], noise=True, depth_and_masks=False)  # RGB and the objects' corners
    t1 = time.perf_counter()
    body, world_m, found_by = find_person(frame.rgb, ctx)
    found = [] if body is None else [body]
    t2 = time.perf_counter()
    truth = person.truth(frame)
    gt_body = BodyKeypoints.from_dict(truth.points_px)
    rng = np.random.default_rng(case["seed"])
    noise = rng.normal(0.0, KEYPOINT_NOISE_PX, (11, 2))
    tips = tuple(Keypoint(*(getattr(gt_body, n).xy + noise[9 + i])) for i, n in enumerate(("left_index", "right_index")))
    noisy = BodyKeypoints.from_arrays(gt_body.xy() + noise[:9], index=tips)
    results = {"kp": clf.classify(noisy)}
    t3 = time.perf_counter()
    results["mp"] = clf.classify(found[0]) if found else None
    t4 = time.perf_counter()
    paper = {"kp": clf_paper.classify(noisy), "mp": clf_paper.classify(found[0]) if found else None}
    index_lines = {"kp": clf_index.classify(noisy), "mp": clf_index.classify(found[0]) if found else None}
    row = dict(case_id=case["case_id"], part=case["part"], population_group=case.get("population_group"),
               distance_m=distance, preset=truth.preset,
               hand=truth.pointing_hand, bent=truth.bent, detected=bool(found), found_by=found_by,
               render_ms=(t1 - t0) * 1000, pose_ms=(t2 - t1) * 1000, classify_ms=(t4 - t3) * 1000)
    for prefix, by_src in (("", results), ("paper_", paper)):
        for src, res in by_src.items():
            for h in HANDS:
                row[f"{prefix}{src}_{h}_pointing"] = bool(res and res.hands[h].pointing)
            row[f"{prefix}{src}_hand"] = res.hand if res else None
            row[f"{prefix}{src}_kind"] = res.kind if res else None
    if found:
        for j in ("left_elbow", "right_elbow", "left_wrist", "right_wrist", "nose"):
            row[f"err_{j}_px"] = float(np.linalg.norm(getattr(found[0], j).xy - truth.points_px[j]))
    # what the classifier saw, to re-score a rule on the stored rows: MediaPipe's keypoints (and
    # metric world landmarks), the noisy ground truth, and the true joints in pixels and camera metres
    row["mp_keypoints"] = _keypoint_record(found[0]) if found else None
    row["mp_world_m"] = {n: [float(v) for v in p] for n, p in world_m.items()} if world_m else None
    row["kp_keypoints"] = _keypoint_record(noisy)
    arm = (*BodyKeypoints.names(), "left_index_tip", "right_index_tip")
    row["true_px"] = {n: [float(v) for v in truth.points_px[n]] for n in arm}
    row["true_cam_m"] = {n: [float(v) for v in truth.points_cam[n]] for n in arm}
    # the pointing forearm inside the image (the paper scored "reliable frames"; at 1.22 m a wide or
    # short person's pointing wrist can leave the frame and MediaPipe then marks it not observed)
    row["pointing_arm_in_view"] = (None if truth.pointing_hand is None else
                                   all(truth.in_view[f"{truth.pointing_hand}_{j}"] for j in ("elbow", "wrist")))
    if ooi:
        quads = {name: t.corners_px for name, t in frame.objects.items()}
        row["target"] = case["target"]
        for src in results:
            wrist, index, pw = results[src], index_lines[src], paper[src]
            # the paper's throughout: its gesture rule and Algorithm 3
            row[f"{src}_ooi_paper"] = object_of_interest(pw.line, quads) if pw and pw.pointing else None
            row[f"{src}_ooi_index"] = object_of_interest(index.line, quads) if index and index.pointing else None
            row[f"{src}_ooi_angle_wrist"] = nearest_object(wrist.line, quads) if wrist and wrist.pointing else None
            row[f"{src}_ooi"] = nearest_object(index.line, quads) if index and index.pointing else None
            if index and index.pointing:  # main rule: next object's angle - the pointed one's (< 0: wrong)
                a = object_angles(index.line, quads)
                others = min(v for n, v in a.items() if n != case["target"])
                row[f"{src}_ooi_margin_deg"] = others - a[case["target"]]
    return row


def _timing_case(case: dict, ctx: Context) -> dict:
    """Render RGB only (its own renderer on the Table-5 world) and run MediaPipe: the per-frame
    cost of the live pipeline, without the ground-truth passes `World.render` adds."""
    import mujoco

    from sim.renderer import Renderer

    world, person = default_world(False, ctx)
    renderer = ctx.memo(("rgb_renderer", False), lambda: Renderer(world.model, CAMERA["height_px"], CAMERA["width_px"]))
    person.place(case["distance_m"])
    person.set_arm_preset(case["preset"], case["hand"])
    from sim.builders.robot import CAMERA_NAME

    cam = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_CAMERA, CAMERA_NAME)
    t0 = time.perf_counter()
    renderer.update_scene(world.data, camera=cam)
    rgb = renderer.render()
    t1 = time.perf_counter()
    find_body(rgb, ctx)
    t2 = time.perf_counter()
    return dict(case_id=case["case_id"], part="timing", rgb_render_ms=(t1 - t0) * 1000, pose_ms=(t2 - t1) * 1000)
