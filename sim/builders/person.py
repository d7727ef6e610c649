"""The mannequin's MjSpec builder: a person's geometry, joints and named sites from a `PersonConfig`.

Call `add_person(spec, PersonConfig("alice", distance_m=2.4, appearance=PersonAppearance(...)))`,
or pass `person_builder(config)` to `World(scene, extra_builders=[...])` (`sim.world` adds a
scene's `people` with `add_person`); then pose the built person with `sim.human.Person(world, "alice")`.
Looks (skin, eyes, hair, clothes, build, height, glasses) are `sim.appearance.PersonAppearance`;
the spectacle frames come from `sim.builders.glasses.add_glasses`, the face around the eyes from
`sim.face_mask`.

Person frame (the mannequin's root, on the floor between the feet): x forward (out of the face),
y to the PERSON's left, z up. Every body, joint, geom and site is named `<name>/<part>`.
Left/right in every name is the person's own left/right.

Joints (hinges, radians): `head_yaw` (about z, + turns to the person's left), `head_pitch`
(about y, + nods down), `head_roll` (about x, + tilts toward the right shoulder),
`{l,r}_shoulder_{z,y,x}` (composed Rz Ry Rx in the torso frame), `{l,r}_elbow` (flexion, 0 =
straight), `{l,r}_wrist` (flexion), `{l,r}_eye_yaw`, `{l,r}_eye_pitch` (+ looks down),
`{l,r}_upper_lid` (follows the eye's pitch; set with the eyes), `jaw` (+ opens). The person never
collides and is posed kinematically (no physics). The eyes (24 mm eyeballs, 11.7 mm irises with a
dark limbal ring, 3.6 mm pupils) show through almond openings about 30 x 10 mm with fixed corners
in a face surface shaped like a person's around the eyes (`sim.face_mask`): an ellipsoid head with
eyeballs stuck on it read to MediaPipe as domes, its eye corners landing on the lids.

The built model also records, for `sim.human.Person`, the placement (numeric `<name>/placement`:
distance, bearing, yaw, floor z, scale) and the appearance with the geoms each of its colours went
to (text `<name>/appearance`, JSON).
"""

from __future__ import annotations

import json
from collections.abc import Callable

import mujoco
import numpy as np

from sim.appearance import BUILDS
from sim.errors import SceneError
from sim.face_mask import FaceMaskShape, face_mask, surface_x
from sim.builders.glasses import add_glasses
from sim.scene import PersonConfig

__all__ = ["add_person", "person_builder"]

# Mannequin dimensions for a 1.75 m person (metres, person frame); scaled by height_m / REF_HEIGHT_M.
REF_HEIGHT_M = 1.75
SHOULDER_Z, SHOULDER_Y = 1.42, 0.20
HIP_Z, HIP_Y = 0.92, 0.09
NECK_TOP_Z = 1.50
UPPER_ARM, FOREARM = 0.29, 0.26
JAW_MAX_RAD = np.deg2rad(22.0)
EYE_X, EYE_Y, EYE_Z, EYE_RADIUS = 0.088, 0.031, 0.135, 0.012  # eyeball centre in the head frame, radius (24 mm eyeball)
IRIS_RADIUS = 0.00585  # 11.7 mm iris (with a dark limbal ring to 13.2 mm), 3.6 mm pupil
PUPIL_X = 0.0122  # the pupil's front surface along the eye's optical axis from the eyeball centre
# Upper-lid caps (part, colour (None = skin), sphere radius, cut-plane normal, offset) in the eye
# frame (x forward, z up), under the face surface: the lid covers the top of the iris, a dark lid
# line shows below its edge. It turns about the eye's pitch axis by `sim.human.UPPER_LID_FOLLOW`
# of the eye's pitch (real upper lids follow the gaze up and down), never with the eye's yaw; the
# lower lid is the face surface's (fixed).
_LID_CAPS = (
    ("upper_lid", None, 0.0127, (-0.45, 0.0, 0.893), -0.0016),
    ("lid_line", (0.06, 0.04, 0.03, 1.0), 0.0125, (-0.45, 0.0, 0.893), -0.0024),
)
# The moving upper lid spans this far either side of the eye's centre; beyond, toward the corners,
# the opening's fixed margin bounds the eye (lids are anchored at the corners, so the corners stay
# put and show the white of the eye when the gaze drops).
UPPER_LID_HALF_WIDTH = 0.0105
CANTHUS_SIZE = (0.0077, 0.016, 0.0085)  # semi-axes of the white filling the opening's corners


def person_builder(config: PersonConfig) -> Callable[[mujoco.MjSpec], None]:
    """An `extra_builders` entry that adds `config`'s person to a spec."""

    def build(spec: mujoco.MjSpec) -> None:
        add_person(spec, config)

    return build


def add_person(spec: mujoco.MjSpec, person: PersonConfig) -> None:
    """Add the mannequin `person` to `spec` as a mocap-rooted kinematic tree (placed by `Person`)."""
    n = person.name
    if spec.body(f"{n}/root") is not None:
        raise SceneError(f"PersonConfig.name: a person named {n!r} is already in the scene")
    look = person.appearance
    s = look.height_m / REF_HEIGHT_M
    # Colours from the appearance are named by its field (geom() records which parts take each, so
    # Person.set_appearance can recolour them); the others are fixed.
    skin, shirt, trousers, hair, shoes = "skin_rgba", "shirt_rgba", "trousers_rgba", "hair_rgba", "shoes_rgba"
    white, iris, limbus, lips, brow_rgba = "sclera_rgba", "iris_rgba", "limbus", "lips_rgba", "brow_rgba"
    pupil, dark, teeth = [0.02, 0.02, 0.02, 1], [0.15, 0.02, 0.03, 1], [0.95, 0.95, 0.9, 1]
    coloured: dict[str, list[str]] = {}

    def v(*xyz: float) -> list[float]:
        return [float(c) * s for c in xyz]

    def geom(body, part, gtype, rgba, size=None, pos=None, fromto=None):
        g = body.add_geom()
        g.name = f"{n}/{part}"
        g.type = gtype
        if isinstance(rgba, str):
            coloured.setdefault(rgba, []).append(part)
            rgba = list(getattr(look, rgba))
        g.rgba = rgba
        g.contype = 0
        g.conaffinity = 0
        g.density = 1000.0
        if fromto is not None:
            g.fromto = v(*fromto)
            g.size = [s * size[0], 0, 0]
        else:
            g.size = v(*size)
            g.pos = v(*(pos or (0, 0, 0)))
        return g

    def add_cap(body, part, rgba, radius, normal, offset, half_width=None):
        """A mesh geom: the spherical cap {|p| <= radius, p . normal >= offset} (body frame), cut to
        |p_y| <= half_width when given."""
        mesh = spec.add_mesh()
        mesh.name = f"{n}/{part}"
        mesh.uservert = (_cap_vertices(radius, normal, offset, half_width) * s).ravel().tolist()
        geom(body, part, mujoco.mjtGeom.mjGEOM_MESH, rgba, size=(0, 0, 0)).meshname = mesh.name

    def site(body, part, pos):
        st = body.add_site()
        st.name = f"{n}/{part}"
        st.pos = v(*pos)
        st.size = [0.005 * s, 0, 0]
        st.rgba = [0, 0, 0, 0]
        st.group = 5

    def hinge(body, part, axis, lo=None, hi=None):
        j = body.add_joint()
        j.name = f"{n}/{part}"
        j.type = mujoco.mjtJoint.mjJNT_HINGE
        j.axis = list(axis)
        j.damping = [5.0, 0.0, 0.0]
        if lo is not None:
            j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            j.range = [lo, hi]
        else:
            j.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        return j

    def body(parent, part, pos):
        b = parent.add_body()
        b.name = f"{n}/{part}"
        b.pos = v(*pos)
        b.gravcomp = 1.0
        return b

    E, C, S = mujoco.mjtGeom.mjGEOM_ELLIPSOID, mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_SPHERE
    # Build: the torso's and limbs' girth scale by g; shoulders and hips move out as the chest and
    # pelvis widen, so the arms and legs stay outside them.
    g = BUILDS[look.build]
    shoulder_y, hip_y = SHOULDER_Y + 0.175 * (g - 1.0), HIP_Y + 0.0875 * (g - 1.0)
    root = spec.worldbody.add_body()
    root.name = f"{n}/root"
    root.mocap = True
    root.pos = [0.0, 0.0, person.floor_z]

    # Legs, pelvis, torso, neck (fixed to the root).
    for side, y in (("l", hip_y), ("r", -hip_y)):
        geom(root, f"{side}_leg", C, trousers, size=(0.062 * g,), fromto=(0, y, HIP_Z, 0, y * 1.1, 0.10))
        geom(root, f"{side}_foot", E, shoes, size=(0.12, 0.05, 0.045), pos=(0.05, y * 1.1, 0.045))
        site(root, f"{'left' if side == 'l' else 'right'}_hip", (0, y, HIP_Z))
    geom(root, "pelvis", E, trousers, size=(0.115 * g, 0.175 * g, 0.11), pos=(0, 0, 0.95))
    geom(root, "chest", E, shirt, size=(0.115 * g, 0.175 * g, 0.21), pos=(0, 0, 1.27))
    geom(root, "abdomen", E, shirt, size=(0.105 * g, 0.15 * g, 0.19), pos=(0, 0, 1.07))
    geom(root, "shoulders", C, shirt, size=(0.06 * g,), fromto=(0, -0.17 * g, SHOULDER_Z, 0, 0.17 * g, SHOULDER_Z))
    geom(root, "neck", C, skin, size=(0.047 * g,), fromto=(0, 0, 1.44, 0.005, 0, NECK_TOP_Z + 0.04))
    site(root, "neck", (0, 0, NECK_TOP_Z))

    # Head with a painted face; the head joints sit at the top of the neck.
    head = body(root, "head", (0, 0, NECK_TOP_Z))
    hinge(head, "head_yaw", (0, 0, 1), -1.6, 1.6)
    hinge(head, "head_pitch", (0, 1, 0), -0.9, 0.9)
    hinge(head, "head_roll", (1, 0, 0), -0.7, 0.7)
    geom(head, "cranium", E, skin, size=(0.095, 0.08, 0.105), pos=(0, 0, 0.12))
    if look.hair_style != "none":
        geom(head, "hair", E, hair, size=(0.096, 0.087, 0.094), pos=(-0.022, 0, 0.148))
    if look.hair_style == "long":  # behind the head and beside the face, down to the shoulders
        geom(head, "hair_long", E, hair, size=(0.075, 0.098, 0.14), pos=(-0.04, 0, 0.06))
    # Mouth: thin lips that meet when the jaw is closed; the dark cavity and the upper teeth behind
    # them only show as the jaw opens (MediaPipe reads it open from about 0.35 of the jaw's range).
    geom(head, "mouth_cavity", E, dark, size=(0.008, 0.022, 0.022), pos=(0.078, 0, 0.050))
    geom(head, "teeth", E, teeth, size=(0.004, 0.0165, 0.0035), pos=(0.0855, 0, 0.0635))
    geom(head, "upper_lip", C, lips, size=(0.004,), fromto=(0.090, -0.022, 0.071, 0.090, 0.022, 0.071))
    geom(head, "nose", C, skin, size=(0.011,), fromto=(0.091, 0, 0.128, 0.108, 0, 0.098))
    site(head, "nose_tip", (0.119, 0, 0.098))
    site(head, "head_centre", (0, 0, 0.12))
    # The face around the eyes: lids draped over the eyeballs, level with brow and nose bridge,
    # with an almond opening per eye (`sim.face_mask`).
    mask = FaceMaskShape(cranium_centre=(0.0, 0.0, 0.12), cranium_axes=(0.095, 0.08, 0.105),
                         eye=(EYE_X, EYE_Y, EYE_Z), eye_radius=EYE_RADIUS)
    verts, tris = face_mask(mask)
    face_mesh = spec.add_mesh()
    face_mesh.name = f"{n}/face"
    face_mesh.uservert = (verts * s).ravel().tolist()
    face_mesh.userface = tris.ravel().tolist()
    face_mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    geom(head, "face", mujoco.mjtGeom.mjGEOM_MESH, skin, size=(0, 0, 0)).meshname = face_mesh.name
    for side, y in (("left", 1.0), ("right", -1.0)):
        geom(head, f"{side}_ear", E, skin, size=(0.013, 0.009, 0.028), pos=(0.008, y * 0.081, 0.122))
        along = np.linspace(0.0, 1.0, 9)
        brow_x = float(surface_x(mask, y * (0.017 + 0.032 * along), 0.158 + 0.003 * along).max()) - 0.0015
        geom(head, f"{side}_brow", C, brow_rgba, size=(0.0042,), fromto=(brow_x, y * 0.017, 0.158, brow_x, y * 0.049, 0.161))
        for corner, dy in (("outer", mask.outer_corner), ("inner", -mask.inner_corner)):
            cy, cz = EYE_Y + dy, EYE_Z + mask.corner_rise * dy
            site(head, f"{side}_eye_{corner}", (float(surface_x(mask, cy, cz)), y * cy, cz))
        site(head, f"{side}_mouth_corner", (0.086, y * 0.024, 0.066))
        eye = body(head, f"{side}_eye", (EYE_X, y * EYE_Y, EYE_Z))
        hinge(eye, f"{side[0]}_eye_yaw", (0, 0, 1), -0.8, 0.8)
        hinge(eye, f"{side[0]}_eye_pitch", (0, 1, 0), -0.8, 0.8)
        geom(eye, f"{side}_sclera", S, white, size=(EYE_RADIUS, 0, 0))
        # Limbal ring, iris and pupil: thin spherical caps on the eyeball's front (about its x axis).
        for part, rgba, radius, half_width in (("limbus", limbus, 0.01210, 0.0066),
                                               ("iris", iris, 0.01215, IRIS_RADIUS), ("pupil", pupil, PUPIL_X, 0.0018)):
            add_cap(eye, f"{side}_{part}", rgba, radius, (1.0, 0.0, 0.0), np.sqrt(radius**2 - half_width**2))
        # White of the eye in the opening's corners, past the eyeball's outline (fixed in the head):
        # flat enough to stay behind the eyeball within 10.5 mm of its centre (the iris, up to 30
        # deg of eye rotation), reaching in front of the head's surface at the corners.
        geom(head, f"{side}_canthus", E, white, size=CANTHUS_SIZE, pos=(EYE_X, y * EYE_Y, EYE_Z))
        site(head, f"{side}_eye", (EYE_X, y * EYE_Y, EYE_Z))
        # The upper lid, under the face surface, follows the eye's pitch inside the opening.
        upper = body(head, f"{side}_upper_lid", (EYE_X, y * EYE_Y, EYE_Z))
        hinge(upper, f"{side[0]}_upper_lid", (0, 1, 0), -0.8, 0.8)
        for part, rgba, radius, normal, offset in _LID_CAPS:
            add_cap(upper, f"{side}_{part}", skin if rgba is None else rgba, radius, normal, offset, UPPER_LID_HALF_WIDTH)
    if look.glasses is not None:
        add_glasses(spec, head, n, look.glasses, s, geom, (EYE_X, EYE_Y, EYE_Z), EYE_RADIUS)
    jaw = body(head, "jaw", (0.0, 0, 0.075))
    hinge(jaw, "jaw", (0, 1, 0), 0.0, float(JAW_MAX_RAD))
    geom(jaw, "jaw", E, skin, size=(0.064, 0.063, 0.042), pos=(0.028, 0, -0.030))
    geom(jaw, "lower_lip", C, lips, size=(0.004,), fromto=(0.090, -0.0198, -0.012, 0.090, 0.0198, -0.012))
    site(jaw, "chin", (0.068, 0, -0.062))

    # Arms: shoulder (3 hinges), elbow, wrist, a hand with an extended index finger.
    for side, y in (("left", 1.0), ("right", -1.0)):
        k = side[0]
        sh = body(root, f"{side}_upper_arm", (0, y * shoulder_y, SHOULDER_Z))
        hinge(sh, f"{k}_shoulder_z", (0, 0, 1))
        hinge(sh, f"{k}_shoulder_y", (0, 1, 0))
        hinge(sh, f"{k}_shoulder_x", (1, 0, 0))
        geom(sh, f"{side}_shoulder", S, shirt, size=(0.056 * g, 0, 0))
        geom(sh, f"{side}_sleeve", C, shirt, size=(0.05 * g,), fromto=(0, 0, 0, 0, 0, -0.12))
        geom(sh, f"{side}_upper_arm", C, skin, size=(0.043 * g,), fromto=(0, 0, -0.10, 0, 0, -UPPER_ARM))
        site(sh, f"{side}_shoulder", (0, 0, 0))
        el = body(sh, f"{side}_forearm", (0, 0, -UPPER_ARM))
        hinge(el, f"{k}_elbow", (0, -1, 0), 0.0, 2.7)
        geom(el, f"{side}_forearm", C, skin, size=(0.036 * g,), fromto=(0, 0, 0, 0, 0, -FOREARM))
        site(el, f"{side}_elbow", (0, 0, 0))
        wr = body(el, f"{side}_hand", (0, 0, -FOREARM))
        hinge(wr, f"{k}_wrist", (0, -1, 0), -1.2, 1.2)
        geom(wr, f"{side}_palm", E, skin, size=(0.042, 0.017, 0.055), pos=(0, 0, -0.055))
        geom(wr, f"{side}_index", C, skin, size=(0.0085,), fromto=(0, 0, -0.10, 0, 0, -0.17))
        site(wr, f"{side}_wrist", (0, 0, 0))
        site(wr, f"{side}_index_tip", (0, 0, -0.178))

    # Remember the placement so `Person(world, name)` can apply it without the config, and the
    # appearance with the parts each colour went to (Person.set_appearance).
    num = spec.add_numeric()
    num.name = f"{n}/placement"
    num.data = [person.distance_m, person.bearing_deg, person.yaw_deg, person.floor_z, s]
    text = spec.add_text()
    text.name = f"{n}/appearance"
    text.data = json.dumps({"appearance": look.to_dict(), "parts": coloured})


def _cap_vertices(radius: float, normal, offset: float, half_width: float | None = None, n: int = 24) -> np.ndarray:
    """(M, 3) points of the spherical cap {|p| <= radius, p . normal >= offset} (its convex hull),
    cut to |p_y| <= half_width when given."""
    u = np.asarray(normal, float) / np.linalg.norm(normal)
    a = np.cross(u, [0.0, 1.0, 0.0] if abs(u[1]) < 0.9 else [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(u, a)
    top = np.arccos(np.clip(offset / radius, -1.0, 1.0))  # polar angle of the cut circle about u
    th, ph = np.meshgrid(np.linspace(0.0, top, n // 2), np.linspace(0.0, 2 * np.pi, n, endpoint=False))
    th, ph = th.ravel(), ph.ravel()
    pts = radius * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * (np.cos(ph)[:, None] * a + np.sin(ph)[:, None] * b))
    if half_width is not None:
        pts[:, 1] = np.clip(pts[:, 1], -half_width, half_width)
    return np.unique(np.round(pts, 9), axis=0)
