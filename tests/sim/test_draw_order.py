"""The colour pass draws the static scenery last (`sim.builders.room.DRAW_LAST`): the same pixels as
MuJoCo's model order, every geom drawn once."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from scenes import SCENES_DIR, bundled_scene
from sim.builders import room
from sim.scene import BackdropConfig, CameraConfig, PersonConfig
from sim.scene_file import load_scene
from sim.world import World


def _person_scene():
    """The bundled one-object scene seen by the 1080p webcam, with the table, a textured backdrop and a
    person between them and the robot."""
    scene = load_scene(bundled_scene("single_object"))
    return dataclasses.replace(scene, camera=CameraConfig(profile="c920", tilt_deg=15.0),
                               backdrop=BackdropConfig(enabled=True, distance_m=2.6, bottom_m=0.0, height_m=2.6,
                                                       texture=SCENES_DIR / "textures" / "rocket.png"),
                               people=[PersonConfig("user", distance_m=1.0)])


def _model_order_rgb(world: World) -> np.ndarray:
    colour = world._rgb_renderer or world._renderer
    colour.update_scene(world.data, camera=world._cam_id)
    colour.disable_depth_rendering()
    colour.disable_segmentation_rendering()
    return colour.render()


@pytest.mark.parametrize("scene", [load_scene(bundled_scene("six_objects")), _person_scene()], ids=["six_objects", "person"])
def test_the_colour_pass_draws_the_scenery_last_with_the_pixels_of_the_model_order(scene):
    world = World(scene)
    try:
        groups = world.model.geom_group
        assert set(groups) == {0, *room.DRAW_LAST}  # scenery in its groups, everything else in 0
        for depth_and_masks in (True, False):
            frame = world.render(noise=False, depth_and_masks=depth_and_masks)
            colour = world._rgb_renderer or world._renderer
            drawn = [g.objid for g in colour.scene.geoms[: colour.scene.ngeom] if g.objtype == mujoco.mjtObj.mjOBJ_GEOM]
            assert sorted(drawn) == list(range(world.model.ngeom))  # every geom once
            tiers = [0, *room.DRAW_LAST]
            assert [tiers.index(groups[i]) for i in drawn] == sorted(tiers.index(groups[i]) for i in drawn)
            assert np.array_equal(frame.rgb, _model_order_rgb(world))
    finally:
        world.close()
