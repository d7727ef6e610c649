"""A second look at a tracked face's mouth: `closer_lips(tracked, fresh, pairs)` gives each video-mode
(tracked) face the inner lips of whichever look, the tracked one or a fresh static-mode one of the same
image, reads the mouth less open, unless the tracked look reads it wide open (`OPEN_MOUTH`).

A silent face whose lips rest slightly parted (a 1-2 px slit showing the teeth) gets face mesh's
inner-lip points snapping between shut and 2-3 px open from frame to frame, while the outer lip
contour holds. Development population, uoi suite, per_group=full, seed 1, Figure 23 scene a:1, the
silent left person of glasses_thin_slim_short (jaw truth 0.03-0.04 of its range in every frame,
facing, 1 deg): `hri.uoi.features.lip_distance` read 0.02-0.67 as tracked and 0.00-0.30 in a static
look, open in different frames; its centre gap was 0.0 px in frame 3 and 3.4 px in frame 6 while the
outer lip height (0 -> 17) stayed 11.0-13.0 px. The same group without glasses flickered as much;
the same faces with the jaw at rest near 0.01 read 0.01-0.04: the slit, not the glasses, is the cause.
A spoken syllable opens the mouth far wider (facing speakers with the jaw past 0.3: 1.4-3.9 in 95 %
of frames), so both looks read it open. The mean of the two looks was tried first: it halved that
flicker but gave flicker to silent faces one look read steadily shut (whole development population,
seed 1, spread: paper-rule speaking skin_VI 1.0 -> 0.75, skin_V_backlit_glasses 1.0 -> 0.5).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np


# The tracked mouth's opening (`_opening`) from which a second look is not taken: a mouth read this
# open is open (a speaker's), and a static look that reads it shut is the one in error. Development
# population, uoi suite, per_group=full over glasses_low_bald_heavy, glasses_thin_slim_short,
# skin_VI_side, skin_V_backlit_glasses, skin_VI_dim_warm and skin_V_dim_hazel, seed 1, without it: a
# facing speaker (glasses_low_bald_heavy b:2) read 2.51 tracked and 0.06 in the static look, so the
# paper rule called it silent in all 4 scored frames (that group 0.978 -> 0.911). Replayed on the
# recorded looks, any value from 0.7 to 1.5 scored the same on seeds 1 and 2 and the whole development
# population (seed 1, spread); 1.0, the silent slits' largest reading (0.89) rounded up, was chosen.
OPEN_MOUTH = 1.0


def _opening(points: np.ndarray, pairs: tuple[tuple[int, int], ...]) -> float:
    """Summed image distance between the facing inner-lip points of one face over the RMS radius of its
    468 mesh points (the units of `hri.uoi.features.lip_distance`, which measures along the head's axis)."""
    upper, lower = (points[[p[k] for p in pairs], :2] for k in (0, 1))
    mesh = points[:468]
    radius = np.sqrt(((mesh - mesh.mean(axis=0)) ** 2).sum(axis=1).mean())
    return float(np.linalg.norm(lower - upper, axis=1).sum() / max(radius, 1e-12))


def closer_lips(tracked: list, fresh: list, pairs: tuple[tuple[int, int], ...]) -> list:
    """`tracked` faces (`hri.landmarks.face.FaceLandmarks`), each with the inner-lip points (`pairs` of
    mesh indices, upper and lower, `hri.landmarks.face.INNER_LIP_PAIRS`) of the `fresh` face whose centre
    lies in its mesh box (the nearest such face) when those read the mouth less open and the tracked
    ones read it less than OPEN_MOUTH open; every other point stays the tracked one's. A tracked face
    no fresh face matches is returned unchanged."""
    idx = [i for pair in pairs for i in pair]
    out = []
    for face in tracked:
        x0, y0, x1, y1 = face.bbox_px
        inside = [f for f in fresh if x0 <= f.center_px[0] <= x1 and y0 <= f.center_px[1] <= y1]
        tracked_opening = _opening(face.points_px, pairs)
        if not inside or tracked_opening >= OPEN_MOUTH:
            out.append(face)
            continue
        other = min(inside, key=lambda f: float(np.linalg.norm(f.center_px - face.center_px)))
        if _opening(other.points_px, pairs) >= tracked_opening:
            out.append(face)
            continue
        points = face.points_px.copy()
        points[idx] = other.points_px[idx]
        out.append(replace(face, points_px=points))
    return out
