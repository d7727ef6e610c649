"""The mannequin's face around the eyes: a height-field mesh with two almond eye openings.

An ellipsoid head with eyeballs stuck on it shows each eye as a dome, which MediaPipe's face mesh
reads as the eye (its lid contour and corners land on the dome, not on the opening). Real faces
are flatter across the eyes: the lids drape over the eyeballs, level with the brow ridge and the
nose bridge, and the eye shows through an almond fissure about 28 x 10 mm with fixed corners.
`face_mask` builds that surface in the head frame (metres; x forward out of the face, y toward
the person's left, z up): x = F(y, z) over the front of the head, equal to the cranium ellipsoid
at its border so the two meet without a step, raised to a gently curved plateau over the eye
band, with the lids a thin shell over each eyeball, and no faces inside the two fissures.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FaceMaskShape:
    """Sizes in metres, head frame. cranium_centre / cranium_axes: the head ellipsoid. eye: (x, |y|,
    z) of the eyeball centres; eye_radius: the eyeball's. The fissure: inner and outer corner
    distance from the eye centre along y, upper and lower margin heights at the middle, and the
    corners' rise per metre outward (the outer corner sits higher).
    """

    cranium_centre: tuple[float, float, float]
    cranium_axes: tuple[float, float, float]
    eye: tuple[float, float, float]
    eye_radius: float
    y_extent: float = 0.070
    z_range: tuple[float, float] = (0.090, 0.190)
    step: float = 0.0006  # grid spacing around the openings
    coarse_step: float = 0.0015  # grid spacing elsewhere (smooth shading needs no more)
    fade: float = 0.45  # the plateau fades into the cranium over this outer fraction of the mask's ellipse
    plateau_curvature: float = 1.0 / 0.07  # 1 / radius of the plateau's horizontal curve
    lid_gap: float = 0.0008  # the lids' shell over the eyeball
    socket: float = 0.8  # the lids rise from the shell to the plateau over this many opening radii
    inner_corner: float = 0.0137
    outer_corner: float = 0.0147
    upper_margin: float = 0.0052
    lower_margin: float = 0.0055
    corner_rise: float = 0.06


def _cranium_x(shape: FaceMaskShape, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    (cx, cy, cz), (ax, ay, az) = shape.cranium_centre, shape.cranium_axes
    q = 1.0 - ((y - cy) / ay) ** 2 - ((z - cz) / az) ** 2
    return cx + ax * np.sqrt(np.clip(q, 0.0, None))


def _smooth_max(a: np.ndarray, b: np.ndarray, k: float) -> np.ndarray:
    """max(a, b) rounded over a width k (polynomial smooth maximum)."""
    h = np.clip(0.5 + 0.5 * (a - b) / k, 0.0, 1.0)
    return b + (a - b) * h + k * h * (1.0 - h)


def _taper(t: np.ndarray) -> np.ndarray:
    """0 -> 0, 1 -> 1 with zero slope at both ends (smoothstep), t clipped to [0, 1]."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def fissure_margins(shape: FaceMaskShape, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower margin heights (metres, above the eye centre) at u metres from the eye's
    centre along y, + toward the outer corner; NaN outside the two corners."""
    u = np.asarray(u, float)
    a = np.where(u >= 0, shape.outer_corner, shape.inner_corner)
    t = np.clip(np.abs(u) / a, 0.0, 1.0)
    rise = shape.corner_rise * u
    upper = shape.upper_margin * (1.0 - t * t) ** 0.75 + rise
    lower = -shape.lower_margin * (1.0 - t * t) ** 0.9 + rise
    outside = np.abs(u) > a
    return np.where(outside, np.nan, upper), np.where(outside, np.nan, lower)


def _shell_x(shape: FaceMaskShape, du: np.ndarray, dz: np.ndarray) -> np.ndarray:
    """x of the lids' thin shell over an eye at (du, dz) metres from its centre (head frame)."""
    q = 1.0 - (du / 0.0165) ** 2 - (dz / 0.0135) ** 2
    return shape.eye[0] + (shape.eye_radius + shape.lid_gap) * np.sqrt(np.clip(q, 0.0, None))


def surface_x(shape: FaceMaskShape, y, z) -> np.ndarray:
    """F(y, z): the face's x (metres) at (y, z), head frame."""
    y, z = np.asarray(y, float), np.asarray(z, float)
    ex, ey, ez = shape.eye
    crn = _cranium_x(shape, y, z)
    # level with the eyeball fronts less 1 mm at the eyes, curving back toward the temples
    x = ex + shape.eye_radius - 0.001 + 0.5 * shape.plateau_curvature * (ey**2 - y**2)
    for side in (1.0, -1.0):
        # around each opening the lids are a thin shell over the eye, so the opening's rim lies on
        # the white of the eye all round (no rim standing in front of it to hide its corners)
        du, dz = side * (y - side * ey), z - ez
        shell = _shell_x(shape, du, dz)
        a = np.where(du >= 0, shape.outer_corner, shape.inner_corner)
        rho = np.sqrt((du / a) ** 2 + (dz / (0.5 * (shape.upper_margin + shape.lower_margin))) ** 2)
        x = np.where(x > shell, shell + (x - shell) * _taper((rho - 1.0) / shape.socket), np.maximum(x, shell))
    # fade into the cranium over an elliptical border: no step, no crease, no corner
    reach_z = np.where(z >= ez, shape.z_range[1] - ez, ez - shape.z_range[0])
    r = np.sqrt((y / shape.y_extent) ** 2 + ((z - ez) / reach_z) ** 2)
    w = _taper((1.0 - r) / shape.fade)
    return crn + np.clip(x - crn, 0.0, None) * w


def _axis(lo: float, hi: float, fine: list[tuple[float, float]], step: float, coarse: float) -> np.ndarray:
    """Grid coordinates from lo to hi: `step` apart inside the `fine` intervals, `coarse` elsewhere."""
    edges = sorted({lo, hi, *(min(max(v, lo), hi) for iv in fine for v in iv)})
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = any(f0 <= 0.5 * (a + b) <= f1 for f0, f1 in fine)
        n = max(1, int(np.ceil((b - a) / (step if inside else coarse) - 1e-9)))
        out.append(np.linspace(a, b, n + 1)[:-1])
    return np.append(np.concatenate(out), hi)


def face_mask(shape: FaceMaskShape) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (V, 3), triangles (T, 3) int) of the face surface, head frame, metres.

    Grid vertices inside a fissure within one step of its margin are moved onto the margin (so
    the opening's edge is smooth); triangles with any vertex deeper inside are left out.
    """
    ex, ey, ez = shape.eye
    near_y = (ey - shape.inner_corner - 0.003, ey + shape.outer_corner + 0.003)
    near_z = (ez - shape.lower_margin - 0.003, ez + shape.upper_margin + shape.corner_rise * shape.outer_corner + 0.003)
    y_half = _axis(0.0, shape.y_extent, [near_y], shape.step, shape.coarse_step)
    ys = np.concatenate([-y_half[:0:-1], y_half])
    zs = _axis(shape.z_range[0], shape.z_range[1], [near_z], shape.step, shape.coarse_step)
    Y, Z = np.meshgrid(ys, zs)
    keep = np.ones(Y.shape, bool)
    for side in (1.0, -1.0):
        u = side * (Y - side * ey)
        upper, lower = fissure_margins(shape, u)
        inside = (Z - ez < upper) & (Z - ez > lower)
        to_upper = upper - (Z - ez)
        to_lower = (Z - ez) - lower
        snap_up = inside & (to_upper <= to_lower) & (to_upper < shape.step)
        snap_down = inside & (to_lower < to_upper) & (to_lower < shape.step)
        Z = np.where(snap_up, ez + upper, np.where(snap_down, ez + lower, Z))
        keep &= ~(inside & ~snap_up & ~snap_down)
    X = surface_x(shape, Y, Z)
    verts = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
    nz, ny = Y.shape
    idx = np.arange(nz * ny).reshape(nz, ny)
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]
    k = keep.ravel()
    tris = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)])
    tris = tris[k[tris].all(axis=1)]
    n = np.cross(verts[tris[:, 1]] - verts[tris[:, 0]], verts[tris[:, 2]] - verts[tris[:, 0]])
    flip = n[:, 0] < 0  # every triangle faces out of the face (+x)
    tris[flip] = tris[flip][:, [0, 2, 1]]
    used = np.unique(tris)
    remap = -np.ones(len(verts), int)
    remap[used] = np.arange(len(used))
    return verts[used], remap[tris]

