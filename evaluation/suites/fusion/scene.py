"""The fusion suite's end-to-end scenes: the four objects (`E2E_OBJECTS`, their covers drawn once
by `object_textures`), the table layouts (`e2e_scene`), the world with the mannequin behind the
table (`e2e_world`); and `detect_objects`, a scene file's objects detected with SIFT (`hri fuse`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from evaluation.context import Context
from evaluation.scenes_shared import population_world

PERSON = "user"
E2E_PERSON_M = {"pointing": 2.3, "gaze": 1.25}  # the mannequin stands behind the table, this far from the camera


@dataclass(frozen=True)
class E2EObject:
    """An object of the end-to-end table: its cover is a colour field around a photograph."""

    name: str
    category: str
    color: str
    size: str
    photo: str
    title: str
    rgb: tuple[int, int, int]
    width_m: float
    height_m: float

    @property
    def attributes(self) -> dict[str, str]:
        return {"category": self.category, "color": self.color, "size": self.size}


E2E_OBJECTS = (
    E2EObject("red_book", "book", "red", "large", "chelsea.png", "NOVEL", (190, 25, 30), 0.20, 0.27),
    E2EObject("blue_book", "book", "blue", "large", "astronaut.png", "ATLAS", (25, 55, 185), 0.20, 0.27),
    E2EObject("cracker_box", "box", "orange", "large", "coffee.png", "CRACKERS", (235, 120, 20), 0.21, 0.29),
    E2EObject("tea_box", "box", "green", "small", "motorcycle.png", "TEA", (30, 140, 60), 0.16, 0.20),
)
E2E_SCALE = {"pointing": 1.0, "gaze": 0.7}  # object size per layout, times E2E_OBJECTS' sizes
# lateral positions on the table per layout (m, + = the robot's right = image right)
E2E_LAYOUT = {
    "pointing": {"red_book": -0.68, "cracker_box": -0.42, "tea_box": 0.42, "blue_book": 0.68},
    "gaze": {"red_book": -0.31, "cracker_box": -0.13, "tea_box": 0.11, "blue_book": 0.29},
}


def _cover(obj: E2EObject):
    """``obj``'s front-face texture, RGB uint8: colour border, a photograph, the title on top."""
    import cv2
    import numpy as np
    from scenes import SCENES_DIR

    h = 800
    w = int(round(h * obj.width_m / obj.height_m))
    img = np.empty((h, w, 3), np.uint8)
    img[:] = obj.rgb
    photo = cv2.cvtColor(cv2.imread(str(SCENES_DIR / "textures" / obj.photo)), cv2.COLOR_BGR2RGB)
    m = int(0.14 * w)
    box = (w - 2 * m, h - 2 * m - int(0.16 * h))
    y0 = m + int(0.16 * h)
    img[y0 : y0 + box[1], m : m + box[0]] = cv2.resize(photo, box, interpolation=cv2.INTER_AREA)
    scale = min(3.0, 0.9 * w / cv2.getTextSize(obj.title, cv2.FONT_HERSHEY_DUPLEX, 1.0, 2)[0][0])
    size = cv2.getTextSize(obj.title, cv2.FONT_HERSHEY_DUPLEX, scale, 3)[0]
    cv2.putText(img, obj.title, ((w - size[0]) // 2, m + size[1]), cv2.FONT_HERSHEY_DUPLEX, scale, (255, 255, 255), 3, cv2.LINE_AA)
    return img


def object_textures() -> dict[str, Path]:
    """The objects' texture files, written once into a temp folder named by the hash of what
    makes them (the objects' specs and photographs), so a changed cover is never read stale."""
    import hashlib
    import os
    import tempfile

    import cv2
    from scenes import SCENES_DIR

    digest = hashlib.sha256(repr(E2E_OBJECTS).encode())
    for obj in E2E_OBJECTS:
        digest.update((SCENES_DIR / "textures" / obj.photo).read_bytes())
    out = Path(tempfile.gettempdir()) / f"hri-fusion-textures-{digest.hexdigest()[:16]}"
    out.mkdir(exist_ok=True)
    paths = {}
    for obj in E2E_OBJECTS:
        path = out / f"{obj.name}.png"
        if not path.is_file():
            tmp = out / f".{obj.name}.{os.getpid()}.png"
            cv2.imwrite(str(tmp), cv2.cvtColor(_cover(obj), cv2.COLOR_RGB2BGR))
            os.replace(tmp, path)
        paths[obj.name] = path
    return paths


# The pointing layout's head camera tilt. At 25 deg the development population's 1.95 m person
# (glasses_low_bald_heavy; the test population has a 1.92 m one) had the head cut at the brow (nose
# 20 px below the image top): MediaPipe swapped the shoulders and read the arm raised at nothing as
# pointing at the blue book (2 of its 2 "nothing" scenes). At 20 deg the whole head is in view
# (nose 44 px down; at 22 deg 18 px, the crown out of view) and the objects' lowest corners 46 px
# above the image bottom. Paired on the development population, seed 1 --set per_group=full, the
# 168 pointing-cue scenes of voice en-us (both with the pointing layout's POINTING_MIN_VISIBILITY
# 0.55): pointed object right 162 -> 164, all four objects detected 154 -> 164 (fewer backlit tea
# boxes lost), scene right 164 of 168 at 20 deg; groups under 8 / 8: glasses_low_bald_heavy 5 (two
# gestures now read "not pointing" where its two "nothing" scenes were wrong before) and
# light_side_left 7. Spread seeds 1 and 2 end to end: 0.938 / 0.917 -> 0.938 / 0.938.
POINTING_TILT_DEG = 20.0


def e2e_scene(layout: str = "pointing"):
    """The four objects standing on a table in front of the robot.

    "pointing": a table at 1.35 m with the objects spread out, the head camera tilted to see the
    whole person standing behind it (the Kinect, as the paper for objects). "gaze": MediaPipe face
    mesh needs the face within ~1.2 m, so a tall table (1.35 m, below the eyes) at 0.8 m with the
    objects at 0.7 scale, the person at 1.25 m behind it turning the head part of the way to an
    object (the gaze suite's HEAD_FRACTION); the camera is the C920 webcam the paper used for the
    person modules (RGB only, so the objects' pose is IPPE's).

    The pointing layout's tilt, POINTING_TILT_DEG, keeps the tallest person's whole head in view.
    """
    from sim.scene import CameraConfig, PlanarObjectConfig, Scene, TableConfig, TablePose

    textures = object_textures()
    scale = E2E_SCALE[layout]
    camera, table = {
        "pointing": (CameraConfig(tilt_deg=POINTING_TILT_DEG), TableConfig(distance_m=1.35, width_m=1.7, depth_m=0.7)),
        "gaze": (CameraConfig(profile="c920", tilt_deg=16.0), TableConfig(distance_m=0.8, height_m=1.35, width_m=1.0, depth_m=0.4)),
    }[layout]
    objects = [PlanarObjectConfig(o.name, scale * o.width_m, scale * o.height_m, 0.03, textures[o.name], o.attributes,
                                  TablePose(lateral_m=E2E_LAYOUT[layout][o.name])) for o in E2E_OBJECTS]
    return Scene(objects=objects, camera=camera, table=table)


def e2e_world(layout: str, ctx: Context, case: dict):
    """The layout's World with the mannequin behind the table, looking like the case's population
    group and under its lighting: one per layout in a worker, compiled once per group
    (`population_world`)."""

    def build(appearance):
        from sim.builders.person import person_builder
        from sim.human import Person
        from sim.scene import PersonConfig
        from sim.world import World

        config = PersonConfig(PERSON, distance_m=E2E_PERSON_M[layout], appearance=appearance)
        world = World(e2e_scene(layout), extra_builders=[person_builder(config)])
        return world, Person(world, PERSON)

    return population_world(ctx, layout, case, build)


def catalog() -> dict[str, dict[str, str]]:
    """Object name -> its attributes (category, color, size), as the fuser reads them."""
    return {o.name: o.attributes for o in E2E_OBJECTS}


def detect_objects(scene, seed: int = 0) -> list:
    """Render ``scene`` (a ``sim.scene.Scene``) and detect its objects with SIFT; templates are the
    scene objects' textures, attributes (``category`` = the noun) from the scene file."""
    from hri.fusion import objects_from_detections
    from hri.perception import ObjectDetector, Template
    from sim.world import World

    if not scene.objects:
        return []
    world = World(scene)
    try:
        frame = world.render(seed=seed)
    finally:
        world.close()
    templates = [Template.from_file(o.name, o.texture, o.width_m, o.height_m) for o in scene.objects]
    detections = ObjectDetector(templates, pose=None).detect(frame.rgb, frame.depth, frame.K)
    return objects_from_detections(detections, {o.name: o.attributes for o in scene.objects})
