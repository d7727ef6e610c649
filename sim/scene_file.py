"""Scene files: the strict TOML loader of `sim.scene`'s dataclasses.

Call `load_scene(path)` for a `sim.scene.Scene`; texture paths are relative to the file's folder,
and every bad value raises one SceneError line "<file>: <key>: <problem>". The format is
documented in ``scenes/README.md``.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from sim.appearance import Lighting, PersonAppearance
from sim.errors import SceneError
from sim.scene import (DEFAULT_LIGHTS, BackdropConfig, CameraConfig, CameraRelativePose, LightConfig, ObjectPose,
                       PersonConfig, PlanarObjectConfig, RobotConfig, Scene, TableConfig, TablePose, WorldPose)
from sim.sensor import PROFILES


class _Section:
    """Typed, strict access to one TOML table whose keys must all be in ``allowed``."""

    def __init__(self, raw: Any, where: str, allowed: tuple[str, ...]):
        self.where = where
        if not isinstance(raw, dict):
            raise SceneError(f"{where}: must be a table, got {type(raw).__name__}")
        unknown = sorted(set(raw) - set(allowed))
        if unknown:
            raise SceneError(f"{self.key(unknown[0])}: unknown key; allowed keys here: {', '.join(allowed)}")
        self.raw = raw

    def key(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def get(self, key: str, default: Any = None) -> Any:
        return self.raw.get(key, default)

    def number(self, key: str, default: float | None = None, positive: bool = False, required: bool = False) -> float | None:
        if required and key not in self.raw:
            raise SceneError(f"{self.key(key)}: missing (a number is required)")
        value = self.get(key, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SceneError(f"{self.key(key)}: must be a number, got {value!r}")
        if positive and value <= 0:
            raise SceneError(f"{self.key(key)}: must be > 0, got {value!r}")
        return float(value)

    def integer(self, key: str) -> int | None:
        value = self.get(key)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            raise SceneError(f"{self.key(key)}: must be a positive integer, got {value!r}")
        return value

    def boolean(self, key: str, default: bool | None = None) -> bool | None:
        value = self.get(key, default)
        if value is not None and not isinstance(value, bool):
            raise SceneError(f"{self.key(key)}: must be true or false, got {value!r}")
        return value

    def string(self, key: str, default: str | None = None, required: bool = False) -> str | None:
        if required and key not in self.raw:
            raise SceneError(f"{self.key(key)}: missing (a string is required)")
        value = self.get(key, default)
        if value is not None and not isinstance(value, str):
            raise SceneError(f"{self.key(key)}: must be a string, got {value!r}")
        return value

    def vector(self, key: str, n: int, default: tuple | None = None, required: bool = False) -> tuple | None:
        if required and key not in self.raw:
            raise SceneError(f"{self.key(key)}: missing (a list of {n} numbers is required)")
        value = self.get(key, default)
        if value is None:
            return None
        ok = isinstance(value, (list, tuple)) and len(value) == n and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
        if not ok:
            raise SceneError(f"{self.key(key)}: must be a list of {n} numbers, got {value!r}")
        return tuple(float(v) for v in value)

    def section(self, key: str, allowed: tuple[str, ...]) -> _Section:
        return _Section(self.get(key, {}), self.key(key), allowed)


CAMERA_KEYS = ("profile", "mount", "tilt_deg", "position_m", "look_at_m", "width_px", "height_px", "fovy_deg",
               "rgb_noise_sigma", "depth_noise", "disparity_quantisation", "antialias_samples", "auto_exposure")
LIGHT_KEYS = ("position_m", "direction", "diffuse", "ambient", "specular", "directional", "cast_shadow")
TABLE_KEYS = ("enabled", "distance_m", "height_m", "width_m", "depth_m", "rgba")
BACKDROP_KEYS = ("enabled", "distance_m", "width_m", "height_m", "bottom_m", "texture", "rgba")
OBJECT_KEYS = ("name", "texture", "width_m", "height_m", "thickness_m", "attributes", "pose")
POSE_KINDS = {
    "in_front_of_camera": ("kind", "distance_m", "yaw_deg", "pitch_deg", "offset_m"),
    "on_table": ("kind", "lateral_m", "depth_m", "yaw_deg", "pitch_deg"),
    "world": ("kind", "position_m", "euler_deg"),
}
POSE_KEYS = tuple(dict.fromkeys(k for keys in POSE_KINDS.values() for k in keys))
PERSON_PLACEMENT_KEYS = ("name", "distance_m", "bearing_deg", "yaw_deg")


def _texture_path(sec: _Section, key: str, base: Path, required: bool) -> Path | None:
    rel = sec.string(key, required=required)
    if rel is None:
        return None
    path = (base / rel).resolve()
    if not path.is_file():
        raise SceneError(f"{sec.key(key)}: texture file not found: {path}")
    return path


def _image_aspect(path: Path, key: str) -> float:
    import cv2

    try:
        with open(path, "rb") as f:
            head = f.read(8)
            f.seek(max(0, path.stat().st_size - 1024))
            tail = f.read()
    except OSError as err:
        raise SceneError(f"{key}: cannot read the texture {path}: {err.strerror or err}") from None
    # A PNG ends with its IEND chunk (PNG spec 11.2.5); without it libpng would print its own
    # "Read Error" line on stderr before ours.
    if head == b"\x89PNG\r\n\x1a\n" and b"IEND\xaeB`\x82" not in tail:
        raise SceneError(f"{key}: truncated PNG (no IEND chunk at its end): {path}")
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise SceneError(f"{key}: not a readable image: {path}")
    return image.shape[0] / image.shape[1]


def _camera(sec: _Section) -> CameraConfig:
    profile = sec.string("profile", "kinect_v1")
    if profile not in PROFILES:
        raise SceneError(f"{sec.key('profile')}: unknown camera profile {profile!r}; known: {', '.join(PROFILES)}")
    mount = sec.string("mount", "head")
    if mount not in ("head", "free"):
        raise SceneError(f"{sec.key('mount')}: must be 'head' or 'free', got {mount!r}")
    config = CameraConfig(
        profile=profile,
        mount=mount,
        tilt_deg=sec.number("tilt_deg", 35.0),
        position_m=sec.vector("position_m", 3, required=mount == "free"),
        look_at_m=sec.vector("look_at_m", 3, required=mount == "free"),
        width_px=sec.integer("width_px"),
        height_px=sec.integer("height_px"),
        fovy_deg=sec.number("fovy_deg", positive=True),
        rgb_noise_sigma=sec.number("rgb_noise_sigma"),
        depth_noise=sec.boolean("depth_noise"),
        disparity_quantisation=sec.boolean("disparity_quantisation"),
        antialias_samples=sec.get("antialias_samples", 0),
        auto_exposure=sec.boolean("auto_exposure"),
    )
    if config.fovy_deg is not None and config.fovy_deg >= 180:
        raise SceneError(f"{sec.key('fovy_deg')}: must be below 180, got {config.fovy_deg}")
    if config.rgb_noise_sigma is not None and config.rgb_noise_sigma < 0:
        raise SceneError(f"{sec.key('rgb_noise_sigma')}: must be >= 0, got {config.rgb_noise_sigma}")
    return config


def _light(sec: _Section) -> LightConfig:
    d = LightConfig()
    light = LightConfig(
        position_m=sec.vector("position_m", 3, d.position_m),
        direction=sec.vector("direction", 3, d.direction),
        diffuse=sec.vector("diffuse", 3, d.diffuse),
        ambient=sec.vector("ambient", 3, d.ambient),
        specular=sec.vector("specular", 3, d.specular),
        directional=sec.boolean("directional", d.directional),
        cast_shadow=sec.boolean("cast_shadow", d.cast_shadow),
    )
    return light


def _table(sec: _Section) -> TableConfig:
    d = TableConfig()
    table = TableConfig(
        enabled=sec.boolean("enabled", d.enabled),
        distance_m=sec.number("distance_m", d.distance_m, positive=True),
        height_m=sec.number("height_m", d.height_m, positive=True),
        width_m=sec.number("width_m", d.width_m, positive=True),
        depth_m=sec.number("depth_m", d.depth_m, positive=True),
        rgba=sec.vector("rgba", 4, d.rgba),
    )
    return table


def _backdrop(sec: _Section, base: Path) -> BackdropConfig:
    d = BackdropConfig()
    texture = _texture_path(sec, "texture", base, required=False)
    if texture is not None:
        _image_aspect(texture, sec.key("texture"))
    backdrop = BackdropConfig(
        enabled=sec.boolean("enabled", d.enabled),
        distance_m=sec.number("distance_m", d.distance_m, positive=True),
        width_m=sec.number("width_m", d.width_m, positive=True),
        height_m=sec.number("height_m", d.height_m, positive=True),
        bottom_m=sec.number("bottom_m", d.bottom_m),
        texture=texture,
        rgba=sec.vector("rgba", 4, d.rgba),
    )
    return backdrop


def _robot(sec: _Section) -> RobotConfig:
    robot = RobotConfig(enabled=sec.boolean("enabled", True), head_pan_deg=sec.number("head_pan_deg", 0.0))
    return robot


def _pose(sec: _Section) -> ObjectPose:
    kind = sec.string("kind", required=True)
    if kind in POSE_KINDS:
        _Section(sec.raw, sec.where + f" (kind {kind!r})", POSE_KINDS[kind])
    if kind == "in_front_of_camera":
        pose = CameraRelativePose(
            distance_m=sec.number("distance_m", positive=True, required=True),
            yaw_deg=sec.number("yaw_deg", 0.0),
            pitch_deg=sec.number("pitch_deg", 0.0),
            offset_m=sec.vector("offset_m", 2, (0.0, 0.0)),
        )
    elif kind == "on_table":
        pose = TablePose(
            lateral_m=sec.number("lateral_m", 0.0),
            depth_m=sec.number("depth_m", 0.0),
            yaw_deg=sec.number("yaw_deg", 0.0),
            pitch_deg=sec.number("pitch_deg", 0.0),
        )
    elif kind == "world":
        pose = WorldPose(position_m=sec.vector("position_m", 3, required=True),
                         euler_deg=sec.vector("euler_deg", 3, (0.0, 0.0, 0.0)))
    else:
        raise SceneError(f"{sec.key('kind')}: must be 'in_front_of_camera', 'on_table' or 'world', got {kind!r}")
    return pose


def _object(sec: _Section, base: Path) -> PlanarObjectConfig:
    name = sec.string("name", required=True)
    if not name or "/" in name:
        raise SceneError(f"{sec.key('name')}: must be non-empty and contain no '/', got {name!r}")
    texture = _texture_path(sec, "texture", base, required=True)
    width = sec.number("width_m", positive=True, required=True)
    height = sec.number("height_m", positive=True)
    aspect = _image_aspect(texture, sec.key("texture"))  # also checks that the image is readable
    height = width * aspect if height is None else height
    thickness = sec.number("thickness_m", 0.03, positive=True)
    if thickness < 0.002:
        raise SceneError(f"{sec.key('thickness_m')}: must be >= 0.002 m, got {thickness}")
    attrs = sec.get("attributes", {})
    if not isinstance(attrs, dict) or not all(isinstance(v, str) for v in attrs.values()):
        raise SceneError(f"{sec.key('attributes')}: must be a table of strings, e.g. {{ color = \"red\" }}, got {attrs!r}")
    pose = _pose(sec.section("pose", POSE_KEYS))
    return PlanarObjectConfig(name=name, width_m=width, height_m=height, thickness_m=thickness, texture=texture,
                              attributes=dict(attrs), pose=pose)


def _person(sec: _Section) -> PersonConfig:
    name = sec.string("name", required=True)
    if not name or "/" in name:
        raise SceneError(f"{sec.key('name')}: must be non-empty and contain no '/', got {name!r}")
    looks = {k: v for k, v in sec.raw.items() if k not in PERSON_PLACEMENT_KEYS}
    return PersonConfig(name=name, distance_m=sec.number("distance_m", 2.4, positive=True),
                        bearing_deg=sec.number("bearing_deg", 0.0), yaw_deg=sec.number("yaw_deg", 0.0),
                        appearance=PersonAppearance.from_dict(looks, where=sec.where))


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file; texture paths are relative to the file's folder.

    Raises SceneError("<file>: <key>: <problem>") on malformed TOML, unknown keys, missing or
    unreadable textures, non-positive sizes, unknown camera profiles and other bad values.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise SceneError(f"{path}: cannot read scene file: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise SceneError(f"{path}: not a UTF-8 text file ({err.reason} at byte {err.start})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"{path}: malformed TOML: {err}") from None
    base = path.resolve().parent
    try:
        root = _Section(raw, "", ("camera", "light", "lighting", "table", "backdrop", "robot", "object", "person"))
        camera = _camera(root.section("camera", CAMERA_KEYS))
        lights_raw = root.get("light")
        lights_raw = [] if lights_raw is None else lights_raw
        if not isinstance(lights_raw, list):
            raise SceneError("light: must be an array of tables ([[light]])")
        lights = [_light(_Section(item, f"light[{i}]", LIGHT_KEYS)) for i, item in enumerate(lights_raw)] or list(DEFAULT_LIGHTS)
        table = _table(root.section("table", TABLE_KEYS))
        backdrop = _backdrop(root.section("backdrop", BACKDROP_KEYS), base)
        robot = _robot(root.section("robot", ("enabled", "head_pan_deg")))
        objects_raw = root.get("object", [])
        if not isinstance(objects_raw, list):
            raise SceneError("object: must be an array of tables ([[object]])")
        objects = [_object(_Section(item, f"object[{i}]", OBJECT_KEYS), base) for i, item in enumerate(objects_raw)]
        people_raw = root.get("person", [])
        if not isinstance(people_raw, list):
            raise SceneError("person: must be an array of tables ([[person]])")
        people = [_person(_Section(item, f"person[{i}]", PERSON_PLACEMENT_KEYS + PersonAppearance.keys()))
                  for i, item in enumerate(people_raw)]
        lighting = None if root.get("lighting") is None else Lighting.from_dict(root.get("lighting"))
        if lighting is not None and lights_raw:
            raise SceneError("lighting: replaces every light; give either lighting or [[light]], not both")
        return Scene(objects=objects, camera=camera, lights=lights, table=table, backdrop=backdrop, robot=robot,
                     path=path.resolve(), people=people, lighting=lighting)
    except SceneError as err:
        raise SceneError(f"{path}: {err}") from None
