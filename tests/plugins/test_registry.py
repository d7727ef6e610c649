"""Registries: a user's module of every interface registered by entry point is found by name, listed
by `hri list` with its distribution, called through the framework's checks; broken ones give one
InputError line naming the plugin and what is wrong (exit 2 from the command)."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from evaluation import cli
from hri import interfaces as I
from hri.errors import InputError
from hri.landmarks.types import BodyKeypoints
from hri.registry import Registry
from hri.verbal.command import ParsedCommand
from tests.plugins import toy_modules as toy

RGB = np.full((240, 320, 3), 128, np.uint8)


def hri(capsys, monkeypatch, *args) -> tuple[int, str, str]:
    """`hri ARGS` in this process through the console entry point: (exit code, stdout, stderr)."""
    monkeypatch.setattr(sys, "argv", ["hri", *args])
    with pytest.raises(SystemExit) as done:
        cli.main()
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


@pytest.mark.parametrize("key, cls", [
    ("feature_extractors", toy.ToyFeatures), ("pose_estimators", toy.ToyPose), ("body_landmarkers", toy.ToyBody),
    ("face_landmarkers", toy.ToyFace), ("command_parsers", toy.ToyParser), ("speech_recognizers", toy.ToySpeech)])
def test_a_plugin_of_every_interface_is_found_by_name(toy_distribution, key, cls):
    reg = I.REGISTRIES[key]
    assert "toy" in reg.names() and reg.source("toy") == "entry point"
    assert "toy-hri-plugin 1.0" in reg.origin("toy") and reg.group in reg.origin("toy")
    module = reg.create("toy")
    assert type(module) is cls and reg.label(module) == f"{reg.kind} 'toy'"


def test_a_module_attr_reference_works_where_a_name_does():
    parser = I.COMMAND_PARSERS.create("tests.plugins.toy_modules:ToyParser", action="take")
    assert I.call_parser(parser, "the book") == ParsedCommand(action="take", object="book")


def test_hri_list_shows_builtins_and_plugins_with_their_distribution(toy_distribution, capsys, monkeypatch):
    code, out, _ = hri(capsys, monkeypatch, "list", "--json")
    table = json.loads(out)
    assert code == 0 and set(table) == set(I.REGISTRIES)
    for key in I.REGISTRIES:
        rows = {r["name"]: r for r in table[key]}
        assert rows["toy"]["source"] == "entry point" and "toy-hri-plugin 1.0" in rows["toy"]["origin"]
        assert rows["broken"]["source"] == "entry point"  # listed from metadata, not imported
    parsers = {r["name"]: r for r in table["command_parsers"]}
    assert parsers["bilstm"] == {"name": "bilstm", "source": "built-in", "origin": "hri.verbal.parser:bilstm"}
    assert parsers["rules"]["source"] == "built-in"
    assert {r["name"] for r in table["body_landmarkers"]} >= {"mediapipe", "toy", "bad"}
    code, text, _ = hri(capsys, monkeypatch, "list")
    assert code == 0 and "hri.command_parsers" in text and "tests.plugins.toy_modules:ToyParser" in text


def test_toy_modules_pass_the_checks(toy_distribution):
    gray = RGB[:, :, 0].copy()
    gray[60:180, 80:240] = np.random.default_rng(0).integers(0, 255, (120, 160), dtype=np.uint8)
    points, sizes, desc = I.call_feature_extractor(I.FEATURE_EXTRACTORS.create("toy"), gray)
    assert len(points) > 10 and desc.dtype == np.uint8 and sizes.shape == (len(points),)
    (body,) = I.call_body_landmarker(I.BODY_LANDMARKERS.create("toy"), RGB)
    assert isinstance(body, BodyKeypoints)
    (face,) = I.call_face_landmarker(I.FACE_LANDMARKERS.create("toy"), RGB)
    assert face.points_px.shape == (478, 3)
    assert I.call_recognizer(I.SPEECH_RECOGNIZERS.create("toy"), np.zeros(16000, np.float32), 16000) == "bring me the book"
    # the words in view go only to a transcribe that takes them
    assert I.call_recognizer(I.SPEECH_RECOGNIZERS.create("toy"), np.zeros(16000, np.float32), 16000, {"book"}) == "bring me the book"


class _SaysWhatItSees:
    def transcribe(self, samples, rate_hz, context_words=frozenset()):
        return " ".join(sorted(context_words))


def test_the_words_in_view_reach_a_recogniser_that_takes_them():
    assert I.call_recognizer(_SaysWhatItSees(), np.zeros(10, np.float32), 16000, ["Box", "book"]) == "book box"
    assert I.call_recognizer(_SaysWhatItSees(), np.zeros(10, np.float32), 16000) == ""


@pytest.mark.parametrize("call, reg, wrong", [
    (lambda m: I.call_feature_extractor(m, RGB[:, :, 0]), I.FEATURE_EXTRACTORS, "points must be (N, 2) float32"),
    (lambda m: I.call_body_landmarker(m, RGB), I.BODY_LANDMARKERS, "detect returned an array (9, 2) float64"),
    (lambda m: I.call_face_landmarker(m, RGB), I.FACE_LANDMARKERS, "points_px must be (478, 3) float, got (468, 3)"),
    (lambda m: I.call_parser(m, "bring it"), I.COMMAND_PARSERS, "parse returned a dict"),
    (lambda m: I.call_recognizer(m, np.zeros(10, np.float32), 16000), I.SPEECH_RECOGNIZERS, "returned a NoneType"),
])
def test_a_wrong_output_is_one_line_naming_the_plugin(toy_distribution, call, reg, wrong):
    with pytest.raises(InputError) as err:
        call(reg.create("bad"))
    message = str(err.value)
    assert "\n" not in message and message.startswith(f"{reg.kind} 'bad': ") and wrong in message


def test_a_plugin_that_does_not_import_is_one_line(toy_distribution):
    for reg in I.REGISTRIES.values():
        with pytest.raises(InputError, match=r"plugin 'broken' \(tests.plugins.no_such_module:Thing\): cannot be loaded: "
                                             "ModuleNotFoundError"):
            reg.create("broken")


def test_an_object_without_the_protocol_is_refused_when_built(toy_distribution):
    with pytest.raises(InputError, match="command parser 'notaparser': .*NotAParser has no parse"):
        I.COMMAND_PARSERS.create("notaparser")
    with pytest.raises(InputError, match="unknown command parser 'nope'; registered: bilstm, rules, "):
        I.COMMAND_PARSERS.create("nope")


@pytest.mark.parametrize("args, wrong", [
    (["parse", "--parser", "bad", "bring it"], "command parser 'bad': parse returned a dict"),
    (["parse", "--parser", "broken", "bring it"], "command parser plugin 'broken'"),
    (["parse", "--parser", "toy", "--audio", "x.wav", "--speech", "bad"], "--audio x.wav: no such file"),
])
def test_commands_give_one_line_and_exit_2(toy_distribution, capsys, monkeypatch, args, wrong):
    code, out, err = hri(capsys, monkeypatch, *args)
    assert code == 2 and out == "" and err.count("\n") == 1 and wrong in err


def test_hri_parse_with_a_plugin_parser(toy_distribution, capsys, monkeypatch):
    code, out, _ = hri(capsys, monkeypatch, "parse", "--parser", "toy", "--json", "give me the book")
    assert code == 0 and json.loads(out)["action"] == "bring" and json.loads(out)["object"] == "book"


def test_a_builtin_name_wins_over_a_plugin_of_that_name(tmp_path, monkeypatch):
    from tests.plugins.conftest import write_distribution

    write_distribution(tmp_path, {"hri.command_parsers": {"rules": "ToyParser"}})
    monkeypatch.syspath_prepend(str(tmp_path))
    I.COMMAND_PARSERS.reload()
    try:
        assert I.COMMAND_PARSERS.origin("rules") == "hri.verbal.rules:RuleParser"
        assert any("tests.plugins.toy_modules:ToyParser" in s for s in I.COMMAND_PARSERS.shadowed())
    finally:
        monkeypatch.undo()
        I.COMMAND_PARSERS.reload()


def test_registry_decorator_and_duplicates():
    reg = Registry("widget", "hri.test_widgets")

    @reg.register("Thing")
    class Thing:
        def __init__(self, size: int = 1):
            self.size = size

    assert reg.names() == ["thing"] and reg.source("thing") == "decorator"
    assert reg.create("THING", size=3).size == 3
    with pytest.raises(InputError, match="widget 'thing': cannot be built: TypeError"):
        reg.create("thing", colour="red")
    with pytest.raises(ValueError, match="registered twice"):
        reg.register("thing")(type("Other", (), {}))


def test_pose_estimator_outputs_are_checked(toy_distribution):
    from hri.perception.template import Template

    template = Template("t", np.full((64, 64, 3), 100, np.uint8), 0.1)
    toy_pose = I.POSE_ESTIMATORS.create("toy")
    assert I.call_pose_estimator(toy_pose, np.eye(3), template, None) == (None, "the toy estimator gives no pose")

    class Both:
        name, needs_depth = "both", False

        def estimate(self, *args):
            return "a pose", "and a reason"

    with pytest.raises(InputError, match="exactly one of pose and reason"):
        I.call_pose_estimator(Both(), np.eye(3), template, None)
