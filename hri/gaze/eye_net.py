"""Eye landmarks by a small CNN: each eye's iris centre and two corners from a crop of the image.

The crop is placed from the face mesh (`crop_affine`): centred on the midpoint of MediaPipe's two
corners of the eye, turned with its corner-to-corner axis, SPAN mesh eye widths wide (CROP_SIZE
pixels; the person's right eye mirrored so both eyes look alike to the net), so a mesh that is off
by half an eye width still holds the eye. Each crop's channels are normalised to zero mean and unit
spread (`normalise`: dim, bright and coloured light look alike). `EyeNet` regresses the iris
centre and the corner on the crop's left and right; `learned_eyes(face, rgb)` is the
`hri.gaze.refine_eyes`-compatible entry point (the same `FaceLandmarks`, iris centres and corners
replaced). Works on any RGB image; nothing here knows about the simulation.

The shipped weights (WEIGHTS, 72k parameters, sha256 4eb26ab864b1...) are the weights d9125a0b4dcc
(next paragraph) fine-tuned again for a dark face in a dim room (twelfth session, 2026-12-18):
`PYTHONPATH=$PWD python -m evaluation.suites.gaze.eye_data make --seeds 100 --out DEV`, the same
`--seeds 101 --out DEV`, `... make --population DARK.toml --seeds 100 --out DARK` (DARK.toml: the
development population's skin_VI_dim_warm and skin_V_dim_hazel groups, copied), then `... eye_data
train --data DEV DARK --seeds 100-101 --init OLD.pt --lr 5e-4 --epochs 6 --oversample
skin_VI_side=8,skin_V_backlit_glasses=4,glasses_low_bald_heavy=4,light_side_left=4,skin_VI=2,light_backlit_window=2
--out hri/gaze/eye_net.pt` with OLD.pt the weights d9125a0b4dcc (`git show 6024d33:hri/gaze/eye_net.pt`;
6870 eyes, 10274 drawn per epoch, 100 s; two runs gave the same tensors). It is the last candidate
of the last paragraph (the figures there; sha256 286fa43da880 is the same tensors saved under another
name). Shipped by the lead over the helper's rule "no validation figure worse": it helps the dark-dim
groups by 2.2-3.3 deg (per_group=full, 120 cases a group), skin_VI_side's 120 cases (seed 2) by 0.4
and the sweep's 48 looks 0.60 -> 0.65, and loses only on small samples: the spread grid's worst group
at seed 2 (13.5 -> 14.7 deg, about 5 cases a group; at seed 1 it gains, 18.8 -> 16.3) and its pooled
median at seed 1 (3.68 -> 3.75; at seed 2 it gains, 5.29 -> 4.94). Grace Hopper reads 13.3 deg off
the camera (mutual gaze under 15 holds, with a smaller margin than 11.0), the astronaut 5.3.

The weights d9125a0b4dcc are the weights below (a52df0c4f7de) fine-tuned on the development
population's hard groups (2026-12-18):
`PYTHONPATH=$PWD python -m evaluation.suites.gaze.eye_data train --data /tmp/eyenet/data --seeds 100-102
--holdout 103 --epochs 6 --init OLD.pt --lr 5e-4 --oversample skin_VI_side=4,skin_V_backlit_glasses=4,
glasses_low_bald_heavy=4,light_side_left=4,skin_VI=2,light_backlit_window=2` with OLD.pt the earlier
weights (`git show 819c0ca:hri/gaze/eye_net.pt`; 12 min on the shared CPU, torch and numpy seed 0;
11352 eyes drawn per epoch). The groups and factors came from the earlier weights' errors on the
held-out seed 103 by group (pupil + corner median, crop px: skin_VI_side 6.5, skin_V_backlit_glasses
4.2, glasses_low_bald_heavy 2.9, light_side_left 2.9, skin_VI 2.3, light_backlit_window 2.3, every
other group 1.4-2.1) and about as large on their training seed 100: the net underfits these
groups, it has not seen too few of them. Held-out seed 103: pupil 1.00 crop px (90th percentile
2.49), corners 0.85 (2.29), against 1.11 (2.76) and 0.88 (2.71). Chosen on the development
population's validation seed 1 with `--set per_group=full` (each hard group's 120 headline cases,
scored offline on the stored MediaPipe faces with the shipped blend, calibrated / uncalibrated
median error, earlier weights -> fine-tuned 4 epochs, factors 3 / 2, lr 5e-4 -> these):
skin_VI_side 19.0 / 15.7 -> 14.6 / 12.2 -> 12.4 / 10.5 deg (gazed object 0.85 -> 0.89 -> 0.93);
skin_V_backlit_glasses 15.7 / 9.7 -> 13.9 / 8.2 -> 12.1 / 6.9; glasses_low_bald_heavy 11.9 / 10.2
-> 11.6 / 10.4 -> 11.2 / 9.9; light_side_left 11.2 / 10.2 -> 9.3 / 8.2 (these); skin_VI 9.2 / 6.1 ->
8.0 / 5.7 -> 6.9 / 5.0; skin_II_green_dim 6.4 / 5.0 -> 6.8 / 5.0; light_dim_warm 3.9 / 4.0 -> 3.9 /
3.9. Every group, seeds 1 and 2 (the spread grid, about 6 headline cases a group): pooled 3.50 /
4.18 -> 3.50 / 3.87 deg, worst group 15.2 skin_VI_side / 15.8 skin_V_backlit_glasses -> 12.9
skin_V_backlit_glasses / 14.2 skin_VI, uncalibrated worst 15.4 / 13.9 -> 10.5 / 10.7
(glasses_low_bald_heavy), gazed object worst 0.80 / 0.83 -> 1.00 / 0.83, far band 7.07 / 5.59 ->
7.50 / 5.94 (worst 29.2 / 27.8 -> 22.2 / 29.1). Photographs (`evaluation.suites.gaze.photos`,
shipped eyes, deg off the camera): astronaut 6.1 -> 6.8 -> 5.6, Grace Hopper 6.5 -> 8.6 -> 11.0
(mutual gaze under 15 in all; her margin shrinks as the hard groups weigh more).

The weights before (a52df0c4f7de) were made by
`PYTHONPATH=$PWD python -m evaluation.suites.gaze.eye_data make --seeds 100-103 --out /tmp/eyenet/data`
then `... eye_data train --data /tmp/eyenet/data --seeds 100-102 --holdout 103 --out hri/gaze/eye_net.pt`
(10 epochs, batch 64, AdamW one-cycle 2e-3, torch and numpy seed 0, one thread; 13-15 min on the
shared CPU; two runs gave the same file, sha256 a52df0c4f7de...): rendered gaze-suite frames of the
development population (populations/development.toml) at seeds 100-102, 6882 eyes (every eye of every frame whose face
MediaPipe found) with the true pupil and corner pixels, augmented (brightness, gamma, colour gain,
side-light shading, glasses rims across the brow and the lower lid, noise, blur, shift, scale,
turn: `evaluation.suites.gaze.eye_data.augment`). On the held-out seed 103 (2294 eyes,
un-augmented crops) the median error is 1.11 crop px for the pupil (90th percentile 2.76) and 0.88
for the corners (2.71); a crop pixel is 1.3 image pixels at 1 m. The weights before the shading
and the rims did better there (0.86 / 2.36 and 0.76 / 2.14) but put the corners of the Grace
Hopper photograph (`evaluation.suites.gaze.photos`) on her dark cat-eye rims, 31.4 deg off the
camera; these read her 6.5 deg off it (the astronaut 17.1 against 14.6; her irises are too small
for the refinement, `hri.gaze.hybrid` keeps the blend there). Cost: 3.2 ms CPU per face (two eyes,
one thread).

Retrained from scratch and not shipped (2026-12-18, before the fine-tuning; each scored offline on the development population's
stored faces of validation seeds 1 and 2 with the shipped blend and the calibration check, and on
the sweep's headline gaze looks, seed 1 (12 looks) and seed 2 with all four objects (24)): milder
re-lighting and rims (GAMMA_MAX 2.0, SHADE_P 0.3, SHADE_DEPTH 0.7, RIM_P 0.2 / 0.1), and the same
with the sweep's kind of look added (`evaluation.suites.gaze.eye_data make --wide`, seeds 104-105:
the head turned 0-50 deg, the eyes up to 55 deg in the head, where the weights a52df0c4f7de's pupils are 7-15 px
off, across the eye). Seed 1 / 2 calibrated median and worst group, far band worst group, sweep
seed 1 median and gazed object, photographs (astronaut, Grace Hopper; deg off the camera):
the weights a52df0c4f7de 3.50 / 4.18, 15.2 / 15.8, 29.2 / 27.8, 18.5 deg 0.67, 6.1 / 6.5; milder 3.43 / 3.98,
13.3 / 14.2, 34.6 / 38.1, 14.3 0.83, 4.4 / 11.2; milder + wide seed 104 3.28 / 3.83, 13.7 / 15.8,
30.8 / 44.5, 8.1 1.00, 6.3 / 14.9; milder + wide 104-105 3.87 / 4.84, 15.5 / 13.4, 35.0 / 47.7, 6.7
1.00, 3.0 / 12.3; these augmentations + wide 104-105 3.15 / 4.04, 19.4 / 14.5, 35.5 / 39.7, 7.1
0.92, 6.8 / 13.7. The wide looks fix the sweep's extreme eye turns, but every candidate loses Grace
Hopper (her cat-eye rims) and the far band's worst group, and the worst groups move by as much
between two data sets as between two candidates.

Fine-tuned for a dark face in a dim room (2026-12-18, from d9125a0b4dcc; the groups skin_VI_dim_warm
and skin_V_dim_hazel, new in the development population: `eye_data make --population` a file of
just the two, seed 100, and of the whole population, seeds 100-101, then `eye_data train --data
DEV DARK --init` these weights, 6 epochs; scored offline on stored faces as above). The two groups'
error is the eyes, not head pose (true pupils and corners put in: 3.1 / 2.6 deg): MediaPipe's
pupils are 10-18 px off, skin_VI_dim_warm's refined ones 21-24 px (the fallback takes the learned
one, 3 px off), the refined corners 8-15 px (the blend keeps three quarters of them). Calibrated
median of the two groups with per_group=full (seed 1; seed 2), the whole population's spread grid
(pooled seed 1 / 2, worst group seed 1 / 2, skin_VI_side each time), skin_VI_side per_group=full
seed 2, the sweep's gaze looks of seeds 1-4 (48; gazed object): these weights 12.1 / 8.7; 10.7 /
8.6; 3.68 / 5.29, 18.8 / 13.5; 11.7; 0.60. Dev seed 100, lr 5e-4, the hard groups oversampled as
above: 9.7 / 8.4; 8.4 / 7.7; 4.00 / 5.14, 19.6 / 15.2; 11.6; 0.58. The same, none oversampled:
10.1 / 8.8; 9.0 / 8.0; 3.89 / 4.63, 23.3 / 13.7; 14.6; 0.62. Dev seeds 100-101, lr 3e-4, none: 9.3
/ 8.7; 9.4 / 8.2; 3.72 / 4.57, 18.0 / 15.3; 12.8; 0.60. Dev seeds 100-101, lr 5e-4, oversampled:
9.6 / 8.2; 8.6 / 7.6; 3.68 / 4.50, 21.2 / 14.6; 12.1; 0.60. The same with skin_VI_side=8 (the
best, sha256 286fa43da880...): 8.8 / 7.3; 7.4 / 7.3; 3.75 / 4.94, 16.3 (glasses_thin_slim_short) /
14.7; 11.3; 0.65. Photographs: all mutual gaze (Grace Hopper 2.6-13.3 deg, 13.3 the last). Each
helps skin_VI_dim_warm by 1.3-3.3 deg and loses the spread grid's worst group on a seed (about 5
cases a group), all but the fourth the pooled seed 1 too (+0.04 to +0.32 deg). The
sweep's loss is not these weights': on those 48 looks they read 0.60, the weights a52df0c4f7de 0.62;
both fail the head facing the camera with the eyes 45-55 deg in the head (16 looks, 33 deg: the
pupils 10 px off, 3.6 deg with the true ones) and, at 40 deg of head turn, the mesh (34 px off).
"""

from __future__ import annotations

import dataclasses
import pickle
from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np

from hri.errors import InputError
from hri.gaze.corners import EYES
from hri.landmarks.face import FaceLandmarks

WEIGHTS = Path(__file__).with_name("eye_net.pt")
CROP_SIZE = (80, 48)  # (width, height) of the net's input crop, pixels
# The crop is SPAN mesh eye widths wide (and SPAN * 48 / 80 high): MediaPipe's corners are 6-20 px
# off in the worst development groups, a third to a half of a 41 px eye width at 1 m (C920, 1080p).
SPAN = 2.5
MIN_EYE_WIDTH_PX = 4.0  # a mesh eye narrower than this holds no resolvable eye


def crop_affine(face: FaceLandmarks, eye: int, span: float = SPAN, size: tuple[int, int] = CROP_SIZE) -> np.ndarray:
    """(2, 3) affine from image pixels to the crop of eye `eye` (0: the person's left, 1: their
    right; the rows of `hri.gaze.corners.EYES`), `span` mesh eye widths across `size` (w, h) pixels.
    Its x runs along the eye from the inner corner to the outer one (eye 1 is mirrored; for a
    face facing the camera x is the image's x for eye 0), its y down across the eye."""
    pts = np.asarray(face.points_px, dtype=np.float64)[:, :2]
    a, b, _ = EYES[eye]
    axis = pts[b] - pts[a]
    width = float(np.linalg.norm(axis))
    if not np.isfinite(width) or width < MIN_EYE_WIDTH_PX:
        raise InputError(f"eye_net: eye {eye}'s mesh corners are {width:.1f} px apart (need >= {MIN_EYE_WIDTH_PX} px, finite)")
    centre = 0.5 * (pts[a] + pts[b])
    w, h = face.image_size
    if not (0 <= centre[0] < w and 0 <= centre[1] < h):
        raise InputError(f"eye_net: eye {eye}'s crop centre ({centre[0]:.0f}, {centre[1]:.0f}) lies outside the {w}x{h} image")
    d = axis / width  # from EYES[eye][0] to EYES[eye][1]: toward image left on an upright face
    v = np.array([d[1], -d[0]])  # the crop's y: -d turned +90 deg, down the image
    u = -d if eye == 0 else d  # eye 0: from its inner corner EYES[0][1]; eye 1: from EYES[1][0]
    scale = size[0] / (span * width)  # crop pixels per image pixel
    R = scale * np.stack([u, v])
    return np.hstack([R, (np.array(size) / 2.0 - R @ centre)[:, None]])


def normalise(crop: np.ndarray) -> np.ndarray:
    """(3, h, w) float32 of an (h, w, 3) uint8 crop: each channel less its mean, over its spread."""
    x = crop.astype(np.float32).transpose(2, 0, 1)
    mean = x.mean(axis=(1, 2), keepdims=True)
    std = x.std(axis=(1, 2), keepdims=True)
    return (x - mean) / np.maximum(std, 2.0)


def to_unit(px: np.ndarray, size: tuple[int, int] = CROP_SIZE) -> np.ndarray:
    """Crop pixels (..., 2) to the net's output units: (0, 0) the crop's centre, +-1 its left / right edge."""
    return (np.asarray(px) - np.array(size) / 2.0) / (size[0] / 2.0)


def from_unit(u: np.ndarray, size: tuple[int, int] = CROP_SIZE) -> np.ndarray:
    """The inverse of `to_unit`."""
    return np.asarray(u) * (size[0] / 2.0) + np.array(size) / 2.0


def _model():
    import torch
    from torch import nn

    def block(i, o, stride):
        return [nn.Conv2d(i, o, 3, stride=stride, padding=1, bias=False), nn.BatchNorm2d(o), nn.ReLU(inplace=True)]

    class EyeNet(nn.Module):
        """(N, 3, 48, 80) normalised crops -> (N, 3, 2) iris centre, left corner, right corner (`to_unit`)."""

        def __init__(self):
            super().__init__()
            self.features = nn.Sequential(*block(3, 8, 2), *block(8, 16, 1), nn.MaxPool2d(2), *block(16, 24, 1),
                                          nn.MaxPool2d(2), *block(24, 32, 1), nn.MaxPool2d(2), *block(32, 48, 1))
            self.head = nn.Sequential(nn.Flatten(), nn.Linear(48 * 3 * 5, 64), nn.ReLU(inplace=True), nn.Linear(64, 6))

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            return self.head(self.features(x)).view(-1, 3, 2)

    return EyeNet()


def build_net():
    """A fresh, untrained `EyeNet` (torch module); `load_net` for the shipped one."""
    return _model()


@lru_cache(maxsize=4)
def load_net(path: str = str(WEIGHTS)):
    """The EyeNet with the weights at `path` (a `state_dict` read with weights_only), in eval mode."""
    import torch

    p = Path(path)
    if not p.is_file():
        raise InputError(f"eye_net: no weights at {p}")
    net = _model()
    try:
        net.load_state_dict(torch.load(p, map_location="cpu", weights_only=True))
    except (RuntimeError, ValueError, EOFError, pickle.UnpicklingError) as e:
        raise InputError(f"eye_net: {p} is not an EyeNet state_dict ({type(e).__name__}: {str(e).splitlines()[0][:120]})") from None
    return net.eval()


def eye_crops(face: FaceLandmarks, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """((2, h, w, 3) uint8 crops, (2, 2, 3) affines image -> crop) of the face's two eyes in `rgb`."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.size == 0:
        raise InputError(f"eye_net needs an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
    if tuple(face.image_size) != (rgb.shape[1], rgb.shape[0]):
        raise InputError(f"eye_net: the face was found on a {face.image_size} image, got {rgb.shape[1]}x{rgb.shape[0]}")
    affines = np.stack([crop_affine(face, e) for e in (0, 1)])
    crops = np.stack([cv2.warpAffine(rgb, A, CROP_SIZE, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
                      for A in affines])
    return crops, affines


def predict_crops(crops: np.ndarray, path: str = str(WEIGHTS)) -> np.ndarray:
    """(N, 3, 2) crop pixels of the iris centre, left and right corner for (N, h, w, 3) uint8 crops."""
    import torch

    x = torch.from_numpy(np.stack([normalise(c) for c in crops]))
    with torch.no_grad():
        out = load_net(path)(x).numpy().astype(np.float64)
    return from_unit(out)


def learned_eyes(face: FaceLandmarks, rgb: np.ndarray, path: str = str(WEIGHTS)) -> FaceLandmarks:
    """A copy of `face` whose two iris centres and four eye corners are the EyeNet's on `rgb`, the
    image the landmarks came from (use it where `hri.gaze.refine_eyes` is used)."""
    crops, affines = eye_crops(face, rgb)
    pred = predict_crops(crops, path)
    pts = np.array(face.points_px, dtype=np.float64)
    for eye, ((a, b, iris), A, p) in enumerate(zip(EYES, affines, pred)):
        Ainv = cv2.invertAffineTransform(A)
        img = p @ Ainv[:, :2].T + Ainv[:, 2]
        first, second = (img[2], img[1]) if eye == 0 else (img[1], img[2])  # the crop's left is the inner corner
        pts[iris, :2], pts[a, :2], pts[b, :2] = img[0], first, second
    return dataclasses.replace(face, points_px=pts)
