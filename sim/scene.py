"""Scene description: the plain dataclasses a `sim.world.World` is built from.

Build a `Scene(objects=[PlanarObjectConfig(...)], people=[PersonConfig(...)], camera=...)` in
code, or read a scene file with `sim.scene_file.load_scene(path)` (the format is documented in
``scenes/README.md``). Units: metres, degrees (at this user surface), colours as RGB(A) in 0-1.
The world frame has its origin on the floor under the robot, x forward (the way the robot faces),
y to the robot's left, z up.
"""

from __future__ import annotations

import math
from dataclasses import InitVar, dataclass, field, replace
from pathlib import Path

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
    """Everything the world is built from. Build in code or with `sim.scene_file.load_scene`.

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
