"""Textured planar boxes: a thin plain box plus a quad mesh carrying the texture once on its front."""

from __future__ import annotations

import functools
import os
from pathlib import Path

import mujoco
import numpy as np

from sim.errors import SceneError
from sim.scene import PlanarObjectConfig

FACE_GAP_M = 0.0005  # the plain box's front sits this far behind the textured quad (no z-fighting)


def body_name(name: str) -> str:
    return f"object/{name}"


def face_geom_name(name: str) -> str:
    return f"object/{name}/face"


def face_corners(width_m: float, height_m: float) -> np.ndarray:
    """(4, 3) face corners TL, TR, BR, BL in the object frame (x right, y up, z out of the face)."""
    w, h = width_m / 2.0, height_m / 2.0
    return np.array([[-w, h, 0.0], [w, h, 0.0], [w, -h, 0.0], [-w, -h, 0.0]])


def read_rgb(path: Path) -> np.ndarray:
    """(H, W, 3) uint8 RGB (read-only) of any image OpenCV reads (PNG, JPEG, ...); SceneError if
    unreadable. Decoded once per version of the file (path, modification time, size) in a process:
    a person suite compiles a world per population group, each with the same textures (the fusion
    suite, development seed 1: 128 decodes, 0.9 s CPU, of 8 files)."""
    try:
        stat = os.stat(path)
    except OSError:
        raise SceneError(f"texture: not a readable image: {path}") from None
    return _decoded(str(path), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=32)
def _decoded(path: str, mtime_ns: int, size: int) -> np.ndarray:
    """`read_rgb` of the file at ``path`` as of ``mtime_ns`` and ``size`` (the cache key)."""
    import cv2

    image = cv2.imread(path, cv2.IMREAD_COLOR)
    if image is None:
        raise SceneError(f"texture: not a readable image: {path}")
    rgb = np.ascontiguousarray(image[..., ::-1])
    rgb.flags.writeable = False
    return rgb


def add_textured_quad(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, texture: Path,
                      width_m: float, height_m: float, pos=(0.0, 0.0, 0.0)) -> mujoco.MjsGeom:
    """Add a ``width_m`` x ``height_m`` quad in the body's xy-plane at ``pos``, facing +z, showing
    ``texture`` exactly once: image top edge at +y, image left edge at -x (upright, not mirrored)."""
    rgb = read_rgb(texture)
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=rgb.shape[1], height=rgb.shape[0],
                           nchannel=3)
    tex.data = rgb.tobytes()  # rows top to bottom
    material = spec.add_material(name=name, specular=0.0, shininess=0.0, reflectance=0.0)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name
    corners = face_corners(width_m, height_m) + np.asarray(pos)
    mesh = spec.add_mesh(
        name=name,
        uservert=corners.ravel().tolist(),
        usertexcoord=[0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0],  # (u, v) with v = 0 at the image's top row
        userface=[0, 2, 1, 0, 3, 2],  # counter-clockwise seen from +z
    )
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    return body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, material=name,
                         contype=0, conaffinity=0, mass=0.0)


def add_planar_object(spec: mujoco.MjSpec, obj: PlanarObjectConfig) -> mujoco.MjsBody:
    """Add ``obj`` as a mocap body (posable at run time) whose frame is the paper's object frame:
    origin at the centre of the textured face, x right, y up, z out of the face."""
    body = spec.worldbody.add_body(name=body_name(obj.name), mocap=True)
    add_textured_quad(spec, body, face_geom_name(obj.name), obj.texture, obj.width_m, obj.height_m)
    depth = obj.thickness_m - FACE_GAP_M
    body.add_geom(name=f"object/{obj.name}/box", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[obj.width_m / 2, obj.height_m / 2, depth / 2], pos=[0.0, 0.0, -FACE_GAP_M - depth / 2],
                  rgba=[0.78, 0.76, 0.72, 1.0], contype=0, conaffinity=0, mass=0.0)
    return body
