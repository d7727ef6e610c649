"""The pointing suite's worlds: the webcam camera, the deep room, the object-of-interest table.

Use `build_world` for a (World, Person) of either part (Table 5 or the object of interest);
`case_world` gives a case's population group's person and light, once per group in a worker.
"""

from __future__ import annotations

from evaluation.context import Context
from evaluation.scenes_shared import population_world

# the webcam the paper points at: RGB noise and auto-exposure as a real one (sim.camera.AUTO_EXPOSURE)
CAMERA = dict(width_px=1280, height_px=720, fovy_deg=43.3, position_m=(0.0, 0.0, 1.45), rgb_noise_sigma=2.0,
              auto_exposure=True)
TABLE5_LOOK_AT = (5.0, 0.0, 1.25)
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


def build_world(with_objects: bool, person_name: str = "user", appearance=None):
    """(World, Person) for the suite; the person (`appearance`, default the default mannequin)
    stands 2.44 m away (moved per case)."""
    from sim.appearance import PersonAppearance
    from sim.human import Person, PersonConfig, person_builder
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
