"""Gates: dotted key lookup, gates that cannot switch themselves off, strict gates files, JUnit XML,
and `hri gates check` on a finished run folder."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest
from typer.testing import CliRunner

from evaluation.cli import app
from evaluation.gates import Gate, check_gates, format_failure, load_gates, lookup
from evaluation.junit import junit_tree
from hri.errors import InputError

SUMMARY = {"run": {"suites": ["rotation", "pointing"], "quick": True},
           "rotation": {"sift": {"max_out_of_plane_deg": {"yaw": 50.0, "pitch": 47.5}, "recognition_rate": 0.7}},
           "pointing": {"mediapipe": {"1.22": {"accuracy": 0.9}}}}


def test_lookup_nested_and_dotted_keys():
    summary = {"pointing": {"mediapipe": {"1.22": {"accuracy": 0.99}}}, "rotation": {"sift": {"x": 1.0}}}
    assert lookup(summary, "pointing.mediapipe.1.22.accuracy") == 0.99
    assert lookup(summary, "rotation.sift.x") == 1.0


def test_typo_in_key_of_a_suite_that_ran_fails_naming_the_closest_keys():
    gate = Gate("rotation.sift.max_out_of_plane_deg.yaww", ">=", 35, quick=True)
    (out,) = check_gates([gate], SUMMARY, quick=True)
    assert out.status == "failed"
    assert "suite rotation ran" in out.reason
    assert "closest: rotation.sift.max_out_of_plane_deg.yaw" in out.reason


def test_skipped_only_when_the_suite_did_not_run_or_full_gate_on_quick_run():
    gates = [Gate("gaze.angular_error_deg_median", "<=", 5, quick=True),
             Gate("pointing.mediapipe.2.44.accuracy", ">=", 0.95, quick=True),
             Gate("pointing.mediapipe.1.22.accuracy", ">=", 0.95, quick=True),
             Gate("rotation.sift.recognition_rate", ">=", 0.5, quick=False)]
    gaze, missing, low, full = check_gates(gates, SUMMARY, quick=True)
    assert (gaze.status, gaze.reason) == ("skipped", "suite gaze did not run")
    assert missing.status == "failed" and "key missing" in missing.reason
    assert (low.status, low.actual) == ("failed", 0.9)
    assert (full.status, full.reason) == ("skipped", "not a quick gate")
    (full,) = check_gates(gates[3:], SUMMARY, quick=False)
    assert full.status == "passed"


def test_non_numeric_summary_value_fails():
    summary = {"run": {"suites": ["s"]}, "s": {"a": None, "b": {"c": 1}, "d": True}}
    outs = check_gates([Gate("s.a", ">=", 0), Gate("s.b", ">=", 0), Gate("s.d", ">=", 0)], summary, quick=False)
    assert [o.status for o in outs] == ["failed"] * 3


@pytest.mark.parametrize("body, message", [
    ("key = 'a.b'\nop = '>='\nvalue = 1\nthreshold = 2\n", "unknown key(s) ['threshold']"),
    ("key = 'a.b'\nop = '=>'\nvalue = 1\n", "'op' must be one of"),
    ("key = 'a.b'\nop = '>='\nvalue = '0.5'\n", "'value' must be a number"),
    ("key = 'a.b'\nop = '>='\nvalue = true\n", "'value' must be a number"),
    ("key = 'a.b'\nop = '>='\nvalue = nan\n", "'value' must be a finite number"),
    ("op = '>='\nvalue = 1\n", "missing field 'key'"),
    ("key = 'a.b'\nvalue = 1\n", "missing field 'op'"),
    ("key = 'a..b'\nop = '>='\nvalue = 1\n", "'key' must be a non-empty dotted string"),
    ("key = 'a.b'\nop = '>='\nvalue = 1\nquick = 'yes'\n", "'quick' must be true or false"),
    ("key = 'a.b'\nop = '>='\nvalue = 1\nname = 3\n", "'name' must be a string"),
])
def test_bad_gate_names_file_and_gate_in_one_line(tmp_path, body, message):
    path = tmp_path / "g.toml"
    path.write_text("[[gate]]\nkey = 'ok.x'\nop = '<'\nvalue = 1\n\n[[gate]]\n" + body)
    with pytest.raises(InputError) as err:
        load_gates(path)
    text = str(err.value)
    assert message in text and text.startswith(f"{path}: gate #2") and "\n" not in text


def test_duplicate_gate_name_is_rejected(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text("[[gate]]\nkey = 'a.x'\nop = '<'\nvalue = 1\nname = 'same'\n"
                    "[[gate]]\nkey = 'a.y'\nop = '<'\nvalue = 2\nname = 'same'\n")
    with pytest.raises(InputError, match=r"gate #2 \('same'\): duplicate gate 'same' \(also gate #1\)"):
        load_gates(path)


def test_bundled_gates_file_is_valid():
    from pathlib import Path

    gates = load_gates(Path(__file__).resolve().parents[2] / "gates.toml")
    assert len({g.label for g in gates}) == len(gates) > 0


def test_junit_has_one_testcase_per_gate_with_failure_and_skipped():
    gates = [Gate("rotation.sift.recognition_rate", ">=", 0.5, quick=True),
             Gate("pointing.mediapipe.1.22.accuracy", ">=", 0.95, quick=True, name="pointing <tight> & \"quoted\""),
             Gate("gaze.ooi_accuracy", ">=", 0.9, quick=True)]
    root = ET.fromstring(ET.tostring(junit_tree(check_gates(gates, SUMMARY, quick=True)).getroot()))
    (suite,) = root.findall("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("skipped")) == ("3", "1", "1")
    passed, failed, skipped = suite.findall("testcase")
    assert passed.find("failure") is None and passed.find("skipped") is None
    assert failed.get("name") == 'pointing <tight> & "quoted"' and failed.get("classname") == "gates.pointing"
    message = failed.find("failure").get("message")
    assert "= 0.9" in message and "required >= 0.95" in message
    assert skipped.find("skipped").get("message") == "suite gaze did not run"


def _run_dir(tmp_path, summary):
    run = tmp_path / "run"
    run.mkdir()
    (run / "summary.json").write_text(json.dumps(summary))
    return run


def test_gates_check_on_a_finished_run(tmp_path):
    run = _run_dir(tmp_path, SUMMARY)
    gates = tmp_path / "gates.toml"
    gates.write_text("[[gate]]\nkey = 'rotation.sift.max_out_of_plane_deg.yaw'\nop = '>='\nvalue = 35\nquick = true\n"
                     "[[gate]]\nkey = 'gaze.ooi_accuracy'\nop = '>='\nvalue = 0.9\nquick = true\n")
    res = CliRunner().invoke(app, ["gates", "check", str(gates), str(run), "--junit", str(tmp_path / "ci" / "j.xml")])
    assert res.exit_code == 0, res.output
    assert "all 1 checked gate(s) passed (1 skipped)" in res.output
    cases = list(ET.parse(tmp_path / "ci" / "j.xml").getroot().iter("testcase"))
    assert [c.find("skipped") is not None for c in cases] == [False, True]
    gates.write_text("[[gate]]\nkey = 'rotation.sift.max_out_of_plane_deg.yaww'\nop = '>='\nvalue = 35\nquick = true\n")
    res = CliRunner().invoke(app, ["gates", "check", str(gates), str(run)])
    assert res.exit_code == 1
    assert "closest: rotation.sift.max_out_of_plane_deg.yaw" in res.output
    assert "1 gate(s) failed of 1 checked (0 skipped)" in res.output


def test_gates_check_respects_the_runs_quick_flag(tmp_path):
    run = _run_dir(tmp_path, {**SUMMARY, "run": {**SUMMARY["run"], "quick": False}})
    gates = tmp_path / "gates.toml"
    gates.write_text("[[gate]]\nkey = 'pointing.mediapipe.1.22.accuracy'\nop = '>='\nvalue = 0.95\n")
    assert CliRunner().invoke(app, ["gates", "check", str(gates), str(run)]).exit_code == 1
    run2 = tmp_path / "quick"
    run2.mkdir()
    (run2 / "summary.json").write_text(json.dumps(SUMMARY))
    res = CliRunner().invoke(app, ["gates", "check", str(gates), str(run2)])
    assert res.exit_code == 0 and "(1 skipped)" in res.output


def test_eval_writes_junit_and_prints_the_gate_table(tmp_path, tiny_registered):
    gates = tmp_path / "gates.toml"
    gates.write_text("[[gate]]\nkey = 'tiny.count'\nop = '=='\nvalue = 12\n"
                     "[[gate]]\nkey = 'tiny.cuont'\nop = '>='\nvalue = 1\n"
                     "[[gate]]\nkey = 'gaze.ooi_accuracy'\nop = '>='\nvalue = 0.9\n")
    junit = tmp_path / "ci" / "junit.xml"
    res = CliRunner().invoke(app, ["eval", "--suite", "tiny", "--out", str(tmp_path / "run"), "--jobs", "1",
                                   "--gates", str(gates), "--junit", str(junit)])
    assert res.exit_code == 1, res.output
    assert "  pass       12 == 12     tiny.count == 12" in res.output
    assert "closest: tiny.count" in res.output
    root = ET.parse(junit).getroot()
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert set(cases) == {"tiny.count == 12", "tiny.cuont >= 1", "gaze.ooi_accuracy >= 0.9"}
    assert cases["tiny.count == 12"].find("failure") is None
    assert "key missing" in cases["tiny.cuont >= 1"].find("failure").get("message")
    assert cases["gaze.ooi_accuracy >= 0.9"].find("skipped") is not None


def test_a_failed_worst_group_gate_says_whether_its_interval_reaches_the_goal():
    def summary(lo, hi, n):
        return {"fusion": {"worst_group": {"e2e_accuracy": 0.5}, "worst_group_name": {"e2e_accuracy": "dim"},
                           "group_interval": {"dim": {"e2e_accuracy": [lo, hi, n]}}}}

    gate = Gate("fusion.worst_group.e2e_accuracy", ">=", 0.9)
    few = format_failure(check_gates([gate], summary(0.09, 0.91, 2), quick=False)[0])
    assert "worst group: dim" in few and "[0.09, 0.91] (2 samples) reaches the goal" in few
    many = format_failure(check_gates([gate], summary(0.30, 0.70, 40), quick=False)[0])
    assert "(40 samples) lies wholly outside the goal: this group misses it" in many
    # a "lower is better" gate: an interval above the goal misses it, one that dips below reaches it
    deg = Gate("fusion.worst_group.e2e_accuracy", "<=", 0.4)
    assert "wholly outside" in format_failure(check_gates([deg], summary(0.45, 0.6, 9), quick=False)[0])
    assert "reaches the goal" in format_failure(check_gates([deg], summary(0.35, 0.6, 9), quick=False)[0])
    # a gate on anything but a worst group, or a summary without intervals, says nothing of them
    plain = {"fusion": {"worst_group": {"e2e_accuracy": 0.5}, "worst_group_name": {"e2e_accuracy": "dim"}}}
    assert "interval" not in format_failure(check_gates([gate], plain, quick=False)[0])
