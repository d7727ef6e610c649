"""A Baxter-like robot from boxes and capsules: pedestal, torso, a panning head with a face
screen and the head-mounted RGB-D camera, two 7-joint arms with Baxter's joint names and limits.

The robot stands at the world origin facing +x. Dimensions follow Baxter's URDF roughly: the
torso origin at 0.93 m, the head pan axis 0.686 m above it, the arm mounts 0.22 m to each side
at 45 deg.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

TORSO_Z_M = 0.93
HEAD_PAN_Z_M = 0.686
HEAD_CAMERA_POS_M = (0.07, 0.0, 0.17)  # in the head body, above the screen
CAMERA_NAME = "head_camera"

# Baxter's joint limits in radians (URDF), per arm joint: axis in the link frame and range.
ARM_JOINTS = (
    ("s0", (0, 0, 1), (-1.7016, 1.7016)),
    ("s1", (0, 1, 0), (-2.147, 1.047)),
    ("e0", (1, 0, 0), (-3.0541, 3.0541)),
    ("e1", (0, 1, 0), (-0.05, 2.618)),
    ("w0", (1, 0, 0), (-3.059, 3.059)),
    ("w1", (0, 1, 0), (-1.5707, 2.094)),
    ("w2", (1, 0, 0), (-3.059, 3.059)),
)
HEAD_PAN_RANGE = (-1.3963, 1.3963)
# Link offsets along the arm (m) from joint i to joint i+1, and the capsule radius of link i.
ARM_OFFSETS = ((0.069, 0, 0.27), (0.102, 0, 0), (0.26, 0, -0.069), (0.104, 0, 0), (0.27, 0, -0.01), (0.115, 0, 0), (0.12, 0, 0))
ARM_RADII = (0.07, 0.06, 0.055, 0.055, 0.045, 0.045, 0.04)
# A resting posture, the same for both arms (only pitch joints bent, so no mirroring is needed):
# arms lowered beside the torso, out of the head camera's view.
REST_POSE = {"s0": 0.0, "s1": 1.0, "e0": 0.0, "e1": 1.9, "w0": 0.0, "w1": 0.6, "w2": 0.0}

RED = [0.72, 0.08, 0.08, 1.0]
DARK = [0.12, 0.12, 0.13, 1.0]
GREY = [0.45, 0.46, 0.48, 1.0]


def _quat(R: np.ndarray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(R, dtype=float).ravel())
    return q.tolist()


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _geom(body, **kw):
    kw.setdefault("contype", 0)
    kw.setdefault("conaffinity", 0)
    return body.add_geom(**kw)


def add_pedestal_and_torso(spec: mujoco.MjSpec) -> mujoco.MjsBody:
    """Pedestal (wheeled base and column) and the torso body, returned."""
    base = spec.worldbody.add_body(name="baxter/pedestal")
    _geom(base, name="baxter/pedestal_base", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.32, 0.32, 0.05], pos=[0, 0, 0.08], rgba=GREY)
    for sx in (-1, 1):
        for sy in (-1, 1):
            _geom(base, name=f"baxter/wheel_{sx}{sy}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.04], pos=[0.28 * sx, 0.28 * sy, 0.04], rgba=DARK)
    _geom(base, name="baxter/column", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.09, (TORSO_Z_M - 0.13) / 2],
          pos=[0, 0, 0.13 + (TORSO_Z_M - 0.13) / 2], rgba=GREY)
    torso = spec.worldbody.add_body(name="baxter/torso", pos=[0, 0, TORSO_Z_M])
    _geom(torso, name="baxter/torso", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.14, 0.17, 0.2], pos=[-0.05, 0, 0.2], rgba=DARK)
    _geom(torso, name="baxter/chest", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.13, 0.12], pos=[0.09, 0, 0.24], rgba=RED)
    _geom(torso, name="baxter/neck", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.04, 0.13], pos=[0.02, 0, 0.53], rgba=DARK)
    return torso


def add_head(spec: mujoco.MjSpec, torso: mujoco.MjsBody, tilt_deg: float | None) -> mujoco.MjsBody:
    """The head on the ``head_pan`` joint with its face screen (two eyes); the RGB-D camera on top
    of it, tilted ``tilt_deg`` downward, when ``tilt_deg`` is not None."""
    head = torso.add_body(name="baxter/head", pos=[0.06, 0, HEAD_PAN_Z_M])
    head.add_joint(name="head_pan", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1], range=list(HEAD_PAN_RANGE), limited=True)
    _geom(head, name="baxter/head_frame", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.15, 0.1], pos=[0.0, 0, 0.02], rgba=DARK)
    _geom(head, name="baxter/screen", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.005, 0.13, 0.085], pos=[0.032, 0, 0.02],
          rgba=[0.95, 0.95, 0.95, 1.0])
    for side in (-1, 1):
        _geom(head, name=f"baxter/eye_{'left' if side > 0 else 'right'}", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
              size=[0.022, 0.002], pos=[0.038, side * 0.05, 0.035], quat=_quat([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]), rgba=DARK)
    _geom(head, name="baxter/sensor_bar", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.14, 0.02], pos=[0.05, 0, 0.15], rgba=[0.05, 0.05, 0.05, 1])
    if tilt_deg is not None:
        add_camera(head, HEAD_CAMERA_POS_M, _head_camera_rotation(tilt_deg))
    return head


def _head_camera_rotation(tilt_deg: float) -> np.ndarray:
    """R_head_mjcam of a camera looking forward (+x), image up ~ +z, pitched ``tilt_deg`` down."""
    t = math.radians(tilt_deg)
    forward = np.array([math.cos(t), 0.0, -math.sin(t)])
    up = np.array([math.sin(t), 0.0, math.cos(t)])
    return np.column_stack([np.cross(forward, up), up, -forward])


def look_at_rotation(position, target) -> np.ndarray:
    """R_world_mjcam of a MuJoCo camera at ``position`` looking at ``target`` (image up ~ world +z)."""
    forward = np.asarray(target, float) - np.asarray(position, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    if np.linalg.norm(right) < 1e-6:
        right = np.array([0.0, -1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return np.column_stack([right, up, -forward])


def add_camera(body: mujoco.MjsBody, pos, R_body_mjcam: np.ndarray) -> mujoco.MjsCamera:
    """The RGB-D camera (MuJoCo convention: x right, y up, looking along -z)."""
    return body.add_camera(name=CAMERA_NAME, pos=list(pos), quat=_quat(R_body_mjcam))


def add_arm(spec: mujoco.MjSpec, torso: mujoco.MjsBody, side: str) -> None:
    """A 7-joint arm (``{side}_s0`` ... ``{side}_w2``) with a two-finger gripper."""
    sign = 1.0 if side == "left" else -1.0
    parent = torso.add_body(name=f"baxter/{side}_arm_mount", pos=[0.025, sign * 0.22, 0.12],
                            quat=_quat(_rz(sign * math.pi / 4)))
    _geom(parent, name=f"baxter/{side}_mount", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.07, 0.03], pos=[0, 0, 0.03], rgba=DARK)
    for i, ((joint, axis, limits), offset, radius) in enumerate(zip(ARM_JOINTS, ARM_OFFSETS, ARM_RADII)):
        pos = [0, 0, 0.06] if i == 0 else ARM_OFFSETS[i - 1]
        link = parent.add_body(name=f"baxter/{side}_{joint}_link", pos=list(pos))
        link.add_joint(name=f"{side}_{joint}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(axis), range=list(limits), limited=True)
        link.add_geom(name=f"baxter/{side}_{joint}_geom", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[radius, 0],
                      fromto=[0, 0, 0, *offset], rgba=RED if i % 2 == 0 else DARK, contype=0, conaffinity=0, mass=2.0)
        parent = link
    end = parent.add_body(name=f"baxter/{side}_gripper", pos=list(ARM_OFFSETS[-1]))
    _geom(end, name=f"baxter/{side}_gripper_base", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02, 0.05, 0.02], rgba=DARK, mass=0.3)
    for finger in (-1, 1):
        _geom(end, name=f"baxter/{side}_finger_{finger}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.008, 0.012],
              pos=[0.06, finger * 0.035, 0], rgba=GREY, mass=0.05)


def add_robot(spec: mujoco.MjSpec, camera_tilt_deg: float | None) -> None:
    """The whole robot; the head camera is added when ``camera_tilt_deg`` is not None."""
    torso = add_pedestal_and_torso(spec)
    add_head(spec, torso, camera_tilt_deg)
    add_arm(spec, torso, "left")
    add_arm(spec, torso, "right")
