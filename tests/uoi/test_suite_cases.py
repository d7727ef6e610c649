"""The uoi suite's Figure 23 scenes over a population: every group gets a scene whose speaking can be
decided, and its speaking figures per rule."""

from collections import Counter, defaultdict

import pytest

from evaluation.populations import load_population
from evaluation.suite import SuiteOptions
from evaluation.suites.uoi.cases import SCENARIOS, SPEAKING_SCENARIO, cases
from evaluation.suites.uoi.summary import _scene_speaking, _scene_undecided

DEV = "populations/development.toml"


def _scenes(**extra):
    return [c for c in cases(SuiteOptions(seed=1, extra={"population": DEV, **extra})) if c["kind"] == "scenario"]


def test_a_spread_run_gives_every_group_a_decidable_scene_and_one_other():
    scenes = _scenes()
    per_group = defaultdict(list)
    for c in scenes:
        per_group[c["population_group"]].append(c["scenario"])
    assert len(per_group) == len(load_population(DEV).groups) and len({c["case_id"] for c in scenes}) == len(scenes)
    for got in per_group.values():
        assert sorted(got)[0] == SPEAKING_SCENARIO and len(got) == 2 and got[0] != got[1]
    others = Counter(c["scenario"] for c in scenes if c["scenario"] != SPEAKING_SCENARIO)
    assert set(others) == set(SCENARIOS) - {SPEAKING_SCENARIO} and max(others.values()) - min(others.values()) <= 1


def test_per_group_full_keeps_every_scenario_three_times_with_the_old_ids_and_seeds():
    scenes = _scenes(per_group="full")
    group = scenes[0]["population_group"]
    mine = sorted(c["case_id"].split("/", 1)[1] for c in scenes if c["population_group"] == group)
    assert mine == sorted(f"scenario:{name}:{i}" for name in SCENARIOS for i in range(3))


def test_scene_speaking_counts_each_rule_and_skips_rows_without_its_keys():
    row = {"left_speaking_right_frames": 3, "left_speaking_scored_frames": 4, "right_speaking_right_frames": 0,
           "right_speaking_scored_frames": 0, "left_motion_speaking_right_frames": 4, "left_motion_speaking_scored_frames": 4,
           "right_motion_speaking_right_frames": 2, "right_motion_speaking_scored_frames": 2,
           "left_motion_speaking_undecided_frames": 0, "right_motion_speaking_undecided_frames": 2}
    paper, motion = _scene_speaking([row], "paper"), _scene_speaking([row], "lip_motion")
    assert (paper.value, paper.n) == (0.75, 4) and (motion.value, motion.n) == (1.0, 6)
    assert _scene_undecided([row], "lip_motion") == 2 and _scene_undecided([row], "paper") == 0
    empty = _scene_speaking([{}], "lip_motion")  # a group with no decided frame: no figure, not 0
    assert empty.n == 0 and empty.value != empty.value
    with pytest.raises(KeyError):
        _scene_speaking([row], "lips")


def test_a_scene_face_without_a_facing_decision_is_not_scored_as_a_facing_error():
    from evaluation.suites.uoi.summary import _rendered_facing

    def person(name, detected, facing, truth):
        return {f"{name}_detected": detected, f"{name}_facing": facing, f"{name}_truth_facing": truth}

    rows = [{"kind": "scenario", **person("left", True, None, False), **person("right", True, True, True)},
            {"kind": "scenario", **person("left", False, None, False), **person("right", True, False, True)},
            {"kind": "rerender", "detected": True, "correct": True}]
    f = _rendered_facing(rows)
    assert (f.value, f.n) == (2 / 3, 3)  # the young track (facing None) and the face not found are left out


def test_a_rendered_scene_does_not_depend_on_the_scene_played_before_it():
    """Renders three Figure 23 scenes through the real face mesh: a scene's row (faces, lips, decisions)
    is the same played first in a worker and played after another scene left the heads turned."""
    import json

    from evaluation.context import Context
    from evaluation.suites.uoi.run import run_case

    options = SuiteOptions(seed=2, extra={"population": DEV, "per_group": "full"})
    group = [c for c in cases(options) if c["kind"] == "scenario" and c["population_group"] == "skin_III"]
    first, scene = (next(c for c in group if c["case_id"].endswith(f"c_face_each_other_both_speak:{i}")) for i in (1, 0))
    alone = run_case(scene, Context(options))
    ctx = Context(options)
    run_case(first, ctx)
    after = run_case(scene, ctx)
    assert json.dumps(alone, sort_keys=True) == json.dumps(after, sort_keys=True)
