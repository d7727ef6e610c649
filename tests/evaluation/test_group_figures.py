"""Per-group figures over a population (issue 14): by_group keys, worst-group gates naming the group,
the person suites' population cases, one world per group, the rotation suite's per-object limits."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from evaluation import runner
from evaluation.context import Context
from evaluation.gates import Gate, check_gates, format_failure
from evaluation.group_figures import median_figure, rate_figure
from evaluation.suite import SuiteOptions

# "dark" is made to fail on purpose: the tiny suite's stand-in module is right only on light skin.
TWO = ('[[group]]\nname = "light"\nskin_rgba = [0.9, 0.8, 0.7]\n'
       '[[group]]\nname = "dark"\nskin_rgba = [0.3, 0.2, 0.1]\nlighting = "dim"\n')


@pytest.fixture
def two_groups(tmp_path):
    path = tmp_path / "two.toml"
    path.write_text(TWO)
    return str(path)


def run_tiny(tmp_path, name, gates=None, **extra):
    cfg = runner.EvalConfig(suites=("tiny",), seed=3, extra=extra)
    return runner.run_eval(cfg, tmp_path / name, jobs=1, gates_path=gates, progress=False)


def test_by_group_keys_and_worst_group_gate(tmp_path, tiny_registered, two_groups):
    gates = tmp_path / "gates.toml"
    gates.write_text('[[gate]]\nkey = "tiny.worst_group.ok_rate"\nop = ">="\nvalue = 0.9\n'
                     '[[gate]]\nkey = "tiny.by_group.light.ok_rate"\nop = ">="\nvalue = 0.9\n')
    res = run_tiny(tmp_path, "run", gates=gates, population=two_groups)
    s = json.loads((tmp_path / "run" / "summary.json").read_text())["tiny"]
    assert s["count"] == 12
    assert s["by_group.light.ok_rate"] == 1.0 and s["by_group.dark.ok_rate"] == 0.0
    assert s["worst_group.ok_rate"] == 0.0 and s["worst_group_name.ok_rate"] == "dark" and s["gap.ok_rate"] == 1.0
    lo, hi, n = s["group_interval.dark.ok_rate"]
    assert n == 6 and lo == 0.0 and 0.0 < hi < 0.5  # Wilson: 0 of 6
    assert s["population"]["groups"] == ["light", "dark"] and s["population"]["per_group"] == "spread"
    failed, passed = [o for o in res.gate_outcomes if o.status == "failed"], [o for o in res.gate_outcomes if o.status == "passed"]
    assert [o.gate.key for o in failed] == ["tiny.worst_group.ok_rate"]
    assert [o.gate.key for o in passed] == ["tiny.by_group.light.ok_rate"]
    assert "worst group: dark" in format_failure(failed[0])
    report = (tmp_path / "run" / "report.md").read_text()
    assert "| dark | 0.000 [0.00, " in report and "| **worst group** | 0.000 (dark) |" in report
    assert (tmp_path / "run" / "tiny_by_group.png").is_file()


def test_per_group_full_gives_every_group_every_case(tmp_path, tiny_registered, two_groups):
    run_tiny(tmp_path, "full", population=two_groups, per_group="full")
    s = json.loads((tmp_path / "full" / "summary.json").read_text())["tiny"]
    assert s["count"] == 24 and s["population"]["per_group"] == "full"
    assert s["group_interval.light.ok_rate"][2] == 12 and s["group_interval.dark.ok_rate"][2] == 12


def test_a_group_without_rows_is_the_worst(tmp_path, tiny_registered, two_groups):
    run_tiny(tmp_path, "one", population=two_groups, n=1)  # one case: only "light" gets it
    s = json.loads((tmp_path / "one" / "summary.json").read_text())["tiny"]
    assert s["by_group.light.ok_rate"] == 1.0 and s["worst_group_name.ok_rate"] == "dark"
    assert s["worst_group.ok_rate"] is None  # NaN in summary.json: a gate on it fails
    outcome = check_gates([Gate("tiny.worst_group.ok_rate", ">=", 0.5)], {"tiny": s}, quick=False)[0]
    assert outcome.status == "failed" and "worst group: dark" in format_failure(outcome)


def test_figures():
    f = rate_figure([True, True, False, None])
    assert (f.value, f.n) == (pytest.approx(2 / 3), 3) and 0 < f.lo < 2 / 3 < f.hi < 1
    assert rate_figure([]).n == 0
    m = median_figure([1.0, 2.0, 3.0, float("nan"), None, 10.0], seed=0)
    assert m.value == 2.5 and m.n == 4 and m.lo <= 2.5 <= m.hi


@pytest.mark.parametrize("suite, person_kinds", [("pointing", {"table5", "ooi"}), ("uoi", {"rerender", "scenario"}),
                                                  ("fusion", {"e2e"})])
def test_person_suites_spread_over_the_population(two_groups, suite, person_kinds):
    from evaluation.suites import SUITES
    from evaluation.executors.worker import load_suite

    s = load_suite(SUITES[suite])
    cases = s.cases(SuiteOptions(extra={"population": two_groups}))
    kind = (lambda c: c["part"]) if suite == "pointing" else (lambda c: c["kind"])
    person = [c for c in cases if kind(c) in person_kinds]
    assert person and all(c["population_group"] in ("light", "dark") and c["group"].endswith(c["population_group"])
                          for c in person)
    assert all(c["appearance"]["skin_rgba"][0] == (0.3 if c["population_group"] == "dark" else 0.9) for c in person)
    assert all((c["lighting"] is None) == (c["population_group"] == "light") for c in person)
    assert not any("population_group" in c for c in cases if kind(c) not in person_kinds)
    strata = {"pointing": lambda c: (c["part"], c.get("distance_m"), c.get("target")),
              "uoi": lambda c: (c["kind"], c.get("scenario")),
              "fusion": lambda c: "feedback" if c["truth"] == "feedback" else c["cue"]}[suite]
    count = Counter((strata(c), c["population_group"]) for c in person)
    for stratum in {strata(c) for c in person}:  # each group gets an even share of every stratum
        assert abs(count[(stratum, "light")] - count[(stratum, "dark")]) <= 1
    full = [c for c in s.cases(SuiteOptions(extra={"population": two_groups, "per_group": "full"})) if kind(c) in person_kinds]
    per_group = Counter(c["population_group"] for c in full)  # every group the whole grid, ids unique
    assert per_group["light"] == per_group["dark"] >= len(person) / 2 and len({c["case_id"] for c in full}) == len(full)


def test_population_world_one_per_kind_and_appearance():
    from evaluation.scenes_shared import population_world
    from evaluation.suites.uoi import stage
    from sim.appearance import Lighting, PersonAppearance

    dark = PersonAppearance(skin_rgba=(0.3, 0.2, 0.1, 1.0)).to_dict()
    ctx, built = Context(SuiteOptions()), []

    def build(look):
        built.append(look)
        return stage(1.85, look)

    try:
        a = population_world(ctx, "stage", {"appearance": dark, "lighting": "dim"}, build)
        assert population_world(ctx, "stage", {"appearance": dark, "lighting": None}, build) is a
        assert len(built) == 1 and a.world.lighting is None
        head = a.world.model.geom("left/cranium")
        assert tuple(round(float(v), 3) for v in head.rgba) == (0.3, 0.2, 0.1, 1.0)
        b = population_world(ctx, "stage", {"lighting": "backlit"}, build)
        assert len(built) == 2 and b is not a and b.world.lighting == Lighting.preset("backlit")
        assert len([k for k in ctx._values if k[0] == "population_world:stage"]) == 1  # the dark stage was closed
    finally:
        ctx.close()


def test_rotation_limit_per_object():
    from evaluation.suites.rotation_limits import object_labels, per_object

    rows = [dict(scene=sc, object=o, axis=axis, sign=sign, seed_index=0, angle_deg=a,
                 recognised=a <= (10 if (o, axis) == ("b", "yaw") else 15))
            for sc in ("x/one.toml", "x/two.toml") for o in ("a", "b") if not (sc == "x/two.toml" and o == "b")
            for axis in ("yaw", "pitch") for sign in (1, -1) for a in (0, 5, 10, 15, 20)]
    out = per_object(rows, object_labels(rows))
    assert set(out["by_object"]) == {"one:a", "two:a", "b"}  # a name in two scenes is told apart by the scene
    assert out["by_object"]["b"]["max_out_of_plane_deg"] == {"yaw": 10.0, "pitch": 15.0}
    assert out["worst_object"]["max_out_of_plane_deg"] == {"yaw": 10.0, "pitch": 15.0}
    assert out["worst_object_name"]["max_out_of_plane_deg"] == {"yaw": "b", "pitch": "one:a"}  # a tie: the first
