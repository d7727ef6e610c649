"""Scene description: plain dataclasses and a strict TOML loader.

Units: metres, degrees (at this user surface), colours as RGB(A) in 0-1. The world frame has its
origin on the floor under the robot, x forward (the way the robot faces), y to the robot's left,
z up. The format is documented in ``scenes/README.md``.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import InitVar, dataclass, field, replace
from pathlib import Path
from typing import Any

from sim.appearance import Lighting, PersonAppearance
from sim.errors import SceneError
from sim.sensor import PROFILES

Vec3 = tuple[float, float, float]
ANTIALIAS_SAMPLES = (0, 2, 4, 8)


@dataclass(frozen=True)
class CameraConfig:
    """The RGB-D camera: a sensor profile plus optional overrides of its values.

    ``mount="head"``: fixed on the robot's head, tilted ``tilt_deg`` downward, turning with the
    head pan joint. ``mount="free"``: at ``position_m`` (world) looking at ``look_at_m``, image
    up as close to world +z as possible. ``None`` overrides keep the profile's value.
    ``antialias_samples``: 0 renders RGB in the exact pass (hard edges); 2, 4 or 8 renders RGB in
    a separate multisampled pass (edges blend like a real camera's), depth and masks stay exact.
    ``auto_exposure``: meter and set the exposure gain like the real camera (None: the profile's
    default, `sim.camera.AUTO_EXPOSURE`; on for kinect_v1 and c920, off for ideal).
    """

    profile: str = "kinect_v1"
    mount: str = "head"
    tilt_deg: float = 35.0
    position_m: Vec3 | None = None
    look_at_m: Vec3 | None = None
    width_px: int | None = None
    height_px: int | None = None
    fovy_deg: float | None = None
    rgb_noise_sigma: float | None = None
    depth_noise: bool | None = None
    disparity_quantisation: bool | None = None
    antialias_samples: int = 0
    auto_exposure: bool | None = None

    def __post_init__(self):
        if isinstance(self.antialias_samples, bool) or self.antialias_samples not in ANTIALIAS_SAMPLES:
            raise SceneError(f"camera.antialias_samples: must be one of {ANTIALIAS_SAMPLES}, got {self.antialias_samples!r}")
        if self.auto_exposure is not None and not isinstance(self.auto_exposure, bool):
            raise SceneError(f"camera.auto_exposure: must be true, false or None, got {self.auto_exposure!r}")
        if self.profile not in PROFILES:
            raise SceneError(f"camera.profile: unknown camera profile {self.profile!r}; known: {', '.join(PROFILES)}")
        if self.mount not in ("head", "free"):
            raise SceneError(f"camera.mount: must be 'head' or 'free', got {self.mount!r}")
        if self.mount == "free" and (self.position_m is None or self.look_at_m is None):
            raise SceneError("camera: mount = 'free' needs position_m and look_at_m")


@dataclass(frozen=True)
class LightConfig:
    """A light. ``directional``: parallel rays along ``direction``; otherwise a spot at ``position_m``."""

    position_m: Vec3 = (0.8, 0.0, 3.0)
    direction: Vec3 = (0.0, 0.0, -1.0)
    diffuse: Vec3 = (0.6, 0.6, 0.6)
    ambient: Vec3 = (0.0, 0.0, 0.0)
    specular: Vec3 = (0.1, 0.1, 0.1)
    directional: bool = False
    cast_shadow: bool = False


# Used when a scene lists no [[light]]: a ceiling spot over the table and a frontal fill light
# from above and behind the robot.
DEFAULT_LIGHTS = (
    LightConfig(position_m=(1.2, 0.0, 2.8), direction=(0.0, 0.0, -1.0), diffuse=(0.45, 0.45, 0.45)),
    LightConfig(position_m=(-1.0, 0.0, 2.5), direction=(0.8, 0.0, -0.6), diffuse=(0.45, 0.45, 0.45), directional=True),
)


@dataclass(frozen=True)
class TableConfig:
    """A table in front of the robot; ``distance_m`` is its centre's x in the world frame."""

    enabled: bool = True
    distance_m: float = 1.2
    height_m: float = 0.75
    width_m: float = 1.6
    depth_m: float = 0.9
    rgba: tuple[float, float, float, float] = (0.55, 0.42, 0.3, 1.0)


@dataclass(frozen=True)
class BackdropConfig:
    """A vertical board facing the robot at world x = ``distance_m``, bottom at ``bottom_m``.

    ``texture``: an image shown once over the whole board (e.g. a collage of photographs);
    ``None`` gives a plain board of colour ``rgba``.
    """

    enabled: bool = False
    distance_m: float = 2.2
    width_m: float = 3.0
    height_m: float = 1.8
    bottom_m: float = 0.5
    texture: Path | None = None
    rgba: tuple[float, float, float, float] = (0.85, 0.85, 0.82, 1.0)


@dataclass(frozen=True)
class RobotConfig:
    """The Baxter-like robot; ``head_pan_deg`` is the initial head pan (positive = to its left)."""

    enabled: bool = True
    head_pan_deg: float = 0.0


@dataclass(frozen=True)
class CameraRelativePose:
    """Face centre at ``distance_m`` along the optical axis (plus ``offset_m`` = (right, down) in the
    camera frame), facing the camera upright, then turned by ``yaw_deg`` about the object's
    vertical axis (y) and ``pitch_deg`` about its horizontal axis (x)."""

    distance_m: float
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0
    offset_m: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class TablePose:
    """Standing upright on the table top with its face toward the robot (world -x), centred
    ``lateral_m`` to the robot's right and ``depth_m`` further away than the table's centre,
    then turned ``yaw_deg`` about its vertical axis and ``pitch_deg`` about its horizontal axis."""

    lateral_m: float = 0.0
    depth_m: float = 0.0
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0


@dataclass(frozen=True)
class WorldPose:
    """Face centre at ``position_m`` (world), orientation R_world_obj = Rz(psi) Ry(theta) Rx(phi)
    with ``euler_deg`` = (phi, theta, psi)."""

    position_m: Vec3
    euler_deg: Vec3 = (0.0, 0.0, 0.0)


ObjectPose = CameraRelativePose | TablePose | WorldPose


@dataclass(frozen=True)
class PlanarObjectConfig:
    """A box whose front face (``width_m`` x ``height_m``) carries ``texture`` once, upright."""

    name: str
    width_m: float
    height_m: float
    thickness_m: float
    texture: Path
    attributes: dict[str, str] = field(default_factory=dict)
    pose: ObjectPose = field(default_factory=lambda: CameraRelativePose(1.0))

    def __post_init__(self):
        if not self.name or "/" in self.name:
            raise SceneError(f"object {self.name!r}: name must be non-empty and contain no '/'")
        for key in ("width_m", "height_m", "thickness_m"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise SceneError(f"object {self.name!r}: {key}: must be a positive number of metres, got {value!r}")
        if self.thickness_m < 0.002:
            raise SceneError(f"object {self.name!r}: thickness_m: must be >= 0.002 m, got {self.thickness_m!r}")
        if not Path(self.texture).is_file():
            raise SceneError(f"object {self.name!r}: texture: file not found: {self.texture}")


@dataclass
class PersonConfig:
    """One mannequin (built by `sim.builders.person`): its name (prefix of every element),
    placement relative to the head camera, and its `appearance`.

    distance_m: horizontal distance from the camera to the person's feet.
    bearing_deg: direction of the person from the camera's horizontal optical axis, + = image right.
    yaw_deg: body turn away from facing the camera, + = turned toward the person's own left.
    floor_z: height of the floor under the feet. height_m, skin_rgba, shirt_rgba, trousers_rgba,
    hair_rgba, shoes_rgba: shorthands that replace that field of `appearance` (None: keep it).
    """

    name: str
    distance_m: float = 2.4
    bearing_deg: float = 0.0
    yaw_deg: float = 0.0
    floor_z: float = 0.0
    appearance: PersonAppearance = field(default_factory=PersonAppearance)
    height_m: InitVar[float | None] = None
    skin_rgba: InitVar[tuple | None] = None
    shirt_rgba: InitVar[tuple | None] = None
    trousers_rgba: InitVar[tuple | None] = None
    hair_rgba: InitVar[tuple | None] = None
    shoes_rgba: InitVar[tuple | None] = None

    def __post_init__(self, height_m, skin_rgba, shirt_rgba, trousers_rgba, hair_rgba, shoes_rgba) -> None:
        if not self.name or "/" in self.name:
            raise SceneError(f"PersonConfig.name: {self.name!r} must be non-empty without '/'")
        short = dict(height_m=height_m, skin_rgba=skin_rgba, shirt_rgba=shirt_rgba, trousers_rgba=trousers_rgba,
                     hair_rgba=hair_rgba, shoes_rgba=shoes_rgba)
        try:
            self.appearance = replace(self.appearance, **{k: v for k, v in short.items() if v is not None})
        except SceneError as err:
            raise SceneError(f"PersonConfig[{self.name}].{err}") from None
        if self.distance_m <= 0:
            raise SceneError(f"PersonConfig[{self.name}].distance_m: {self.distance_m} must be > 0")


@dataclass(frozen=True)
class Scene:
    """Everything the world is built from. Build in code or with `load_scene`.

    people: mannequins the world adds (`sim.builders.person`; control them with `sim.human.Person`).
    lighting: None keeps ``lights`` (and the dim headlight); a `Lighting` replaces them all.
    """

    objects: list[PlanarObjectConfig] = field(default_factory=list)
    camera: CameraConfig = field(default_factory=CameraConfig)
    lights: list[LightConfig] = field(default_factory=lambda: list(DEFAULT_LIGHTS))
    table: TableConfig = field(default_factory=TableConfig)
    backdrop: BackdropConfig = field(default_factory=BackdropConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    path: Path | None = None
    people: list[PersonConfig] = field(default_factory=list)
    lighting: Lighting | None = None

    def __post_init__(self):
        names = [o.name for o in self.objects]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise SceneError(f"object: duplicate object names {duplicates}")
        names = [p.name for p in self.people]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise SceneError(f"person: duplicate person names {duplicates}")
        if self.camera.mount == "head" and not self.robot.enabled:
            raise SceneError("camera.mount: 'head' needs robot.enabled = true")
        if any(isinstance(o.pose, TablePose) for o in self.objects) and not self.table.enabled:
            raise SceneError("object.pose: kind = 'on_table' needs table.enabled = true")

    def object(self, name: str) -> PlanarObjectConfig:
        """The object called ``name`` (SceneError if absent)."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise SceneError(f"object: no object named {name!r}; objects: {[o.name for o in self.objects]}")


# ----------------------------------------------------------------------------------------------
# TOML loading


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
