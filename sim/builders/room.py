"""The room: floor, walls, lights, a table and an optional (photo-collage) backdrop."""

from __future__ import annotations

import mujoco
import numpy as np

from sim.appearance import Lighting
from sim.builders.planar_object import add_textured_quad
from sim.scene import BackdropConfig, LightConfig, TableConfig

ROOM_HALF_WIDTH_M = 3.0
BACK_WALL_X_M = 3.8  # inside the Kinect's 4 m range, so the background has depth readings
REAR_WALL_X_M = -2.0  # behind the robot


# Geom groups of the static scenery, which `sim.world.World` draws after everything else in its
# colour pass, furniture (table, backdrop) then the shell (floor, walls): MuJoCo draws opaque geoms
# in scene order and the software rasteriser shades every fragment that passes the depth test so
# far, so a floor or wall drawn before the people and objects in front of it was shaded and then
# painted over. Drawn last, its hidden fragments fail the depth test unshaded. The pixels are the
# same (the depth test picks the nearest surface in any order; tests/sim/test_draw_order.py); the
# gaze suite's 1920x1080 frame 64 -> 51 ms CPU (`hri eval --suite gaze`, development seed 1, its
# 1152 frames, one rasteriser thread; every row the same). MuJoCo's default visual option shows
# groups 0-2, so the segmentation pass and any viewer see the scene as before.
FURNITURE_GROUP, SHELL_GROUP = 1, 2
DRAW_LAST = (FURNITURE_GROUP, SHELL_GROUP)  # in this order, after group 0


def _static(geom: mujoco.MjsGeom, group: int = SHELL_GROUP) -> mujoco.MjsGeom:
    geom.contype = geom.conaffinity = 0
    geom.group = group
    return geom


def add_floor_and_walls(spec: mujoco.MjSpec) -> None:
    """A grey checker floor and plain walls behind and beside the scene."""
    spec.add_texture(name="room/floor", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.42, 0.42, 0.44], rgb2=[0.36, 0.36, 0.38], width=256, height=256)
    floor = spec.add_material(name="room/floor", texrepeat=[8, 8], specular=0.0)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "room/floor"
    world = spec.worldbody
    _static(world.add_geom(name="room/floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[6, 6, 0.1], material="room/floor"))
    wall = [0.78, 0.76, 0.72, 1.0]
    # a material (MuJoCo's defaults, as a geom without one) so Lighting.background can make it glow
    spec.add_material(name="room/back_wall")
    _static(world.add_geom(name="room/back_wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, ROOM_HALF_WIDTH_M, 1.5],
                           pos=[BACK_WALL_X_M + 0.05, 0, 1.5], rgba=wall, material="room/back_wall"))
    _static(world.add_geom(name="room/rear_wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, ROOM_HALF_WIDTH_M, 1.5],
                           pos=[REAR_WALL_X_M - 0.05, 0, 1.5], rgba=wall))
    for side in (-1, 1):
        _static(world.add_geom(name=f"room/side_wall_{'left' if side > 0 else 'right'}", type=mujoco.mjtGeom.mjGEOM_BOX,
                               size=[2.9, 0.05, 1.5], pos=[0.9, side * (ROOM_HALF_WIDTH_M + 0.05), 1.5], rgba=wall))


# Materials that glow with Lighting.background (the room's back wall, the backdrop's board and photos).
BACKGROUND_MATERIALS = ("room/back_wall", "backdrop/board", "backdrop/photos")
KEY_LIGHT = "room/key_light"  # the Lighting rig's key light (off while the scene's own lights are on)
HEADLIGHT = (0.25, 0.25)  # the dim headlight's ambient and diffuse with the scene's own lights


def add_lights(spec: mujoco.MjSpec, lights: list[LightConfig], lighting: Lighting | None) -> None:
    """The scene's lights (on when `lighting` is None) plus a dim headlight so nothing is pitch
    black, and the Lighting rig's key light (on when `lighting` is given); `apply_lighting` sets
    them, also at run time."""
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
    for i, light in enumerate(lights):
        spec.worldbody.add_light(
            name=f"room/light_{i}", pos=list(light.position_m), dir=list(light.direction),
            diffuse=list(light.diffuse), ambient=list(light.ambient), specular=list(light.specular),
            type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL if light.directional else mujoco.mjtLightType.mjLIGHT_SPOT,
            castshadow=light.cast_shadow, cutoff=70.0, exponent=1.0)
    spec.worldbody.add_light(name=KEY_LIGHT, pos=[0.0, 0.0, 3.0], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                             specular=[0.1, 0.1, 0.1], castshadow=False)
    a, d = HEADLIGHT
    spec.visual.headlight.ambient, spec.visual.headlight.diffuse = [a] * 3, [d] * 3


def apply_lighting(model: mujoco.MjModel, lighting: Lighting | None) -> None:
    """Switch a compiled model between its scene's lights (None) and the `lighting` rig: the key
    light's direction and colour, the headlight's ambient and fill, the background's glow."""
    key = model.light(KEY_LIGHT).id
    scene_lights = np.arange(model.nlight) != key
    model.light_active[scene_lights] = lighting is None
    model.light_active[key] = lighting is not None
    mats = [model.material(n).id for n in BACKGROUND_MATERIALS
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_MATERIAL, n) >= 0]
    if lighting is None:
        a, d = HEADLIGHT
        model.vis.headlight.ambient, model.vis.headlight.diffuse = [a] * 3, [d] * 3
        model.mat_emission[mats] = 0.0
        return
    rgb = np.array(lighting.rgb)
    model.light_dir[key] = lighting.key_direction()
    model.light_diffuse[key] = lighting.intensity * rgb
    model.vis.headlight.ambient = lighting.ambient * rgb
    model.vis.headlight.diffuse = lighting.fill * rgb
    model.mat_emission[mats] = lighting.background


def add_table(spec: mujoco.MjSpec, table: TableConfig) -> None:
    """A table top (3 cm) on four legs, centred at world x = ``distance_m``."""
    body = spec.worldbody.add_body(name="table")
    top = 0.015
    _static(body.add_geom(name="table/top", type=mujoco.mjtGeom.mjGEOM_BOX, size=[table.depth_m / 2, table.width_m / 2, top],
                          pos=[table.distance_m, 0, table.height_m - top], rgba=list(table.rgba)), FURNITURE_GROUP)
    leg_h = (table.height_m - 2 * top) / 2
    for sx in (-1, 1):
        for sy in (-1, 1):
            _static(body.add_geom(
                name=f"table/leg_{'f' if sx < 0 else 'b'}{'r' if sy < 0 else 'l'}", type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.025, 0.025, leg_h], rgba=[0.3, 0.25, 0.2, 1],
                pos=[table.distance_m + sx * (table.depth_m / 2 - 0.05), sy * (table.width_m / 2 - 0.05), leg_h]), FURNITURE_GROUP)


def add_backdrop(spec: mujoco.MjSpec, backdrop: BackdropConfig) -> None:
    """A board facing the robot at world x = ``distance_m``, showing its texture once if it has one."""
    # board frame: x = world -y (right as the robot sees it), y = world z, z = world -x (toward the robot)
    centre = [backdrop.distance_m, 0.0, backdrop.bottom_m + backdrop.height_m / 2]
    R = np.array([[0, 0, -1], [-1, 0, 0], [0, 1, 0]], dtype=float)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, R.ravel())
    body = spec.worldbody.add_body(name="backdrop", pos=centre, quat=quat.tolist())
    spec.add_material(name="backdrop/board")  # MuJoCo's defaults; glows with Lighting.background
    _static(body.add_geom(name="backdrop/board", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0, 0, -0.011],
                          size=[backdrop.width_m / 2, backdrop.height_m / 2, 0.01], rgba=list(backdrop.rgba),
                          material="backdrop/board"), FURNITURE_GROUP)
    if backdrop.texture is not None:
        add_textured_quad(spec, body, "backdrop/photos", backdrop.texture, backdrop.width_m, backdrop.height_m).group = FURNITURE_GROUP
