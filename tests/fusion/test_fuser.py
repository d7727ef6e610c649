"""Fusion rules: pointing over speech, gaze, image-frame positions, unknown names, empty views, navigation."""

from types import SimpleNamespace

import numpy as np
import pytest

from hri.errors import InputError
from hri.fusion import NEED_ACTION, NEED_OBJECT, Feedback, Fuser, SceneObject, TaskConfiguration, objects_from_detections, resolve_position
from hri.verbal.command import ParsedCommand


def cmd(**slots) -> ParsedCommand:
    return ParsedCommand(**{k: slots.get(k) for k in ("action", "object", "color", "size", "position", "destination")})


@pytest.fixture
def table():
    """Two books and a Cheez-It box, left to right in the image."""
    return [
        SceneObject("book-1", "book", {"color": "green"}, (170, 300)),
        SceneObject("book-2", "book", {"color": "red"}, (320, 300)),
        SceneObject("cheez-it", "box", {"color": "red", "size": "large"}, (470, 290)),
    ]


def test_pointing_wins_over_conflicting_speech(table):
    result = Fuser().fuse(table, cmd(action="bring", object="book", color="red"), pointed="cheez-it")
    assert isinstance(result, TaskConfiguration)
    assert (result.object_id, result.object_name, result.decided_by, result.cues) == ("cheez-it", "box", "pointing", ("pointing",))
    assert len(result.conflicts) == 1 and "book-2" in result.conflicts[0]


def test_pointing_resolves_what_speech_leaves_ambiguous(table):
    # speech "the book" (a missed colour word) matches two books; pointing picks one and agrees
    result = Fuser().fuse(table, cmd(action="bring", object="book"), pointed="book-1")
    assert (result.object_id, result.cues, result.conflicts) == ("book-1", ("pointing", "speech"), ())


def test_pointing_wins_over_gaze_and_gaze_wins_over_speech(table):
    fuser = Fuser()
    both = fuser.fuse(table, cmd(action="bring"), pointed="book-2", gazed="book-1")
    assert both.object_id == "book-2" and "gaze at book-1" in both.conflicts[0]
    gaze = fuser.fuse(table, cmd(action="give", object="book", color="green"), gazed="cheez-it")
    assert (gaze.object_id, gaze.decided_by) == ("cheez-it", "gaze") and "book-1" in gaze.conflicts[0]


def test_speech_and_the_nearest_gaze_outvote_pointing(table):
    green_book = cmd(action="give", object="book", color="green")
    result = Fuser().fuse(table, green_book, pointed="cheez-it", gazed=["book-1", "cheez-it"])
    assert (result.object_id, result.decided_by, result.cues) == ("book-1", "gaze", ("gaze", "speech"))
    assert "pointing at cheez-it outvoted" in result.conflicts[0]
    # the paper's rule: pointing always wins
    paper = Fuser(outvote_pointing=False).fuse(table, green_book, pointed="cheez-it", gazed=["book-1", "cheez-it"])
    assert (paper.object_id, paper.decided_by) == ("cheez-it", "pointing")
    # only the nearest gazed object votes; speech agreeing with pointing, or saying nothing, leaves it
    assert Fuser().fuse(table, green_book, pointed="cheez-it", gazed=["book-2", "book-1"]).object_id == "cheez-it"
    assert Fuser().fuse(table, cmd(action="give", object="box"), pointed="cheez-it", gazed="book-1").object_id == "cheez-it"
    assert Fuser().fuse(table, cmd(action="give"), pointed="cheez-it", gazed="book-1").object_id == "cheez-it"


def test_gaze_conflict_can_ask_instead(table):
    asking = Fuser(gaze_conflict="ask")
    result = asking.fuse(table, cmd(action="give", object="book", color="green"), gazed="cheez-it")
    assert isinstance(result, Feedback) and result.message == NEED_OBJECT and result.candidates == ("cheez-it", "book-1")
    assert asking.fuse(table, cmd(action="give", color="red"), gazed=["book-1", "book-2"]).object_id == "book-2"
    assert asking.fuse(table, cmd(action="give"), gazed="book-1").object_id == "book-1"
    with pytest.raises(InputError, match="gaze_conflict"):
        Fuser(gaze_conflict="speech")


def test_gaze_candidates_are_filtered_by_speech(table):
    # two objects within the gaze threshold, nearest first; speech keeps the red one
    result = Fuser().fuse(table, cmd(action="give", color="red"), gazed=["book-1", "book-2"])
    assert (result.object_id, result.cues) == ("book-2", ("gaze", "speech"))
    nearest = Fuser().fuse(table, cmd(action="give"), gazed=["book-1", "book-2"])
    assert nearest.object_id == "book-1"


def test_position_words_are_resolved_in_the_image_frame(table):
    fuser = Fuser()
    assert fuser.fuse(table, cmd(action="bring", object="book", position="left")).object_id == "book-1"
    assert fuser.fuse(table, cmd(action="bring", object="book", position="right")).object_id == "book-2"
    assert fuser.fuse(table, cmd(action="bring", position="middle")).object_id == "book-2"
    assert fuser.fuse(table, cmd(action="bring", color="red", position="left")).object_id == "book-2"
    # mirror the image: the same words now pick the other objects
    mirrored = [SceneObject(o.id, o.name, o.attributes, (640 - o.center_px[0], o.center_px[1])) for o in table]
    assert fuser.fuse(mirrored, cmd(action="bring", object="book", position="left")).object_id == "book-2"
    assert fuser.fuse(mirrored, cmd(action="bring", position="right")).object_id == "book-1"
    # front = lower in the image (nearer, on a table seen from above), back = higher
    depth = [SceneObject("near", "cup", {}, (300, 400)), SceneObject("far", "cup", {}, (310, 250))]
    assert fuser.fuse(depth, cmd(action="grab", object="cup", position="front")).object_id == "near"
    assert fuser.fuse(depth, cmd(action="grab", object="cup", position="back")).object_id == "far"


def test_position_words_that_do_not_single_out_one_object_give_feedback(table):
    fuser = Fuser(position_margin_px=20)
    middle_of_two = fuser.fuse(table, cmd(action="bring", object="book", position="middle"))
    assert isinstance(middle_of_two, Feedback) and set(middle_of_two.candidates) == {"book-1", "book-2"}
    close = [SceneObject("a", "book", {}, (300, 300)), SceneObject("b", "book", {}, (310, 200))]
    assert isinstance(fuser.fuse(close, cmd(action="bring", object="book", position="left")), Feedback)
    assert fuser.fuse(close, cmd(action="bring", object="book", position="back")).object_id == "b"
    assert [o.id for o in resolve_position(close, "right", margin_px=5)] == ["b"]
    with pytest.raises(InputError, match="upward"):
        resolve_position(close, "upward")


def test_unknown_object_name(table):
    result = Fuser().fuse(table, cmd(action="bring", object="banana"))
    assert isinstance(result, Feedback) and result.message == NEED_OBJECT and "banana" in result.reason
    assert result.candidates == ()
    pointed = Fuser().fuse(table, cmd(action="bring", object="banana"), pointed="book-1")
    assert pointed.object_id == "book-1" and "no object in view" in pointed.conflicts[0]


def test_no_objects_in_view():
    result = Fuser().fuse([], cmd(action="bring", object="book", color="red"))
    assert isinstance(result, Feedback) and result.message == NEED_OBJECT and result.reason == "no objects in view"
    assert isinstance(Fuser().fuse([], cmd(action="bring")), Feedback)


def test_single_object_needs_no_description():
    only = [SceneObject("mug-1", "mug", {"color": "white"}, (320, 240))]
    assert Fuser().fuse(only, cmd(action="bring")).object_id == "mug-1"


def test_navigation_commands_need_no_object(table):
    for objects in (table, []):
        result = Fuser().fuse(objects, cmd(action="go", position="left"))
        assert isinstance(result, TaskConfiguration)
        assert (result.action, result.object_id, result.position) == ("go", None, "left")
    assert Fuser().fuse(table, cmd(action="stop")).to_dict()["object_id"] is None
    # a navigation verb that names an object is about that object
    assert Fuser().fuse(table, cmd(action="go", object="box")).object_id == "cheez-it"


def test_missing_action_asks_for_it(table):
    result = Fuser().fuse(table, cmd(object="book", color="red"))
    assert isinstance(result, Feedback) and result.message == NEED_ACTION and result.candidates == ("book-2",)
    pointed = Fuser().fuse(table, cmd(object="box"), pointed="cheez-it")
    assert pointed.message == NEED_ACTION and pointed.candidates == ("cheez-it",)
    neither = Fuser().fuse(table, cmd(object="book"))
    assert neither.message == NEED_ACTION and set(neither.candidates) == {"book-1", "book-2"}


def test_slots_pass_through_and_json(table):
    result = Fuser().fuse(table, cmd(action="put", object="book", color="red", destination="shelf"))
    d = result.to_dict()
    assert d["type"] == "task" and d["destination"] == "shelf" and d["object_attributes"] == {"color": "red"}
    fb = Fuser().fuse(table, cmd(action="bring")).to_dict()
    assert fb["type"] == "feedback" and fb["feedback"] == NEED_OBJECT and len(fb["candidates"]) == 3


def test_any_object_with_the_slots_is_a_command(table):
    plain = SimpleNamespace(action="bring", object="book", color="red", size=None, position=None, destination=None)
    assert Fuser().fuse(table, plain).object_id == "book-2"


def test_bad_cues_and_views_raise_input_error(table):
    with pytest.raises(InputError, match="pointed object 'mug'"):
        Fuser().fuse(table, cmd(action="bring"), pointed="mug")
    with pytest.raises(InputError, match="gazed object 'mug'"):
        Fuser().fuse(table, cmd(action="bring"), gazed=["book-1", "mug"])
    with pytest.raises(InputError, match="twice"):
        Fuser().fuse(table + table[:1], cmd(action="bring"))
    with pytest.raises(InputError, match="center_px or corners_px"):
        SceneObject("x", "box")


def test_objects_from_detections_centres_and_ids():
    def det(name, x):
        return SimpleNamespace(name=name, corners_px=np.array([[x, 100], [x + 50, 100], [x + 50, 200], [x, 200]], float))

    catalog = {"book_red": {"category": "book", "color": "red"}, "tea": {"category": "box", "size": "small"}}
    objects = objects_from_detections([det("tea", 400), det("book_red", 300), det("book_red", 100)], catalog)
    assert [o.id for o in objects] == ["book_red-1", "book_red-2", "tea"]
    assert objects[0].center_px == (125.0, 150.0) and objects[0].name == "book" and objects[0].attributes == {"color": "red"}
    assert objects[2].name == "box" and objects[2].attributes == {"size": "small"}


def test_task_queue_keeps_arrival_order(table):
    from hri.fusion import TaskQueue

    fuser, queue = Fuser(), TaskQueue()
    commands = [cmd(action="bring", object="book", color="red"), cmd(action="go", position="left"),
                cmd(action="put", color="green", destination="shelf")]
    assert [queue.push(fuser.fuse(table, c)) for c in commands] == [1, 2, 3]
    with pytest.raises(InputError, match="only TaskConfiguration"):
        queue.push(fuser.fuse(table, cmd(action="bring")))
    lines = queue.table().splitlines()
    assert lines[0].split()[:4] == ["NO", "Object", "Object", "id"] and len(lines) == 4
    assert lines[2].split() == ["2", "None", "None", "go", "None", "left", "None"]
    assert [queue.pop().object_id for _ in range(3)] == ["book-2", None, "book-1"]
    assert queue.pop() is None and len(queue) == 0
