"""Random mutations of the bundled scenes: load_scene gives a Scene or one SceneError line, nothing else."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sim.errors import SceneError
from sim.scene import Scene
from sim.scene_file import load_scene
from tests.fuzz.conftest import fuzz

SCENES = Path(__file__).resolve().parents[2] / "scenes"
BUNDLED = sorted(SCENES.glob("*.toml"))


def toml_value(v) -> str:
    """TOML text of a value (inline tables for dicts); the test's own writer, tomllib reads it back."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def toml_text(doc: dict) -> str:
    lines = []
    for k, v in doc.items():
        if not isinstance(v, (dict, list)) or (isinstance(v, list) and not all(isinstance(x, dict) for x in v)) \
                or (isinstance(v, list) and not v):
            lines.append(f"{json.dumps(k)} = {toml_value(v)}")
    for k, v in doc.items():
        if isinstance(v, dict):
            lines += [f"[{json.dumps(k)}]"] + [f"{json.dumps(a)} = {toml_value(b)}" for a, b in v.items()]
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for item in v:
                lines += [f"[[{json.dumps(k)}]]"] + [f"{json.dumps(a)} = {toml_value(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-(2**63), 2**63 - 1), st.sampled_from([0, -1, 1, 10**9, 2**31]),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0.0, -0.0, 1e-9, 1e300, -5.0, 179.9, 180.0]),
    st.text(max_size=20), st.sampled_from(["", "textures", "textures/", "..", "textures/astronaut.png",
                                           "textures/missing.png", "/dev/null", "README.md", "free", "head",
                                           "world", "on_table", "in_front_of_camera", "kinect_v1", "\x00"]),
    st.lists(st.floats(-5, 5), max_size=5), st.lists(st.text(max_size=3), max_size=3),
    st.dictionaries(st.sampled_from(["kind", "color", "x", "distance_m"]), st.one_of(st.text(max_size=5), st.floats(-2, 2)),
                    max_size=3),
)


def paths(node, prefix=()):
    """Every (path) to a value or table in a parsed TOML document."""
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += paths(v, prefix + (i,))
    return out


@st.composite
def mutated_scene(draw):
    doc = tomllib.loads(draw(st.sampled_from(BUNDLED)).read_text())
    for _ in range(draw(st.integers(1, 4))):
        targets = paths(doc)
        if not targets:
            break
        where = draw(st.sampled_from(targets))
        parent = doc
        for k in where[:-1]:
            parent = parent[k]
        action = draw(st.sampled_from(["replace", "delete", "add", "duplicate"]))
        if action == "delete":
            del parent[where[-1]]
        elif action == "add" and isinstance(parent, dict):
            key = draw(st.sampled_from(["extra", "name", "texture", "pose", "kind", "mount", "enabled"]))
            parent[key] = draw(VALUES.filter(lambda v: v is not None))
        elif action == "duplicate" and isinstance(parent, list):
            parent.append(json.loads(json.dumps(parent[where[-1]])))
        else:
            value = draw(VALUES)
            if value is None:
                del parent[where[-1]]
            else:
                parent[where[-1]] = value
    return doc


@fuzz(250)
@given(mutated_scene())
def test_mutated_scene_loads_or_one_scene_error(tmp_path_factory, doc):
    folder = tmp_path_factory.mktemp("scene")
    (folder / "textures").symlink_to(SCENES / "textures")
    (folder / "README.md").write_text("not an image\n")
    path = folder / "mutated.toml"
    path.write_text(toml_text(doc))
    try:
        scene = load_scene(path)
    except SceneError as err:
        message = str(err)
        assert message.startswith(str(path)) and "\n" not in message.strip(), message
    else:
        assert isinstance(scene, Scene)


@pytest.mark.parametrize("scene", BUNDLED, ids=lambda p: p.name)
def test_writer_round_trips_the_bundled_scenes(scene):
    doc = tomllib.loads(scene.read_text())
    assert tomllib.loads(toml_text(doc)) == doc
