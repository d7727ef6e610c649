"""Spectacle frames for the mannequin (`sim.builders.person.add_person` calls `add_glasses` when the
appearance has `glasses`): rims, a bridge and temples, no lenses."""

from __future__ import annotations

import mujoco
import numpy as np

from sim.appearance import Glasses


def add_glasses(spec: mujoco.MjSpec, head: mujoco.MjsBody, n: str, glasses: Glasses, s: float, geom,
                eye: tuple[float, float, float], eye_radius: float) -> None:
    """Spectacle frames on the head: a rim round each eye `glasses.vertex_mm` in front of the
    cornea (a flat band, 2.5 mm deep, round a superellipse |y/a|^4 + |z/b|^4 = 1 opening), a bridge
    over the nose and temples back to the ears. `geom(body, part, type, rgba, size, pos, fromto)`
    is add_person's geom maker (scaling by s); `eye` = (x, |y|, z) of the eyeball centres and
    `eye_radius`, head frame, metres (unscaled)."""
    mm = 0.001
    rgba = list(glasses.rim_rgba)
    a, b, w = 0.5 * glasses.lens_width_mm * mm, 0.5 * glasses.lens_height_mm * mm, glasses.rim_mm * mm
    eye_x, eye_y, eye_z = eye
    x0, z0 = eye_x + eye_radius + glasses.vertex_mm * mm, eye_z + glasses.offset_mm * mm
    for side, y in (("left", 1.0), ("right", -1.0)):
        mesh = spec.add_mesh()
        mesh.name = f"{n}/{side}_glasses_rim"
        verts, tris = rim_mesh(a, b, w, 0.0025)
        mesh.uservert = ((verts + [x0, y * eye_y, z0]) * s).ravel().tolist()
        mesh.userface = tris.ravel().tolist()
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
        geom(head, f"{side}_glasses_rim", mujoco.mjtGeom.mjGEOM_MESH, rgba, size=(0, 0, 0)).meshname = mesh.name
        outer = eye_y + a + 0.5 * w
        geom(head, f"{side}_glasses_temple", mujoco.mjtGeom.mjGEOM_CAPSULE, rgba, size=(0.0012,),
             fromto=(x0 - 0.00125, y * outer, z0 + 0.5 * b, 0.0, y * 0.084, 0.135))
    inner = eye_y - a - 0.5 * w
    geom(head, "glasses_bridge", mujoco.mjtGeom.mjGEOM_CAPSULE, rgba, size=(max(0.5 * w, 0.001),),
         fromto=(x0 - 0.00125, -inner, z0 + 0.4 * b, x0 - 0.00125, inner, z0 + 0.4 * b))


def rim_mesh(a: float, b: float, width: float, depth: float, n: int = 48) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, triangles) of a flat band round the superellipse |y/a|^4 + |z/b|^4 = 1 (the
    opening) out to the same curve grown by `width`, from x = 0 back to x = -depth; every triangle
    faces out of the band."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    c, si = np.cos(t), np.sin(t)
    ring = np.stack([np.sign(c) * np.abs(c) ** 0.5, np.sign(si) * np.abs(si) ** 0.5], axis=1)  # exponent 4
    loops = []
    for x in (0.0, -depth):
        for grow in (0.0, width):
            loops.append(np.column_stack([np.full(n, x), (a + grow) * ring[:, 0], (b + grow) * ring[:, 1]]))
    verts = np.concatenate(loops)  # loops: front inner, front outer, back inner, back outer
    fi, fo, bi, bo = (np.arange(n) + k * n for k in range(4))
    nxt = lambda idx: np.roll(idx, -1)  # noqa: E731
    quads = [(fi, fo, (1.0, 0.0)), (bi, bo, (-1.0, 0.0)), (fo, bo, (0.0, 1.0)), (fi, bi, (0.0, -1.0))]
    tris, wants = [], []
    for p, q, (ax, radial) in quads:
        for tri in (np.stack([p, q, nxt(q)], 1), np.stack([p, nxt(q), nxt(p)], 1)):
            tris.append(tri)
            centre = verts[tri].mean(axis=1)
            out = np.zeros_like(centre)
            out[:, 0] = ax
            out[:, 1:] = radial * centre[:, 1:] / np.linalg.norm(centre[:, 1:], axis=1, keepdims=True)
            wants.append(out)
    tris, wants = np.concatenate(tris), np.concatenate(wants)
    normal = np.cross(verts[tris[:, 1]] - verts[tris[:, 0]], verts[tris[:, 2]] - verts[tris[:, 0]])
    flip = np.einsum("ij,ij->i", normal, wants) < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return verts, tris
