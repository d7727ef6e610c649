"""Suite `fusion`: its cases, the paper rows through the suite, scoring, and one rendered scene."""

import os

import pytest

from evaluation.suite import SuiteOptions
from evaluation.suites import fusion

os.environ.setdefault("MUJOCO_GL", "egl")


def test_cases_are_deterministic_and_quick_is_a_subset():
    full, quick = fusion.SUITE.cases(SuiteOptions()), fusion.SUITE.cases(SuiteOptions(quick=True))
    assert full == fusion.SUITE.cases(SuiteOptions())
    ids = [c["case_id"] for c in full]
    assert len(set(ids)) == len(ids) and sum(c["kind"] == "paper" for c in full) == 14
    assert {c["case_id"] for c in quick} < set(ids)
    e2e = [c for c in quick if c["kind"] == "e2e"]
    assert {c["cue"] for c in e2e} == {"pointing", "gaze", "none"} and any(c["truth"] == "feedback" for c in e2e)


def _e2e_row(cue, truth, got, got_text=None):
    return {"kind": "e2e", "case_id": f"e2e/{cue}-{truth}-{got}", "cue": cue, "target": None, "command": "c", "voice": "en",
            "transcript": "c", "transcript_exact": True, "detected_all": True, "pointing_state": "-",
            "pointed": None, "gaze_state": None, "gazed": None, "gazed_truth": None, "truth": truth, "ambiguous": truth == "feedback",
            "got": got, "correct": got == truth, "got_from_text": got_text or got,
            "correct_from_text": (got_text or got) == truth, "got_gaze_ask": got, "correct_gaze_ask": got == truth,
            "got_paper_theta_d": got, "correct_paper_theta_d": got == truth, "reason": None, "render_ms": 1.0, "detect_ms": 1.0,
            "cues_ms": 1.0, "synth_ms": 1.0, "speech_ms": 1.0, "fuse_ms": 1.0}


def test_summary_scores_objects_and_ambiguity_separately(tmp_path):
    rows = [_e2e_row("pointing", "a", "a"), _e2e_row("none", "b", "feedback", "b"), _e2e_row("none", "a", "no action (a)"),
            _e2e_row("none", "feedback", "feedback"), _e2e_row("none", "feedback", "a", "feedback")]
    s = fusion.SUITE.summarize(rows, SuiteOptions())
    assert s["e2e_accuracy"] == pytest.approx(1 / 3) and s["e2e_accuracy_from_text"] == pytest.approx(2 / 3)
    assert s["ambiguity_detected_rate"] == 0.5 and s["ambiguity_detected_rate_from_text"] == 1.0
    assert s["e2e_accuracy_by_cue"] == {"none": 0.0, "pointing": 1.0} and s["e2e_ambiguous_cases"] == 2
    assert s["wrong_guess_rate"] == 0.2  # only the ambiguous scene answered with object "a"
    rows[1].update(missed="b,c", detected_second_look="a")  # b not detected: speech matched nothing
    report = fusion.SUITE.report(rows, s, tmp_path)
    assert report.count("| e2e/") == 5 and "WRONG" in report
    assert report.count("| all |") == 4 and "| missed b, c; second look a |" in report


def test_outcome_of_a_missing_action():
    from hri.fusion import NEED_ACTION, NEED_OBJECT, Feedback

    assert fusion.outcome(Feedback(NEED_ACTION, "no action", ("a",))) == "no action (a)"
    assert fusion.outcome(Feedback(NEED_ACTION, "no action", ("a", "b"))) == "feedback"
    assert fusion.outcome(Feedback(NEED_OBJECT, "2 objects")) == "feedback"


@pytest.fixture(scope="module")
def ctx():
    from evaluation.context import Context

    context = Context(SuiteOptions(quick=True))
    yield context
    context.close()


def test_rendered_pointing_scene_fuses_to_the_pointed_object(ctx):
    """The suite's hri.Pipeline on its rendered pointing layout: objects, the pointed object, fusion."""
    from hri.fusion import Fuser
    from hri.verbal.command import ParsedCommand

    from evaluation.suites.fusion.cases import speech_condition

    case = {"cue": "pointing", "target": "tea_box", "seed": 3, "command": "give me that", "voice": "en-us",
            **speech_condition(3)}
    result, user, *_ = fusion.observe(case, ctx)
    assert sorted(o.id for o in result.objects) == sorted(o.name for o in fusion.E2E_OBJECTS)
    assert user is not None and user.pointed == "tea_box", user and user.pointing_state
    assert result.task.object_id == "tea_box" and result.task.decided_by == "pointing"
    # speech names the other box: pointing wins
    task = Fuser().fuse(result.objects, ParsedCommand(action="give", object="box", color="orange"), user.pointed)
    assert task.object_id == "tea_box" and task.conflicts
    # without the gesture the same words pick the cracker box, in the image frame "left" too
    alone = Fuser().fuse(result.objects, ParsedCommand(action="give", object="box", position="left"))
    assert alone.object_id == "cracker_box"


def test_pointing_layout_shows_the_tallest_persons_whole_head(ctx):
    """The pointing layout's camera (`scene.POINTING_TILT_DEG`) sees the top of the head of the
    development population's tallest person, as well as every object."""
    import numpy as np

    from evaluation.populations import bundled_population, load_population

    tallest = max(load_population(bundled_population("development")).groups, key=lambda g: g.appearance.height_m)
    case = {"cue": "none", "seed": 5, **tallest.case_fields()}
    world, person = fusion.e2e_world("pointing", ctx, case)
    person.set_arm_preset("not_pointing")
    frame = world.render(seed=5, noise=False, depth_and_masks=False)
    T = person.T_world_person()
    top_world = T[:3, 3] + tallest.appearance.height_m * T[:3, 2]  # the crown, above the feet
    T_cam_world = np.linalg.inv(frame.T_world_cam)
    top = frame.K @ (T_cam_world[:3, :3] @ top_world + T_cam_world[:3, 3])
    assert tallest.appearance.height_m >= 1.9 and top[1] / top[2] > 0, top[1] / top[2]
    assert all(o.corners_px[:, 1].max() < frame.rgb.shape[0] for o in frame.objects.values())
