"""The uoi suite's rendered faces: two mannequins in a plain room (`stage`, `cached_stage` for a
case's population group), a random face sequence's spec (`random_face_spec`) and its render read
by the chosen face landmarker (`render_face_sequence`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evaluation import modules
from evaluation.context import Context
from evaluation.scenes_shared import FACE_OFFSET_M, case_appearance, match_face, population_world
from evaluation.suite import SuiteOptions
from hri.interfaces import call_face_landmarker

HEIGHTS_M = (1.85, 1.95)  # mannequin heights: the faces sit at different heights in the image
PEOPLE = ("left", "right")  # the two mannequins of every world, as seen from the robot
# The built-in face mesh looks again at a dark face in a dim room (`FaceMeshLandmarker(dark_relook=True)`,
# `hri.landmarks.dark`). Development population, uoi suite, per_group=full over skin_VI_side,
# skin_V_backlit_glasses, skin_VI_dim_warm and skin_V_dim_hazel, seeds 1 / 2, off -> on: skin_VI_dim_warm
# paper-rule speaking 0.870 -> 1.0 / 0.792 -> 1.0, lip motion 0.935 -> 1.0 / 0.979 -> 0.958, rendered
# facing 0.978 -> 1.0 / 1.0 -> 1.0; Figure 23 scenes by the paper rule 33 -> 35 of 36 both seeds (lip motion
# 36 of 36 either way); the other three groups unchanged. Still wrong there: the backlit silent face's
# jitter (paper rule, skin_V_backlit_glasses 0.913 / 0.917: no relook against a bright surround) and
# speakers turned 42-49 deg whose mouth reads nearly closed. Whole development population, seed 1 (spread),
# off -> on: every group figure the same but skin_VI_dim_warm's lip motion 1.0 -> 0.8 (2 of its 10 decided
# frames: a speaker turned 46 deg whose range read 0.9 on the lifted image, 1.47 as given; the facing silent
# face there read 0.01-0.03 open lifted, 0.01-0.42 as given). The lift reads turned speakers' mouths less open
# (per_group=full seed 2: the same, 0.979 -> 0.958); the cost, not yet fixed.
DARK_RELOOK = True
# The built-in face mesh looks a second time at the lips (`FaceMeshLandmarker(lip_relook=True)`,
# `hri.landmarks.lips`): a silent face whose lips rest slightly parted read open in some frames.
# Development population, uoi suite, per_group=full over glasses_low_bald_heavy, glasses_thin_slim_short,
# skin_VI_side, skin_V_backlit_glasses, skin_VI_dim_warm and skin_V_dim_hazel, off -> on, paper-rule
# speaking: seed 1 0.940 -> 0.981 of 268 decided frames (glasses_thin_slim_short 0.771 -> 0.917,
# skin_V_backlit_glasses 0.913 -> 1.0; Figure 23 by that rule 51 -> 54 of 54), seed 2 0.958 -> 0.961
# (glasses_thin_slim_short 0.979 -> 1.0); lip motion, facing and Figure 23 the same; no group worse.
# Whole development population, seed 1, spread: every group figure the same but lip motion's
# skin_VI_dim_warm 0.8 -> 1.0 (a speaker turned 46 deg, range 0.83 over its window, had one frame read
# shut by the static look: range 1.01). The stored speaking dataset keeps its single-look lip points
# (paper rule 0.930, lip motion 0.950, unchanged); its 140 sequences re-rendered (seed 8, not shipped)
# and read both ways on the same frames: paper rule 0.911 -> 0.917 (calibration half 0.926 -> 0.922,
# test half 0.897 -> 0.913), lip motion 0.939 either way.
# Speakers turned 41-50 deg whose tracked mouth read nearly shut (the static look at the whole image missing
# them) now take the lips of a static look at the zoom window around them when it reads the mouth wide open
# (`hri.landmarks.lips.wider_lips`, `TURNED_DEG`). Per_group=full over light_dim_warm, glasses_low_bald_heavy,
# glasses_thin_slim_short, skin_V_backlit_glasses, skin_VI_dim_warm and skin_V_dim_hazel, before -> after:
# seed 1 paper rule glasses_thin_slim_short 0.917 -> 1.0; seed 2 paper rule glasses_low_bald_heavy 0.917 ->
# 1.0, lip motion skin_VI_dim_warm 0.958 -> 1.0; Figure 23 scenes the same (54 / 54 and 53 / 54 by the paper
# rule); whole development population, seed 1, spread: paper rule glasses_low_bald_heavy 0.75 -> 1.0, every
# other figure the same.
# Still wrong: seed 2 skin_V_backlit_glasses' silent face, which both looks read open in about half the
# frames (0.917), and skin_V_dim_hazel c:1's turned speaker read 0.1-0.3 open by every look (0.930).
# That speaker, and the turned speakers behind nearly every other wrong paper-rule decision of the Figure 23
# scenes (per_group=full, seeds 3 and 4), now take the inner lips the image shows between their red lips
# when those read the mouth wide open (`hri.landmarks.lips.opened_lips`; its figures there).
LIP_RELOOK = True


def face_scene():
    """A plain room: no table or objects, a backdrop, the head camera tilted 8 deg down."""
    from sim.scene import BackdropConfig, CameraConfig, Scene, TableConfig

    return Scene(objects=[], camera=CameraConfig(tilt_deg=8.0), table=TableConfig(enabled=False),
                 backdrop=BackdropConfig(enabled=True, distance_m=2.6, bottom_m=0.0, height_m=2.6))


@dataclass
class Stage:
    """A world with two mannequins of one height and their face player."""

    world: object
    people: dict
    motion: object

    def close(self) -> None:
        self.world.close()


def stage(height_m: float, appearance=None) -> Stage:
    """A world with the people "left" and "right" of `height_m` (close it when done), both looking
    like `appearance` (default the default mannequin); "right" wears a red shirt and darker hair
    where `appearance` keeps the default ones, so the two differ."""
    from dataclasses import replace

    from sim.appearance import PersonAppearance
    from sim.builders.person import person_builder
    from sim.face_motion import FaceMotion
    from sim.human import Person
    from sim.scene import PersonConfig
    from sim.world import World

    look, default = appearance or PersonAppearance(), PersonAppearance()
    right = replace(look, **{k: v for k, v in (("shirt_rgba", (0.7, 0.2, 0.2, 1.0)), ("hair_rgba", (0.1, 0.08, 0.05, 1.0)))
                             if getattr(look, k) == getattr(default, k)})
    cfgs = [PersonConfig("left", distance_m=1.0, bearing_deg=-12, height_m=height_m, appearance=look),
            PersonConfig("right", distance_m=1.0, bearing_deg=12, height_m=height_m, appearance=right)]
    world = World(face_scene(), extra_builders=[person_builder(c) for c in cfgs])
    people = {c.name: Person(world, c.name) for c in cfgs}
    return Stage(world, people, FaceMotion(world, people))


def face_height_m(height_m: float, case: dict) -> float:
    """The people's height: the case's population group's when it sets one, else `height_m`."""
    from sim.appearance import PersonAppearance

    look = case_appearance(case)
    return height_m if look.height_m == PersonAppearance().height_m else look.height_m


def cached_stage(height_m: float, ctx: Context, case: dict | None = None) -> Stage:
    """`stage` with the case's population group's people and lighting (`face_height_m` tall; no
    case: the default mannequin), one per height in a worker (`population_world`)."""
    case = case or {}
    height = face_height_m(height_m, case)
    return population_world(ctx, f"stage:{height:.3f}", case, lambda look: stage(height, look))


def landmarker(options: SuiteOptions, people: int = 2):
    """A fresh face landmarker for `people` faces in view, one per sequence (``--set
    face_landmarker=NAME``; the built-in face mesh in video mode: it tracks faces from frame to
    frame, searches the zoom windows when it finds fewer than `people`, `fill_windows`, and looks
    again at a dark face, `DARK_RELOOK`, and a second time at the lips, `LIP_RELOOK`).
    Close it with `modules.close`."""
    return modules.build(options, "face_landmarker", max_faces=people, static_image_mode=False, fill_windows=True,
                         dark_relook=DARK_RELOOK, lip_relook=LIP_RELOOK)


def random_face_spec(rng: np.random.Generator) -> dict:
    """One person's face sequence: distance 0.3-1.2 m, anywhere across the view, facing or not.

    Facing: the head within 6 deg of the camera. Not facing: turned 20-65 deg to either side
    (toward someone or something beside the robot), or looking 20-40 deg down/up (at a table, a
    screen) turned up to 30 deg. Speaking or silent either way.
    """
    facing = bool(rng.random() < 0.5)
    spec = {
        "distance_m": float(rng.uniform(0.3, 1.2)),
        "bearing_deg": float(rng.uniform(-18.0, 18.0)),
        "body_yaw_deg": float(rng.uniform(-20.0, 20.0)),
        "height_m": float(HEIGHTS_M[int(rng.integers(len(HEIGHTS_M)))]),
        "speaking": bool(rng.random() < 0.5),
        "facing": facing,
    }
    sign = float(rng.choice([-1.0, 1.0]))
    if facing:
        spec.update(yaw_deg=float(rng.uniform(-6.0, 6.0)), pitch_deg=float(rng.uniform(-6.0, 6.0)))
    elif rng.random() < 0.7:
        spec.update(yaw_deg=sign * float(rng.uniform(20.0, 65.0)), pitch_deg=float(rng.uniform(-10.0, 10.0)))
    else:
        spec.update(yaw_deg=float(rng.uniform(-30.0, 30.0)), pitch_deg=sign * float(rng.uniform(20.0, 40.0)))
    return spec


def render_face_sequence(spec: dict, n_frames: int, seed: int, ctx: Context, case: dict | None = None) -> tuple[list, list]:
    """Render one person ("left"; "right" stands behind the camera) playing `spec`, on the
    context's stages, with `case`'s population group's looks and lighting (`cached_stage`).

    Returns per frame the matched `FaceLandmarks` (or None) and the `FaceTruth`.
    """
    from sim.face_motion import FaceScript

    st = cached_stage(spec["height_m"], ctx, case)
    person = st.people["left"]
    person.place(spec["distance_m"] + FACE_OFFSET_M, spec["bearing_deg"], spec["body_yaw_deg"])
    st.people["right"].place(3.0, 180.0, 0.0)
    script = FaceScript(look="camera", yaw_deg=spec["yaw_deg"], pitch_deg=spec["pitch_deg"], speaking=spec["speaking"])
    faces, truths = [], []
    mesh = landmarker(ctx.options, people=1)
    try:
        for frame, truth in st.motion.play({"left": script}, n_frames, seed):
            t = truth["left"]
            faces.append(match_face(call_face_landmarker(mesh, frame.rgb), t.head_center_px))
            truths.append(t)
    finally:
        modules.close(mesh)
    return faces, truths
