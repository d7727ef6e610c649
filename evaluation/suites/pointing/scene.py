"""The pointing suite's worlds: the webcam camera, the deep room, the object-of-interest table.

Use `build_world` for a (World, Person) of either part (Table 5 or the object of interest);
`case_world` gives a case's population group's person and light, once per group in a worker.
"""

from __future__ import annotations

import numpy as np

from evaluation.context import Context
from evaluation.scenes_shared import population_world

# the webcam the paper points at: RGB noise and auto-exposure as a real one (sim.camera.AUTO_EXPOSURE)
CAMERA = dict(width_px=1280, height_px=720, fovy_deg=43.3, position_m=(0.0, 0.0, 1.45), rgb_noise_sigma=2.0,
              auto_exposure=True)
TABLE5_LOOK_AT = (5.0, 0.0, 1.25)  # the camera's aim as built; Table-5 frames aim at the person (`aim_at_person`)
# Table 5's camera turns to the person ("positioned in the center of the image frame", paper
# Section 4.4; `aim_at_person`), from geometry alone, never from scores. MediaPipe's pose detector
# is a face detector standing in for a person detector and assumes the head is visible (BlazePose,
# arXiv 2006.10204 Sec. 2.2; its model card lists "head is not visible" out of scope), so the whole
# head comes first: the camera centres the person's mid-height unless that cuts the head, and then
# tilts up until the top of the head lies CROWN_MARGIN_PX below the top edge (2.7 cm at 1.22 m, room
# for hair). With the webcam's 43.3 deg the image is ~0.97 m high at 1.22 m: for the shortest person
# of either population (1.58 m) everything down to the hanging wrists is in view, for the tallest
# (1.95 m) every pointing elbow and wrist (the lowest, bent across, 66 px above the bottom) but not
# the hanging wrists (0.49 h below the crown); tests/pointing/test_framing.py holds it. The aim as
# built (TABLE5_LOOK_AT) framed 0.91-1.88 m above the floor at 1.22 m: the tallest person's head was
# cut above the eyes and a 1.58 m person's bent wrists fell below the image (dev seed 1
# per_group=full: 21 of the 79 wrong MediaPipe hand samples at 1.22 m had the pointing forearm out of
# the image, 25 more a hanging wrist below it that MediaPipe drew inside). Sideways no aim helps:
# at 1.22 m a 1.95 m person's outstretched wrist reaches |x/z| 0.73 facing the camera and 0.99 at
# +-20 deg yaw with 12 deg jitter, beyond the webcam's 0.71 (70.4 deg). Measured after (the same
# seed 1 grid, with `PoseLandmarks.body`'s wrist beside the image): wrong MediaPipe hand samples at
# 1.22 / 2.44 / 3.66 / 4.88 m 79 / 12 / 14 / 7 -> 34 / 18 / 10 / 3, worst cell 0.901 / 0.979 /
# 0.974 / 0.984 -> 0.969 / 0.969 / 0.974 / 0.990.
CROWN_MARGIN_PX = 20.0
OOI_LOOK_AT = (5.0, 0.0, 0.9)
OOI_TABLE_M, OOI_PERSON_M = 1.6, 3.0
# name, texture, width, height, thickness, lateral (robot's right, m), attributes
OOI_OBJECTS = (
    ("book-1", "astronaut.png", 0.19, 0.243, 0.03, -0.45, {"color": "orange", "category": "book"}),
    ("cheez-it", "coffee.png", 0.16, 0.22, 0.06, 0.0, {"color": "red", "category": "box"}),
    ("book-2", "rocket.png", 0.18, 0.256, 0.03, 0.45, {"color": "blue", "category": "book"}),
)


def deep_room(spec) -> None:
    """extra_builders entry: move the room's back wall to 6.6 m and lengthen the side walls."""
    wall = spec.geom("room/back_wall")
    wall.pos = [6.6, 0.0, wall.pos[2]]
    for side in ("left", "right"):
        g = spec.geom(f"room/side_wall_{side}")
        g.size = [4.4, g.size[1], g.size[2]]
        g.pos = [2.2, g.pos[1], g.pos[2]]


def pointing_scene(with_objects: bool):
    """The suite's Scene: webcam camera, lights over the person's area; the OOI table and objects
    when `with_objects`."""
    from scenes import SCENES_DIR
    from sim.scene import (CameraConfig, LightConfig, PlanarObjectConfig, RobotConfig, Scene, TableConfig,
                           TablePose)

    look_at = OOI_LOOK_AT if with_objects else TABLE5_LOOK_AT
    camera = CameraConfig(profile="ideal", mount="free", look_at_m=look_at, **CAMERA)
    lights = [
        LightConfig(position_m=(-0.5, 0.0, 2.6), direction=(1.0, 0.0, -0.35), diffuse=(0.5, 0.5, 0.5), directional=True),
        LightConfig(position_m=(3.0, 0.0, 3.0), direction=(0.0, 0.0, -1.0), diffuse=(0.4, 0.4, 0.4)),
    ]
    objects = []
    if with_objects:
        for name, tex, w, h, t, lateral, attrs in OOI_OBJECTS:
            objects.append(PlanarObjectConfig(name, w, h, t, SCENES_DIR / "textures" / tex, dict(attrs),
                                              TablePose(lateral_m=lateral)))
    table = TableConfig(enabled=with_objects, distance_m=OOI_TABLE_M, width_m=1.6, depth_m=0.6)
    return Scene(objects=objects, camera=camera, lights=lights, table=table, robot=RobotConfig(enabled=False))


def aim_at_person(world, person, distance_m: float, bearing_deg: float, yaw_deg: float) -> None:
    """Stand `person` as `Person.place` says (distance and bearing from the camera's aim as built,
    TABLE5_LOOK_AT) and turn the camera to them: centred on their mid-height, tilted up just enough
    to keep the top of the head CROWN_MARGIN_PX below the image's top edge. The framing depends on
    where the person stands and how tall they are, never on their gesture."""
    world.aim_camera(TABLE5_LOOK_AT)
    person.place(distance_m, bearing_deg, yaw_deg)
    feet = person.T_world_person()[:3, 3]
    cam = world.T_world_cam()[:3, 3]
    height = person.appearance.height_m
    ground = float(np.hypot(*(feet - cam)[:2]))
    f_px = 0.5 * CAMERA["height_px"] / np.tan(np.radians(CAMERA["fovy_deg"] / 2))
    crown = np.arctan2(feet[2] + height - cam[2], ground)  # elevation of the top of the head
    centre = np.arctan2(feet[2] + 0.5 * height - cam[2], ground)
    elevation = max(centre, crown - np.arctan((0.5 * CAMERA["height_px"] - CROWN_MARGIN_PX) / f_px))
    world.aim_camera(cam + [feet[0] - cam[0], feet[1] - cam[1], ground * np.tan(elevation)])


def build_world(with_objects: bool, person_name: str = "user", appearance=None):
    """(World, Person) for the suite; the person (`appearance`, default the default mannequin)
    stands 2.44 m away (moved per case)."""
    from sim.appearance import PersonAppearance
    from sim.builders.person import person_builder
    from sim.human import Person
    from sim.scene import PersonConfig
    from sim.world import World

    distance = OOI_PERSON_M if with_objects else 2.44
    config = PersonConfig(person_name, distance_m=distance, appearance=appearance or PersonAppearance())
    world = World(pointing_scene(with_objects), extra_builders=[deep_room, person_builder(config)])
    return world, Person(world, person_name)


def default_world(with_objects: bool, ctx: Context):
    """`build_world` with the default mannequin, once per worker (the timing cases)."""
    return ctx.memo(("world", with_objects), lambda: build_world(with_objects))


def case_world(case: dict, ctx: Context):
    """`build_world` with the case's population group's person and lighting (one world per group
    and part in a worker: `population_world`)."""
    ooi = case["part"] == "ooi"
    return population_world(ctx, case["part"], case, lambda appearance: build_world(ooi, appearance=appearance))
