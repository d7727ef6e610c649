"""One uoi case: a Table 4 classifier on the stored facing dataset, a speaking sweep point on the
stored speaking dataset, a fresh facing re-render, or a Figure 23 scene played through
`hri.uoi.UserOfInterest` (`run_case`)."""

from __future__ import annotations

import time

import numpy as np

from evaluation import modules
from evaluation.context import Context
from evaluation.scenes_shared import FACE_OFFSET_M, match_face
from evaluation.suites.uoi.cases import RULE_PREFIX, SCENARIO_FRAMES, SCENARIO_PLACES, SCENARIOS, SPEAKING_SCORED_FROM
from evaluation.suites.uoi.data import (FACING_DATA, FACING_MODEL, N_FACING_FRAMES, SPEAKING_DATA, THETAS, THETAS_M,
                                        calibrate, load_facing_dataset, load_speaking_dataset, speaking_accuracy,
                                        speaking_split, split_70_30)
from evaluation.suites.uoi.scene import (HEIGHTS_M, PEOPLE, cached_stage, landmarker, random_face_spec,
                                         render_face_sequence)
from hri.interfaces import call_face_landmarker

def _facing_case(case: dict, ctx: Context) -> dict:
    from hri.uoi import FacingClassifier, sequence_features

    X, y, _ = ctx.memo(("facing_data", str(FACING_DATA)), load_facing_dataset)
    train, test = split_70_30(len(y), case["seed"])
    t0 = time.perf_counter()
    clf = FacingClassifier(n_frames=N_FACING_FRAMES, classifier=case["classifier"]).fit(X[train], y[train])
    fit_ms = (time.perf_counter() - t0) * 1e3
    feats = sequence_features(X[test])
    t0 = time.perf_counter()
    pred = clf.pipeline_.predict(feats).astype(bool)
    per_sample_ms = (time.perf_counter() - t0) * 1e3 / len(test)
    return {"case_id": case["case_id"], "kind": "facing", "classifier": case["classifier"],
            "accuracy": float((pred == y[test]).mean()), "n_train": int(len(train)), "n_test": int(len(test)),
            "n_components": clf.n_components, "fit_ms": fit_ms, "predict_per_sample_ms": per_sample_ms}


def _speaking_case(case: dict, ctx: Context) -> dict:
    from hri.uoi import LipMotionDetector, SpeakingDetector

    d = ctx.memo(("speaking_data", str(SPEAKING_DATA)), load_speaking_dataset)
    calib, test = speaking_split(d)
    lips, spk, facing = d["lips"][test], d["speaking"][test], d["facing"][test]
    default = SpeakingDetector()
    n = case.get("n_frames", default.n_frames)
    theta = case.get("theta_s", default.theta_s)
    det = SpeakingDetector(theta_s=theta, n_frames=n)
    row = {"case_id": case["case_id"], "kind": "speaking", "sweep": case["sweep"], "n_frames": n, "theta_s": theta,
           "accuracy": speaking_accuracy(lips, spk, det)}
    if case["sweep"] == "main":
        best, _ = calibrate(d["lips"][calib], d["speaking"][calib], lambda t: SpeakingDetector(t, n), THETAS)
        motion = LipMotionDetector()
        best_m, _ = calibrate(d["lips"][calib], d["speaking"][calib], lambda t: LipMotionDetector(t, motion.n_frames), THETAS_M)
        row.update(
            calibrated_theta_s=best, n_test_sequences=int(len(test)),
            accuracy_facing=speaking_accuracy(lips[facing], spk[facing], det),
            accuracy_not_facing=speaking_accuracy(lips[~facing], spk[~facing], det),
            frame_accuracy=speaking_accuracy(lips, spk, SpeakingDetector(theta, 1)),
            motion_theta_m=motion.theta_m, motion_theta_open=motion.theta_open, motion_calibrated_theta_m=best_m, motion_n_frames=motion.n_frames,
            motion_accuracy=speaking_accuracy(lips, spk, motion),
            motion_accuracy_facing=speaking_accuracy(lips[facing], spk[facing], motion),
            motion_accuracy_not_facing=speaking_accuracy(lips[~facing], spk[~facing], motion),
        )
    return row


def _facing_model(ctx: Context):
    from hri.uoi import FacingClassifier

    return ctx.memo(("facing_model", str(FACING_MODEL)), lambda: FacingClassifier.load(FACING_MODEL))


def _rerender_case(case: dict, ctx: Context) -> dict:
    spec = random_face_spec(np.random.default_rng(case["seed"]))
    faces, truths = render_face_sequence(spec, N_FACING_FRAMES, case["seed"], ctx, case)
    row = {"case_id": case["case_id"], "kind": "rerender", "population_group": case.get("population_group"),
           "truth_facing": bool(truths[-1].facing),
           "facing_angle_deg": truths[-1].facing_angle_deg, "distance_m": spec["distance_m"], "detected": False,
           "predicted_facing": None, "facing_score": None, "correct": None}
    if all(f is not None for f in faces):
        from hri.uoi.facing import FACING_THRESHOLD

        score = float(_facing_model(ctx).predict_proba(np.stack([f.mesh for f in faces])[None])[0])
        pred = score >= FACING_THRESHOLD
        row.update(detected=True, predicted_facing=pred, facing_score=score, correct=pred == row["truth_facing"])
    return row


def _scenario_case(case: dict, ctx: Context) -> dict:
    """One Figure 23 scene through one `UserOfInterest` with the shipped speaking rule
    (`hri.uoi.SHIPPED_SPEAKING`) and every other rule of `RULE_PREFIX` compared on the same tracks and
    facing decisions: the users of interest and the person fields are the shipped rule's; each rule's
    users of interest and speaking decisions (counted from SPEAKING_SCORED_FROM on) are its own."""
    from sim.face_motion import FaceScript

    from hri.uoi import SHIPPED_SPEAKING, UserOfInterest, make_speaking_detector

    left_s, right_s, expected = SCENARIOS[case["scenario"]]
    said = {"left": left_s["speaking"], "right": right_s["speaking"]}
    st = cached_stage(HEIGHTS_M[0], ctx, case)
    rng = np.random.default_rng(case["seed"])
    for name, (dist, bearing) in SCENARIO_PLACES.items():
        st.people[name].place(dist + FACE_OFFSET_M + rng.uniform(-0.05, 0.05), bearing + rng.uniform(-2, 2), 0.0)
        # the head centre (12 cm above the neck) moves with the head: read it at rest, not where the
        # worker's previous scene left it (that made a scene's look-at target, and so its faces, depend
        # on the scene played before it: dev seed 2 per_group=full, skin_III c:0 rendered alone vs after a:0, b:0)
        st.people[name].set_head(0.0, 0.0)
    heads = {n: p.points_world()["head_centre"] for n, p in st.people.items()}
    scripts = {}
    for name, s, other in (("left", left_s, "right"), ("right", right_s, "left")):
        look = "point" if s["look"] == "other" else "camera"
        scripts[name] = FaceScript(look=look, point=heads[other] if look == "point" else None, speaking=s["speaking"])
    tracker = UserOfInterest(facing=_facing_model(ctx), speaking=make_speaking_detector(SHIPPED_SPEAKING),
                             compared={rule: make_speaking_detector(rule) for rule in RULE_PREFIX if rule != SHIPPED_SPEAKING})
    mesh = landmarker(ctx.options)
    states, truths = {rule: {} for rule in RULE_PREFIX}, {}
    # per rule and person: per frame from SPEAKING_SCORED_FROM with a decision, right?; frames with the face found, no decision
    speaking_right = {rule: {name: [] for name in PEOPLE} for rule in RULE_PREFIX}
    undecided = {rule: {name: 0 for name in PEOPLE} for rule in RULE_PREFIX}
    trace = {name: [] for name in PEOPLE}  # per frame: None (face not found) or [track id, facing score, lip distance]
    for k, (frame, truth) in enumerate(st.motion.play(scripts, SCENARIO_FRAMES, case["seed"])):
        faces = call_face_landmarker(mesh, frame.rgb)
        matched = {name: match_face(faces, t.head_center_px) for name, t in truth.items()}
        found = tracker.update(faces)
        for rule in RULE_PREFIX:
            for name, face in matched.items():
                s = next((s for f, s in zip(faces, found) if f is face), None) if face is not None else None
                if s is not None and rule != SHIPPED_SPEAKING:
                    s = s.as_rule(rule)
                states[rule][name] = s
                if k + 1 >= SPEAKING_SCORED_FROM and s is not None:  # a face not found: no decision
                    if s.speaking is None:
                        undecided[rule][name] += 1
                    else:
                        speaking_right[rule][name].append(s.speaking == said[name])
        for name, s in states[SHIPPED_SPEAKING].items():
            trace[name].append(None if s is None else [s.track_id, s.facing_score, s.lip_distance])
        truths = truth
    modules.close(mesh)
    got = {rule: sorted(n for n, s in st_.items() if s is not None and s.is_user_of_interest) for rule, st_ in states.items()}
    row = {"case_id": case["case_id"], "kind": "scenario", "population_group": case.get("population_group"),
           "scenario": case["scenario"], "expected": ",".join(expected), "speaking_rule": SHIPPED_SPEAKING,
           "got": ",".join(got[SHIPPED_SPEAKING]), "passed": got[SHIPPED_SPEAKING] == sorted(expected),
           "paper_got": ",".join(got["paper"]), "paper_passed": got["paper"] == sorted(expected),
           **{f"{name}_frames": v for name, v in trace.items()}}
    for rule, prefix in RULE_PREFIX.items():
        for name in PEOPLE:
            v = speaking_right[rule][name]
            row.update({f"{name}_{prefix}speaking_right_frames": int(sum(v)), f"{name}_{prefix}speaking_scored_frames": len(v),
                        f"{name}_{prefix}speaking_undecided_frames": undecided[rule][name]})
    for name in PEOPLE:
        s, paper, t = states[SHIPPED_SPEAKING].get(name), states["paper"].get(name), truths[name]
        row.update({f"{name}_facing_angle_deg": t.facing_angle_deg, f"{name}_truth_facing": bool(t.facing),
                    f"{name}_detected": s is not None,
                    f"{name}_facing": None if s is None else s.facing,
                    f"{name}_facing_score": None if s is None else s.facing_score,
                    f"{name}_speaking": None if s is None else s.speaking,
                    f"{name}_speaking_score": None if s is None else s.speaking_score,
                    f"{name}_paper_speaking": None if paper is None else paper.speaking,
                    f"{name}_paper_speaking_score": None if paper is None else paper.speaking_score})
    return row


def run_case(case: dict, ctx: Context) -> dict:
    """The row of one case, by its kind."""
    run = {"facing": _facing_case, "speaking": _speaking_case, "rerender": _rerender_case, "scenario": _scenario_case}
    return run[case["kind"]](case, ctx)
