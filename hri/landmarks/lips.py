"""A second look at a tracked face's mouth: `closer_lips(tracked, fresh, pairs)` gives each video-mode
(tracked) face the inner lips of whichever look, the tracked one or a fresh static-mode one of the same
image, reads the mouth less open, unless the tracked look reads it wide open (`OPEN_MOUTH`); a face
turned away (`turned`, `TURNED_DEG`) first gets those of whichever static look (of the whole image or of
the zoom window around the face) reads the mouth most open, if that reads it wide open (`wider_lips`),
and then the inner lips the image itself shows between the red lips (`seen_lips`) when those read it wide
open and more open still (`opened_lips`): face mesh reads many turned speakers' open mouths shut in every look.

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


# The head yaw (`eye_yaw_deg`) from which a face counts as turned away (`wider_lips` first). A speaker
# turned 40-50 deg (Figure 23 scene c, 1.05 m away) is tracked with the mouth read nearly shut while the
# jaw is open wide, and the static look at the whole image misses that face in most frames; a static look
# at the zoom window around it finds it. Development population, uoi suite, per_group=full over
# light_dim_warm, glasses_low_bald_heavy, glasses_thin_slim_short, skin_V_backlit_glasses,
# skin_VI_dim_warm and skin_V_dim_hazel, replayed on the recorded looks: seed 1 glasses_thin_slim_short
# c:2's right person (41 deg, jaw 0.44-0.78 of its range) read 0.03-0.19 tracked in 3 of its 4 scored
# frames, 0.9-2.4 in the window's look. Any value from 8 to 25 scored the same on seeds 1 and 2 (28: seed 2
# glasses_low_bald_heavy 1.0 -> 0.917, a speaker whose tracked mesh read its yaw 16-33 deg); facing faces
# read 0-6 deg (972 person-frames, seed 1); 20 was chosen. Taking the more open look at any opening (not
# only from OPEN_MOUTH) also lifted seed 2 skin_V_dim_hazel (paper rule 0.93 -> 1.0), but the speaking
# dataset's 140 sequences re-rendered (seed 8, not shipped) and read with the suite's landmarker: paper rule
# 0.917 -> 0.897 (silent faces turned away 0.836 -> 0.728: their window look reads a slit 0.2-0.9 open);
# with OPEN_MOUTH: paper rule 0.917 -> 0.919, lip motion 0.939 -> 0.945 (silent turned 0.836 / 0.873 ->
# 0.836 / 0.867). Keeping the less open look (`closer_lips`) for a turned face with none wide open matters:
# without it the paper rule there fell to 0.911 (silent turned 0.799).
TURNED_DEG = 20.0


def eye_yaw_deg(points: np.ndarray) -> float:
    """The head's yaw away from the camera (deg, 0-90) from the depth difference of the outer eye corners
    (mesh points 33 and 263, face mesh's z in the units of x)."""
    d = points[263] - points[33]
    return float(np.degrees(np.arctan2(abs(d[2]), abs(d[0]))))


def turned(face) -> bool:
    """Whether a face (`hri.landmarks.face.FaceLandmarks`) is turned away (`TURNED_DEG`)."""
    return eye_yaw_deg(face.points_px) >= TURNED_DEG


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
    out = []
    for face in tracked:
        other = _match(face, fresh)
        tracked_opening = _opening(face.points_px, pairs)
        if other is None or tracked_opening >= OPEN_MOUTH or _opening(other.points_px, pairs) >= tracked_opening:
            out.append(face)
        else:
            out.append(_with_lips(face, other, pairs))
    return out


def wider_lips(face, looks: list[list], pairs: tuple[tuple[int, int], ...]):
    """For a face turned away (`turned`): `face` with the inner lips of the face matched to it (as in
    `closer_lips`) in whichever of `looks` (each a list of fresh static-mode faces) reads the mouth most
    open, when that reads it at least OPEN_MOUTH open and more open than `face`'s own; None when none does."""
    own = _opening(face.points_px, pairs)
    wide = [(_opening(m.points_px, pairs), i, m) for i, m in enumerate(_match(face, look) for look in looks) if m is not None]
    wide = [w for w in wide if w[0] >= OPEN_MOUTH and w[0] > own]
    return _with_lips(face, max(wide)[2], pairs) if wide else None


def _match(face, fresh: list):
    """The `fresh` face whose centre lies in `face`'s mesh box, the nearest such; None if none does."""
    inside = [f for f in fresh if face.contains(f.center_px)]
    return min(inside, key=lambda f: float(np.linalg.norm(f.center_px - face.center_px)), default=None)


def _with_lips(face, other, pairs: tuple[tuple[int, int], ...]):
    """`face` with `other`'s inner-lip points (`pairs`), every other point its own."""
    idx = [i for pair in pairs for i in pair]
    points = face.points_px.copy()
    points[idx] = other.points_px[idx]
    return replace(face, points_px=points)


# Face mesh's outer lip contour (mesh indices); with the inner lips, the points whose redness is the lips'.
OUTER_LIP = (61, 146, 91, 181, 84, 17, 314, 405, 321, 375, 291, 409, 270, 269, 267, 0, 37, 39, 40, 185)
# The image's look at a turned face's mouth (`seen_lips`, `opened_lips`). A speaker turned 45-50 deg whose
# mouth is open wide in the image (the teeth and the dark inside between the red lips) has face mesh put both
# inner lips on the upper lip in every look, tracked, static or zoomed: dev seed 3, per_group=full,
# light_dim_warm c:1's right person read 0.03-0.09 in 8 of the 10 frames its jaw was 0.42-0.59 open. These
# turned speakers were nearly every wrong paper-rule decision of the Figure 23 scenes on the development
# population (per_group=full, seeds 3 / 4: 18 of 20 and 10 of 10 wrong frames; the rest a facing silent face's
# slit, light_frontal_cool a:2) and lip motion's one (seed 4 skin_II c:0). Redness, CIELAB a* (OpenCV's 8-bit
# less 128), tells the lips from the opening: the lips' redness is the LIP_PERCENTILE-th percentile at the
# lip points (a turned face's mesh puts some on the teeth or the cheek: their median read 17-18 where the lips
# read 31-45), a pixel is lip from LIP_RED of it and opening under GAP_RED of it (the teeth read 12-19 in the
# warm dim light). Chosen on seed 3's eight scenes with a wrong decision, replayed on their recorded looks and
# frames: paper rule 16 -> 29 of 35 decided frames at the 50th percentile, 33 at the 80th; LIP_RED 0.6 or 0.7
# and GAP_RED 0.6 or 0.65 the same. Lips reading no redder than MIN_LIP_RED bound no opening: the speaking
# dataset's 140 sequences re-rendered at seed 13 (no one's before, not shipped) and read by the suite's face
# mesh had a silent backlit face looking 20 deg up whose mesh lay on its chin (light_backlit_window, lips'
# redness 13-16) read open in 26 frames; without the floor its paper rule 0.940 -> 0.936 (silent turned 0.879
# -> 0.853); with 15: 0.943 (calibration half 0.950 -> 0.957, test half 0.930 -> 0.930; speakers turned away
# 0.914 -> 0.926, silent turned 0.879 either way), lip motion 0.941 either way. Replayed on the Figure 23 b
# and c scenes (per_group=full, the a scenes have no turned face): paper rule seed 1 509 -> 515 of 519 (518
# without the floor: skin_I c:2's lips read 11-23), seed 2 524 -> 533 of 534 (skin_V_dim_hazel c:1 0 -> 3 of
# 3), seed 3 509 -> 527 of 527; lip motion 519, 534, 527 of them right before and after. The uoi suite
# (`hri eval`), development population: per_group=full seed 3 paper rule 0.981 -> 0.998 of 1079 decided
# frames (worst skin_VI 0.909 -> light_frontal_cool 0.958, the facing slit), lip motion 1.0 and Figure 23
# 207 / 207 either way, rendered facing 1.0 in every group; seed 4 paper rule 0.991 -> 0.998 of 1082 (worst
# skin_II 0.917 -> iris_green 0.958), lip motion 0.999 -> 1.0 (skin_II 0.979 -> 1.0), Figure 23 207 / 207
# either way (rendered facing 0.998, skin_V_backlit_glasses' two misses the same with the image's look off);
# whole population seed 1 spread: paper rule
# 0.981 -> 1.0 (light_dim_warm 0.667 -> 1.0, skin_II_green_dim 0.909 -> 1.0), every other figure the same.
LIP_PERCENTILE = 80.0
LIP_RED = 0.7
GAP_RED = 0.6
MIN_LIP_RED = 15.0


def seen_lips(face, rgb: np.ndarray, pairs: tuple[tuple[int, int], ...]):
    """`face` with each lower inner-lip point (`pairs` of mesh indices, upper and lower) set below its upper
    point by the mouth's opening seen in `rgb` (the image the face was found in) there: down the head's
    vertical axis in the image, the longest run of opening pixels (`GAP_RED`) that starts from 0.1 of the
    face's RMS radius above the upper point to 0.3 below it, with lip pixels (`LIP_RED`) above and below it;
    none, no opening. None when the lips read no redder than MIN_LIP_RED (nothing to tell them from the opening)."""
    import cv2

    points = face.points_px
    h, w = rgb.shape[:2]
    mesh = points[:468, :2]
    radius = float(np.sqrt(((mesh - mesh.mean(axis=0)) ** 2).sum(axis=1).mean()))
    across = _unit(points[263, :2] - points[33, :2])
    down = _unit((points[152, :2] - points[10, :2]) - ((points[152, :2] - points[10, :2]) @ across) * across)
    lip_idx = list(OUTER_LIP) + [i for pair in pairs for i in pair]
    x0, y0 = np.floor(points[lip_idx, :2].min(axis=0) - radius).astype(int).clip(0, [w - 1, h - 1])
    x1, y1 = np.ceil(points[lip_idx, :2].max(axis=0) + radius).astype(int).clip(0, [w - 1, h - 1]) + 1
    red = cv2.cvtColor(np.ascontiguousarray(rgb[y0:y1, x0:x1]), cv2.COLOR_RGB2LAB)[..., 1].astype(np.float64) - 128.0

    def redness(xy: np.ndarray) -> np.ndarray:
        return red[np.rint(xy[..., 1] - y0).astype(int).clip(0, y1 - y0 - 1), np.rint(xy[..., 0] - x0).astype(int).clip(0, x1 - x0 - 1)]

    lip_red = float(np.percentile(redness(points[lip_idx, :2]), LIP_PERCENTILE))
    if lip_red <= MIN_LIP_RED:
        return None
    steps = np.arange(-0.3 * radius, 0.8 * radius, 0.5)  # half-pixel steps down from above the upper lip
    near = (steps >= -0.1 * radius) & (steps <= 0.3 * radius)
    out = points.copy()
    for u, v in pairs:
        line = redness(points[u, :2] + steps[:, None] * down)
        lip, gap = line >= LIP_RED * lip_red, line < GAP_RED * lip_red
        length = 0.0
        for i in np.flatnonzero(gap & near & np.r_[True, ~gap[:-1]]):  # where runs of opening pixels start
            end = i + int(np.argmax(~gap[i:])) if not gap[i:].all() else len(gap)
            if lip[:i].any() and lip[end:].any():
                length = max(length, 0.5 * (end - i))
        out[v, :2] = points[u, :2] + length * down
        out[v, 2] = points[u, 2]
    return replace(face, points_px=out)


def opened_lips(face, rgb: np.ndarray, pairs: tuple[tuple[int, int], ...]):
    """`face` with the inner lips the image shows (`seen_lips`) when they read the mouth at least OPEN_MOUTH
    open and more open than `face`'s own; else `face`."""
    seen = seen_lips(face, rgb, pairs)
    if seen is None:
        return face
    opening = _opening(seen.points_px, pairs)
    return seen if opening >= OPEN_MOUTH and opening > _opening(face.points_px, pairs) else face


def _unit(v: np.ndarray) -> np.ndarray:
    return v / max(float(np.linalg.norm(v)), 1e-12)
